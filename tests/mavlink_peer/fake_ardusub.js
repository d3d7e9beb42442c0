// vehicle_io --backend mavlink against a fake ArduSub written with node-mavlink, over
// real UDP on 127.0.0.1 and real DDS (its own domain, set by CTest):
//  A. connection: our HEARTBEAT (sysid 255, GCS) at 1 Hz, SET_MESSAGE_INTERVAL for the three
//     streams, DO_SET_MODE ALT_HOLD (the fake ignores the first one: we must retry with
//     confirmation 1), ARM; vehicle/state shows armed, mode 2, link_ok, depth and battery
//     from the fake's telemetry;
//  B. control/command -> MANUAL_CONTROL values (the feed-forward in its steady state,
//     computed here independently from the README's equations), rate >= 45 Hz, target 1;
//  C. garbage, a corrupted and a truncated frame, a second vehicle and a second GCS from
//     another socket: no crash, link_errors counts them, MANUAL_CONTROL keeps going to the
//     fake only;
//  D. the command writer killed: failsafe in vehicle/state and neutral MANUAL_CONTROL within
//     the timeout, never silence;
//  E. the fake disarms on its own: vehicle/state shows it, nothing re-arms it;
//  F. the fake falls silent: link_ok false, telemetry_stale true within the link timeout.
// usage: node fake_ardusub.js BIN_DIR UDP_PORT      (exit 0 when every check holds)
'use strict';
const { Proc, echo, MavPeer, rateOf, sleep, mono, checker } = require('./harness');

const [bin, portArg] = process.argv.slice(2);
const port = Number(portArg);
const { check, finish } = checker();

const HEARTBEAT = 0, SYS_STATUS = 1, ATTITUDE = 30, MANUAL_CONTROL = 69, COMMAND_LONG = 76, COMMAND_ACK = 77, SCALED_PRESSURE2 = 137;

// The feed-forward of services/vehicle_io/README.md, written out again here, as the
// pulses ArduSub must derive from our sticks: pulse = trunc(1500 + 0.4 g v).
const GAIN = 0.5;
const pulseOf = (v) => Math.trunc(1500 + 0.4 * GAIN * v);
function expectedPulses(u, v, w) {
  const yawP = 4.5, dz = 40, xmax = 113.14, ymax = 84.85;
  const thrustPulse = (f) => Math.round(1500 + 400 * Math.max(-GAIN, Math.min(GAIN, f)));
  // Damping, and the turn's Coriolis terms at the commanded rate: -m_v v r in surge, +m_u u r
  // in sway (m_u = 17, m_v = 24.2 kg); the 0.3 s velocity reference has settled by then, so its
  // acceleration term m a is 0.
  const x = thrustPulse((4.03 * u + 18.18 * u * Math.abs(u) - 24.2 * v * w) / xmax);
  const y = thrustPulse(-(6.22 * v + 21.66 * v * Math.abs(v) + 17.0 * u * w) / ymax);
  const rateCwCdeg = (-w * 18000) / Math.PI;
  const d = Math.abs(rateCwCdeg) / ((4500 / (400 - dz)) * yawP);  // us beyond the dead zone
  const r = 1500 + Math.sign(rateCwCdeg) * Math.round(dz + d);
  return { x, y, r };
}

async function main() {
  const fake = new MavPeer(1, 1);
  await fake.ready;
  const state = { armed: false, mode: 19, beating: true, modeRequests: 0, armRequests: [], intervals: [] };
  fake.onPacket = (p) => {
    if (p.header.msgid !== COMMAND_LONG || p.header.sysid !== 255) return;
    const c = p.fields;
    if (c.target_system !== 1) return;
    let result = 0;
    if (c.command === 176) {
      state.modeRequests += 1;
      if (state.modeRequests === 1) return;  // lost: vehicle_io must resend
      state.mode = c.param2;
    } else if (c.command === 400) {
      state.armRequests.push({ t: mono(), arm: c.param1, confirmation: c.confirmation });
      state.armed = c.param1 === 1;
    } else if (c.command === 511) {
      state.intervals.push({ msgid: c.param1, us: c.param2 });
    } else {
      result = 3;
    }
    fake.send(COMMAND_ACK, { command: c.command, result }, port);
  };
  const depth = 0.85;  // m
  const pressure = 1013.25 + (depth * 997 * 9.80665) / 100;
  const t0 = mono();
  const timers = [
    setInterval(() => state.beating && fake.send(HEARTBEAT, { custom_mode: state.mode, type: 12, autopilot: 3, base_mode: 1 | (state.armed ? 128 : 0), system_status: 4, mavlink_version: 3 }, port), 1000),
    setInterval(() => state.beating && fake.send(ATTITUDE, { time_boot_ms: Math.round((mono() - t0) * 1000), roll: 0.01, pitch: 0.02, yaw: 0.5, rollspeed: 0, pitchspeed: 0, yawspeed: -0.1 }, port), 20),
    setInterval(() => state.beating && fake.send(SCALED_PRESSURE2, { time_boot_ms: 1, press_abs: pressure, press_diff: 0, temperature: 1800 }, port), 40),
    setInterval(() => state.beating && fake.send(SYS_STATUS, { voltage_battery: 15800, current_battery: -1, battery_remaining: -1 }, port), 500),
  ];

  const vio = new Proc('vehicle_io', `${bin}/vehicle_io`, ['--backend', 'mavlink', '--set', 'mavlink.host=127.0.0.1', '--set', `mavlink.port=${port}`, '--set', 'rates.stats_period_s=0']);
  const states = echo(bin, 'vehicle/state');
  let pub = null;
  try {
    await vio.waitFor(/ready/, 30);
    fake.send(HEARTBEAT, { custom_mode: state.mode, type: 12, autopilot: 3, base_mode: 1, system_status: 3, mavlink_version: 3 }, port);
    const cmd = { v_xi_m_s: 0.2, v_eta_m_s: 0.1, omega_rad_s: 0.3, depth_m: -1 };
    pub = new Proc('pub', `${bin}/cohelm-topic`, ['pub', 'control/command', '--json', JSON.stringify(cmd), '--rate', '50']);
    pub.quiet = true;

    // --- A. connection ---
    const deadlineA = mono() + 15;
    while (mono() < deadlineA && !(state.armed && state.mode === 2)) await sleep(50);
    await sleep(2500);
    const gcsBeats = fake.of(HEARTBEAT).filter((p) => p.header.sysid === 255);
    check(gcsBeats.length >= 2 && gcsBeats.every((p) => p.fields.type === 6 && p.fields.autopilot === 8), `GCS heartbeats from sysid 255, type 6 (${gcsBeats.length})`);
    const hbRate = rateOf(gcsBeats);
    check(hbRate.hz > 0.8 && hbRate.hz < 1.25, `heartbeat rate ${hbRate.hz.toFixed(2)} Hz (gaps ${gcsBeats.slice(1).map((p, i) => (p.t - gcsBeats[i].t).toFixed(3)).join(" ")} s)`);
    check([30, 137, 1].every((id) => state.intervals.some((i) => i.msgid === id && i.us > 0)), `SET_MESSAGE_INTERVAL for 30, 137, 1 (${JSON.stringify(state.intervals)})`);
    const modeCmds = fake.of(COMMAND_LONG).filter((p) => p.fields.command === 176);
    check(modeCmds.length >= 2 && modeCmds[1].fields.confirmation === 1 && modeCmds[1].fields.param2 === 2, `DO_SET_MODE 2 retried with confirmation 1 (${modeCmds.map((p) => p.fields.confirmation)})`);
    check(state.mode === 2 && state.armed, `fake now in ALT_HOLD and armed (mode ${state.mode}, armed ${state.armed})`);
    const sA = states.samples.filter((x) => x.t > mono() - 1).map((x) => x.s);
    const last = sA[sA.length - 1] || {};
    check(last.armed === true && last.vehicle_mode === 2 && last.link_ok === true && last.telemetry_stale === false, `vehicle/state armed ${last.armed}, mode ${last.vehicle_mode}, link_ok ${last.link_ok}, stale ${last.telemetry_stale}`);
    check(Math.abs(last.depth_m - depth) < 0.002, `depth ${last.depth_m} m from SCALED_PRESSURE2 (want ${depth})`);
    check(Math.abs(last.battery_v - 15.8) < 1e-6, `battery ${last.battery_v} V from SYS_STATUS`);
    check(Math.abs(last.yaw_rad - (Math.PI / 2 - 0.5)) < 1e-5 && Math.abs(last.yaw_rate_rad_s - 0.1) < 1e-6 && Math.abs(last.pitch_rad + 0.02) < 1e-6, `attitude converted (yaw ${last.yaw_rad}, rate ${last.yaw_rate_rad_s}, pitch ${last.pitch_rad})`);

    // --- B. commands -> MANUAL_CONTROL ---
    const tB = mono();
    await sleep(2000);
    const mc = fake.of(MANUAL_CONTROL, tB).filter((p) => p.header.sysid === 255);
    const want = expectedPulses(cmd.v_xi_m_s, cmd.v_eta_m_s, cmd.omega_rad_s);
    const lastMc = mc[mc.length - 1].fields;
    const got = { x: pulseOf(lastMc.x), y: pulseOf(lastMc.y), r: pulseOf(lastMc.r) };
    check(got.x === want.x && got.y === want.y && got.r === want.r && lastMc.z === 500, `MANUAL_CONTROL x ${lastMc.x} y ${lastMc.y} r ${lastMc.r} z ${lastMc.z} -> pulses ${JSON.stringify(got)} (want ${JSON.stringify(want)}, z 500)`);
    check(mc.every((p) => p.fields.target === 1), 'MANUAL_CONTROL target 1');
    const mcRate = rateOf(mc);
    check(mcRate.hz >= 45, `MANUAL_CONTROL ${mcRate.hz.toFixed(1)} Hz, period p50 ${mcRate.p50_ms.toFixed(1)} ms p99 ${mcRate.p99_ms.toFixed(1)} ms max ${mcRate.max_ms.toFixed(1)} ms sd ${mcRate.sd_ms.toFixed(2)} ms`);

    // --- C. bad input and other systems ---
    const errorsBefore = last.link_errors;
    const intruder = new MavPeer(2, 1);
    await intruder.ready;
    const gcs2 = new MavPeer(254, 190);
    await gcs2.ready;
    const good = fake.protocol.serialize(require('./peer_common').makeMessage(HEARTBEAT, { custom_mode: 2, type: 12, autopilot: 3, base_mode: 129 }), 7);
    const corrupt = Buffer.from(good); corrupt[12] ^= 0xff;
    for (let i = 0; i < 20; ++i) {
      fake.raw(Buffer.from([0x00, 0xfd, 0x33, 0x99, 0x12, 0xfe, 0x01]), port);
      fake.raw(corrupt, port);
      fake.raw(good.subarray(0, 9), port);
      intruder.send(HEARTBEAT, { custom_mode: 2, type: 12, autopilot: 3, base_mode: 0 }, port);
      gcs2.send(MANUAL_CONTROL, { x: 1000, y: 0, z: 500, r: 0, target: 1 }, port);
      await sleep(20);
    }
    await sleep(1500);
    const sC = states.samples[states.samples.length - 1].s;
    check(vio.child.exitCode === null, 'vehicle_io still running after bad input');
    check(sC.link_errors - errorsBefore >= 80, `link_errors rose by ${sC.link_errors - errorsBefore} (>= 80 of 100 bad datagrams)`);
    check(sC.armed === true, 'a second vehicle did not change armed');
    check(intruder.packets.length === 0 && gcs2.packets.length === 0, `nothing sent to the intruders (${intruder.packets.length}, ${gcs2.packets.length})`);
    const warnLines = vio.lines.filter((l) => /mavlink: (bad_crc|garbage|truncated|frame from system)/.test(l.line));
    check(warnLines.length > 0 && warnLines.length <= 8, `bad input logged once per burst (${warnLines.length} lines)`);
    intruder.close();
    gcs2.close();

    // --- D. the command writer dies ---
    pub.child.kill('SIGKILL');
    const tKill = mono();
    let tNeutral = null;
    let tFailsafe = null;
    while (mono() - tKill < 5 && (tNeutral === null || tFailsafe === null)) {
      const n = fake.of(MANUAL_CONTROL, tKill).find((p) => p.fields.x === 0 && p.fields.y === 0 && p.fields.r === 0 && p.fields.z === 500);
      if (n && tNeutral === null) tNeutral = n.t;
      const f = states.samples.find((x) => x.t >= tKill && x.s.failsafe === true);
      if (f && tFailsafe === null) tFailsafe = f.t;
      await sleep(10);
    }
    check(tNeutral !== null && tNeutral - tKill < 1.0, `neutral MANUAL_CONTROL ${tNeutral ? (tNeutral - tKill).toFixed(3) : 'never'} s after the writer was killed (timeout 0.25 s)`);
    check(tFailsafe !== null && tFailsafe - tKill < 1.0, `failsafe in vehicle/state after ${tFailsafe ? (tFailsafe - tKill).toFixed(3) : 'never'} s`);
    await sleep(1000);
    const mcD = fake.of(MANUAL_CONTROL, tKill + 0.5);
    check(rateOf(mcD).hz >= 45 && mcD.every((p) => p.fields.x === 0 && p.fields.z === 500), `neutral MANUAL_CONTROL keeps coming in failsafe (${rateOf(mcD).hz.toFixed(1)} Hz)`);

    // --- E. vehicle-side disarm ---
    const armsBefore = state.armRequests.length;
    state.armed = false;
    const tDis = mono();
    fake.send(HEARTBEAT, { custom_mode: state.mode, type: 12, autopilot: 3, base_mode: 1, system_status: 4, mavlink_version: 3 }, port);
    let tSeen = null;
    while (mono() - tDis < 3 && tSeen === null) {
      const s = states.samples.find((x) => x.t >= tDis && x.s.armed === false);
      if (s) tSeen = s.t;
      await sleep(10);
    }
    check(tSeen !== null, `vehicle-side disarm in vehicle/state after ${tSeen ? (tSeen - tDis).toFixed(3) : 'never'} s`);
    await sleep(2000);
    check(state.armRequests.length === armsBefore && !state.armed, 'nothing re-armed the vehicle');

    // --- F. the vehicle falls silent ---
    state.beating = false;
    const tSilent = mono();
    let tLost = null;
    let tStale = null;
    while (mono() - tSilent < 8 && tLost === null) {
      const s = states.samples.find((x) => x.t >= tSilent && x.s.link_ok === false);
      if (s) tLost = s.t;
      const st = states.samples.find((x) => x.t >= tSilent && x.s.telemetry_stale === true);
      if (st && tStale === null) tStale = st.t;
      await sleep(20);
    }
    check(tStale !== null && tStale - tSilent < 1.5, `telemetry_stale after ${tStale ? (tStale - tSilent).toFixed(2) : 'never'} s (timeout 0.5 s)`);
    check(tLost !== null && tLost - tSilent > 2.0 && tLost - tSilent < 5.0, `link_ok false after ${tLost ? (tLost - tSilent).toFixed(2) : 'never'} s (last heartbeat up to 1 s before; timeout 3 s)`);
    await sleep(500);
    const mcF = rateOf(fake.of(MANUAL_CONTROL, tSilent + 0.5));
    check(mcF.hz >= 45, `MANUAL_CONTROL still sent toward a silent vehicle (${mcF.hz.toFixed(1)} Hz)`);
  } finally {
    timers.forEach(clearInterval);
    if (pub) await pub.stop();
    const r = await vio.stop();
    await states.stop();
    fake.close();
    check(r.code === 0, `vehicle_io stopped with exit ${r.code} on SIGTERM`);
  }
  finish();
}

main().catch((e) => { console.error(e); process.exit(1); });
