"""Run-folder readers: the fixture loads, and each kind of garbled input is refused with
a message that names the file, line and column."""

import json
import math
import shutil
import tempfile
import unittest
from pathlib import Path

from analysis_test_paths import FIXTURES_DIR
from cohelm_analysis import io as runio
from cohelm_analysis import metrics

FIXTURE = FIXTURES_DIR / "run_small"


class Fixture(unittest.TestCase):
    def test_loads(self):
        run = runio.load_run(FIXTURE)
        self.assertEqual(len(run.trials), 12)
        self.assertEqual(set(run.timeseries), {(1, "MC"), (1, "CC"), (2, "MC"), (2, "CC")})
        self.assertEqual(len(run.warnings), 8)  # participants 3-6 have no timeseries
        self.assertIn("no timeseries for participant 3 MC", run.warnings[0])
        t = run.trials[10]
        self.assertEqual((t["participant"], t["mode"], t["completed"]), (6, "CC", False))
        self.assertTrue(math.isnan(t["time_s"]) and math.isnan(t["tlx_wwl"]))
        self.assertEqual(run.meta["seed"], 42)
        self.assertAlmostEqual(run.scenario["path_length_m"], 1.6 + math.pi / 4 + 0.4, places=2)
        self.assertEqual([g["label"] for g in run.scenario["gaps"]], ["A", "B", "C"])
        ts = run.timeseries[(1, "MC")]
        self.assertEqual(len(ts["t_s"]), 26)
        self.assertTrue(math.isnan(ts["vis_e2_m"][ts["in_gap"] > 0][0]))
        # trials.csv's RMSE is the RMSE of the fixture's samples (4 decimals).
        self.assertAlmostEqual(metrics.timeseries_rmse(ts, "e2_m"), run.trials[0]["rmse_e2_m"], places=4)

    def test_pairing(self):
        trials = runio.read_trials(FIXTURE / "trials.csv")
        paired, by_p, excluded = metrics.pair_trials(trials)
        self.assertEqual(paired, [1, 2, 3, 4, 5])
        self.assertEqual(excluded, ["participant 6: CC trial not completed"])
        self.assertEqual(metrics.pair_trials(trials, include_incomplete=True)[0], [1, 2, 3, 4, 5, 6])
        mc, cc = metrics.paired_values(paired, by_p, "recognition_rate")
        self.assertEqual(list(mc), [1.0, 2 / 3, 1.0, 1.0, 2 / 3])
        first, second = metrics.order_values(paired, by_p, "time_s")
        self.assertEqual(list(first), [12.5, 14.0, 15.2, 12.9, 16.4])
        self.assertEqual(metrics.pair_trials(trials[:3])[2], ["participant 2: no MC trial"])


class Garbled(unittest.TestCase):
    def setUp(self):
        self.dir = Path(tempfile.mkdtemp())
        shutil.copytree(FIXTURE, self.dir / "run")
        self.run_dir = self.dir / "run"
        self.csv = self.run_dir / "trials.csv"
        self.lines = self.csv.read_text().splitlines()

    def tearDown(self):
        shutil.rmtree(self.dir)

    def write(self, lines):
        self.csv.write_text("\n".join(lines) + "\n")

    def replace_cell(self, line_no, column, value):
        header = self.lines[0].split(",")
        cells = self.lines[line_no - 1].split(",")
        cells[header.index(column)] = value
        lines = list(self.lines)
        lines[line_no - 1] = ",".join(cells)
        self.write(lines)

    def assert_refused(self, pattern, reader=runio.load_run, arg=None):
        with self.assertRaisesRegex(runio.InputError, pattern):
            reader(self.run_dir if arg is None else arg)

    def test_missing_files(self):
        self.csv.unlink()
        self.assert_refused(r"trials\.csv: file not found")
        self.assert_refused("not a directory", arg=self.dir / "nope")

    def test_missing_scenario(self):
        (self.run_dir / "scenario.json").unlink()
        self.assert_refused(r"scenario\.json: file not found")

    def test_missing_column(self):
        header = self.lines[0].replace("rmse_e3_rad,", "")
        self.write([header])
        self.assert_refused("missing column.*rmse_e3_rad")

    def test_header_only_and_empty(self):
        self.write(self.lines[:1])
        self.assert_refused("no trials")
        self.csv.write_text("")
        self.assert_refused("empty file")

    def test_wrong_field_count(self):
        self.write(self.lines[:3] + [self.lines[3] + ",7"] + self.lines[4:])
        self.assert_refused(r"trials\.csv:4: 25 fields, the header has 24")

    def test_bad_values(self):
        cases = [
            (2, "mode", "AUTO", r":2: column mode: 'AUTO' is not MC or CC"),
            (2, "order", "3", r":2: column order: 3 is not one of 1, 2"),
            (2, "completed", "yes", r":2: column completed: 'yes' is not an integer"),
            (3, "rmse_e2_m", "abc", r":3: column rmse_e2_m: 'abc' is not a number"),
            (3, "rmse_e2_m", "inf", r":3: column rmse_e2_m: 'inf' is not finite"),
            (3, "rmse_e2_m", "-0.1", r":3: column rmse_e2_m: -0.1 outside 0\.\.inf"),
            (4, "assist_active_fraction", "1.2", r":4: column assist_active_fraction: 1.2 outside 0\.\.1"),
            (4, "path_lost_episodes", "1.5", "not a whole count"),
            (5, "targets_correct", "4", r"targets_correct: 4 > targets_total 3"),
            (5, "tlx_wwl", "120", r"column tlx_wwl: 120 outside 0\.\.100"),
            (5, "participant", "x", "column participant: 'x' is not an integer"),
        ]
        for line_no, col, value, pattern in cases:
            with self.subTest(col=col, value=value):
                self.replace_cell(line_no, col, value)
                self.assert_refused(pattern)

    def test_duplicates(self):
        self.replace_cell(3, "mode", "MC")  # participant 1 now has two MC trials
        self.assert_refused(r":3: participant 1 has a second MC trial \(first on line 2\)")
        self.replace_cell(3, "order", "1")  # and participant 1 two trials with order 1
        self.lines = self.csv.read_text().splitlines()
        self.replace_cell(3, "mode", "CC")
        self.assert_refused(r":3: participant 1 has two trials with order 1")
        header = self.lines[0] + ",time_s"
        self.write([header] + [line + ",1" for line in self.lines[1:]])
        self.assert_refused("duplicate column.*time_s")

    def test_timeseries(self):
        ts = self.run_dir / "timeseries" / "p1_MC.csv"
        lines = ts.read_text().splitlines()
        lines[3], lines[4] = lines[4], lines[3]
        ts.write_text("\n".join(lines) + "\n")
        self.assert_refused(r"p1_MC\.csv:5: t_s goes backwards \(1\.5 -> 1\)")
        ts.write_text(lines[0].replace(",in_gap", ",gap") + "\n")
        self.assert_refused("missing column.*in_gap")
        lines = self.run_dir.joinpath("timeseries", "p1_CC.csv").read_text().splitlines()
        lines[2] = lines[2].replace(",0,1,", ",2,1,", 1)
        self.run_dir.joinpath("timeseries", "p1_CC.csv").write_text("\n".join(lines) + "\n")
        self.assert_refused(r"p1_CC\.csv:3: column in_gap: 2 is not one of 0, 1", runio.read_timeseries,
                            self.run_dir / "timeseries" / "p1_CC.csv")

    def test_scenario(self):
        path = self.run_dir / "scenario.json"
        sc = json.loads(path.read_text())
        for mutate, pattern in (
            (lambda s: s.pop("tags"), "missing key 'tags'"),
            (lambda s: s.__setitem__("pool_x_m", -1), "pool_x_m: must be > 0"),
            (lambda s: s.__setitem__("path", [[0, 0]]), "path: expected a list of at least 2"),
            (lambda s: s["gaps"][1].__setitem__("s_end_m", 9.0), r"gaps\[1\]: need 0 <= s_start_m < s_end_m"),
            (lambda s: s["targets"][0].pop("radius_m"), r"targets\[0\]: missing key 'radius_m'"),
            (lambda s: s.__setitem__("start", [1, 2]), r"start: expected \[x, y, theta\]"),
        ):
            with self.subTest(pattern=pattern):
                bad = json.loads(json.dumps(sc))
                mutate(bad)
                path.write_text(json.dumps(bad))
                self.assert_refused(pattern)
        path.write_text("{ not json")
        self.assert_refused("not valid JSON")

    def test_meta(self):
        meta = self.run_dir / "meta.json"
        meta.write_text("[1, 2]")
        self.assert_refused("expected a JSON object, got list")
        meta.unlink()
        self.assertIsNone(runio.load_run(self.run_dir).meta)


if __name__ == "__main__":
    unittest.main()
