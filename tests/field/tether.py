#!/usr/bin/python3
"""The tether harness: robot and surface as two network namespaces joined by one veth pair,
shaped with `tc tbf`, running the real services with the shipped robot.xml / surface.xml.

    tests/field/tether.py [--rates 10,3,1] [--cut] [--json FILE]

For each rate it runs one CC trial of the scenario (vehicle_io and a probe in the robot
namespace; vision, control, haptic_console with the simulated operator, the trial runner and
a probe in the surface namespace) and prints: command latency at the robot (arrival minus
stamp, one clock: both namespaces share this machine's CLOCK_REALTIME), command deadline
misses, camera frames per second reaching vision (from vision's camera/feedback: a probe of its
own on camera/image would put a second copy of the stream on the link), vision's valid path observations
per second, the trial's RMSE e2 and assist fraction; with --cut, the link is cut for 3 s in
mid-trial and it prints cut -> failsafe in vehicle/state (seen on the robot) and link back ->
first command at the robot and failsafe cleared.

Needs root and `ip netns` (iproute2) and `tc` with tbf; the addresses are namespaced
(10.231.7.0/30 between the two namespaces this harness creates), nothing leaves the machine.
Every process and both namespaces are removed on exit, also after an error.
"""
from __future__ import annotations

import argparse
import json
import os
import shutil
import signal
import statistics
import subprocess
import sys
import tempfile
import time
from dataclasses import dataclass, field

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.environ.get("COHELM_SOURCE_DIR", os.path.abspath(os.path.join(HERE, "../..")))
BIN = os.environ.get("COHELM_BIN_DIR", os.path.join(ROOT, "build", "bin"))
ROBOT_IP, SURFACE_IP = "10.231.7.1", "10.231.7.2"


def can_run() -> str | None:
    """None when this machine can run the harness, else why not."""
    if os.geteuid() != 0:
        return "needs root (ip netns, tc)"
    for tool in ("ip", "tc"):
        if shutil.which(tool, path="/usr/sbin:/usr/bin:/sbin:/bin") is None:
            return f"{tool} not found (Debian package iproute2)"
    probe = f"cohelm-probe-{os.getpid()}"
    p = subprocess.run(["ip", "netns", "add", probe], capture_output=True, text=True)
    if p.returncode != 0:
        return f"cannot create a network namespace: {p.stderr.strip()}"
    subprocess.run(["ip", "netns", "del", probe], capture_output=True)
    return None


def skip_unless_runnable() -> None:
    """For the tests: skip, saying why, where the harness cannot run."""
    why = can_run()
    if why:
        import unittest
        raise unittest.SkipTest(f"the tether harness cannot run here: {why}")


def sh(*argv: str) -> None:
    p = subprocess.run(list(argv), capture_output=True, text=True)
    if p.returncode != 0:
        raise RuntimeError(f"{' '.join(argv)}: {p.stderr.strip()}")


def pct(xs: list[float], q: float) -> float:
    if not xs:
        return float("nan")
    s = sorted(xs)
    return s[min(len(s) - 1, int(round(q / 100.0 * (len(s) - 1))))]


class Tether:
    """Two namespaces, one veth pair, optional tbf shaping on both ends."""

    def __init__(self, rate_mbit: float | None, qos: bool = True, loss_permille: int = 0):
        tag = f"{os.getpid() % 100000}"
        self.robot, self.surface = f"cohelm-robot-{tag}", f"cohelm-surface-{tag}"
        self.if_robot, self.if_surface = f"cr{tag}", f"cs{tag}"
        self.rate_mbit = rate_mbit
        self.qos = qos
        self.loss_permille = loss_permille
        self.procs: list[tuple[str, subprocess.Popen]] = []

    def __enter__(self) -> Tether:
        try:
            sh("ip", "netns", "add", self.robot)
            sh("ip", "netns", "add", self.surface)
            sh("ip", "link", "add", self.if_robot, "netns", self.robot, "type", "veth",
               "peer", "name", self.if_surface, "netns", self.surface)
            for ns, dev, ip in ((self.robot, self.if_robot, ROBOT_IP), (self.surface, self.if_surface, SURFACE_IP)):
                sh("ip", "-n", ns, "addr", "add", f"{ip}/30", "dev", dev)
                sh("ip", "-n", ns, "link", "set", "lo", "up")
                sh("ip", "-n", ns, "link", "set", dev, "up")
                if self.rate_mbit and self.qos:
                    # what a field team runs on both machines: the shipped shaper with a priority band
                    sh("ip", "netns", "exec", ns, os.path.join(ROOT, "deploy", "tether", "tether-qos.sh"), dev,
                       str(int(self.rate_mbit * 1000)), "50")
                elif self.rate_mbit:
                    # a plain FIFO link: burst a few frames' worth of bytes at most; latency bounds the queue
                    sh("tc", "-n", ns, "qdisc", "add", "dev", dev, "root", "tbf", "rate", f"{self.rate_mbit}mbit",
                       "burst", "32kbit", "latency", "50ms")
        except Exception:
            self.__exit__(None, None, None)
            raise
        return self

    def qdisc_stats(self) -> str:
        """Sent/dropped/overlimits of the shaping on both ends (tc -s), for the log."""
        out = []
        for ns, dev in ((self.robot, self.if_robot), (self.surface, self.if_surface)):
            p = subprocess.run(["tc", "-n", ns, "-s", "qdisc", "show", "dev", dev], capture_output=True, text=True)
            out.append(f"== {ns} {dev}\n{p.stdout}")
        return "".join(out)

    def __exit__(self, *exc) -> None:
        for _, p in reversed(self.procs):
            if p.poll() is None:
                p.send_signal(signal.SIGTERM)
        deadline = time.monotonic() + 5
        for _, p in self.procs:
            try:
                p.wait(timeout=max(0.1, deadline - time.monotonic()))
            except subprocess.TimeoutExpired:
                p.kill()
                p.wait()
        for ns in (self.robot, self.surface):
            subprocess.run(["ip", "netns", "del", ns], capture_output=True)

    def env(self, side: str, domain: int) -> dict[str, str]:
        robot = side == "robot"
        uri = f"file://{ROOT}/deploy/cyclonedds/{'robot' if robot else 'surface'}.xml"
        if self.loss_permille:
            # Cyclone drops this many per mille of the packets it sends (every process, both
            # sides: the tether's loss, and the loopback inside each machine as well)
            uri += f",<Internal><Test><XmitLossiness>{self.loss_permille}</XmitLossiness></Test></Internal>"
        return dict(os.environ, COHELM_SOURCE_DIR=ROOT, COHELM_DOMAIN=str(domain), CYCLONEDDS_URI=uri,
                    COHELM_TETHER_IF=self.if_robot if robot else self.if_surface,
                    SURFACE_IP=SURFACE_IP, VEHICLE_IP=ROBOT_IP)

    def start(self, side: str, name: str, argv: list[str], domain: int, log_dir: str) -> subprocess.Popen:
        ns = self.robot if side == "robot" else self.surface
        log = open(os.path.join(log_dir, f"{name}.log"), "w")
        p = subprocess.Popen(["ip", "netns", "exec", ns, *argv], env=self.env(side, domain), stdout=log,
                             stderr=subprocess.STDOUT, stdin=subprocess.DEVNULL)
        log.close()
        self.procs.append((name, p))
        return p

    def set_link(self, up: bool) -> None:
        sh("ip", "-n", self.robot, "link", "set", self.if_robot, "up" if up else "down")


def wait_line(path: str, needle: str, proc: subprocess.Popen, timeout_s: float) -> None:
    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline:
        with open(path, errors="replace") as f:
            if needle in f.read():
                return
        if proc.poll() is not None:
            raise RuntimeError(f"{os.path.basename(path)}: exited {proc.returncode} before '{needle}'")
        time.sleep(0.1)
    raise RuntimeError(f"{os.path.basename(path)}: no '{needle}' within {timeout_s} s")


@dataclass
class Result:
    rate_mbit: float | None
    trial: dict = field(default_factory=dict)
    figures: dict = field(default_factory=dict)


def services(scenario: str, rate_mbit: float | None, robot_probe: tuple[str, str],
             surface_probe: tuple[str, str]) -> dict[str, tuple[str, list[str]]]:
    """The processes of a trial across the tether: name -> (side, argv). The probes get
    (topics, output file)."""
    # a slow start on the shaped link, as a field deployment over a narrow tether would set it.
    # sim/truth at 25 Hz (the default is 100): it is the simulator's, a real vehicle has none, and
    # at 100 Hz to the two surface readers (the simulated operator, the trial runner) it took
    # about 200 small packets a second of the high band, which left the camera 4.8-5.9 Hz of
    # valid observations at 1 Mbit/s (8.8-9.6 Hz at 25 Hz). The operator model samples what it
    # sees at the video rate anyway; the baseline runs at the same rate.
    start_kbit_s = min(20000, int(500 * rate_mbit)) if rate_mbit else 20000
    return {
        "vehicle_io": ("robot", [f"{BIN}/vehicle_io", "--set", f"sim.scenario={scenario}",
                                 "--set", f"video.start_kbit_s={start_kbit_s}",
                                 "--set", "rates.truth_hz=25"]),
        "probe_robot": ("robot", [f"{BIN}/tether_probe", "--topics", robot_probe[0], "--out", robot_probe[1]]),
        "vision": ("surface", [f"{BIN}/vision"]),
        "control": ("surface", [f"{BIN}/control"]),
        "haptic_console": ("surface", [f"{BIN}/haptic_console", "--device", "sim"]),
        "probe_surface": ("surface", [f"{BIN}/tether_probe", "--topics", surface_probe[0], "--out", surface_probe[1]]),
    }


def run_trial(rate_mbit: float | None, cut: bool, out_dir: str, domain: int = 67,
              scenario: str = "u_path", cut_at_s: float = 15.0, cut_for_s: float = 3.0, qos: bool = True,
              loss_permille: int = 0) -> Result:
    os.makedirs(out_dir, exist_ok=True)
    res = Result(rate_mbit)
    with Tether(rate_mbit, qos, loss_permille) as t:
        probe_r = os.path.join(out_dir, "probe_robot.json")
        probe_s = os.path.join(out_dir, "probe_surface.json")
        svc = services(scenario, rate_mbit, ("command,state", probe_r), ("feedback,path", probe_s))
        procs = {n: t.start(side, n, argv, domain, out_dir) for n, (side, argv) in svc.items()}
        for n, p in procs.items():
            wait_line(os.path.join(out_dir, f"{n}.log"), "ready", p, 60)
        trial_dir = os.path.join(out_dir, "trial")
        trial = t.start("surface", "trial", [f"{BIN}/trial", "live", "--modes", "CC", "--participant", "1",
                                             "--seed", "1", "--scenario", scenario, "--out", trial_dir],
                        domain, out_dir)
        t_start = time.time_ns()
        t_cut = t_back = None
        if cut:
            time.sleep(cut_at_s)
            t_cut = time.time_ns()
            t.set_link(False)
            time.sleep(cut_for_s)
            t_back = time.time_ns()
            t.set_link(True)
        rc = trial.wait(timeout=300)
        t_end = time.time_ns()
        with open(os.path.join(out_dir, "qdisc.txt"), "w") as f:
            f.write(t.qdisc_stats())
        for n in ("probe_robot", "probe_surface"):
            procs[n].send_signal(signal.SIGTERM)
            procs[n].wait(timeout=10)
        if rc != 0:
            raise RuntimeError(f"trial exited {rc} (log {out_dir}/trial.log)")
        with open(os.path.join(trial_dir, "summary.json")) as f:
            summary = json.load(f)
        res.trial = summary["trials"][0] if isinstance(summary, dict) and "trials" in summary else summary[0]
        with open(probe_r) as f:
            robot = json.load(f)
        with open(probe_s) as f:
            surface = json.load(f)

    dur_s = (t_end - t_start) * 1e-9
    lat = robot["command"]["latency_ms"]
    arr = robot["command"]["arrival_ns"]
    # Commands stamped while the link was cut arrive as a backlog when it returns (queued on
    # the surface side); they are counted apart, not as the link's latency.
    def in_cut(a_ns: int, l_ms: float) -> bool:
        stamp = a_ns - l_ms * 1e6
        return t_cut is not None and t_cut <= stamp <= t_back
    in_trial = [x for x, a in zip(lat, arr) if t_start <= a <= t_end and not in_cut(a, x)]
    backlog = [x for x, a in zip(lat, arr) if in_cut(a, x) and a >= (t_back or 0)]
    # frames that reached vision, from its own camera/feedback reports (local to the surface)
    reports = [r for r in surface["feedback"] if t_start <= r[0] <= t_end]
    valid = [a for a, v in zip(surface["path"]["arrival_ns"], surface["path"]["valid"]) if v and t_start <= a <= t_end]
    fig = res.figures
    fig["duration_s"] = dur_s
    fig["commands"] = len(in_trial)
    fig["command_p50_ms"] = statistics.median(in_trial) if in_trial else float("nan")
    fig["command_p99_ms"] = pct(in_trial, 99)
    fig["command_max_ms"] = max(in_trial) if in_trial else float("nan")
    fig["command_deadline_missed"] = robot["command"]["deadline_missed"]
    fig["camera_hz"] = sum(r[1] for r in reports) / dur_s  # over the whole trial, cut included
    fig["camera_kbit_s"] = 8e-3 * sum(r[2] for r in reports) / dur_s
    # Vision's rate is judged while the link is up: the cut and the second after it are the
    # cut test's (frames cannot cross a dead link).
    gone_ns = (t_back - t_cut + 1e9) if t_cut is not None else 0
    up = [a for a in valid if t_cut is None or not (t_cut <= a <= t_back + 1e9)]
    fig["valid_path_hz"] = len(up) / (dur_s - gone_ns * 1e-9)
    if cut:
        fs = robot["state"]["failsafe"]
        on = [e[0] for e in fs if e[1] and e[0] >= t_cut]
        off = [e[0] for e in fs if not e[1] and e[0] >= t_back]
        first_cmd = [a for a in arr if a >= t_back]
        fig["cut_to_failsafe_ms"] = (on[0] - t_cut) * 1e-6 if on else float("nan")
        fig["back_to_command_ms"] = (first_cmd[0] - t_back) * 1e-6 if first_cmd else float("nan")
        fig["back_to_failsafe_clear_ms"] = (off[0] - t_back) * 1e-6 if off else float("nan")
        fig["cut_backlog_commands"] = len(backlog)
        fig["cut_backlog_max_age_ms"] = max(backlog) if backlog else 0.0
    return res


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--rates", default="10,3,1", help="Mbit/s, comma-separated; 0 = unshaped")
    ap.add_argument("--cut", action="store_true", help="cut the link for 3 s in mid-trial")
    ap.add_argument("--scenario", default="u_path")
    ap.add_argument("--plain", action="store_true",
                    help="shape with a plain FIFO (tbf) instead of deploy/tether/tether-qos.sh")
    ap.add_argument("--loss", type=int, default=0, help="per mille of packets every process drops on send")
    ap.add_argument("--json", help="write the figures here")
    ap.add_argument("--keep", help="keep logs and probe files in this folder")
    a = ap.parse_args()
    # SIGTERM/SIGINT unwind through the Tether's __exit__ (processes stopped, namespaces removed)
    signal.signal(signal.SIGTERM, lambda *_: sys.exit(143))
    why = can_run()
    if why:
        print(f"tether: cannot run here: {why}", file=sys.stderr)
        return 77
    base = a.keep or tempfile.mkdtemp(prefix="cohelm-tether-")
    results = []
    for r in [float(x) for x in a.rates.split(",")]:
        res = run_trial(r or None, a.cut, os.path.join(base, f"rate_{r:g}"), scenario=a.scenario,
                        qos=not a.plain, loss_permille=a.loss)
        results.append({"rate_mbit": r, "rmse_e2_m": res.trial.get("rmse_e2_m"),
                        "assist_active_fraction": res.trial.get("assist_active_fraction"),
                        "goal": res.trial.get("goal_reached", res.trial.get("goal")), **res.figures})
        row = results[-1]
        print(f"{r:g} Mbit/s: commands p50 {row['command_p50_ms']:.2f} ms p99 {row['command_p99_ms']:.2f} ms "
              f"max {row['command_max_ms']:.1f} ms, deadline missed {row['command_deadline_missed']}; camera "
              f"{row['camera_hz']:.1f} Hz ({row['camera_kbit_s']:.0f} kbit/s); valid path {row['valid_path_hz']:.1f} Hz; "
              f"RMSE e2 {row['rmse_e2_m']:.4f} m; assist {100 * row['assist_active_fraction']:.0f} %"
              + (f"; cut -> failsafe {row['cut_to_failsafe_ms']:.0f} ms, back -> command "
                 f"{row['back_to_command_ms']:.0f} ms, failsafe cleared {row['back_to_failsafe_clear_ms']:.0f} ms, "
                 f"backlog {row['cut_backlog_commands']} commands up to {row['cut_backlog_max_age_ms']:.0f} ms old"
                 if a.cut else ""), flush=True)
    return finish(results, a.json, a.keep, base)


def finish(results, json_path: str | None, keep: str | None, base: str) -> int:
    """Writes the figures to json_path (if any) and removes the run's folder unless kept."""
    if json_path:
        with open(json_path, "w") as f:
            json.dump(results, f, indent=1)
    if not keep:
        shutil.rmtree(base, ignore_errors=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
