"""NASA-TLX weights and WWL against a hand example, and input validation."""

import math
import unittest

import analysis_test_paths  # noqa: F401  (sys.path)
from cohelm_analysis import tlx

RATINGS = {"mental": 70, "physical": 20, "temporal": 50, "performance": 30, "effort": 60, "frustration": 40}
# The participant always prefers the subscale earlier in this ranking, so it wins
# against every subscale after it: mental 5 wins, effort 4, temporal 3, frustration 2,
# performance 1, physical 0 (sum 15).
RANKING = ["mental", "effort", "temporal", "frustration", "performance", "physical"]
WEIGHTS = {"mental": 5, "effort": 4, "temporal": 3, "frustration": 2, "performance": 1, "physical": 0}
# WWL = (5*70 + 4*60 + 3*50 + 2*40 + 1*30 + 0*20) / 15 = (350 + 240 + 150 + 80 + 30) / 15
#     = 850 / 15 = 56.667; raw TLX = (70 + 20 + 50 + 30 + 60 + 40) / 6 = 270 / 6 = 45.
WWL = 850.0 / 15.0


def preferred(a, b):
    return a if RANKING.index(a) < RANKING.index(b) else b


class Weights(unittest.TestCase):
    def test_fifteen_pairs_cover_every_combination_once(self):
        self.assertEqual(len(tlx.PAIRS), 15)
        self.assertEqual(len({frozenset(p) for p in tlx.PAIRS}), 15)

    def test_tally_from_a_mapping_and_from_triples(self):
        choices = {(a, b): preferred(a, b) for a, b in tlx.PAIRS}
        self.assertEqual(tlx.weights_from_choices(choices), WEIGHTS)
        # Either order of a pair is the same pair.
        triples = [(b, a, preferred(a, b)) for a, b in tlx.PAIRS]
        self.assertEqual(tlx.weights_from_choices(triples), WEIGHTS)

    def test_wwl_and_raw(self):
        self.assertAlmostEqual(tlx.weighted_workload(RATINGS, WEIGHTS), WWL, places=12)
        self.assertAlmostEqual(tlx.weighted_workload(RATINGS, WEIGHTS), 56.6667, places=4)
        self.assertAlmostEqual(tlx.raw_tlx(RATINGS), 45.0, places=12)

    def test_equal_ratings_give_that_rating_whatever_the_weights(self):
        flat = {k: 35.0 for k in tlx.SUBSCALES}
        self.assertAlmostEqual(tlx.weighted_workload(flat, WEIGHTS), 35.0, places=12)


class Validation(unittest.TestCase):
    def choices(self):
        return {(a, b): preferred(a, b) for a, b in tlx.PAIRS}

    def test_missing_pair(self):
        c = self.choices()
        del c[("mental", "physical")]
        with self.assertRaisesRegex(tlx.TlxError, "1 of 15 pairs unanswered: mental / physical"):
            tlx.weights_from_choices(c)

    def test_duplicate_pair(self):
        triples = [(a, b, preferred(a, b)) for a, b in tlx.PAIRS] + [("physical", "mental", "mental")]
        with self.assertRaisesRegex(tlx.TlxError, "answered twice"):
            tlx.weights_from_choices(triples)

    def test_choice_outside_the_pair(self):
        c = self.choices()
        c[("mental", "physical")] = "effort"
        with self.assertRaisesRegex(tlx.TlxError, "neither of the two"):
            tlx.weights_from_choices(c)

    def test_unknown_or_same_subscale(self):
        with self.assertRaisesRegex(tlx.TlxError, "unknown subscale"):
            tlx.pair_key("mental", "boredom")
        with self.assertRaisesRegex(tlx.TlxError, "two different"):
            tlx.pair_key("effort", "effort")

    def test_ratings(self):
        for bad, msg in ((101, "must be in 0..100"), (-1, "must be in 0..100"), (math.nan, "must be in"),
                         ("high", "not a number")):
            r = dict(RATINGS, effort=bad)
            with self.assertRaisesRegex(tlx.TlxError, f"'effort'.*{msg}"):
                tlx.validate_ratings(r)
        r = dict(RATINGS)
        del r["temporal"]
        with self.assertRaisesRegex(tlx.TlxError, "'temporal' is missing"):
            tlx.validate_ratings(r)
        with self.assertRaisesRegex(tlx.TlxError, "unknown subscale"):
            tlx.validate_ratings(dict(RATINGS, boredom=3))
        self.assertEqual(tlx.validate_ratings(dict(RATINGS, effort=100))["effort"], 100.0)

    def test_weights(self):
        with self.assertRaisesRegex(tlx.TlxError, "sum to 15, got 16"):
            tlx.weighted_workload(RATINGS, dict(WEIGHTS, physical=1))
        with self.assertRaisesRegex(tlx.TlxError, "integer 0..5"):
            tlx.weighted_workload(RATINGS, dict(WEIGHTS, mental=6, effort=3))
        with self.assertRaisesRegex(tlx.TlxError, "integer 0..5"):
            tlx.weighted_workload(RATINGS, dict(WEIGHTS, mental=4.5, effort=4.5))


if __name__ == "__main__":
    unittest.main()
