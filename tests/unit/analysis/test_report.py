"""tools/analyze.py end to end on the fixture run folder, its error exits, the summary
table, findings that follow the numbers, and the plot geometry helpers."""

import csv
import json
import math
import shutil
import subprocess
import tempfile
import unittest
from pathlib import Path

import numpy as np
from scipy import stats as sps

from analysis_test_paths import FIXTURES_DIR, PYTHON, TOOLS_DIR
from cohelm_analysis import io as runio
from cohelm_analysis import plots, report, stats

FIXTURE = FIXTURES_DIR / "run_small"
CLI = str(TOOLS_DIR / "analyze.py")
FIGURES = ("trajectory_p1.png", "e2_time_p1.png", "e3_time_p1.png", "rmse_paired.png",
           "subjective_paired.png", "time_assist_paired.png")


def analyze_cli(*args):
    return subprocess.run([PYTHON, CLI, *map(str, args)], capture_output=True, text=True, timeout=120)


def copy_fixture(dst: Path) -> Path:
    shutil.copytree(FIXTURE, dst / "run")
    return dst / "run"


class EndToEnd(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = Path(tempfile.mkdtemp())
        cls.run_dir = copy_fixture(cls.tmp)
        cls.proc = analyze_cli(cls.run_dir)
        cls.md = (cls.run_dir / "report.md").read_text() if cls.proc.returncode == 0 else ""
        cls.st = json.loads((cls.run_dir / "stats.json").read_text()) if cls.proc.returncode == 0 else {}

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp)

    def test_exit_status(self):
        self.assertEqual(self.proc.returncode, 0, self.proc.stderr)
        self.assertIn("6 figures", self.proc.stdout)

    def test_figures_exist_are_png_and_not_blank(self):
        import matplotlib.image as mpimg

        for name in FIGURES:
            with self.subTest(figure=name):
                p = self.run_dir / "figures" / name
                self.assertTrue(p.is_file())
                self.assertEqual(p.read_bytes()[:8], b"\x89PNG\r\n\x1a\n")
                self.assertGreater(p.stat().st_size, 5000)
                img = mpimg.imread(p)
                self.assertGreater(img.shape[0], 200)
                self.assertGreater(float(np.std(img[..., :3])), 0.05)  # something is drawn
                self.assertIn(f"](figures/{name})", self.md)

    def test_report_names_every_metric_and_test(self):
        for key in self.st["metrics"]:
            self.assertIn(key, self.md)
        for key in ("rmse_e2_m", "rmse_e3_rad", "time_s", "tlx_wwl", "vas_attention",
                    "assist_active_fraction"):
            self.assertIn(f"| {key}", self.md)
        self.assertIn("paired t-test", self.md)
        self.assertIn("Wilcoxon signed-rank", self.md)
        for section in ("## What was run", "## Findings", "## Per-trial table", "## Summary per condition",
                        "## Statistics per metric", "## Figures", "## Warnings"):
            self.assertIn(section, self.md)
        self.assertIn("- seed: `42`", self.md)
        self.assertIn("no timeseries for participant 3 MC", self.md)
        self.assertIn("participant 6: CC trial not completed", self.md)

    def test_stats_match_an_independent_computation(self):
        with (FIXTURE / "trials.csv").open() as fh:
            rows = list(csv.DictReader(fh))
        val = {(int(r["participant"]), r["mode"]): float(r["rmse_e2_m"]) for r in rows}
        mc = [val[(p, "MC")] for p in range(1, 6)]
        cc = [val[(p, "CC")] for p in range(1, 6)]
        ref = sps.ttest_rel(mc, cc)
        r = self.st["metrics"]["rmse_e2_m"]
        self.assertEqual(r["n_pairs"], 5)
        self.assertEqual(r["test"], "paired t-test")
        self.assertAlmostEqual(r["statistic"], ref.statistic, places=10)
        self.assertAlmostEqual(r["p"], ref.pvalue, places=12)
        # d = .0275 .018 .033 .014 .040 -> mean 0.1325 / 5 = 0.0265
        self.assertAlmostEqual(r["mean_diff"], 0.0265, places=12)
        self.assertEqual(r["values"]["participant"], [1, 2, 3, 4, 5])
        # MC assist fraction is 0 for everyone: normality untestable, so Wilcoxon.
        a = self.st["metrics"]["assist_active_fraction"]
        self.assertEqual(a["test"], "Wilcoxon signed-rank")
        self.assertAlmostEqual(a["p"], 2 / 32, places=12)
        # Vision RMSE is empty for two of the ten paired trials: 3 pairs remain.
        self.assertEqual(self.st["metrics"]["rmse_e2_vision_m"]["n_pairs"], 3)
        self.assertEqual(self.st["crossover"], {"MC_first": 3, "CC_first": 2})
        self.assertEqual(len(self.st["timeseries_check"]), 4)
        for c in self.st["timeseries_check"]:
            self.assertLess(c["relative_difference"], 0.01)

    def test_findings_follow_the_numbers(self):
        f = "\n".join(self.st["findings"])
        self.assertIn("RMSE of lateral error e2: CC was lower (better) than MC", f)
        self.assertIn("time to goal: CC did not beat MC; CC was higher (worse)", f)
        self.assertIn("CC was significantly better on 3 (rmse_e2_m, rmse_e3_rad, tlx_wwl)", f)
        self.assertIn("targets correct / targets total: CC was higher (better)", f)
        self.assertIn("so this run does not show that CC is better here", f)


class FindingsFlip(unittest.TestCase):
    def test_swapped_conditions_are_reported_plainly(self):
        # The same numbers with the MC and CC labels exchanged: now CC loses on the errors.
        with tempfile.TemporaryDirectory() as d:
            run_dir = copy_fixture(Path(d))
            csv_path = run_dir / "trials.csv"
            text = csv_path.read_text().replace(",MC,", ",XX,").replace(",CC,", ",MC,")
            text = text.replace(",XX,", ",CC,")
            csv_path.write_text(text)
            ts_dir = run_dir / "timeseries"
            for p in list(ts_dir.iterdir()):  # two steps: p1_MC -> p1_CC must not clobber p1_CC
                p.rename(p.with_name(p.name + ".swap"))
            for p in list(ts_dir.iterdir()):
                p.rename(p.with_name(p.name[: -len(".swap")].replace("MC", "XX").replace("CC", "MC")
                                     .replace("XX", "CC")))
            st = report.analyze(runio.load_run(run_dir))
        f = "\n".join(st["findings"])
        self.assertIn("RMSE of lateral error e2: CC did not beat MC; CC was higher (worse)", f)
        self.assertIn("CC was significantly better on 0 and", f)
        self.assertIn("significantly worse on 3 (rmse_e2_m, rmse_e3_rad, tlx_wwl)", f)
        self.assertIn("CC did not significantly beat MC on any of them", f)
        self.assertAlmostEqual(st["metrics"]["rmse_e2_m"]["mean_diff"], -0.0265, places=12)


class FindingSentences(unittest.TestCase):
    def finding(self, mc, cc, better="lower"):
        r = stats.compare_paired(mc, cc)
        r.update(label="an error", unit="m", better=better, primary=True, higher_means="")
        return r, report.metric_finding("err", r)

    def test_direction_follows_the_test_that_ran(self):
        # MC - CC = -0.01 seven times and +1.0 once: the mean says MC is larger (0.116),
        # the signed ranks say CC is larger (W- = 28 > W+ = 8). Shapiro-Wilk rejects
        # normality, Wilcoxon runs, so the sentence must go by the ranks.
        cc = [0.5, 0.6, 0.7, 0.8, 0.9, 1.0, 1.1, 1.2]
        mc = [c - 0.01 for c in cc[:7]] + [cc[7] + 1.0]
        r, text = self.finding(mc, cc)
        self.assertEqual(r["test"], "Wilcoxon signed-rank")
        self.assertGreater(r["mean_diff"], 0.0)
        self.assertEqual((r["wilcoxon"]["W_plus"], r["wilcoxon"]["W_minus"]), (8.0, 28.0))
        self.assertIn("CC did not beat MC; CC was higher (worse)", text)
        # With higher = better the same numbers favour CC.
        _, text = self.finding(mc, cc, better="higher")
        self.assertIn("CC was higher (better) than MC", text)

    def test_t_test_direction_and_significance_words(self):
        from test_stats import CC5, MC5

        _, text = self.finding(MC5, CC5)
        self.assertIn("CC was lower (better) than MC", text)
        self.assertIn("significant at alpha = 0.05 (paired t-test, p = 0.0132)", text)
        _, text = self.finding(CC5, MC5)
        self.assertIn("CC did not beat MC; CC was higher (worse)", text)
        self.assertNotIn("not significant", text)


class NotEnoughData(unittest.TestCase):
    def test_two_participants_still_give_a_report(self):
        with tempfile.TemporaryDirectory() as d:
            run_dir = copy_fixture(Path(d))
            lines = (run_dir / "trials.csv").read_text().splitlines()
            (run_dir / "trials.csv").write_text("\n".join(lines[:5]) + "\n")
            p = analyze_cli(run_dir)
            self.assertEqual(p.returncode, 0, p.stderr)
            md = (run_dir / "report.md").read_text()
            st = json.loads((run_dir / "stats.json").read_text())
        self.assertEqual(st["metrics"]["rmse_e2_m"]["status"], "not enough data")
        self.assertIsNone(st["metrics"]["rmse_e2_m"]["p"])
        self.assertIn("not enough data: 2 complete pair(s), need at least 3", md)
        self.assertIn("No primary metric could be tested", md)


class BatchRunWithoutQuestionnaire(unittest.TestCase):
    def test_no_tlx_columns_no_subjective_figure(self):
        with tempfile.TemporaryDirectory() as d:
            run_dir = copy_fixture(Path(d))
            path = run_dir / "trials.csv"
            rows = [line.split(",")[:16] for line in path.read_text().splitlines()]  # up to targets_correct
            path.write_text("\n".join(",".join(r) for r in rows) + "\n")
            (run_dir / "meta.json").unlink()
            written = report.write_report(run_dir)
            md = written["report"].read_text()
            st = json.loads(written["stats"].read_text())
            figs = sorted(p.name for p in (run_dir / "figures").iterdir())
        self.assertNotIn("tlx_wwl", st["metrics"])
        self.assertNotIn("vas_attention", st["metrics"])
        self.assertNotIn("subjective_paired.png", figs)
        self.assertEqual(len(figs), 5)
        self.assertIn("meta.json: not present", md)
        self.assertIn("rmse_e2_m", md)


class CliErrors(unittest.TestCase):
    def test_missing_trials_csv(self):
        with tempfile.TemporaryDirectory() as d:
            run_dir = copy_fixture(Path(d))
            (run_dir / "trials.csv").unlink()
            for args in ((run_dir,), (run_dir, "--summary-only")):
                p = analyze_cli(*args)
                self.assertEqual(p.returncode, 2)
                self.assertIn("analyze: error:", p.stderr)
                self.assertIn("trials.csv: file not found", p.stderr)
                self.assertNotIn("Traceback", p.stderr)
            self.assertFalse((run_dir / "report.md").exists())

    def test_garbled_trials_csv_and_missing_folder(self):
        with tempfile.TemporaryDirectory() as d:
            run_dir = copy_fixture(Path(d))
            path = run_dir / "trials.csv"
            path.write_text(path.read_text().replace("3,2,CC,302", "3,2,CX,302"))
            p = analyze_cli(run_dir)
            self.assertEqual(p.returncode, 2)
            self.assertIn("trials.csv:7: column mode: 'CX' is not MC or CC", p.stderr)
            p = analyze_cli(Path(d) / "absent")
            self.assertEqual(p.returncode, 2)
            self.assertIn("not a directory", p.stderr)

    def test_participant_without_timeseries(self):
        with tempfile.TemporaryDirectory() as d:
            run_dir = copy_fixture(Path(d))
            p = analyze_cli(run_dir, "--participant", 4)
            self.assertEqual(p.returncode, 2)
            self.assertIn("participant 4 has no timeseries", p.stderr)


class SummaryOnly(unittest.TestCase):
    def test_fixed_width_table(self):
        p = analyze_cli(FIXTURE, "--summary-only")
        self.assertEqual(p.returncode, 0, p.stderr)
        lines = p.stdout.splitlines()
        self.assertEqual(len(lines), 13)  # header + 12 trials
        self.assertEqual(lines[0].split(), ["participant", "order", "mode", "rmse_e2_m", "rmse_e3_rad",
                                            "time_s", "assist_active_fraction", "completed"])
        self.assertEqual(lines[1].split(), ["1", "1", "MC", "0.0415", "0.0575", "12.5", "0.000", "yes"])
        self.assertEqual(lines[11].split(), ["6", "1", "CC", "0.0440", "0.0610", "-", "0.400", "no"])
        self.assertEqual(len({len(line) for line in lines}), 1)  # every line the same width
        self.assertFalse((FIXTURE / "report.md").exists())


class PlotGeometry(unittest.TestCase):
    def test_path_pieces_leave_exactly_the_gaps_out(self):
        path = np.array([[0.0, 0.0], [1.0, 0.0], [2.0, 0.0], [2.0, 1.0]])  # 3 m
        gaps = [{"s_start_m": 0.5, "s_end_m": 0.7}, {"s_start_m": 2.2, "s_end_m": 2.5}]
        pieces = plots.path_pieces(path, gaps)
        self.assertEqual(len(pieces), 3)
        lengths = [float(np.sum(np.hypot(*np.diff(p, axis=0).T))) for p in pieces]
        self.assertAlmostEqual(sum(lengths), 3.0 - 0.2 - 0.3, places=12)
        np.testing.assert_allclose(pieces[0][-1], [0.5, 0.0])
        np.testing.assert_allclose(pieces[1][0], [0.7, 0.0])
        np.testing.assert_allclose(pieces[1][-1], [2.0, 0.2])
        np.testing.assert_allclose(pieces[2][0], [2.0, 0.5])
        np.testing.assert_allclose(pieces[2][-1], [2.0, 1.0])
        # A gap at the very start leaves one piece.
        self.assertEqual(len(plots.path_pieces(path, [{"s_start_m": 0.0, "s_end_m": 1.0}])), 1)

    def test_flag_spans(self):
        t = np.array([0.0, 1.0, 2.0, 3.0, 4.0])
        spans = plots.flag_spans(t, np.array([0, 1, 1, 0, 1]))
        self.assertEqual(spans, [(0.5, 2.5), (3.5, 4.0)])
        self.assertEqual(plots.flag_spans(t, np.zeros(5)), [])

    def test_fmt(self):
        self.assertEqual(report.fmt(None), "-")
        self.assertEqual(report.fmt(math.nan), "-")
        self.assertEqual(report.fmt(0.000123456), "0.0001235")
        self.assertEqual(report.fmt(True), "yes")


if __name__ == "__main__":
    unittest.main()
