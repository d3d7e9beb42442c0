"""The questionnaire driven through a text stream and through the CLI's piped stdin."""

import io
import json
import subprocess
import tempfile
import unittest
from pathlib import Path

from analysis_test_paths import PYTHON, TOOLS_DIR
from cohelm_analysis import questionnaire, tlx
from test_tlx import RATINGS, WEIGHTS, WWL, preferred

CLI = str(TOOLS_DIR / "questionnaire.py")


def answers(seed, ratings=RATINGS, vas=72.5, by_name_every=4):
    """Input lines answering as the RANKING participant would, pair order from the seed.
    Every ``by_name_every``-th pair is answered by subscale title instead of 1/2."""
    lines = [str(ratings[k]) for k in tlx.SUBSCALES]
    for i, (a, b) in enumerate(questionnaire.pair_order(seed)):
        win = preferred(a, b)
        lines.append(tlx.SUBSCALE_TEXT[win][0] if i % by_name_every == 3 else ("1" if win == a else "2"))
    lines.append(str(vas))
    return lines


class PairOrder(unittest.TestCase):
    def test_reproducible_and_a_permutation(self):
        a, b = questionnaire.pair_order(11), questionnaire.pair_order(11)
        self.assertEqual(a, b)
        self.assertEqual(sorted(tlx.pair_key(*p) for p in a), sorted(tlx.PAIRS))
        self.assertNotEqual(questionnaire.pair_order(12), a)
        # Shuffled, and some pairs shown in reverse sheet order.
        self.assertNotEqual([tlx.pair_key(*p) for p in a], list(tlx.PAIRS))
        self.assertTrue(any(p != tlx.pair_key(*p) for p in a))


class Stream(unittest.TestCase):
    def test_all_answers_give_the_hand_example(self):
        out = io.StringIO()
        r = questionnaire.run_questionnaire(io.StringIO("\n".join(answers(5)) + "\n"), out, seed=5,
                                            participant=3, mode="CC")
        self.assertEqual(r["weights"], WEIGHTS)
        self.assertAlmostEqual(r["tlx_wwl"], WWL, places=12)
        self.assertEqual(r["ratings"], {k: float(v) for k, v in RATINGS.items()})
        self.assertEqual(r["vas_attention"], 72.5)
        self.assertEqual((r["participant"], r["mode"], r["seed"]), (3, "CC", 5))
        self.assertEqual(r["trial_columns"]["tlx_wwl"], r["tlx_wwl"])
        self.assertEqual(r["trial_columns"]["tlx_effort"], 60.0)
        self.assertEqual(len(r["pairs"]), 15)
        text = out.getvalue()
        self.assertIn("path-following task", text)
        self.assertIn("objects recognition task", text)
        self.assertIn("Pair 15/15", text)
        self.assertNotIn("Not accepted", text)

    def test_bad_answers_are_re_asked(self):
        lines = answers(9)
        # Rating 1 (mental): a word, then out of range, then empty, then the real answer.
        lines[0:1] = ["lots", "150", "", str(RATINGS["mental"])]
        # First pair (after the 6 ratings, now at index 9): "3" then the real answer.
        lines[9:10] = ["3", lines[9]]
        # VAS: "-5" then the real answer.
        lines[-1:] = ["-5", lines[-1]]
        out = io.StringIO()
        r = questionnaire.run_questionnaire(io.StringIO("\n".join(lines) + "\n"), out, seed=9)
        text = out.getvalue()
        self.assertIn("Not accepted: 'lots' is not a number", text)
        self.assertIn("Not accepted: 150 is outside 0..100", text)
        self.assertIn("Not accepted: empty answer", text)
        self.assertIn("Not accepted: '3' is not 1 or 2", text)
        self.assertIn("Not accepted: -5 is outside 0..100", text)
        self.assertEqual(text.count("1/6 Mental Demand"), 4)  # asked once plus three re-asks
        self.assertEqual(r["weights"], WEIGHTS)
        self.assertEqual(r["ratings"]["mental"], 70.0)

    def test_input_ending_early_aborts(self):
        lines = answers(2)[:10]
        with self.assertRaisesRegex(questionnaire.QuestionnaireAborted, "input ended"):
            questionnaire.run_questionnaire(io.StringIO("\n".join(lines) + "\n"), io.StringIO(), seed=2)


class Cli(unittest.TestCase):
    def run_cli(self, args, lines):
        return subprocess.run([PYTHON, CLI, *args], input="\n".join(lines) + "\n", capture_output=True,
                              text=True, timeout=60)

    def test_piped_stdin_writes_json(self):
        with tempfile.TemporaryDirectory() as d:
            out = Path(d) / "sub" / "p4_MC.json"
            lines = answers(4)
            lines[2:3] = ["x", lines[2]]  # one bad answer through the real CLI
            p = self.run_cli(["--out", str(out), "--seed", "4", "--participant", "4", "--mode", "MC"], lines)
            self.assertEqual(p.returncode, 0, p.stderr)
            self.assertIn("Not accepted: 'x' is not a number", p.stdout)
            r = json.loads(out.read_text())
            self.assertEqual(r["format"], questionnaire.RESULT_FORMAT)
            self.assertEqual(r["weights"], WEIGHTS)
            self.assertAlmostEqual(r["tlx_wwl"], WWL, places=12)
            self.assertEqual(r["mode"], "MC")
            # An existing file is not overwritten without --force.
            p = self.run_cli(["--out", str(out), "--seed", "4"], lines)
            self.assertEqual(p.returncode, 2)
            self.assertIn("exists", p.stderr)
            p = self.run_cli(["--out", str(out), "--seed", "5", "--force"], answers(5, vas=10))
            self.assertEqual(p.returncode, 0, p.stderr)
            self.assertEqual(json.loads(out.read_text())["vas_attention"], 10.0)

    def test_early_eof_exits_1_and_writes_nothing(self):
        with tempfile.TemporaryDirectory() as d:
            out = Path(d) / "a.json"
            p = self.run_cli(["--out", str(out), "--seed", "1"], answers(1)[:-1])
            self.assertEqual(p.returncode, 1)
            self.assertIn("input ended before the answer to: attention allocation", p.stderr)
            self.assertFalse(out.exists())


if __name__ == "__main__":
    unittest.main()
