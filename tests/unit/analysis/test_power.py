"""cohelm_analysis.power: d_z intervals and power of the paired t-test (issue 15), against
published values (Cohen 1988 / G*Power: d = 0.5 needs 34 pairs and d = 0.8 needs 15 for
80 % power at alpha 0.05, two-sided) and against simulation."""
import math
import unittest

import numpy as np

from cohelm_analysis import power as pw


class Power(unittest.TestCase):
    def test_known_sample_sizes(self):
        self.assertEqual(pw.n_for_power(0.5), 34)
        self.assertEqual(pw.n_for_power(0.8), 15)
        self.assertEqual(pw.n_for_power(-0.5), 34)  # the sign does not matter
        self.assertIsNone(pw.n_for_power(0.0))
        self.assertIsNone(pw.n_for_power(float("nan")))
        self.assertGreaterEqual(pw.paired_power(0.5, 34), 0.8)
        self.assertLess(pw.paired_power(0.5, 33), 0.8)

    def test_power_matches_simulation(self):
        rng = np.random.default_rng(5)
        n, dz, hits, reps = 12, 0.7, 0, 2000
        from scipy import stats
        for _ in range(reps):
            d = rng.normal(dz, 1.0, n)
            hits += stats.ttest_1samp(d, 0.0).pvalue < 0.05
        self.assertAlmostEqual(hits / reps, pw.paired_power(dz, n), delta=0.035)

    def test_dz_interval_covers_and_is_ordered(self):
        lo, hi = pw.dz_ci(0.5, 16)
        self.assertLess(lo, 0.5)
        self.assertGreater(hi, 0.5)
        # The large-sample approximation SE = sqrt(1/n + dz^2/(2n)) is close at n = 200.
        lo2, hi2 = pw.dz_ci(0.5, 200)
        se = math.sqrt(1 / 200 + 0.25 / 400)
        self.assertAlmostEqual(hi2 - lo2, 2 * 1.96 * se, delta=0.01)
        self.assertIsNone(pw.dz_ci(0.5, 2))
        # Coverage by simulation: about 95 % of intervals hold the true d_z.
        rng = np.random.default_rng(7)
        cover, reps = 0, 200
        for _ in range(reps):
            d = rng.normal(1.0, 1.0, 16)
            lo, hi = pw.dz_ci(float(np.mean(d) / np.std(d, ddof=1)), 16)
            cover += lo <= 1.0 <= hi
        self.assertAlmostEqual(cover / reps, 0.95, delta=0.05)


if __name__ == "__main__":
    unittest.main()
