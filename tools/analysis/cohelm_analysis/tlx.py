"""NASA-TLX weighted workload (Hart & Staveland 1988), as used in the paper's section III-F.

Six subscales are rated 0..100 (higher = more workload; for "performance" 0 = perfect,
100 = failure, so that it points the same way). The 15 pairwise comparisons ask which of
two subscales contributed more to the workload; each subscale's weight is the number of
times it was chosen (0..5, the weights sum to 15). WWL = sum(w_i * r_i) / 15, in 0..100.

Pure functions; invalid input raises ``TlxError`` with a message that names the field.
"""

from __future__ import annotations

import itertools
import math
from typing import Mapping, Sequence

#: Subscale keys, in the order of the NASA-TLX sheet; trials.csv columns are "tlx_<key>".
SUBSCALES: tuple[str, ...] = ("mental", "physical", "temporal", "performance", "effort", "frustration")

#: Wording shown to the participant: (title, question, anchor at 0, anchor at 100).
SUBSCALE_TEXT: dict[str, tuple[str, str, str, str]] = {
    "mental": ("Mental Demand", "How mentally demanding was the task?", "very low", "very high"),
    "physical": ("Physical Demand", "How physically demanding was the task?", "very low", "very high"),
    "temporal": ("Temporal Demand", "How hurried or rushed was the pace of the task?", "very low",
                 "very high"),
    "performance": ("Performance", "How successful were you in accomplishing what you were asked to do?",
                    "perfect", "failure"),
    "effort": ("Effort", "How hard did you have to work to accomplish your level of performance?",
               "very low", "very high"),
    "frustration": ("Frustration", "How insecure, discouraged, irritated, stressed and annoyed were you?",
                    "very low", "very high"),
}

#: The 15 unordered pairs, in a fixed canonical order (sheet order of SUBSCALES).
PAIRS: tuple[tuple[str, str], ...] = tuple(itertools.combinations(SUBSCALES, 2))

RATING_MIN, RATING_MAX = 0.0, 100.0
N_PAIRS = len(PAIRS)  # 15


class TlxError(ValueError):
    """Invalid TLX input; the message names the offending field."""


def pair_key(a: str, b: str) -> tuple[str, str]:
    """Canonical (sheet-order) key of the pair {a, b}."""
    if a not in SUBSCALES or b not in SUBSCALES:
        raise TlxError(f"unknown subscale in pair ({a!r}, {b!r}); known: {', '.join(SUBSCALES)}")
    if a == b:
        raise TlxError(f"a pair needs two different subscales, got ({a!r}, {b!r})")
    return (a, b) if SUBSCALES.index(a) < SUBSCALES.index(b) else (b, a)


def validate_ratings(ratings: Mapping[str, float]) -> dict[str, float]:
    """Check that all six subscales are present, finite and in 0..100; return floats."""
    unknown = sorted(set(ratings) - set(SUBSCALES))
    if unknown:
        raise TlxError(f"unknown subscale(s) in ratings: {', '.join(unknown)}")
    out: dict[str, float] = {}
    for key in SUBSCALES:
        if key not in ratings:
            raise TlxError(f"rating for '{key}' is missing")
        try:
            v = float(ratings[key])
        except (TypeError, ValueError):
            raise TlxError(f"rating for '{key}' is not a number: {ratings[key]!r}") from None
        if not math.isfinite(v) or not RATING_MIN <= v <= RATING_MAX:
            raise TlxError(f"rating for '{key}' must be in {RATING_MIN:g}..{RATING_MAX:g}, got {v:g}")
        out[key] = v
    return out


def weights_from_choices(choices: Mapping[tuple[str, str], str] | Sequence[tuple[str, str, str]]
                         ) -> dict[str, int]:
    """Tally the 15 pairwise choices into weights (0..5 each, sum 15).

    ``choices`` maps a pair (either order) to the chosen subscale, or is a sequence of
    (a, b, chosen) triples. Every one of the 15 pairs must appear exactly once.
    """
    items = choices.items() if isinstance(choices, Mapping) else [((a, b), c) for a, b, c in choices]
    seen: dict[tuple[str, str], str] = {}
    for pair, chosen in items:
        if len(pair) != 2:
            raise TlxError(f"a pair has two subscales, got {pair!r}")
        key = pair_key(pair[0], pair[1])
        if key in seen:
            raise TlxError(f"pair {key[0]} / {key[1]} answered twice")
        if chosen not in key:
            raise TlxError(f"choice {chosen!r} for pair {key[0]} / {key[1]} is neither of the two")
        seen[key] = chosen
    missing = [f"{a} / {b}" for a, b in PAIRS if (a, b) not in seen]
    if missing:
        raise TlxError(f"{len(missing)} of {N_PAIRS} pairs unanswered: {', '.join(missing)}")
    weights = {k: 0 for k in SUBSCALES}
    for chosen in seen.values():
        weights[chosen] += 1
    return weights


def validate_weights(weights: Mapping[str, int]) -> dict[str, int]:
    """Weights must be integers 0..5 for all six subscales, summing to 15."""
    out: dict[str, int] = {}
    for key in SUBSCALES:
        if key not in weights:
            raise TlxError(f"weight for '{key}' is missing")
        w = weights[key]
        if isinstance(w, bool) or not float(w).is_integer() or not 0 <= w <= len(SUBSCALES) - 1:
            raise TlxError(f"weight for '{key}' must be an integer 0..{len(SUBSCALES) - 1}, got {w!r}")
        out[key] = int(w)
    total = sum(out.values())
    if total != N_PAIRS:
        raise TlxError(f"weights must sum to {N_PAIRS}, got {total}")
    return out


def weighted_workload(ratings: Mapping[str, float], weights: Mapping[str, int]) -> float:
    """WWL = sum(w_i * r_i) / 15, in 0..100."""
    r = validate_ratings(ratings)
    w = validate_weights(weights)
    return sum(w[k] * r[k] for k in SUBSCALES) / N_PAIRS


def raw_tlx(ratings: Mapping[str, float]) -> float:
    """Unweighted ("raw") TLX: the mean of the six ratings, reported beside WWL."""
    r = validate_ratings(ratings)
    return sum(r.values()) / len(SUBSCALES)
