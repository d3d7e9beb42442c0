"""Paired MC-vs-CC statistics, following the procedure of the paper's section IV.

For each metric the paper ran, on the paired samples of the two conditions:
Shapiro-Wilk on each condition, an F-test for equal variances, then the paired t-test
when normality was not rejected (alpha = 0.05) and the Wilcoxon signed-rank test when it
was. ``compare_paired`` does the same and adds what the paper leaves out: descriptives,
the mean difference MC - CC with its 95 % confidence interval and Cohen's d_z, and an
explicit status when the data do not allow a test.

Normality basis: by default the decision uses Shapiro-Wilk on *each condition*, as the
paper did. The paired t-test strictly assumes normal *differences*, so
``normality_on="differences"`` is offered too; Shapiro-Wilk on the differences is always
computed and reported, whichever basis decides.

The F-test is reported because the paper reports it. It does not choose the test: the
paired t-test works on the differences and makes no equal-variance assumption.

All functions are pure: arrays in, plain dicts of Python floats/ints/str/None out (ready
for JSON). Not thread-hostile: no shared state.
"""

from __future__ import annotations

import math
from typing import Iterable, Sequence

import numpy as np
from scipy import stats as sps

#: Significance level of every decision (paper: 0.05).
ALPHA_DEFAULT = 0.05
#: Shapiro-Wilk needs at least 3 values; with fewer pairs no test is run.
MIN_PAIRS = 3
#: Exact Wilcoxon distribution up to this many non-zero differences, normal approximation
#: beyond. The exact one is cheap (O(n^3)) and correct with ties, so the bound is generous.
WILCOXON_EXACT_MAX_N = 100
#: Differences and |differences| closer than this fraction of the data's magnitude are
#: treated as equal: CSV values like 0.7 - 0.5 and 0.5 - 0.3 differ in the last bit and
#: would otherwise break a real tie or hide a real zero difference.
REL_TOL = 1e-9

NOT_ENOUGH_DATA = "not enough data"


def _finite_array(values: Iterable[float]) -> np.ndarray:
    return np.asarray([float(v) for v in values], dtype=float)


def _f(x) -> float | None:
    """Plain float for JSON; None for NaN/inf/None."""
    if x is None:
        return None
    x = float(x)
    return x if math.isfinite(x) else None


def describe(values: Sequence[float]) -> dict:
    """n, mean, SD (n - 1), median, min, max of the finite values; None where undefined."""
    x = _finite_array(values)
    x = x[np.isfinite(x)]
    n = int(x.size)
    if n == 0:
        return {"n": 0, "mean": None, "sd": None, "median": None, "min": None, "max": None}
    return {
        "n": n,
        "mean": _f(np.mean(x)),
        "sd": _f(np.std(x, ddof=1)) if n >= 2 else None,
        "median": _f(np.median(x)),
        "min": _f(np.min(x)),
        "max": _f(np.max(x)),
    }


def shapiro_wilk(values: Sequence[float], alpha: float = ALPHA_DEFAULT) -> dict:
    """Shapiro-Wilk normality test. ``rejected`` is None when the test cannot run
    (n < 3, or all values equal, where W is undefined)."""
    x = _finite_array(values)
    n = int(x.size)
    out = {"n": n, "W": None, "p": None, "rejected": None, "note": ""}
    if n < MIN_PAIRS:
        out["note"] = f"n = {n} < {MIN_PAIRS}"
        return out
    scale = float(np.max(np.abs(x)))
    if float(np.ptp(x)) <= REL_TOL * scale or scale == 0.0:
        out["note"] = "all values equal"
        return out
    w, p = sps.shapiro(x)
    out.update(W=_f(w), p=_f(p), rejected=bool(p < alpha))
    return out


def f_test(a: Sequence[float], b: Sequence[float]) -> dict:
    """Two-sided F-test of equal variances: F = s_a^2 / s_b^2 with (n_a - 1, n_b - 1)
    degrees of freedom, p = 2 min(P(F' <= F), P(F' >= F)), capped at 1."""
    xa, xb = _finite_array(a), _finite_array(b)
    na, nb = int(xa.size), int(xb.size)
    out = {"F": None, "df1": na - 1, "df2": nb - 1, "p": None, "note": ""}
    if na < 2 or nb < 2:
        out["note"] = "need at least 2 values per condition"
        return out
    va, vb = float(np.var(xa, ddof=1)), float(np.var(xb, ddof=1))
    if va == 0.0 or vb == 0.0:
        # 0 or inf is not a variance ratio anyone can test: one sample did not vary at all.
        out["note"] = "a sample has zero variance: F undefined"
        return out
    f = va / vb
    p = 2.0 * min(sps.f.cdf(f, na - 1, nb - 1), sps.f.sf(f, na - 1, nb - 1))
    out.update(F=_f(f), p=_f(min(1.0, p)))
    return out


def paired_t(d: Sequence[float], sd_tol: float = 0.0) -> dict:
    """Paired t-test on differences d: t = mean(d) / (sd(d) / sqrt(n)), n - 1 dof,
    two-sided p. t is undefined (None, with a note) when sd(d) <= sd_tol: equal
    differences that differ only by float rounding would otherwise give a huge t."""
    x = _finite_array(d)
    n = int(x.size)
    out = {"t": None, "df": n - 1, "p": None, "note": ""}
    if n < 2:
        out["note"] = "need at least 2 pairs"
        return out
    sd = float(np.std(x, ddof=1))
    if sd <= sd_tol:
        out["note"] = "all paired differences equal (sd = 0): t undefined"
        return out
    t = float(np.mean(x)) / (sd / math.sqrt(n))
    out.update(t=_f(t), p=_f(2.0 * sps.t.sf(abs(t), n - 1)))
    return out


def _signed_rank_null(ranks2: np.ndarray) -> np.ndarray:
    """Null distribution of 2 W+ (W+ = sum of the ranks carrying a + sign, each sign + or -
    with probability 1/2 independently). Ranks are passed doubled so that mid-ranks of ties
    (k + 0.5) become integers; the result is exact and conditional on the tie pattern."""
    total = int(ranks2.sum())
    prob = np.zeros(total + 1)
    prob[0] = 1.0
    for r in ranks2:
        r = int(r)
        shifted = np.zeros_like(prob)
        shifted[r:] = prob[: total + 1 - r]
        # Averaging keeps the vector a probability distribution: no 2^n overflow.
        prob = 0.5 * (prob + shifted)
    return prob


def wilcoxon_signed_rank(
    d: Sequence[float],
    zero_method: str = "wilcox",
    exact_max_n: int = WILCOXON_EXACT_MAX_N,
    tol: float | None = None,
) -> dict:
    """Two-sided Wilcoxon signed-rank test on paired differences d.

    zero_method "wilcox" drops zero differences before ranking (the classic test);
    "pratt" ranks them with the rest and then drops their ranks. Tied |d| get mid-ranks.
    Up to ``exact_max_n`` non-zero differences the p-value is exact (the permutation
    distribution of the actual, possibly tied, ranks); beyond, a normal approximation
    with the tie-aware variance sum(r^2)/4 and a continuity correction of 1/2.
    ``tol``: |d| <= tol counts as zero and |d| within tol count as tied (default:
    REL_TOL times max |d|).

    Returns W+ and W- (sums of positive and negative ranks), W = min(W+, W-), p, the
    matched-pairs rank-biserial correlation (W+ - W-) / (W+ + W-), and counts.
    """
    if zero_method not in ("wilcox", "pratt"):
        raise ValueError(f"zero_method must be 'wilcox' or 'pratt', got {zero_method!r}")
    x = _finite_array(d)
    n_total = int(x.size)
    scale = float(np.max(np.abs(x))) if n_total else 0.0
    if tol is None:
        tol = REL_TOL * scale
    absx = np.abs(x)
    is_zero = absx <= tol
    out = {
        "W_plus": None, "W_minus": None, "W": None, "p": None, "method": None,
        "n": n_total, "n_zero": int(is_zero.sum()), "n_used": 0, "n_tie_groups": 0,
        "rank_biserial": None, "note": "",
    }
    if n_total == 0 or bool(is_zero.all()):
        out["note"] = "all paired differences are zero" if n_total else "no data"
        return out
    # Snap |d| to a grid of width tol so float noise cannot split a tie.
    key = np.round(absx / tol) if tol > 0 else absx
    if zero_method == "wilcox":
        keep = ~is_zero
        ranks = sps.rankdata(key[keep])
        signs = np.sign(x[keep])
    else:
        all_ranks = sps.rankdata(np.where(is_zero, 0.0, key))
        keep = ~is_zero
        ranks = all_ranks[keep]
        signs = np.sign(x[keep])
    n = int(ranks.size)
    _, counts = np.unique(key[keep], return_counts=True)
    out["n_used"] = n
    out["n_tie_groups"] = int(np.sum(counts > 1))
    w_plus = float(ranks[signs > 0].sum())
    w_minus = float(ranks[signs < 0].sum())
    out.update(W_plus=w_plus, W_minus=w_minus, W=min(w_plus, w_minus),
               rank_biserial=_f((w_plus - w_minus) / (w_plus + w_minus)))
    if n <= exact_max_n:
        ranks2 = np.rint(2.0 * ranks).astype(np.int64)
        prob = _signed_rank_null(ranks2)
        w2 = int(round(2.0 * w_plus))
        p_low = float(prob[: w2 + 1].sum())
        p_high = float(prob[w2:].sum())
        out["p"] = _f(min(1.0, 2.0 * min(p_low, p_high)))
        out["method"] = "exact"
    else:
        mean = float(ranks.sum()) / 2.0
        var = float(np.sum(ranks ** 2)) / 4.0
        dev = abs(w_plus - mean) - 0.5
        z = max(dev, 0.0) / math.sqrt(var)
        out["p"] = _f(min(1.0, 2.0 * sps.norm.sf(z)))
        out["method"] = "normal approximation"
        out["z"] = _f(math.copysign(z, w_plus - mean))
    return out


def _fmt_p(p: float | None) -> str:
    return "n/a" if p is None else f"{p:.3g}"


def compare_paired(
    mc: Sequence[float],
    cc: Sequence[float],
    alpha: float = ALPHA_DEFAULT,
    normality_on: str = "conditions",
    labels: tuple[str, str] = ("MC", "CC"),
) -> dict:
    """Compare paired samples mc[i], cc[i] (one participant each) as the paper did.

    Pairs with a missing (non-finite) value in either condition are dropped and counted.
    Differences are MC - CC: positive means MC is larger. ``labels`` name the two samples
    in the reason text and (lower-cased) as the keys of their descriptives and
    Shapiro-Wilk results, e.g. ("first", "second") for an order check.

    ``result["test"]`` is "paired t-test", "Wilcoxon signed-rank" or None, ``reason`` says
    why in words, ``status`` is "ok", "not enough data" (fewer than 3 pairs) or
    "degenerate" (no test statistic exists, e.g. all differences zero).
    """
    if normality_on not in ("conditions", "differences"):
        raise ValueError(f"normality_on must be 'conditions' or 'differences', got {normality_on!r}")
    ka, kb = labels[0].lower(), labels[1].lower()
    if ka == kb or "diff" in (ka, kb):
        raise ValueError(f"labels must be two different names other than 'diff', got {labels!r}")
    a, b = _finite_array(mc), _finite_array(cc)
    if a.size != b.size:
        raise ValueError(f"paired samples differ in length: {a.size} vs {b.size}")
    ok = np.isfinite(a) & np.isfinite(b)
    a, b = a[ok], b[ok]
    n = int(a.size)
    scale = float(max(np.max(np.abs(a)), np.max(np.abs(b)))) if n else 0.0
    d = a - b
    # A difference below the data's float resolution is a zero, not a tiny effect.
    d[np.abs(d) <= REL_TOL * scale] = 0.0

    res: dict = {
        "n_pairs": n,
        "n_dropped_missing": int((~ok).sum()),
        "alpha": alpha,
        "normality_on": normality_on,
        ka: describe(a),
        kb: describe(b),
        "diff": describe(d),
        "mean_diff": _f(np.mean(d)) if n else None,
        "ci95": None,
        "cohen_dz": None,
        "labels": list(labels),
        "shapiro": {ka: shapiro_wilk(a, alpha), kb: shapiro_wilk(b, alpha),
                    "diff": shapiro_wilk(d, alpha)},
        "f_test": f_test(a, b),
        "t_test": None,
        "wilcoxon": None,
        "test": None,
        "statistic": None,
        "statistic_name": None,
        "p": None,
        "significant": None,
        "status": "ok",
        "reason": "",
    }
    if n >= 2:
        sd = float(np.std(d, ddof=1))
        half = float(sps.t.ppf(0.975, n - 1)) * sd / math.sqrt(n)
        res["ci95"] = [_f(np.mean(d) - half), _f(np.mean(d) + half)]
        if sd > REL_TOL * scale:
            res["cohen_dz"] = _f(np.mean(d) / sd)
    if n < MIN_PAIRS:
        res["status"] = NOT_ENOUGH_DATA
        res["reason"] = f"{NOT_ENOUGH_DATA}: {n} complete pair(s), need at least {MIN_PAIRS}"
        return res
    res["t_test"] = paired_t(d, sd_tol=REL_TOL * scale)
    res["wilcoxon"] = wilcoxon_signed_rank(d, tol=REL_TOL * scale)

    if bool(np.all(d == 0.0)):
        res["status"] = "degenerate"
        res["reason"] = "all paired differences are zero: no difference to test"
        return res

    sw = res["shapiro"]
    basis = [(labels[0], sw[ka]), (labels[1], sw[kb])] if normality_on == "conditions" else [
        (f"{labels[0]} - {labels[1]}", sw["diff"])]
    untestable = [f"{name} ({r['note']})" for name, r in basis if r["rejected"] is None]
    rejected = [name for name, r in basis if r["rejected"]]
    use_t = False
    if untestable:
        res["reason"] = (f"normality of {'; '.join(untestable)} not testable "
                         "-> Wilcoxon signed-rank")
    elif rejected:
        ps = ", ".join(f"{name} p = {_fmt_p(r['p'])}" for name, r in basis if r["rejected"])
        res["reason"] = f"Shapiro-Wilk rejects normality ({ps} < {alpha:g}) -> Wilcoxon signed-rank"
    elif res["t_test"]["t"] is None:
        res["reason"] = (f"normality not rejected but {res['t_test']['note']} "
                         "-> Wilcoxon signed-rank")
    else:
        use_t = True
        ps = ", ".join(f"{name} p = {_fmt_p(r['p'])}" for name, r in basis)
        res["reason"] = f"Shapiro-Wilk does not reject normality ({ps} >= {alpha:g}) -> paired t-test"

    if use_t:
        res.update(test="paired t-test", statistic=res["t_test"]["t"], statistic_name="t",
                   p=res["t_test"]["p"])
    else:
        w = res["wilcoxon"]
        res.update(test="Wilcoxon signed-rank", statistic=w["W"], statistic_name="W",
                   p=w["p"])
        if w["n_zero"]:
            res["reason"] += f" ({w['n_zero']} zero difference(s) dropped)"
    res["significant"] = None if res["p"] is None else bool(res["p"] < alpha)
    return res
