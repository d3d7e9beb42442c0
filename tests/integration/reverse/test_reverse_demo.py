"""Issue 15, reversing end to end: every service of the demo a real process over DDS on
loopback (vehicle_io with sim.scenario s_curve_reverse latches a mission/path with reverse
set and each tag's curvature in the direction of travel; vision passes tags backwards; the
console's simulated operator pulls the stick back), MC then CC with the same participant.
Both trials must reach the path's start driven backwards all the way, and CC must beat MC by
the margin the lockstep test states (tests/unit/trial/lockstep_test.cpp)."""
import csv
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
SCENARIO = "s_curve_reverse"
GOAL_S_M = 0.1
PATH_LENGTH_M = 1.0 + 0.8 * math.pi + 1.0
CC_OVER_MC_MAX = {"rmse_e2_m": 0.5, "rmse_e3_rad": 0.6}


class ReverseDemo(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.TemporaryDirectory(prefix="cohelm_reverse_")
        cls.run_dir = Path(cls.tmp.name) / "run"
        env = dict(os.environ, COHELM_BUILD_DIR=str(BUILD))
        p = subprocess.run([str(ROOT / "tools" / "demo.sh"), "--scenario", SCENARIO, "--out", str(cls.run_dir)],
                           cwd=ROOT, env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                           timeout=360)
        cls.rc, cls.out = p.returncode, p.stdout
        print(cls.out[-3000:])

    @classmethod
    def tearDownClass(cls):
        cls.tmp.cleanup()

    def summary(self):
        self.assertEqual(self.rc, 0, self.out[-2000:])
        return {t["mode"]: t for t in json.loads((self.run_dir / "summary.json").read_text())}

    def test_both_trials_reach_the_start_driven_backwards(self):
        live = self.summary()
        self.assertEqual(sorted(live), ["CC", "MC"])
        for mode, t in live.items():
            self.assertTrue(t["completed"], t)
            series = sorted((self.run_dir / "timeseries").glob(f"*_{mode}.csv"))
            self.assertEqual(len(series), 1, series)
            with series[0].open() as f:
                rows = list(csv.DictReader(f))
            speeds = [float(r["speed_m_s"]) for r in rows if float(r["t_s"]) > 2.0]
            s = [float(r["s_m"]) for r in rows if r["s_m"] not in ("", "nan")]
            s = [x for x in s if math.isfinite(x)]
            forward = sum(1 for v in speeds if v > 0.0)
            print(f"live {mode}: {len(rows)} rows, min speed {min(speeds):.3f} m/s, {forward} forward rows, "
                  f"s {s[0]:.3f} -> {s[-1]:.3f} m, {t['time_s']:.1f} s, e2 {t['rmse_e2_m']:.4f} m, "
                  f"e3 {t['rmse_e3_rad']:.4f} rad")
            self.assertEqual(forward, 0, f"{mode}: the operator pushed the stick forward")
            self.assertLess(min(speeds), -0.1)
            self.assertGreater(s[0], PATH_LENGTH_M - 0.2)
            self.assertLess(s[-1], GOAL_S_M + 0.05)
        self.assertEqual(live["MC"]["assist_active_fraction"], 0.0)
        self.assertGreater(live["CC"]["assist_active_fraction"], 0.5)

    def test_vision_saw_the_arcs_curvature_from_tags_passed_backwards(self):
        self.summary()
        rec = self.run_dir / "recording"
        with (rec / "vision_path.csv").open() as f:
            rows = list(csv.DictReader(f))
        from_tag = [float(r["rho_1_m"]) for r in rows if r["valid"] in ("1", "true") and r["rho_from_tag"] in ("1", "true")]
        print(f"vision: {len(rows)} observations, {len(from_tag)} valid with a tag's curvature, values "
              f"{sorted(set(round(x, 3) for x in from_tag))}")
        self.assertEqual(sorted(set(round(x, 3) for x in from_tag)), [-1.25, 0.0, 1.25])

    def test_live_cc_beats_mc_reversing(self):
        live = self.summary()
        for key, most in CC_OVER_MC_MAX.items():
            r = live["CC"][key] / live["MC"][key]
            print(f"live reversing CC/MC {key}: {r:.3f} (at most {most})")
            self.assertLess(r, most, key)


if __name__ == "__main__":
    unittest.main()
