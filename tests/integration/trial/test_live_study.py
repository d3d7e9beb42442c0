"""The study with people (`./cohelm experiment --live`), rehearsed with the simulated
device: a participant file, each trial recorded over DDS, the NASA-TLX and the attention
VAS answered through the terminal (here a pipe) after each trial and stored with it."""
import csv
import json
import os
import subprocess
import tempfile
import unittest
from pathlib import Path

ROOT = Path(os.environ["COHELM_SOURCE_DIR"])
BIN = Path(os.environ["COHELM_BIN_DIR"])

RATINGS = [40, 20, 30, 50, 35, 25]  # mental, physical, temporal, performance, effort, frustration
VAS = 60


def answers_for_one_trial(pair_answer: str) -> list:
    # Enter to start, six ratings, a bad answer that must be asked again, the fifteen
    # pairs, the VAS.
    return ["", *map(str, RATINGS[:1]), "abc", *map(str, RATINGS[1:]), *([pair_answer] * 15), str(VAS)]


class LiveStudy(unittest.TestCase):
    def test_two_trials_with_questionnaires_end_in_one_report(self):
        with tempfile.TemporaryDirectory(prefix="cohelm_live_") as tmp:
            people = Path(tmp) / "people.csv"
            people.write_text("participant,label,first\n2,rehearsal,CC\n")
            lines = answers_for_one_trial("1") + answers_for_one_trial("2")
            run = Path(tmp) / "run"
            env = dict(os.environ, COHELM_BUILD_DIR=str(BIN.parent))
            p = subprocess.run(["/usr/bin/python3", str(ROOT / "tools" / "live_study.py"), "--participants",
                                str(people), "--out", str(run), "--device", "sim", "--scenario", "straight"],
                               input="\n".join(lines) + "\n", text=True, stdout=subprocess.PIPE,
                               stderr=subprocess.STDOUT, env=env, timeout=300)
            self.assertEqual(p.returncode, 0, p.stdout[-3000:])
            self.assertIn("is not", p.stdout)  # the bad answer was refused and asked again
            rows = list(csv.DictReader(open(run / "trials.csv")))
            self.assertEqual([(r["participant"], r["order"], r["mode"]) for r in rows], [("2", "1", "CC"), ("2", "2", "MC")])
            for r in rows:
                self.assertEqual(r["completed"], "1")
                self.assertEqual(float(r["vas_attention"]), VAS)
                self.assertEqual(float(r["tlx_mental"]), RATINGS[0])
                self.assertGreater(float(r["tlx_wwl"]), 0.0)
            # Different pair choices give different weights, hence different WWL.
            self.assertNotEqual(rows[0]["tlx_wwl"], rows[1]["tlx_wwl"])
            q = json.loads((run / "questionnaire" / "p2_CC.json").read_text())
            self.assertEqual(q["trial_columns"]["vas_attention"], VAS)
            self.assertTrue((run / "report.md").exists())
            self.assertTrue((run / "figures" / "subjective_paired.png").exists())
            meta = json.loads((run / "recording" / "meta.json").read_text())
            self.assertGreater(meta["samples"]["sim/truth"], 0)


if __name__ == "__main__":
    unittest.main()
