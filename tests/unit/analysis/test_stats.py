"""cohelm_analysis.stats against numbers worked out by hand (shown in the comments)."""

import math
import unittest
import warnings

import numpy as np
from scipy import stats as sps

import analysis_test_paths  # noqa: F401  (sys.path)
from cohelm_analysis import stats

# A 5-pair table.
#   MC = 0.40 0.55 0.30 0.62 0.48   mean 2.35 / 5 = 0.47
#   CC = 0.30 0.40 0.28 0.45 0.37   mean 1.80 / 5 = 0.36
#   d  = 0.10 0.15 0.02 0.17 0.11   mean 0.55 / 5 = 0.11
MC5 = [0.40, 0.55, 0.30, 0.62, 0.48]
CC5 = [0.30, 0.40, 0.28, 0.45, 0.37]
# d - mean = -0.01 0.04 -0.09 0.06 0.00; squares sum 0.0001+0.0016+0.0081+0.0036+0 = 0.0134
# s_d^2 = 0.0134 / 4 = 0.00335, s_d = 0.0578792, se = sqrt(0.00335 / 5) = sqrt(0.00067) = 0.0258844
# t = 0.11 / 0.0258844 = 4.249671 with 4 dof.
T5 = 0.11 / math.sqrt(0.00067)
# MC - 0.47 = -0.07 0.08 -0.17 0.15 0.01; squares sum 0.0628; s^2 = 0.0157
# CC - 0.36 = -0.06 0.04 -0.08 0.09 0.01; squares sum 0.0198; s^2 = 0.00495
# F = 0.0157 / 0.00495 = 3.171717 with (4, 4) dof.
F5 = 0.0157 / 0.00495


def t4_cdf(t):
    """Student t CDF for 4 degrees of freedom in closed form:
    F(t) = 1/2 + (3/8) u (1 - t^2 / (12 (1 + t^2 / 4))),  u = t / sqrt(1 + t^2 / 4)."""
    u = t / math.sqrt(1.0 + t * t / 4.0)
    return 0.5 + 0.375 * u * (1.0 - t * t / (12.0 * (1.0 + t * t / 4.0)))


def f44_cdf(f):
    """F(4, 4) CDF: I_x(2, 2) = 3 x^2 - 2 x^3 with x = f / (f + 1)."""
    x = f / (f + 1.0)
    return 3.0 * x * x - 2.0 * x ** 3


class HandTable(unittest.TestCase):
    def setUp(self):
        self.r = stats.compare_paired(MC5, CC5)

    def test_descriptives(self):
        self.assertAlmostEqual(self.r["mc"]["mean"], 0.47, places=12)
        self.assertAlmostEqual(self.r["cc"]["mean"], 0.36, places=12)
        self.assertAlmostEqual(self.r["mc"]["sd"], math.sqrt(0.0157), places=12)
        self.assertAlmostEqual(self.r["cc"]["median"], 0.37, places=12)
        self.assertAlmostEqual(self.r["mean_diff"], 0.11, places=12)
        self.assertAlmostEqual(self.r["diff"]["sd"], math.sqrt(0.00335), places=12)

    def test_paired_t_and_p_from_the_t4_formula(self):
        self.assertEqual(self.r["test"], "paired t-test")
        self.assertAlmostEqual(self.r["statistic"], T5, places=9)
        self.assertAlmostEqual(self.r["statistic"], 4.249671, places=5)
        p_hand = 2.0 * (1.0 - t4_cdf(T5))  # = 0.013162
        self.assertAlmostEqual(self.r["p"], p_hand, places=10)
        self.assertAlmostEqual(self.r["p"], 0.013162, places=6)
        self.assertTrue(self.r["significant"])
        self.assertEqual(self.r["t_test"]["df"], 4)

    def test_f_ratio_and_its_p(self):
        f = self.r["f_test"]
        self.assertAlmostEqual(f["F"], F5, places=10)
        self.assertAlmostEqual(f["F"], 3.171717, places=5)
        self.assertEqual((f["df1"], f["df2"]), (4, 4))
        self.assertAlmostEqual(f["p"], 2.0 * (1.0 - f44_cdf(F5)), places=10)  # = 0.2897

    def test_ci_and_effect_size(self):
        # t_{0.975, 4} = 2.776445 (table); half-width 2.776445 * 0.0258844 = 0.071866
        lo, hi = self.r["ci95"]
        self.assertAlmostEqual(lo, 0.11 - 2.776445 * math.sqrt(0.00067), places=6)
        self.assertAlmostEqual(hi, 0.11 + 2.776445 * math.sqrt(0.00067), places=6)
        self.assertAlmostEqual(lo, 0.038134, places=5)
        # d_z = 0.11 / 0.0578792 = 1.900510
        self.assertAlmostEqual(self.r["cohen_dz"], 0.11 / math.sqrt(0.00335), places=10)

    def test_wilcoxon_is_computed_alongside(self):
        # All five differences positive: W+ = 1+2+3+4+5 = 15, W- = 0, W = 0;
        # exactly one of the 2^5 = 32 sign patterns is that extreme on each side: p = 2/32.
        w = self.r["wilcoxon"]
        self.assertEqual((w["W_plus"], w["W_minus"], w["W"]), (15.0, 0.0, 0.0))
        self.assertAlmostEqual(w["p"], 2.0 / 32.0, places=12)
        self.assertEqual(w["rank_biserial"], 1.0)

    def test_shapiro_on_both_conditions_and_differences(self):
        sw = self.r["shapiro"]
        for key, sample in (("mc", MC5), ("cc", CC5)):
            w, p = sps.shapiro(sample)
            self.assertAlmostEqual(sw[key]["W"], w, places=12)
            self.assertAlmostEqual(sw[key]["p"], p, places=12)
            self.assertFalse(sw[key]["rejected"])
        self.assertIsNotNone(sw["diff"]["p"])
        self.assertIn("MC p = ", self.r["reason"])
        self.assertIn("-> paired t-test", self.r["reason"])


class WilcoxonByHand(unittest.TestCase):
    def test_eight_pairs_no_ties(self):
        # |d| ranks: 0.1 -> 1, 0.2 -> 2, 0.5 -> 3, 0.7 -> 4, 0.9 -> 5, 1.1 -> 6, 1.3 -> 7, 1.5 -> 8.
        # Negative: 0.1 and 0.2 -> W- = 1 + 2 = 3, W+ = 36 - 3 = 33, W = 3.
        # Subsets of {1..8} with sum <= 3: {}, {1}, {2}, {3}, {1,2} -> 5 of 2^8 = 256.
        # Two-sided p = 2 * 5 / 256 = 0.0390625.
        d = [0.5, -0.1, 0.7, -0.2, 0.9, 1.1, 1.3, 1.5]
        w = stats.wilcoxon_signed_rank(d)
        self.assertEqual((w["W_plus"], w["W_minus"], w["W"]), (33.0, 3.0, 3.0))
        self.assertEqual(w["method"], "exact")
        self.assertAlmostEqual(w["p"], 10.0 / 256.0, places=14)
        self.assertAlmostEqual(w["rank_biserial"], 30.0 / 36.0, places=14)
        # Mirrored signs: the lower tail now, the same two-sided p.
        m = stats.wilcoxon_signed_rank([-x for x in d])
        self.assertEqual((m["W_plus"], m["W_minus"]), (3.0, 33.0))
        self.assertAlmostEqual(m["p"], 10.0 / 256.0, places=14)

    def test_ties_get_mid_ranks_and_an_exact_conditional_p(self):
        # d = 1, 1, -2, 3: |d| ranks 1.5, 1.5, 3, 4. W+ = 1.5 + 1.5 + 4 = 7, W- = 3.
        # The 16 sign patterns with W+ <= 3: {}, {1.5a}, {1.5b}, {1.5a, 1.5b}, {3} -> 5/16;
        # by symmetry P(W+ >= 7) = 5/16 too; two-sided p = 10/16.
        w = stats.wilcoxon_signed_rank([1.0, 1.0, -2.0, 3.0])
        self.assertEqual((w["W_plus"], w["W_minus"]), (7.0, 3.0))
        self.assertEqual(w["n_tie_groups"], 1)
        self.assertAlmostEqual(w["p"], 10.0 / 16.0, places=14)

    def test_zero_differences_wilcox_and_pratt(self):
        d = [0.0, 0.3, 0.5, -0.1, 0.7]
        # wilcox: drop the zero; ranks of 0.3 0.5 0.1 0.7 are 2 3 1 4; W- = 1, W+ = 9.
        # n = 4: W+ <= 1 for {} and {1}: 2/16; p = 4/16.
        w = stats.wilcoxon_signed_rank(d)
        self.assertEqual((w["n_zero"], w["n_used"], w["W_plus"], w["W_minus"]), (1, 4, 9.0, 1.0))
        self.assertAlmostEqual(w["p"], 0.25, places=14)
        # pratt: rank with the zero (0 -> 1, 0.1 -> 2, 0.3 -> 3, 0.5 -> 4, 0.7 -> 5), then drop
        # it: W- = 2, W+ = 3 + 4 + 5 = 12. Subsets of {2,3,4,5} with sum <= 2: {}, {2}: 2/16.
        w = stats.wilcoxon_signed_rank(d, zero_method="pratt")
        self.assertEqual((w["W_plus"], w["W_minus"]), (12.0, 2.0))
        self.assertAlmostEqual(w["p"], 0.25, places=14)
        with self.assertRaises(ValueError):
            stats.wilcoxon_signed_rank(d, zero_method="zsplit")

    def test_exact_matches_scipy_without_ties(self):
        rng = np.random.default_rng(7)
        for n in (5, 9, 14, 23):
            d = rng.normal(0.4, 1.0, n)
            mine = stats.wilcoxon_signed_rank(d)
            ref = sps.wilcoxon(d, method="exact")
            self.assertEqual(mine["W"], ref.statistic)
            self.assertAlmostEqual(mine["p"], ref.pvalue, places=12)

    def test_normal_approximation_matches_scipy_with_ties(self):
        d = np.round(np.random.default_rng(3).normal(0.3, 1.0, 40), 1)
        d = d[d != 0.0]
        mine = stats.wilcoxon_signed_rank(d, exact_max_n=10)
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            ref = sps.wilcoxon(d, method="approx", correction=True)
        self.assertEqual(mine["method"], "normal approximation")
        self.assertGreater(mine["n_tie_groups"], 0)
        self.assertAlmostEqual(mine["W"], ref.statistic, places=12)
        self.assertAlmostEqual(mine["p"], ref.pvalue, places=12)
        # ...and the exact p with ties is close to it at n = 40.
        exact = stats.wilcoxon_signed_rank(d)
        self.assertLess(abs(exact["p"] - mine["p"]), 0.01)


class BranchChoice(unittest.TestCase):
    # One outlier makes MC clearly non-normal (Shapiro-Wilk p = 1.9e-6 for this set).
    MC = [0.10, 0.11, 0.10, 0.12, 0.11, 0.10, 0.11, 0.95]
    CC = [0.08, 0.10, 0.07, 0.10, 0.10, 0.07, 0.09, 0.20]

    def test_non_normal_condition_takes_wilcoxon(self):
        r = stats.compare_paired(self.MC, self.CC)
        self.assertTrue(r["shapiro"]["mc"]["rejected"])
        self.assertLess(r["shapiro"]["mc"]["p"], 0.001)
        self.assertEqual(r["test"], "Wilcoxon signed-rank")
        self.assertIn("rejects normality (MC p = ", r["reason"])
        self.assertEqual(r["statistic_name"], "W")
        self.assertEqual(r["p"], r["wilcoxon"]["p"])
        # d = .02 .01 .03 .02 .01 .03 .02 .75: all positive -> W = 0, exact p = 2/256.
        self.assertEqual(r["statistic"], 0.0)
        self.assertAlmostEqual(r["p"], 2.0 / 256.0, places=12)
        # Float noise (0.11 - 0.10 vs 0.12 - 0.11) must not break the ties of |d|.
        self.assertEqual(r["wilcoxon"]["n_tie_groups"], 3)

    def test_basis_on_differences_can_choose_differently(self):
        # Both conditions skewed the same way, but the paired differences look normal.
        mc = [1.0, 1.1, 1.0, 1.2, 1.1, 1.0, 1.1, 9.0]
        cc = [0.9, 0.95, 0.82, 1.1, 0.93, 0.87, 1.02, 8.86]
        on_cond = stats.compare_paired(mc, cc)
        on_diff = stats.compare_paired(mc, cc, normality_on="differences")
        self.assertEqual(on_cond["test"], "Wilcoxon signed-rank")
        self.assertFalse(on_diff["shapiro"]["diff"]["rejected"])
        self.assertEqual(on_diff["test"], "paired t-test")
        self.assertIn("MC - CC p = ", on_diff["reason"])
        with self.assertRaises(ValueError):
            stats.compare_paired(mc, cc, normality_on="both")

    def test_alpha_moves_the_decision(self):
        # The hand table: t-test p = 0.013162; significant at 0.05, not at 0.01.
        self.assertTrue(stats.compare_paired(MC5, CC5, alpha=0.05)["significant"])
        self.assertFalse(stats.compare_paired(MC5, CC5, alpha=0.01)["significant"])


class EdgeCases(unittest.TestCase):
    def test_fewer_than_three_pairs(self):
        for n in (0, 1, 2):
            r = stats.compare_paired(MC5[:n], CC5[:n])
            self.assertEqual(r["status"], stats.NOT_ENOUGH_DATA)
            self.assertIn("not enough data", r["reason"])
            self.assertIsNone(r["test"])
            self.assertIsNone(r["p"])
            self.assertIsNone(r["significant"])
            self.assertEqual(r["n_pairs"], n)
        r = stats.compare_paired(MC5[:2], CC5[:2])
        self.assertAlmostEqual(r["mean_diff"], 0.125, places=12)  # (0.10 + 0.15) / 2
        self.assertIsNotNone(r["ci95"])

    def test_missing_values_drop_the_pair(self):
        mc = MC5 + [math.nan, 0.5]
        cc = CC5 + [0.2, math.nan]
        r = stats.compare_paired(mc, cc)
        self.assertEqual((r["n_pairs"], r["n_dropped_missing"]), (5, 2))
        self.assertAlmostEqual(r["statistic"], T5, places=9)
        r = stats.compare_paired([math.nan] * 4, [1.0] * 4)
        self.assertEqual(r["status"], stats.NOT_ENOUGH_DATA)

    def test_all_differences_zero(self):
        r = stats.compare_paired([0.2, 0.3, 0.4, 0.5], [0.2, 0.3, 0.4, 0.5])
        self.assertEqual(r["status"], "degenerate")
        self.assertIn("all paired differences are zero", r["reason"])
        self.assertIsNone(r["p"])
        self.assertEqual(r["mean_diff"], 0.0)

    def test_constant_nonzero_difference_falls_back_to_wilcoxon(self):
        # Every participant 0.25 better: sd(d) = 0 up to float rounding, so t is undefined.
        mc = [0.9, 0.65, 1.4, 1.1, 0.7]
        cc = [0.65, 0.4, 1.15, 0.85, 0.45]
        r = stats.compare_paired(mc, cc)
        self.assertIsNone(r["t_test"]["t"])
        self.assertEqual(r["test"], "Wilcoxon signed-rank")
        self.assertIn("sd = 0", r["reason"])
        self.assertAlmostEqual(r["p"], 2.0 / 32.0, places=12)  # all five ties positive
        self.assertIsNone(r["cohen_dz"])

    def test_constant_condition_is_not_testable_for_normality(self):
        # assist_active_fraction under MC is 0 for everyone.
        r = stats.compare_paired([0.0] * 5, [0.8, 0.7, 0.9, 0.75, 0.85])
        self.assertIsNone(r["shapiro"]["mc"]["rejected"])
        self.assertEqual(r["shapiro"]["mc"]["note"], "all values equal")
        self.assertEqual(r["test"], "Wilcoxon signed-rank")
        self.assertIn("not testable", r["reason"])
        self.assertIsNone(r["f_test"]["F"])
        self.assertIn("zero variance", r["f_test"]["note"])

    def test_length_mismatch_and_bad_labels_raise(self):
        with self.assertRaises(ValueError):
            stats.compare_paired([1.0, 2.0], [1.0])
        with self.assertRaises(ValueError):
            stats.compare_paired(MC5, CC5, labels=("a", "A"))

    def test_labels_name_the_samples(self):
        r = stats.compare_paired(MC5, CC5, labels=("first", "second"))
        self.assertAlmostEqual(r["first"]["mean"], 0.47, places=12)
        self.assertIn("first p = ", r["reason"])

    def test_f_test_needs_two_values(self):
        self.assertIsNone(stats.f_test([1.0], [1.0, 2.0])["F"])
        self.assertIsNone(stats.paired_t([1.0])["t"])
        self.assertIsNone(stats.shapiro_wilk([1.0, 2.0])["rejected"])
        self.assertEqual(stats.describe([])["n"], 0)


if __name__ == "__main__":
    unittest.main()
