"""Which numbers are compared, which way is better, and how trials pair up.

A participant contributes a pair when there is one MC and one CC trial for them and (by
default) both were completed: an aborted trial's time and RMSE cover a different stretch
of path, so pairing it with a full trial would compare unlike things.
Pure functions over the trial dicts of ``io.read_trials``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .tlx import SUBSCALES


@dataclass(frozen=True)
class Metric:
    key: str  # trials.csv column, or a derived name (recognition_rate)
    label: str  # words for tables and findings
    unit: str  # "" for dimensionless
    better: str | None  # "lower", "higher", or None (no better direction)
    primary: bool  # named in the Findings paragraph
    optional: bool = False  # only there when trials.csv has the column(s)
    higher_means: str = ""  # for better=None: what a higher value says, in words


METRICS: tuple[Metric, ...] = (
    Metric("rmse_e2_m", "RMSE of lateral error e2", "m", "lower", True),
    Metric("rmse_e3_rad", "RMSE of angular error e3", "rad", "lower", True),
    Metric("rmse_e2_vision_m", "RMSE of e2 seen by vision", "m", "lower", False),
    Metric("rmse_e3_vision_rad", "RMSE of e3 seen by vision", "rad", "lower", False),
    Metric("max_abs_e2_m", "max |e2|", "m", "lower", False),
    Metric("time_s", "time to goal", "s", "lower", True),
    Metric("path_lost_episodes", "path-lost episodes", "", "lower", False),
    Metric("recognition_rate", "targets correct / targets total", "", "higher", True),
    Metric("assist_active_fraction", "assist-active fraction", "", None, False,
           higher_means="assistance active for more of the trial"),
    Metric("tlx_wwl", "NASA-TLX weighted workload (WWL)", "", "lower", True, optional=True),
    *(Metric(f"tlx_{k}", f"TLX {k}", "", "lower", False, optional=True) for k in SUBSCALES),
    Metric("vas_attention", "attention VAS (0 path, 100 objects)", "", None, True, optional=True,
           higher_means="more attention to the objects recognition task"),
)
METRIC_BY_KEY = {m.key: m for m in METRICS}


def metric_value(trial: dict, key: str) -> float:
    """The metric's value for one trial; NaN when missing or undefined."""
    if key == "recognition_rate":
        total = trial.get("targets_total", math.nan)
        correct = trial.get("targets_correct", math.nan)
        return correct / total if total and total > 0 and not math.isnan(correct) else math.nan
    return float(trial.get(key, math.nan))


def available_metrics(trials: list[dict]) -> list[Metric]:
    """The metrics this run can have: optional ones only if their column exists."""
    if not trials:
        return []
    return [m for m in METRICS if not m.optional or m.key in trials[0]]


def pair_trials(trials: list[dict], include_incomplete: bool = False
                ) -> tuple[list[int], dict[int, dict[str, dict]], list[str]]:
    """Participants with one MC and one CC trial (both completed unless
    ``include_incomplete``), sorted; the trials by participant and mode; and one line per
    participant left out, saying why."""
    by_p: dict[int, dict[str, dict]] = {}
    for t in trials:
        by_p.setdefault(t["participant"], {})[t["mode"]] = t
    paired, excluded = [], []
    for p in sorted(by_p):
        modes = by_p[p]
        lacking = [m for m in ("MC", "CC") if m not in modes]
        if lacking:
            excluded.append(f"participant {p}: no {' or '.join(lacking)} trial")
            continue
        aborted = [m for m in ("MC", "CC") if not modes[m]["completed"]]
        if aborted and not include_incomplete:
            excluded.append(f"participant {p}: {' and '.join(aborted)} trial not completed")
            continue
        paired.append(p)
    return paired, by_p, excluded


def paired_values(participants: list[int], by_p: dict[int, dict[str, dict]], key: str
                  ) -> tuple[np.ndarray, np.ndarray]:
    """MC and CC values of ``key`` for the paired participants, in the same order."""
    mc = np.array([metric_value(by_p[p]["MC"], key) for p in participants], dtype=float)
    cc = np.array([metric_value(by_p[p]["CC"], key) for p in participants], dtype=float)
    return mc, cc


def order_values(participants: list[int], by_p: dict[int, dict[str, dict]], key: str
                 ) -> tuple[np.ndarray, np.ndarray]:
    """First-trial and second-trial values of ``key`` (whatever the mode): a learning or
    fatigue effect across the crossover shows here."""
    first, second = [], []
    for p in participants:
        trials = {t["order"]: t for t in by_p[p].values()}
        first.append(metric_value(trials[1], key))
        second.append(metric_value(trials[2], key))
    return np.array(first, dtype=float), np.array(second, dtype=float)


def timeseries_rmse(ts: dict[str, np.ndarray], column: str) -> float:
    """RMSE over the samples of a column (samples are taken at a fixed rate), NaN ignored."""
    x = ts[column]
    x = x[np.isfinite(x)]
    return float(np.sqrt(np.mean(x * x))) if x.size else math.nan
