// The ArduSub stand-in (ardusub_sim) checked by a node-mavlink GCS client over UDP, for the
// ArduSub behaviour vehicle_io relies on: heartbeat identity, default and requested stream
// rates, modes (GUIDED denied without a position estimate), arming with COMMAND_ACK, the
// sysid 255 gate on MANUAL_CONTROL, r as a yaw-rate demand with ArduSub's scaling, z as a
// climb demand in ALT_HOLD, and the 3 s pilot-input failsafe.
// usage: node standin_client.js BIN_DIR UDP_PORT
'use strict';
const { Proc, MavPeer, rateOf, sleep, mono, checker } = require('./harness');

const [bin, portArg] = process.argv.slice(2);
const port = Number(portArg);
const { check, finish } = checker();
const HEARTBEAT = 0, ATTITUDE = 30, MANUAL_CONTROL = 69, COMMAND_LONG = 76, COMMAND_ACK = 77, SCALED_PRESSURE2 = 137, STATUSTEXT = 253;

async function main() {
  const gcs = new MavPeer(255, 190, port);
  await gcs.ready;
  const other = new MavPeer(254, 190);
  await other.ready;
  const sim = new Proc('ardusub_sim', `${bin}/ardusub_sim`, ['--gcs', `127.0.0.1:${port}`]);
  let vehiclePort = null;
  let mcTimer = null;
  try {
    await sim.waitFor(/ready/, 20);
    const t0 = mono();
    while (mono() - t0 < 5 && !gcs.of(HEARTBEAT).length) await sleep(20);
    const hb0 = gcs.of(HEARTBEAT)[0];
    vehiclePort = hb0.from.port;
    check(hb0.header.sysid === 1 && hb0.header.compid === 1 && hb0.fields.type === 12 && hb0.fields.autopilot === 3, 'heartbeat: sysid 1/1, SUBMARINE, ARDUPILOTMEGA');
    check(hb0.fields.custom_mode === 19 && (hb0.fields.base_mode & 128) === 0, 'boots in MANUAL, disarmed');
    const beat = setInterval(() => gcs.send(HEARTBEAT, { type: 6, autopilot: 8, system_status: 4, mavlink_version: 3 }, vehiclePort), 1000);
    await sleep(2200);
    const att0 = rateOf(gcs.of(ATTITUDE, t0 + 0.2));
    check(att0.hz > 3 && att0.hz < 5, `default ATTITUDE ${att0.hz.toFixed(2)} Hz (SR default 4 Hz)`);

    const cmd = (command, p1, p2) => {
      const t = mono();
      gcs.send(COMMAND_LONG, { command, param1: p1, param2: p2, target_system: 1, target_component: 1 }, vehiclePort);
      return t;
    };
    const ackOf = async (command, since) => {
      const end = mono() + 2;
      while (mono() < end) {
        const a = gcs.of(COMMAND_ACK, since).find((p) => p.fields.command === command);
        if (a) return a.fields;
        await sleep(10);
      }
      return null;
    };
    let t = cmd(511, 30, 20000);
    const aInt = await ackOf(511, t);
    check(aInt && aInt.result === 0 && aInt.target_system === 255, `SET_MESSAGE_INTERVAL acked (${JSON.stringify(aInt)})`);
    const tRate = mono();
    await sleep(1500);
    const att1 = rateOf(gcs.of(ATTITUDE, tRate + 0.2));
    check(att1.hz > 45 && att1.hz < 52, `requested ATTITUDE ${att1.hz.toFixed(1)} Hz (50 asked)`);
    t = cmd(176, 1, 4);
    const aGuided = await ackOf(176, t);
    check(aGuided && aGuided.result === 2, `GUIDED denied without a position estimate (result ${aGuided && aGuided.result})`);
    t = cmd(176, 1, 2);
    const aMode = await ackOf(176, t);
    t = cmd(400, 1, 0);
    const aArm = await ackOf(400, t);
    check(aMode && aMode.result === 0 && aArm && aArm.result === 0, 'ALT_HOLD and ARM accepted');
    const tArm = mono();
    mcTimer = setInterval(() => gcs.send(MANUAL_CONTROL, { x: 0, y: 0, z: 500, r: 0, target: 1 }, vehiclePort), 40);
    await sleep(1200);
    const hbArmed = gcs.of(HEARTBEAT, tArm).pop();
    check(hbArmed && hbArmed.fields.custom_mode === 2 && (hbArmed.fields.base_mode & 128) !== 0, 'heartbeat shows ALT_HOLD and armed');

    // The gate: full yaw stick from sysid 254 does nothing.
    clearInterval(mcTimer);
    mcTimer = setInterval(() => {
      gcs.send(MANUAL_CONTROL, { x: 0, y: 0, z: 500, r: 0, target: 1 }, vehiclePort);
      other.send(MANUAL_CONTROL, { x: 0, y: 0, z: 500, r: 1000, target: 1 }, vehiclePort);
    }, 40);
    await sleep(1500);
    const yawGate = gcs.of(ATTITUDE).pop().fields.yawspeed;
    check(Math.abs(yawGate) < 0.01, `MANUAL_CONTROL from sysid 254 ignored (yawspeed ${yawGate.toFixed(4)} rad/s)`);

    // r = 600 at gain 0.5: pulse 1620, 80 us past the 40 us dead zone -> 4500 * 80 / 360 =
    // 1000 cdeg of stick, times ACRO_YAW_P 4.5 = 45 deg/s clockwise.
    clearInterval(mcTimer);
    mcTimer = setInterval(() => gcs.send(MANUAL_CONTROL, { x: 0, y: 0, z: 800, r: 600, target: 1 }, vehiclePort), 40);
    const tYaw = mono();
    const p0 = gcs.of(SCALED_PRESSURE2).pop().fields.press_abs;
    await sleep(2500);
    const yaw = gcs.of(ATTITUDE).pop().fields.yawspeed;
    check(Math.abs(yaw - (45 * Math.PI) / 180) < 0.03, `r 600 -> yawspeed ${yaw.toFixed(4)} rad/s (ArduSub scaling: ${(45 * Math.PI / 180).toFixed(4)})`);
    const p1 = gcs.of(SCALED_PRESSURE2).pop().fields.press_abs;
    const climbed = ((p0 - p1) * 100) / (997 * 9.80665);
    // z 800: (300 / 500) * 0.5 m/s = 0.3 m/s for about 2.5 s, limited by the surface.
    check(climbed > 0.5 && climbed < 0.8 + 1e-6, `z 800 in ALT_HOLD climbed ${climbed.toFixed(3)} m in ${(mono() - tYaw).toFixed(1)} s`);

    // Pilot-input failsafe: no MANUAL_CONTROL for 3 s -> disarmed, with a STATUSTEXT.
    clearInterval(mcTimer);
    mcTimer = null;
    const tLast = gcs.of(MANUAL_CONTROL).length ? mono() : mono();
    let tText = null;
    while (mono() - tLast < 6 && tText === null) {
      const s = gcs.of(STATUSTEXT, tLast).find((p) => /pilot input/.test(p.fields.text));
      if (s) tText = s.t;
      await sleep(10);
    }
    check(tText !== null && tText - tLast > 2.9 && tText - tLast < 3.4, `pilot-input failsafe ${tText ? (tText - tLast).toFixed(3) : 'never'} s after the last MANUAL_CONTROL (FS_PILOT_TIMEOUT 3 s)`);
    await sleep(1200);
    const hbEnd = gcs.of(HEARTBEAT).pop();
    check((hbEnd.fields.base_mode & 128) === 0, 'disarmed after the failsafe');
    clearInterval(beat);
  } finally {
    if (mcTimer) clearInterval(mcTimer);
    const r = await sim.stop();
    gcs.close();
    other.close();
    check(r.code === 0, `ardusub_sim exit ${r.code} on SIGTERM`);
  }
  finish();
}

main().catch((e) => { console.error(e); process.exit(1); });
