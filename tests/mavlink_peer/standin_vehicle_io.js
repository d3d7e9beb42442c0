// vehicle_io --backend mavlink flying the ArduSub stand-in (ardusub_sim), real processes
// over UDP on 127.0.0.1 and DDS (domain from CTest):
//  1. connection: vehicle/state link_ok, ALT_HOLD, armed, depth of the stand-in;
//  2. control/command omega 0.3 rad/s -> vehicle/state yaw rate 0.3 (our inverse through
//     the stand-in's ArduSub scaling and rate controller);
//  3. the command writer killed -> failsafe, neutral sticks: the yaw rate returns to 0 and
//     the stand-in stays armed (never silence: no pilot-input failsafe);
//  4. vehicle_io SIGKILLed -> the stand-in's own 3 s pilot-input failsafe fires;
//  5. a new vehicle_io arms it again; frozen (SIGSTOP) for 4 s -> the stand-in disarms;
//     resumed, vehicle/state shows the ArduSub-side disarm and nothing re-arms.
// usage: node standin_vehicle_io.js BIN_DIR UDP_PORT
'use strict';
const { Proc, echo, sleep, mono, checker, until } = require('./harness');

const [bin, portArg] = process.argv.slice(2);
const port = Number(portArg);
const { check, finish } = checker();

function startVio() {
  return new Proc('vehicle_io', `${bin}/vehicle_io`, ['--backend', 'mavlink', '--set', 'mavlink.host=127.0.0.1', '--set', `mavlink.port=${port}`, '--set', 'rates.stats_period_s=0']);
}

async function main() {
  const sim = new Proc('ardusub_sim', `${bin}/ardusub_sim`, ['--gcs', `127.0.0.1:${port}`]);
  let vio = startVio();
  const states = echo(bin, 'vehicle/state');
  let pub = null;
  const lastState = () => (states.samples.length ? states.samples[states.samples.length - 1] : null);
  try {
    await sim.waitFor(/ready/, 20);
    await vio.waitFor(/ready/, 30);
    const up = await until(() => { const s = lastState(); return s && s.s.link_ok && s.s.armed && s.s.vehicle_mode === 2 && !s.s.telemetry_stale ? s : null; }, 20);
    check(up !== null, 'vehicle/state: link_ok, armed, ALT_HOLD, telemetry fresh');
    check(up && Math.abs(up.s.depth_m - 0.8) < 0.01, `depth ${up && up.s.depth_m.toFixed(3)} m (stand-in starts at 0.8)`);

    pub = new Proc('pub', `${bin}/cohelm-topic`, ['pub', 'control/command', '--json', JSON.stringify({ omega_rad_s: 0.3, depth_m: -1 }), '--rate', '50']);
    pub.quiet = true;
    await sleep(4000);
    const rates = states.samples.filter((x) => x.t > mono() - 1).map((x) => x.s.yaw_rate_rad_s);
    const mean = rates.reduce((a, b) => a + b, 0) / rates.length;
    check(Math.abs(mean - 0.3) < 0.02, `commanded 0.3 rad/s -> yaw rate ${mean.toFixed(4)} rad/s in vehicle/state`);

    pub.child.kill('SIGKILL');
    const tKill = mono();
    const fs = await until(() => states.samples.find((x) => x.t > tKill && x.s.failsafe), 2);
    check(fs !== null && fs.t - tKill < 0.6, `failsafe ${fs ? (fs.t - tKill).toFixed(3) : 'never'} s after the writer was killed`);
    await sleep(2000);
    const still = lastState().s;
    check(Math.abs(still.yaw_rate_rad_s) < 0.02, `neutral sticks stop the turn (yaw rate ${still.yaw_rate_rad_s.toFixed(4)})`);
    await sleep(2500);
    check(lastState().s.armed && !sim.lines.some((l) => /pilot input/.test(l.line)), 'stand-in still armed 4.5 s into our failsafe (neutral sticks, never silence)');

    vio.child.kill('SIGKILL');
    const tVio = mono();
    await vio.exited;
    const fsLine = await until(() => sim.lines.find((l) => l.t > tVio && /pilot input/.test(l.line)), 6);
    check(fsLine !== null && fsLine.t - tVio > 2.8 && fsLine.t - tVio < 3.6, `vehicle_io killed -> stand-in pilot-input failsafe after ${fsLine ? (fsLine.t - tVio).toFixed(3) : 'never'} s`);

    vio = startVio();
    await vio.waitFor(/ready/, 30);
    const tRe = mono();
    const rearmed = await until(() => states.samples.find((x) => x.t > tRe && x.s.armed && x.s.link_ok), 15);
    check(rearmed !== null, 'a new vehicle_io connects and arms the stand-in again');
    vio.child.kill('SIGSTOP');
    const tStop = mono();
    await sleep(4000);
    vio.child.kill('SIGCONT');
    const tCont = mono();
    check(sim.lines.some((l) => l.t > tStop && /pilot input/.test(l.line)), 'frozen vehicle_io: the stand-in disarmed itself');
    const dis = await until(() => states.samples.find((x) => x.t > tCont && !x.s.armed && x.s.link_ok), 5);
    check(dis !== null, `ArduSub-side disarm in vehicle/state ${dis ? (dis.t - tCont).toFixed(3) : 'never'} s after resuming`);
    check(vio.lines.some((l) => /DISARMED \(by the vehicle side\)/.test(l.line)), 'vehicle_io logged the vehicle-side disarm');
    await sleep(2000);
    check(!lastState().s.armed, 'nothing re-armed it');
  } finally {
    if (pub) await pub.stop();
    const r = await vio.stop();
    await states.stop();
    const rs = await sim.stop();
    check(r.code === 0 && rs.code === 0, `vehicle_io exit ${r.code}, ardusub_sim exit ${rs.code} on SIGTERM`);
  }
  finish();
}

main().catch((e) => { console.error(e); process.exit(1); });
