"""./cohelm experiment --conditions (tools/experiment.sh, without ./cohelm's build step): two conditions (no current / 0.1 m/s cross current,
no velocity sensor) x 3 simulated participants on the straight scenario, control fed the
true errors. Checks the report, the figure, the statistics' shape and that the current
now matters (a stock BlueROV2 without velocity sensor is pushed by it)."""
import json
import os
import subprocess
import tempfile
import unittest
from pathlib import Path

ROOT = Path(os.environ["COHELM_SOURCE_DIR"])

GRID = """
description: "it_conditions: current on/off, no velocity sensor"
participants: 3
seed: 2
factors:
  current_cross_m_s: [0.0, 0.1]
fixed:
  scenario: straight
  velocity_sensor: none
  vision_in_loop: false
"""


class Conditions(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.TemporaryDirectory(prefix="cohelm_conditions_")
        d = Path(cls.tmp.name)
        (d / "grid.yaml").write_text(GRID)
        cls.out = d / "out"
        p = subprocess.run([str(ROOT / "tools" / "experiment.sh"), "--conditions", str(d / "grid.yaml"), "--out",
                            str(cls.out)], cwd=ROOT, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                           timeout=540)
        cls.rc, cls.stdout, cls.stderr = p.returncode, p.stdout, p.stderr
        print(cls.stderr[-3000:])

    @classmethod
    def tearDownClass(cls):
        cls.tmp.cleanup()

    def test_runs_and_reports(self):
        self.assertEqual(self.rc, 0, self.stderr[-2000:])
        self.assertIn("12/12 trials", self.stderr)  # the progress bar reached the end
        md = (self.out / "conditions.md").read_text()
        self.assertIn("## RMSE e2 (m)", md)
        self.assertIn("d_z [95 % CI]", md)
        self.assertTrue((self.out / "figures" / "effect_vs_factors.png").stat().st_size > 1000)
        doc = json.loads((self.out / "conditions.json").read_text())
        self.assertEqual(len(doc["results"]), 2)
        for r in doc["results"]:
            self.assertEqual(r["analysis"]["n_participants"], 3)
            m = r["analysis"]["metrics"]["rmse_e2_m"]
            self.assertEqual(m["n_pairs"], 3)
            lo, hi = m["dz_ci95"]
            self.assertLess(lo, m["dz"])
            self.assertGreater(hi, m["dz"])
            self.assertIsNotNone(m["n_for_80_power"])
            # The condition's own config reached vehicle_io through the study.
            cfg = (Path(r["run_dir"]).parent / "vehicle_io.yaml").read_text()
            self.assertIn("kind: none", cfg)

    def test_the_current_pushes_a_vehicle_without_velocity_sensor(self):
        self.assertEqual(self.rc, 0)
        doc = json.loads((self.out / "conditions.json").read_text())
        calm, current = (r["analysis"]["metrics"]["rmse_e2_m"] for r in doc["results"])
        print(f"MC rmse e2 {calm['mc_mean']:.4f} -> {current['mc_mean']:.4f} m, "
              f"CC {calm['cc_mean']:.4f} -> {current['cc_mean']:.4f} m with 0.1 m/s cross current")
        # Measured (3 participants, seed 2): see deploy/experiments/README.md.
        self.assertGreater(current["mc_mean"], 1.2 * calm["mc_mean"])
        self.assertGreater(current["cc_mean"], 1.2 * calm["cc_mean"])

    def test_bad_grid_is_a_clear_error(self):
        d = Path(self.tmp.name)
        (d / "bad.yaml").write_text("factors:\n  warp_drive: [1, 2]\n")
        p = subprocess.run([str(ROOT / "tools" / "experiment.sh"), "--conditions", str(d / "bad.yaml")], cwd=ROOT,
                           stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, timeout=60)
        self.assertEqual(p.returncode, 2)
        self.assertIn("factors.warp_drive: unknown factor", p.stderr)


    def test_every_shipped_grid_loads_and_names_real_scenarios(self):
        # deploy/experiments/*.yaml as a user would pass them: the grid parses, every
        # condition's scenario file exists, and the count is the one its header states.
        import sys
        sys.path.insert(0, str(ROOT / "tools"))
        import conditions as cond
        grids = sorted((ROOT / "deploy" / "experiments").glob("*.yaml"))
        self.assertGreaterEqual(len(grids), 2)
        expected = {"conditions.yaml": 48, "reversing.yaml": 12}
        for g in grids:
            grid = cond.load_grid(g)
            cs = cond.conditions(grid)
            self.assertIn(g.name, expected, "a new shipped grid: state its condition count here")
            self.assertEqual(len(cs), expected[g.name], g.name)
            for c in cs:
                self.assertTrue(cond.find_scenario(str(c.get("scenario", "u_path"))).is_file(), (g.name, c))


if __name__ == "__main__":
    unittest.main()
