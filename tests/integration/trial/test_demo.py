"""The demo end to end in its short form (CI): every service a real process over DDS on
loopback, MC then CC on the s_curve scenario with the same simulated participant; then the
same participant in lockstep, whose RMSEs must agree with the live ones within a stated
tolerance derived from measured spread (the consistency test), and CC must beat MC live by
the margin the lockstep test states."""
import json
import math
import os
import subprocess
import tempfile
import unittest
from pathlib import Path

ROOT = Path(os.environ["COHELM_SOURCE_DIR"])
BIN = Path(os.environ["COHELM_BIN_DIR"])
BUILD = BIN.parent
SCENARIO = "s_curve"

# Live and lockstep run the same cores on the same participant, but live timing (DDS
# latency, loops that are not phase-locked, scheduling on a shared machine) differs, so the
# trajectories are not identical. Measured against the deterministic lockstep (MC e2 0.0386 m,
# e3 0.1133 rad; CC e2 0.00603 m, e3 0.0463 rad), s_curve, participant 1, seed 1, ratio live /
# lockstep:
#   with control on a fixed 50 Hz clock (8 runs, machine shared with 4 other builds):
#     MC e2 1.020-1.063, MC e3 1.023-1.185, CC e2 1.115-1.172, CC e3 1.049-1.098
#   with event-driven control (issue 13; 5 runs: one fresh-clone CI run, 4 demos, idle machine):
#     MC e2 1.037-1.046, MC e3 1.088-1.128, CC e2 1.038-1.090, CC e3 0.991-1.040
#   with issue 15's defaults (no velocity sensor on the vehicle, lateral drift estimate in the
#   law; lockstep MC e2 0.04284 m, e3 0.1436 rad; CC e2 0.00682 m, e3 0.0482 rad), 17 runs:
#   5 idle, 8 at load 12-13, one fresh-clone CI run (the first band of this law came from a
#   single CC run, which that CI run missed at CC e3 0.942), and 3 of issue 15's reversing
#   branch at load 9-11, one with a build beside it (CC e2 1.238, CC e3 not reached):
#     MC e2 1.094-1.111, MC e3 1.074-1.097, CC e2 1.063-1.238, CC e3 0.911-0.998
#   with issue 15's world-frame current estimate (the default; lockstep MC unchanged, CC e2
#   0.00838 m, e3 0.0449 rad), 9 runs of tools/demo.sh --scenario s_curve: 6 on the idle
#   machine (load 0.6-1.7), 3 beside three busy loops (load 3.7-5.3):
#     MC e2 1.090-1.108, MC e3 1.071-1.087, CC e2 1.100-1.207, CC e3 0.995-1.075
#   and 3 runs after issue 13's half-size vision (lockstep CC e2 0.00831 m, e3 0.0451 rad; load
#   3-5 beside two builds): MC e2 1.093-1.100, MC e3 1.071-1.087, CC e2 1.119-1.206, CC e3
#   0.996-1.050 (inside the set above: the bands stay)
# Live MC is about 10 % worse than lockstep (was 4 % with the ideal sensor). Likely cause
# (not isolated): without velocity sensor the vehicle's unmeasured drift (accelerometer bias
# and noise through the estimate) differs with the simulator's step (rates.step_hz live, 1 ms
# in lockstep) and the live timing; CC e2 spreads most, most under load. The band accepted:
# the measured range (the last set) widened on each side by its own width (at least 0.05),
# the lower end at most 1.
MEASURED_RATIO = {
    ("MC", "rmse_e2_m"): (1.090, 1.108),
    ("MC", "rmse_e3_rad"): (1.071, 1.087),
    ("CC", "rmse_e2_m"): (1.100, 1.207),
    ("CC", "rmse_e3_rad"): (0.995, 1.075),
}


def ratio_band(lo, hi):
    w = max(hi - lo, 0.05)
    return min(1.0, lo - w), hi + w


# The headline on the live path: CC below MC by the margin the lockstep test states
# (tests/unit/trial/lockstep_test.cpp); live measured CC/MC 0.167-0.177 in e2 and
# 0.366-0.429 in e3 (the 8 runs above), 0.156-0.164 and 0.368-0.391 with event-driven control,
# 0.153-0.164 and 0.282-0.309 with the lateral-only estimate (14 of the runs above), 0.195-0.213
# and 0.288-0.312 with the world-frame current estimate (the 9 runs above).
CC_OVER_MC_MAX = {"rmse_e2_m": 0.5, "rmse_e3_rad": 0.6}


def run(cmd, timeout, env=None):
    p = subprocess.run(cmd, cwd=ROOT, env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                       timeout=timeout)
    return p.returncode, p.stdout


class Demo(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.TemporaryDirectory(prefix="cohelm_demo_")
        cls.run_dir = Path(cls.tmp.name) / "run"
        env = dict(os.environ, COHELM_BUILD_DIR=str(BUILD))
        cls.rc, cls.out = run([str(ROOT / "tools" / "demo.sh"), "--scenario", SCENARIO, "--out", str(cls.run_dir)],
                              timeout=300, env=env)
        print(cls.out[-3000:])

    @classmethod
    def tearDownClass(cls):
        cls.tmp.cleanup()

    def test_demo_succeeds_and_every_process_exits_0(self):
        self.assertEqual(self.rc, 0, self.out[-2000:])
        logs = self.run_dir / "logs"
        for svc in ("vehicle_io", "vision", "control", "haptic_console", "recorder"):
            text = (logs / f"{svc}.log").read_text(errors="replace")
            self.assertIn("stopped (exit 0)", text, f"{svc} did not stop cleanly")
        self.assertIn("stopped (exit 0)", (logs / "trial.log").read_text(errors="replace"))

    def test_summary_has_both_trials_with_finite_values(self):
        summary = json.loads((self.run_dir / "summary.json").read_text())
        self.assertEqual([t["mode"] for t in summary], ["MC", "CC"])
        for t in summary:
            for key in ("rmse_e2_m", "rmse_e3_rad", "time_s", "assist_active_fraction"):
                self.assertTrue(math.isfinite(t[key]), f"{t['mode']} {key} = {t[key]}")
            self.assertTrue(t["completed"], t)
        self.assertEqual(summary[0]["assist_active_fraction"], 0.0)
        self.assertGreater(summary[1]["assist_active_fraction"], 0.5)
        self.assertTrue((self.run_dir / "report.md").exists())
        self.assertTrue(any((self.run_dir / "figures").glob("*.png")))

    def test_report_has_the_latency_budget(self):
        report = (self.run_dir / "report.md").read_text()
        self.assertIn("## Latency budget, camera to thrusters", report)
        self.assertTrue((self.run_dir / "figures" / "latency.png").exists())
        hops = {h["hop"]: h for h in json.loads((self.run_dir / "latency.json").read_text())}
        total = hops["capture -> control/command (total)"]
        self.assertGreater(total["n"], 100)  # the commands carry their source frame
        self.assertTrue(0.0 < total["p50_ms"] < 1000.0, total)
        self.assertGreater(hops["control/command -> applied by vehicle_io"]["n"], 100)

    def test_recording_holds_every_stream(self):
        rec = self.run_dir / "recording"
        meta = json.loads((rec / "meta.json").read_text())
        for topic in ("camera/image", "vehicle/state", "vision/path", "operator/input", "control/command",
                      "control/status", "sim/truth", "trial/event"):
            self.assertGreater(meta["samples"][topic], 0, topic)
        self.assertEqual(meta["write_errors"], 0)
        self.assertIn("control", meta["configs"])

    def test_live_and_lockstep_agree(self):
        self.assertEqual(self.rc, 0)
        lock = Path(self.tmp.name) / "lockstep"
        rc, out = run([str(BIN / "trial"), "experiment", "--participants", "1", "--seed", "1", "--scenario",
                       SCENARIO, "--out", str(lock)], timeout=120)
        self.assertEqual(rc, 0, out[-2000:])
        live = {t["mode"]: t for t in json.loads((self.run_dir / "summary.json").read_text())}
        step = {t["mode"]: t for t in json.loads((lock / "summary.json").read_text())}
        for mode in ("MC", "CC"):
            for key in ("rmse_e2_m", "rmse_e3_rad"):
                a, b = live[mode][key], step[mode][key]
                lo, hi = ratio_band(*MEASURED_RATIO[(mode, key)])
                print(f"consistency {mode} {key}: live {a:.5f}, lockstep {b:.5f}, ratio {a / b:.3f} "
                      f"(band {lo:.3f}-{hi:.3f})")
                self.assertGreaterEqual(a / b, lo, f"{mode} {key}")
                self.assertLessEqual(a / b, hi, f"{mode} {key}")

    def test_live_cc_beats_mc(self):
        self.assertEqual(self.rc, 0)
        live = {t["mode"]: t for t in json.loads((self.run_dir / "summary.json").read_text())}
        for key, most in CC_OVER_MC_MAX.items():
            r = live["CC"][key] / live["MC"][key]
            print(f"live CC/MC {key}: {r:.3f} (at most {most})")
            self.assertLess(r, most, key)

if __name__ == "__main__":
    unittest.main()
