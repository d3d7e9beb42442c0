"""Readers for a trial run folder, with validation.

RUN/
  trials.csv                     one row per trial (required)
  scenario.json                  the map (required)
  timeseries/p<participant>_<mode>.csv   one per trial (a missing file is a warning)
  meta.json                      free-form (optional)

Every reader raises ``InputError`` with the file, line and column of the first problem,
so that the CLI can exit non-zero with one clear message. Empty cells and "nan" mean
"missing" (NaN) where a column allows it; "inf" and out-of-range values are errors,
because a garbled number must not turn into a statistic.
"""

from __future__ import annotations

import csv
import json
import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from .tlx import SUBSCALES

MODES = ("MC", "CC")

ID_COLUMNS = ("participant", "order", "mode", "seed", "completed")
#: Metric columns of trials.csv and their allowed range (lo, hi); NaN (empty) is allowed.
METRIC_COLUMNS: dict[str, tuple[float, float]] = {
    "time_s": (0.0, math.inf),
    "rmse_e2_m": (0.0, math.inf),
    "rmse_e3_rad": (0.0, math.inf),
    "rmse_e2_vision_m": (0.0, math.inf),
    "rmse_e3_vision_rad": (0.0, math.inf),
    "max_abs_e2_m": (0.0, math.inf),
    "assist_active_fraction": (0.0, 1.0),
    "path_lost_episodes": (0.0, math.inf),
    "targets_total": (0.0, math.inf),
    "targets_recognised": (0.0, math.inf),
    "targets_correct": (0.0, math.inf),
}
COUNT_COLUMNS = ("path_lost_episodes", "targets_total", "targets_recognised", "targets_correct")
#: Present only for live trials with people; 0..100 each.
OPTIONAL_COLUMNS: tuple[str, ...] = ("tlx_wwl",) + tuple(f"tlx_{k}" for k in SUBSCALES) + ("vas_attention",)

TIMESERIES_COLUMNS = ("t_s", "x_m", "y_m", "theta_rad", "s_m", "e2_m", "e3_rad", "in_gap", "vis_valid",
                      "vis_e2_m", "vis_e3_rad", "assist_active", "speed_m_s", "phi_y_rad", "phi_d_rad",
                      "omega_rad_s")
#: Columns that must have a value in every row; the others may be empty (NaN).
TIMESERIES_REQUIRED = ("t_s", "x_m", "y_m", "e2_m", "e3_rad")
TIMESERIES_FLAGS = ("in_gap", "vis_valid", "assist_active")


class InputError(Exception):
    """A missing or garbled input file; the message says which file, line and column."""


def _parse_float(text: str, where: str, allow_missing: bool) -> float:
    t = text.strip()
    if t == "" or t.lower() == "nan":
        if allow_missing:
            return math.nan
        raise InputError(f"{where}: value is missing")
    try:
        v = float(t)
    except ValueError:
        raise InputError(f"{where}: '{text}' is not a number") from None
    if not math.isfinite(v):
        raise InputError(f"{where}: '{text}' is not finite")
    return v


def _parse_int(text: str, where: str, allowed: tuple[int, ...] | None = None) -> int:
    t = text.strip()
    try:
        v = int(t)
    except ValueError:
        raise InputError(f"{where}: '{text}' is not an integer") from None
    if allowed is not None and v not in allowed:
        raise InputError(f"{where}: {v} is not one of {', '.join(map(str, allowed))}")
    return v


def _read_csv(path: Path) -> tuple[list[str], list[tuple[int, list[str]]]]:
    """Header and (line number, cells) of the non-blank rows; checks the field counts."""
    if not path.is_file():
        raise InputError(f"{path}: file not found")
    try:
        with path.open(newline="", encoding="utf-8") as fh:
            reader = csv.reader(fh)
            rows = [(reader.line_num, r) for r in reader]
    except (UnicodeDecodeError, csv.Error) as e:
        raise InputError(f"{path}: cannot be read as CSV ({e})") from None
    rows = [(ln, r) for ln, r in rows if any(c.strip() for c in r)]
    if not rows:
        raise InputError(f"{path}: empty file (no header)")
    (_, header), body = rows[0], rows[1:]
    header = [h.strip() for h in header]
    dup = sorted({h for h in header if header.count(h) > 1})
    if dup:
        raise InputError(f"{path}: duplicate column(s) {', '.join(dup)}")
    for ln, r in body:
        if len(r) != len(header):
            raise InputError(f"{path}:{ln}: {len(r)} fields, the header has {len(header)}")
    return header, body


def read_trials(path: Path) -> list[dict]:
    """Parse and validate trials.csv. Each trial is a dict: ids as int/str/bool, metrics as
    float (NaN = missing); optional columns only if the header has them."""
    path = Path(path)
    header, body = _read_csv(path)
    missing = [c for c in ID_COLUMNS + tuple(METRIC_COLUMNS) if c not in header]
    if missing:
        raise InputError(f"{path}: missing column(s) {', '.join(missing)}")
    optional = [c for c in OPTIONAL_COLUMNS if c in header]
    if not body:
        raise InputError(f"{path}: no trials (header only)")
    trials: list[dict] = []
    seen: dict[tuple[int, str], int] = {}
    orders: dict[tuple[int, int], int] = {}
    for ln, cells in body:
        row = dict(zip(header, cells))

        def where(col: str) -> str:
            return f"{path}:{ln}: column {col}"

        t: dict = {"line": ln}
        t["participant"] = _parse_int(row["participant"], where("participant"))
        t["order"] = _parse_int(row["order"], where("order"), (1, 2))
        mode = row["mode"].strip()
        if mode not in MODES:
            raise InputError(f"{where('mode')}: '{row['mode']}' is not MC or CC")
        t["mode"] = mode
        t["seed"] = _parse_int(row["seed"], where("seed"))
        t["completed"] = bool(_parse_int(row["completed"], where("completed"), (0, 1)))
        for col, (lo, hi) in METRIC_COLUMNS.items():
            v = _parse_float(row[col], where(col), allow_missing=True)
            if not math.isnan(v):
                if not lo <= v <= hi:
                    raise InputError(f"{where(col)}: {v:g} outside {lo:g}..{hi:g}")
                if col in COUNT_COLUMNS and not v.is_integer():
                    raise InputError(f"{where(col)}: {v:g} is not a whole count")
            t[col] = v
        for col in optional:
            v = _parse_float(row[col], where(col), allow_missing=True)
            if not math.isnan(v) and not 0.0 <= v <= 100.0:
                raise InputError(f"{where(col)}: {v:g} outside 0..100")
            t[col] = v
        for col in ("targets_recognised", "targets_correct"):
            if t[col] > t["targets_total"]:  # NaN compares False: fine
                raise InputError(f"{where(col)}: {t[col]:g} > targets_total {t['targets_total']:g}")
        key = (t["participant"], t["mode"])
        if key in seen:
            raise InputError(f"{path}:{ln}: participant {key[0]} has a second {key[1]} trial "
                             f"(first on line {seen[key]})")
        okey = (t["participant"], t["order"])
        if okey in orders:
            raise InputError(f"{path}:{ln}: participant {okey[0]} has two trials with order {okey[1]} "
                             f"(first on line {orders[okey]})")
        seen[key] = ln
        orders[okey] = ln
        trials.append(t)
    return trials


def read_timeseries(path: Path) -> dict[str, np.ndarray]:
    """Parse one timeseries CSV into column arrays (float; flags as 0.0/1.0)."""
    path = Path(path)
    header, body = _read_csv(path)
    missing = [c for c in TIMESERIES_COLUMNS if c not in header]
    if missing:
        raise InputError(f"{path}: missing column(s) {', '.join(missing)}")
    if not body:
        raise InputError(f"{path}: no samples (header only)")
    idx = {c: header.index(c) for c in TIMESERIES_COLUMNS}
    data = {c: np.empty(len(body)) for c in TIMESERIES_COLUMNS}
    for i, (ln, cells) in enumerate(body):
        for c in TIMESERIES_COLUMNS:
            where = f"{path}:{ln}: column {c}"
            if c in TIMESERIES_FLAGS:
                data[c][i] = _parse_int(cells[idx[c]], where, (0, 1))
            else:
                data[c][i] = _parse_float(cells[idx[c]], where, allow_missing=c not in TIMESERIES_REQUIRED)
    dt = np.diff(data["t_s"])
    if np.any(dt < 0):
        k = int(np.argmax(dt < 0)) + 1
        raise InputError(f"{path}:{body[k][0]}: t_s goes backwards ({data['t_s'][k - 1]:g} -> "
                         f"{data['t_s'][k]:g})")
    return data


def _need(obj: dict, key: str, where: str):
    if not isinstance(obj, dict) or key not in obj:
        raise InputError(f"{where}: missing key '{key}'")
    return obj[key]


def _num(v, where: str, positive: bool = False) -> float:
    if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
        raise InputError(f"{where}: expected a finite number, got {v!r}")
    if positive and v <= 0:
        raise InputError(f"{where}: must be > 0, got {v!r}")
    return float(v)


def _points(v, where: str, min_len: int) -> np.ndarray:
    if not isinstance(v, list) or len(v) < min_len:
        raise InputError(f"{where}: expected a list of at least {min_len} [x, y] points")
    pts = []
    for i, p in enumerate(v):
        if not isinstance(p, list) or len(p) != 2:
            raise InputError(f"{where}[{i}]: expected [x, y], got {p!r}")
        pts.append([_num(p[0], f"{where}[{i}][0]"), _num(p[1], f"{where}[{i}][1]")])
    return np.asarray(pts, dtype=float)


def read_scenario(path: Path) -> dict:
    """Parse and validate scenario.json; point lists become (N, 2) arrays."""
    path = Path(path)
    raw = _read_json(path)
    w = str(path)
    sc = {
        "name": str(_need(raw, "name", w)),
        "pool_x_m": _num(_need(raw, "pool_x_m", w), f"{w}: pool_x_m", positive=True),
        "pool_y_m": _num(_need(raw, "pool_y_m", w), f"{w}: pool_y_m", positive=True),
        "path": _points(_need(raw, "path", w), f"{w}: path", 2),
        "tape_width_m": _num(_need(raw, "tape_width_m", w), f"{w}: tape_width_m", positive=True),
    }
    start = _need(raw, "start", w)
    if not isinstance(start, list) or len(start) != 3:
        raise InputError(f"{w}: start: expected [x, y, theta]")
    sc["start"] = [_num(s, f"{w}: start") for s in start]
    goal = _need(raw, "goal", w)
    if not isinstance(goal, list) or len(goal) != 2:
        raise InputError(f"{w}: goal: expected [x, y]")
    sc["goal"] = [_num(g, f"{w}: goal") for g in goal]
    length = float(np.sum(np.hypot(*np.diff(sc["path"], axis=0).T)))
    gaps = []
    for i, g in enumerate(_need(raw, "gaps", w)):
        gw = f"{w}: gaps[{i}]"
        s0 = _num(_need(g, "s_start_m", gw), f"{gw}.s_start_m")
        s1 = _num(_need(g, "s_end_m", gw), f"{gw}.s_end_m")
        if not 0.0 <= s0 < s1 <= length + 1e-6:
            raise InputError(f"{gw}: need 0 <= s_start_m < s_end_m <= path length {length:.3f} m, "
                             f"got {s0:g}..{s1:g}")
        gaps.append({"label": str(_need(g, "label", gw)), "s_start_m": s0, "s_end_m": s1,
                     "polyline": _points(g.get("polyline", []), f"{gw}.polyline", 0)
                     if g.get("polyline") else np.zeros((0, 2))})
    sc["gaps"] = gaps
    sc["tags"] = []
    for i, tg in enumerate(_need(raw, "tags", w)):
        tw = f"{w}: tags[{i}]"
        sc["tags"].append({"id": _need(tg, "id", tw), "x_m": _num(_need(tg, "x_m", tw), f"{tw}.x_m"),
                           "y_m": _num(_need(tg, "y_m", tw), f"{tw}.y_m"),
                           "size_m": _num(_need(tg, "size_m", tw), f"{tw}.size_m", positive=True)})
    sc["targets"] = []
    for i, tg in enumerate(_need(raw, "targets", w)):
        tw = f"{w}: targets[{i}]"
        sc["targets"].append({"id": _need(tg, "id", tw), "x_m": _num(_need(tg, "x_m", tw), f"{tw}.x_m"),
                              "y_m": _num(_need(tg, "y_m", tw), f"{tw}.y_m"),
                              "radius_m": _num(_need(tg, "radius_m", tw), f"{tw}.radius_m", positive=True),
                              "slits": _need(tg, "slits", tw)})
    sc["path_length_m"] = length
    return sc


def _read_json(path: Path):
    if not path.is_file():
        raise InputError(f"{path}: file not found")
    try:
        return json.loads(path.read_text(encoding="utf-8"))
    except (UnicodeDecodeError, json.JSONDecodeError) as e:
        raise InputError(f"{path}: not valid JSON ({e})") from None


def read_meta(path: Path) -> dict | None:
    """meta.json is optional and free-form; if present it must be a JSON object."""
    path = Path(path)
    if not path.exists():
        return None
    meta = _read_json(path)
    if not isinstance(meta, dict):
        raise InputError(f"{path}: expected a JSON object, got {type(meta).__name__}")
    return meta


def timeseries_path(run_dir: Path, participant: int, mode: str) -> Path:
    return Path(run_dir) / "timeseries" / f"p{participant}_{mode}.csv"


@dataclass
class Run:
    """Everything read from one run folder."""

    run_dir: Path
    trials: list[dict]
    scenario: dict
    meta: dict | None
    #: (participant, mode) -> timeseries columns, for the files that exist.
    timeseries: dict[tuple[int, str], dict[str, np.ndarray]] = field(default_factory=dict)
    warnings: list[str] = field(default_factory=list)


def load_run(run_dir: Path) -> Run:
    """Read and validate a whole run folder. Missing timeseries files become warnings."""
    run_dir = Path(run_dir)
    if not run_dir.is_dir():
        raise InputError(f"{run_dir}: not a directory")
    trials = read_trials(run_dir / "trials.csv")
    scenario = read_scenario(run_dir / "scenario.json")
    meta = read_meta(run_dir / "meta.json")
    run = Run(run_dir=run_dir, trials=trials, scenario=scenario, meta=meta)
    for t in trials:
        p = timeseries_path(run_dir, t["participant"], t["mode"])
        if p.is_file():
            run.timeseries[(t["participant"], t["mode"])] = read_timeseries(p)
        else:
            run.warnings.append(f"no timeseries for participant {t['participant']} {t['mode']} "
                                f"({p.relative_to(run_dir)})")
    return run
