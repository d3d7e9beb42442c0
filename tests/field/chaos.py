#!/usr/bin/python3
"""Crashes across the tether: during one CC trial over the shaped tether (tests/field/tether.py's
namespaces, deploy/tether/tether-qos.sh), SIGKILL each surface service in turn at a random
moment and restart it after RESTART_S, as systemd's Restart=on-failure (RestartSec) or compose's
restart policy would (control after 1 s, longer than the command timeout); after the trial,
the same for vehicle_io on the robot.

    tests/field/chaos.py [--seed N] [--rate MBIT] [--json FILE] [--keep DIR]

What it measures, per kill (one clock: both namespaces share this machine's CLOCK_REALTIME):
- control killed: kill -> `failsafe` in vehicle/state at the robot (zero setpoints), the
  thrusters' largest |force| (sim/truth) while it is down; restart -> first command at the robot.
- haptic_console killed: kill -> first zero command at the robot (control's dead man); restart ->
  first non-zero command again.
- vision killed: restart -> first valid vision/path again (the assistance comes back).
- recorder killed: the recording's gap (last sample written by the killed recorder to the first
  of the restarted one, vehicle/state's recv_ns).
- vehicle_io killed (after the trial): restart -> commands applied again by the new process.
Over the whole run: non-finite values in commands received at the robot and in the simulated
thrust (must be none), and whether the trial still completes.
"""
from __future__ import annotations

import argparse
import csv
import json
import os
import random
import signal
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import tether  # noqa: E402

BIN = tether.BIN
RESTART_S = 0.1  # deploy/systemd/cohelm@.service's RestartSec
# (service, earliest, latest kill moment after the trial starts, s; down for, s): apart so each
# recovers first. control stays down longer than vehicle_io's command timeout (0.25 s), as a
# slow restart would, so that the onboard failsafe acts; a restart within the timeout only
# holds the last command that long.
SCHEDULE = (("vision", 3.0, 5.0, RESTART_S), ("control", 9.0, 11.0, 1.0), ("haptic_console", 15.0, 17.0, RESTART_S),
            ("recorder", 21.0, 23.0, RESTART_S))


def first_after(times: list[int], t_ns: int, pred=None, values=None) -> int | None:
    for i, a in enumerate(times):
        if a >= t_ns and (pred is None or pred(values[i])):
            return a
    return None


def ms(a: int | None, b: int) -> float:
    return (a - b) * 1e-6 if a is not None else float("nan")


def recv_ns(path: str) -> list[int]:
    if not os.path.exists(path):
        return []
    # A SIGKILL can cut the file's last line: rows with missing cells are not samples.
    with open(path, newline="") as f:
        return [int(r["recv_ns"]) for r in csv.DictReader(f) if None not in r.values() and r.get("recv_ns")]


def run(out_dir: str, seed: int = 1, rate_mbit: float = 10.0, domain: int = 68, scenario: str = "u_path") -> dict:
    rng = random.Random(seed)
    os.makedirs(out_dir, exist_ok=True)
    fig: dict = {"seed": seed, "rate_mbit": rate_mbit, "restart_s": RESTART_S}
    with tether.Tether(rate_mbit, qos=True) as t:
        probe_r = os.path.join(out_dir, "probe_robot.json")
        probe_s = os.path.join(out_dir, "probe_surface.json")
        rec = [os.path.join(out_dir, "recording_0"), os.path.join(out_dir, "recording_1")]
        argv = tether.services(scenario, rate_mbit, ("command,state,truth", probe_r), ("path", probe_s))
        argv["recorder"] = ("surface", [f"{BIN}/recorder", "--out", rec[0]])
        procs = {n: t.start(side, n, a, domain, out_dir) for n, (side, a) in argv.items()}
        for n, p in procs.items():
            tether.wait_line(os.path.join(out_dir, f"{n}.log"), "ready", p, 60)
        trial_dir = os.path.join(out_dir, "trial")
        trial = t.start("surface", "trial", [f"{BIN}/trial", "live", "--modes", "CC", "--participant", "1",
                                             "--seed", str(seed), "--scenario", scenario, "--out", trial_dir],
                        domain, out_dir)
        t0, t0_ns = time.monotonic(), time.time_ns()
        kills: dict[str, dict] = {}

        def crash(name: str, down_s: float, restart_argv: list[str] | None = None) -> None:
            side, a = argv[name]
            p = procs[name]
            if p.poll() is not None:
                raise RuntimeError(f"{name} had already exited ({p.returncode}) before its kill")
            k = {"kill_ns": time.time_ns()}
            # `ip netns exec` execs the service, so the pid is the service's own
            os.kill(p.pid, signal.SIGKILL)
            p.wait(timeout=10)
            time.sleep(down_s)
            k["restart_ns"] = time.time_ns()
            procs[name] = t.start(side, f"{name}_restarted", restart_argv or a, domain, out_dir)
            kills[name] = k

        for name, lo, hi, down_s in SCHEDULE:
            at = rng.uniform(lo, hi)
            while time.monotonic() - t0 < at:
                if trial.poll() is not None:
                    raise RuntimeError(f"the trial ended ({trial.returncode}) before {name}'s kill at {at:.1f} s")
                time.sleep(0.01)
            crash(name, down_s, [f"{BIN}/recorder", "--out", rec[1]] if name == "recorder" else None)
        rc = trial.wait(timeout=300)
        if rc != 0:
            raise RuntimeError(f"trial exited {rc} (log {out_dir}/trial.log)")
        time.sleep(1.0)
        crash("vehicle_io", RESTART_S)
        deadline = time.monotonic() + 30
        tether.wait_line(os.path.join(out_dir, "vehicle_io_restarted.log"), "ready", procs["vehicle_io"], 60)
        time.sleep(max(0.0, min(5.0, deadline - time.monotonic())))
        alive = {n: p.poll() is None for n, p in procs.items()}
        for n in ("probe_robot", "probe_surface"):
            procs[n].send_signal(signal.SIGTERM)
            procs[n].wait(timeout=10)
        with open(os.path.join(trial_dir, "summary.json")) as f:
            summary = json.load(f)
        with open(probe_r) as f:
            robot = json.load(f)
        with open(probe_s) as f:
            surface = json.load(f)

    trial_row = summary["trials"][0] if isinstance(summary, dict) and "trials" in summary else summary[0]
    fig["trial_completed"] = bool(trial_row.get("completed"))
    fig["rmse_e2_m"] = trial_row.get("rmse_e2_m")
    fig["services_alive_at_end"] = all(v for n, v in alive.items() if not n.startswith("probe"))
    cmd = robot["command"]
    arr, speed = cmd["arrival_ns"], cmd["speed_sum"]
    fig["command_nonfinite"] = cmd["nonfinite"]
    fig["thrust_nonfinite"] = robot["truth"]["nonfinite"]
    states = robot["state"]["samples"]
    s_arr = [s[0] for s in states]
    thrust = robot["truth"]["max_abs_thrust_n"]
    th_arr = [x[0] for x in thrust]

    k = kills["control"]
    fs = first_after(s_arr, k["kill_ns"], lambda s: s[2], states)
    fig["control_kill_to_failsafe_ms"] = ms(fs, k["kill_ns"])
    # the thrusters while control is down, from 100 ms after the failsafe (the thrust lag) to the restart
    down = [x[1] for x in thrust if fs is not None and fs + 100_000_000 <= x[0] <= k["restart_ns"]]
    fig["control_down_max_thrust_n"] = max(down) if down else float("nan")
    fig["control_restart_to_command_ms"] = ms(first_after(arr, k["restart_ns"]), k["restart_ns"])

    k = kills["haptic_console"]
    fig["console_kill_to_zero_command_ms"] = ms(first_after(arr, k["kill_ns"], lambda v: v == 0.0, speed),
                                                 k["kill_ns"])
    fig["console_restart_to_nonzero_command_ms"] = ms(first_after(arr, k["restart_ns"], lambda v: v > 0.0, speed),
                                                      k["restart_ns"])

    k = kills["vision"]
    p_arr, p_valid = surface["path"]["arrival_ns"], surface["path"]["valid"]
    fig["vision_restart_to_valid_path_ms"] = ms(first_after(p_arr, k["restart_ns"], lambda v: v == 1, p_valid),
                                                k["restart_ns"])

    k = kills["recorder"]
    old, new = recv_ns(os.path.join(rec[0], "vehicle_state.csv")), recv_ns(os.path.join(rec[1], "vehicle_state.csv"))
    fig["recorder_gap_ms"] = ms(new[0], old[-1]) if old and new else float("nan")
    fig["recorder_kill_to_last_saved_ms"] = ms(k["kill_ns"], old[-1]) if old else float("nan")

    k = kills["vehicle_io"]
    applied = first_after(s_arr, k["restart_ns"], lambda s: s[1] > 0, states)
    fig["vehicle_io_restart_to_commands_applied_ms"] = ms(applied, k["restart_ns"])
    fig["kill_s_after_trial_start"] = {n: round((v["kill_ns"] - t0_ns) * 1e-9, 2) for n, v in kills.items()}
    return fig


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--rate", type=float, default=10.0, help="tether rate, Mbit/s")
    ap.add_argument("--json", help="write the figures here")
    ap.add_argument("--keep", help="keep logs, probe files and recordings in this folder")
    a = ap.parse_args()
    signal.signal(signal.SIGTERM, lambda *_: sys.exit(143))
    why = tether.can_run()
    if why:
        print(f"chaos: cannot run here: {why}", file=sys.stderr)
        return 77
    base = a.keep or tempfile.mkdtemp(prefix="cohelm-chaos-")
    fig = run(base, a.seed, a.rate)
    print(json.dumps(fig, indent=1))
    return tether.finish(fig, a.json, a.keep, base)


if __name__ == "__main__":
    sys.exit(main())
