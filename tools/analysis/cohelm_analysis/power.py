"""Effect sizes, their confidence intervals and power for paired designs (issue 15).

Cohen's d_z = mean(d) / sd(d) of the paired differences d. Its sampling distribution:
t = d_z sqrt(n) follows a noncentral t with n - 1 degrees of freedom and noncentrality
delta = d_z_true sqrt(n). The 95 % interval of d_z inverts that (the delta whose
distribution puts t at its 97.5 % and 2.5 % points), divided by sqrt(n).

Power of the two-sided paired t-test at level alpha with n pairs and true effect d_z:
P(|T| > t_crit) with T ~ nct(n - 1, d_z sqrt(n)). The participants needed are the
smallest n >= 2 whose power reaches the target. Pure functions, scipy only.
"""

from __future__ import annotations

import math

import numpy as np
from scipy import optimize
from scipy import stats as sps


def dz_ci(dz: float, n: int, level: float = 0.95) -> tuple[float, float] | None:
    """Confidence interval of d_z from n pairs (exact, noncentral t); None for n < 3 or non-finite d_z."""
    if n < 3 or dz is None or not math.isfinite(dz):
        return None
    df = n - 1
    t_obs = dz * math.sqrt(n)
    hi_q = 1.0 - (1.0 - level) / 2.0
    lo_q = (1.0 - level) / 2.0

    def delta_at(q: float) -> float:
        # nct.cdf(t_obs; df, delta) decreases in delta: find delta with cdf = q.
        def f(d):
            with np.errstate(all="ignore"):
                return sps.nct.cdf(t_obs, df, d) - q

        span = 10.0 + 2.0 * abs(t_obs)
        return optimize.brentq(f, t_obs - span, t_obs + span, xtol=1e-10)

    return delta_at(hi_q) / math.sqrt(n), delta_at(lo_q) / math.sqrt(n)


def paired_power(dz: float, n: int, alpha: float = 0.05) -> float:
    """Power of the two-sided paired t-test with n pairs for a true effect d_z."""
    if n < 2:
        return 0.0
    df = n - 1
    tc = sps.t.ppf(1.0 - alpha / 2.0, df)
    nc = abs(dz) * math.sqrt(n)
    with np.errstate(all="ignore"):  # far tails underflow to 0, which is the right value
        return float(sps.nct.sf(tc, df, nc) + sps.nct.cdf(-tc, df, nc))


def n_for_power(dz: float, power: float = 0.8, alpha: float = 0.05, n_max: int = 100000) -> int | None:
    """Smallest n >= 2 with paired_power >= power; None if d_z is 0/non-finite or n would exceed n_max."""
    if dz is None or not math.isfinite(dz) or dz == 0.0:
        return None
    lo, hi = 2, 2
    while paired_power(dz, hi, alpha) < power:
        lo, hi = hi, hi * 2
        if hi > n_max:
            return None
    while lo < hi:  # power grows with n: bisect on [lo, hi]
        mid = (lo + hi) // 2
        if paired_power(dz, mid, alpha) >= power:
            hi = mid
        else:
            lo = mid + 1
    return hi
