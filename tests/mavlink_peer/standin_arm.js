// The pilot's arm / disarm through the MAVLink backend (issue 20), real processes over UDP on
// 127.0.0.1 and DDS (domain from CTest): ardusub_sim (the ArduSub stand-in), vehicle_io
// --backend mavlink, and haptic_console with the sim device's scripted buttons:
//  1. connected and armed at start (command.armed_at_start);
//  2. the disarm button -> COMMAND_LONG COMPONENT_ARM_DISARM 0, ACKed: the stand-in disarms
//     and vehicle/state (from its heartbeat) shows armed false;
//  3. the arm chord (start + back held 0.8 s) on the disarmed vehicle -> ARM, ACKed: armed.
// usage: node standin_arm.js BIN_DIR UDP_PORT
'use strict';
const { Proc, echo, sleep, mono, checker, until } = require('./harness');

const [bin, portArg] = process.argv.slice(2);
const port = Number(portArg);
const { check, finish } = checker();

async function main() {
  const sim = new Proc('ardusub_sim', `${bin}/ardusub_sim`, ['--gcs', `127.0.0.1:${port}`]);
  const vio = new Proc('vehicle_io', `${bin}/vehicle_io`, ['--backend', 'mavlink', '--set', 'mavlink.host=127.0.0.1',
    '--set', `mavlink.port=${port}`, '--set', 'rates.stats_period_s=0']);
  const states = echo(bin, 'vehicle/state');
  let console_ = null;
  const lastState = () => (states.samples.length ? states.samples[states.samples.length - 1] : null);
  try {
    await sim.waitFor(/ready/, 20);
    await vio.waitFor(/ready/, 30);
    const up = await until(() => { const s = lastState(); return s && s.s.link_ok && s.s.armed ? s : null; }, 20);
    check(up !== null, 'vehicle/state: link_ok and armed at start');

    // Times from the console's first loop cycle: disarm at 4 s, the chord at 9 s.
    console_ = new Proc('console', `${bin}/haptic_console`, ['--device', 'sim', '--hand', 'none', '--set',
      'sim.button_script=4 b 0.1; 9 start+back 0.8', '--set', 'console.stats_period_s=0']);
    await console_.waitFor(/ready/, 20);
    const t0 = mono();
    await console_.waitFor(/pilot asks to disarm the vehicle \(request 1\)/, 10);
    const tReq = console_.lines.find((l) => /pilot asks to disarm/.test(l.line)).t;
    const off = await until(() => states.samples.find((x) => x.t > tReq && !x.s.armed && x.s.link_ok), 5);
    check(off !== null, `DISARM -> vehicle/state armed false ${off ? (off.t - tReq).toFixed(3) : 'never'} s after the request`);
    check(vio.lines.some((l) => /the pilot asks to DISARM \(request 1\)/.test(l.line)), 'vehicle_io acted on the request');
    await vio.waitFor(/COMPONENT_ARM_DISARM accepted/, 3);
    check(true, 'COMMAND_ACK accepted for the DISARM');
    check(sim.lines.some((l) => l.t > tReq && /disarmed/.test(l.line)), 'the stand-in logged its disarm');
    await sleep(1500);
    check(!lastState().s.armed, 'still disarmed 1.5 s later');

    await console_.waitFor(/pilot asks to arm the vehicle \(request 2\)/, 10);
    const tArm = console_.lines.find((l) => /pilot asks to arm/.test(l.line)).t;
    check(tArm - t0 > 8.5, `the chord acted once held (${(tArm - t0).toFixed(2)} s after start; pressed at 9 s)`);
    const on = await until(() => states.samples.find((x) => x.t > tArm && x.s.armed && x.s.link_ok), 5);
    check(on !== null, `ARM -> vehicle/state armed ${on ? (on.t - tArm).toFixed(3) : 'never'} s after the request`);
    check(sim.lines.some((l) => l.t > tArm && /armed/.test(l.line)), 'the stand-in logged its arm');
  } finally {
    const rc = console_ ? await console_.stop() : { code: 0 };
    const r = await vio.stop();
    await states.stop();
    const rs = await sim.stop();
    check(rc.code === 0 && r.code === 0 && rs.code === 0,
      `haptic_console exit ${rc.code}, vehicle_io exit ${r.code}, ardusub_sim exit ${rs.code} on SIGTERM`);
  }
  finish();
}

main().catch((e) => { console.error(e); process.exit(1); });
