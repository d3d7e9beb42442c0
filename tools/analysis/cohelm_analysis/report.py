"""A run folder -> RUN/stats.json (every number), RUN/figures/*.png and RUN/report.md.

``analyze`` computes the statistics from a loaded ``io.Run`` (pure); ``findings`` turns
them into sentences from the numbers alone (no claim is written in advance: if CC does
not beat MC the text says so); ``render_markdown`` and ``summary_table`` format;
``write_report`` is the imperative shell used by tools/analyze.py.
"""

from __future__ import annotations

import json
import math
from dataclasses import asdict, dataclass
from pathlib import Path

import numpy as np

from . import __version__
from . import io as runio
from . import metrics as mx
from . import stats

# Figure file names (relative to RUN/figures/); the trajectory/timeseries ones get _p<id>.
FIG_RMSE = "rmse_paired.png"
FIG_SUBJECTIVE = "subjective_paired.png"
FIG_TIME_ASSIST = "time_assist_paired.png"


@dataclass(frozen=True)
class Options:
    alpha: float = stats.ALPHA_DEFAULT  # significance level, default 0.05, range (0, 0.5)
    normality_on: str = "conditions"  # "conditions" (paper) or "differences"
    include_incomplete: bool = False  # pair trials that did not reach the goal, default False
    participant: int | None = None  # whose trajectory/timeseries to plot; None = first paired


def _jsonable(x):
    """numpy scalars -> Python, NaN/inf -> None, recursively."""
    if isinstance(x, dict):
        return {str(k): _jsonable(v) for k, v in x.items()}
    if isinstance(x, (list, tuple)):
        return [_jsonable(v) for v in x]
    if isinstance(x, np.ndarray):
        return [_jsonable(v) for v in x.tolist()]
    if isinstance(x, (np.bool_, bool)):
        return bool(x)
    if isinstance(x, (np.integer,)):
        return int(x)
    if isinstance(x, (float, np.floating)):
        return float(x) if math.isfinite(x) else None
    if isinstance(x, Path):
        return str(x)
    return x


def analyze(run: runio.Run, options: Options = Options()) -> dict:
    """All statistics of a run as a JSON-ready dict."""
    if not 0.0 < options.alpha < 0.5:
        raise ValueError(f"alpha must be in (0, 0.5), got {options.alpha}")
    participants, by_p, excluded = mx.pair_trials(run.trials, options.include_incomplete)
    metric_list = mx.available_metrics(run.trials)
    out: dict = {
        "tool": f"cohelm_analysis {__version__}",
        "run_dir": str(run.run_dir),
        "meta": run.meta,
        "scenario": {"name": run.scenario["name"], "path_length_m": run.scenario["path_length_m"],
                     "gaps": [g["label"] for g in run.scenario["gaps"]]},
        "options": asdict(options),
        "n_trials": len(run.trials),
        "n_participants": len(by_p),
        "paired_participants": participants,
        "excluded": excluded,
        "crossover": {
            "MC_first": sum(1 for p in participants if by_p[p]["MC"]["order"] == 1),
            "CC_first": sum(1 for p in participants if by_p[p]["CC"]["order"] == 1),
        },
        "metrics": {},
        "order_check": {},
        "timeseries_check": [],
        "warnings": list(run.warnings),
    }
    for m in metric_list:
        mc, cc = mx.paired_values(participants, by_p, m.key)
        res = stats.compare_paired(mc, cc, alpha=options.alpha, normality_on=options.normality_on)
        res.update(label=m.label, unit=m.unit, better=m.better, primary=m.primary,
                   higher_means=m.higher_means, values={"participant": participants, "MC": mc, "CC": cc})
        out["metrics"][m.key] = res
        if m.primary:
            first, second = mx.order_values(participants, by_p, m.key)
            oc = stats.compare_paired(first, second, alpha=options.alpha, normality_on=options.normality_on,
                                      labels=("first", "second"))
            out["order_check"][m.key] = {k: oc[k] for k in (
                "n_pairs", "first", "second", "mean_diff", "ci95", "test", "p", "significant", "status",
                "reason")}
    for t in run.trials:
        ts = run.timeseries.get((t["participant"], t["mode"]))
        if ts is None or math.isnan(t["rmse_e2_m"]):
            continue
        r_ts = mx.timeseries_rmse(ts, "e2_m")
        rel = abs(r_ts - t["rmse_e2_m"]) / max(t["rmse_e2_m"], 1e-9)
        out["timeseries_check"].append({"participant": t["participant"], "mode": t["mode"],
                                        "rmse_e2_m_trials_csv": t["rmse_e2_m"],
                                        "rmse_e2_m_timeseries": r_ts, "relative_difference": rel})
        # The runner may weight samples differently (time, goal cut-off): only a large
        # disagreement points at a bug, so only that is flagged.
        if rel > 0.10:
            out["warnings"].append(
                f"participant {t['participant']} {t['mode']}: rmse_e2_m {t['rmse_e2_m']:.4g} in trials.csv "
                f"vs {r_ts:.4g} from the timeseries ({100 * rel:.0f} % apart)")
    out["findings"] = findings(out)
    return _jsonable(out)


def fmt(x, digits: int = 4) -> str:
    """Compact number for tables: None/NaN -> '-'."""
    if x is None or (isinstance(x, float) and not math.isfinite(x)):
        return "-"
    if isinstance(x, bool):
        return "yes" if x else "no"
    if isinstance(x, int):
        return str(x)
    return f"{x:.{digits}g}"


def _with_unit(x, unit: str) -> str:
    return fmt(x) + (f" {unit}" if unit and x is not None else "")


def _test_phrase(r: dict) -> str:
    return f"{r['test']}, p = {fmt(r['p'], 3)}"


def _direction(r: dict) -> int:
    """+1 if CC is larger than MC, -1 if smaller, 0 if neither, judged the way the chosen
    test judges: by the mean difference for the t-test, by the signed ranks (W- vs W+)
    for Wilcoxon, so that a sentence never contradicts its p-value."""
    if r["test"] == "Wilcoxon signed-rank":
        w = r["wilcoxon"]
        return (w["W_minus"] > w["W_plus"]) - (w["W_minus"] < w["W_plus"])
    d = r["mean_diff"] or 0.0
    return (d < 0.0) - (d > 0.0)


def _cc_better(r: dict) -> bool:
    return _direction(r) == (-1 if r["better"] == "lower" else 1)


def metric_finding(key: str, r: dict) -> str:
    """One sentence on one metric, from its numbers."""
    label, unit = r["label"], r["unit"]
    if r["status"] != "ok":
        return f"{label} ({key}): {r['reason']}."
    centre = (f"mean MC {_with_unit(r['mc']['mean'], unit)} vs CC {_with_unit(r['cc']['mean'], unit)}"
              + (f", median MC {fmt(r['mc']['median'])} vs CC {fmt(r['cc']['median'])}"
                 if r["test"] != "paired t-test" else ""))
    ci = r["ci95"]
    diff = (f"MC - CC = {_with_unit(r['mean_diff'], unit)}"
            + (f", 95 % CI {fmt(ci[0])} to {fmt(ci[1])}" if ci else ""))
    sig_txt = (("" if r["significant"] else "not ")
               + f"significant at alpha = {r['alpha']:g} ({_test_phrase(r)})")
    direction = _direction(r)
    if direction == 0:
        return f"{label}: no difference in direction between MC and CC ({centre}; {diff}); {sig_txt}."
    word = "higher" if direction > 0 else "lower"
    if r["better"] is None:
        head = f"{label}: CC was {word} than MC"
        if r.get("higher_means"):
            head += f" (higher = {r['higher_means']})"
        return f"{head} ({centre}; {diff}); the difference is {sig_txt}."
    if _cc_better(r):
        verdict = "and the difference is " + sig_txt
        if not r["significant"]:
            verdict += ", so this run does not show that CC is better here"
        return f"{label}: CC was {word} (better) than MC ({centre}; {diff}), {verdict}."
    return (f"{label}: CC did not beat MC; CC was {word} (worse) ({centre}; {diff}), "
            f"and the difference is {sig_txt}.")


def findings(st: dict) -> list[str]:
    """The Findings paragraph: an overall sentence, then one sentence per primary metric."""
    prim = {k: r for k, r in st["metrics"].items() if r["primary"]}
    tested = {k: r for k, r in prim.items() if r["status"] == "ok" and r["better"] is not None}
    cc_sig = [k for k, r in tested.items() if r["significant"] and _cc_better(r)]
    mc_sig = [k for k, r in tested.items() if r["significant"] and not _cc_better(r)]
    n = len(st["paired_participants"])
    lines = []
    head = (f"{n} participant(s) with a paired MC/CC trial ({st['crossover']['MC_first']} MC first, "
            f"{st['crossover']['CC_first']} CC first).")
    if not tested:
        head += " No primary metric could be tested."
    else:
        def listed(keys: list[str]) -> str:
            return f"{len(keys)}" + (f" ({', '.join(keys)})" if keys else "")

        head += (f" Of {len(tested)} tested primary metric(s) with a better direction, CC was "
                 f"significantly better on {listed(cc_sig)} and significantly worse on {listed(mc_sig)}.")
        if not cc_sig:
            head += " CC did not significantly beat MC on any of them in this run."
    if 0 < n < 6:
        head += (f" With {n} pairs the tests have little power; an exact Wilcoxon p cannot go below "
                 f"{2 / 2 ** n:.3g}.")
    lines.append(head)
    lines += [metric_finding(k, r) for k, r in prim.items()]
    if st["excluded"]:
        lines.append("Left out of the paired tests: " + "; ".join(st["excluded"]) + ".")
    learned = [k for k, r in st["order_check"].items() if r["significant"]]
    if learned:
        lines.append("Order effect: the second trial differed significantly from the first on "
                     + ", ".join(learned) + " (see the order check); the crossover balances it only "
                     "if the orders are balanced.")
    return lines


# --- tables ------------------------------------------------------------------------------

TRIAL_TABLE_COLUMNS = ("participant", "order", "mode", "seed", "completed", "time_s", "rmse_e2_m",
                       "rmse_e3_rad", "rmse_e2_vision_m", "rmse_e3_vision_rad", "max_abs_e2_m",
                       "assist_active_fraction", "path_lost_episodes", "targets")
SUMMARY_COLUMNS = ("participant", "order", "mode", "rmse_e2_m", "rmse_e3_rad", "time_s",
                   "assist_active_fraction")


def _sorted_trials(trials: list[dict]) -> list[dict]:
    return sorted(trials, key=lambda t: (t["participant"], t["order"]))


def _cell(t: dict, col: str) -> str:
    if col == "targets":
        return "/".join(fmt(t[c]) if not math.isnan(t[c]) else "-" for c in
                        ("targets_correct", "targets_recognised", "targets_total"))
    v = t.get(col)
    if col == "completed":
        return "yes" if v else "no"
    if isinstance(v, float) and v.is_integer() and col in runio.COUNT_COLUMNS:
        return str(int(v))
    return v if isinstance(v, str) else fmt(v)


def summary_table(trials: list[dict]) -> str:
    """Fixed-width per-trial table (the demo prints it): one line per trial, numbers
    right-aligned with fixed decimals so that columns line up; '-' = missing."""
    decimals = {"rmse_e2_m": 4, "rmse_e3_rad": 4, "time_s": 1, "assist_active_fraction": 3}
    header = list(SUMMARY_COLUMNS) + ["completed"]
    widths = [len(c) for c in header]
    rows = []
    for t in _sorted_trials(trials):
        cells = [str(t["participant"]), str(t["order"]), t["mode"]]
        cells += ["-" if math.isnan(t[c]) else f"{t[c]:.{decimals[c]}f}" for c in SUMMARY_COLUMNS[3:]]
        cells.append("yes" if t["completed"] else "no")
        rows.append(cells)
        widths = [max(w, len(c)) for w, c in zip(widths, cells)]
    lines = ["  ".join(c.rjust(w) for c, w in zip(r, widths)).rstrip() for r in [header] + rows]
    return "\n".join(lines) + "\n"


def _md_table(header: list[str], rows: list[list[str]], align_right_from: int = 1) -> str:
    sep = ["---" if i < align_right_from else "---:" for i in range(len(header))]
    out = ["| " + " | ".join(header) + " |", "| " + " | ".join(sep) + " |"]
    out += ["| " + " | ".join(r) + " |" for r in rows]
    return "\n".join(out)


def _optional_trial_columns(trials: list[dict]) -> list[str]:
    return [c for c in ("tlx_wwl", "vas_attention") if trials and c in trials[0]]


def render_markdown(run: runio.Run, st: dict, figures: dict[str, str]) -> str:
    """report.md text; ``figures`` maps a caption to a path relative to the run folder."""
    md: list[str] = [f"# cohelm trial report: {st['scenario']['name']}", ""]
    md += ["## What was run", ""]
    md.append(f"- Run folder: `{run.run_dir}`; analysed by {st['tool']} (tools/analyze.py).")
    md.append(f"- Scenario `{st['scenario']['name']}`: path {fmt(st['scenario']['path_length_m'])} m, "
              f"gaps {', '.join(st['scenario']['gaps']) or 'none'}.")
    md.append(f"- {st['n_trials']} trial(s), {st['n_participants']} participant(s), "
              f"{len(st['paired_participants'])} paired (MC and CC"
              + ("" if st["options"]["include_incomplete"] else ", both completed") + "); "
              f"order: {st['crossover']['MC_first']} MC first, {st['crossover']['CC_first']} CC first.")
    md.append(f"- Tests: alpha = {st['options']['alpha']:g}; normality judged on "
              + ("each condition (as the paper)" if st["options"]["normality_on"] == "conditions"
                 else "the paired differences") + "; differences are MC - CC.")
    meta = run.meta
    if meta is None:
        md.append("- meta.json: not present.")
    else:
        for key in ("seed", "version", "git", "started", "mode", "participants"):
            if key in meta and not isinstance(meta[key], (dict, list)):
                md.append(f"- {key}: `{meta[key]}`")
        if "config" in meta:
            md += ["- config:", "", "```json", json.dumps(meta["config"], indent=2, sort_keys=True), "```"]
        rest = {k: v for k, v in meta.items() if k not in ("seed", "version", "git", "started", "mode",
                                                             "participants", "config")}
        if rest:
            md += ["- other meta.json entries:", "", "```json", json.dumps(rest, indent=2, sort_keys=True),
                   "```"]
    md += ["", "## Findings", ""]
    md += [f"- {line}" for line in st["findings"]]

    md += ["", "## Per-trial table", ""]
    extra = _optional_trial_columns(run.trials)
    header = list(TRIAL_TABLE_COLUMNS) + extra
    header_txt = [("targets (correct/recognised/total)" if c == "targets" else c) for c in header]
    md.append(_md_table(header_txt, [[_cell(t, c) for c in header] for t in _sorted_trials(run.trials)], 3))

    md += ["", "## Summary per condition (paired participants)", ""]
    rows = []
    for key, r in st["metrics"].items():
        for mode in ("MC", "CC"):
            d = r[mode.lower()]
            rows.append([key if mode == "MC" else "", mode, fmt(d["n"]), fmt(d["mean"]), fmt(d["sd"]),
                         fmt(d["median"]), fmt(d["min"]), fmt(d["max"])])
    md.append(_md_table(["metric", "mode", "n", "mean", "SD", "median", "min", "max"], rows, 2))

    md += ["", "## Statistics per metric (MC vs CC, paired)", ""]
    rows = []
    for key, r in st["metrics"].items():
        sw = r["shapiro"]
        ci = r["ci95"]
        rows.append([
            f"{key}" + (f" [{r['unit']}]" if r["unit"] else ""), fmt(r["n_pairs"]),
            r["test"] or r["status"],
            (f"{r['statistic_name']} = {fmt(r['statistic'])}" if r["statistic"] is not None else "-"),
            fmt(r["p"], 3), fmt(r["significant"]),
            f"{fmt(sw['mc']['p'], 3)} / {fmt(sw['cc']['p'], 3)} / {fmt(sw['diff']['p'], 3)}",
            (f"{fmt(r['f_test']['F'], 3)} ({fmt(r['f_test']['p'], 3)})"),
            f"{fmt(r['mean_diff'])} [{fmt(ci[0]) if ci else '-'}, {fmt(ci[1]) if ci else '-'}]",
            fmt(r["cohen_dz"], 3),
        ])
    md.append(_md_table(["metric", "n", "test", "statistic", "p", "significant",
                         "Shapiro-Wilk p MC / CC / diff", "F (p)", "mean MC - CC [95 % CI]", "d_z"], rows, 1))
    md += ["", "Why each test (Shapiro-Wilk decides: paired t-test if normality is not rejected, "
           "else Wilcoxon signed-rank; the F-test is reported as in the paper and does not decide):", ""]
    md += [f"- {key}: {r['reason']}" for key, r in st["metrics"].items()]

    if st["order_check"]:
        md += ["", "## Order check (first vs second trial, whatever the mode)", ""]
        rows = [[key, fmt(r["n_pairs"]), fmt(r["first"]["mean"]), fmt(r["second"]["mean"]),
                 r["test"] or r["status"], fmt(r["p"], 3), fmt(r["significant"])]
                for key, r in st["order_check"].items()]
        md.append(_md_table(["metric", "n", "mean first", "mean second", "test", "p", "significant"], rows,
                            1))

    md += ["", "## Figures", ""]
    for caption, rel in figures.items():
        md += [f"![{caption}]({rel})", "", f"*{caption}*", ""]
    if not figures:
        md.append("No figures (see warnings).")
    if st["warnings"]:
        md += ["", "## Warnings", ""]
        md += [f"- {w}" for w in st["warnings"]]
    md.append("")
    md.append("All numbers are in `stats.json` beside this file.")
    return "\n".join(md) + "\n"


# --- figures -------------------------------------------------------------------------------

def choose_participant(run: runio.Run, paired: list[int], wanted: int | None) -> int | None:
    """The participant whose trajectory and timeseries are drawn: ``wanted`` if given
    (must have a timeseries), else the first paired one with both timeseries, else the
    first with any."""
    have = {p for p, _ in run.timeseries}
    if wanted is not None:
        if wanted not in have:
            raise runio.InputError(f"participant {wanted} has no timeseries in {run.run_dir / 'timeseries'}")
        return wanted
    both = [p for p in paired if (p, "MC") in run.timeseries and (p, "CC") in run.timeseries]
    if both:
        return both[0]
    return min(have) if have else None


def make_figures(run: runio.Run, st: dict, options: Options) -> dict[str, str]:
    """Draw every figure into RUN/figures/; return caption -> path relative to RUN."""
    from . import plots  # matplotlib only when figures are wanted (--summary-only stays fast)

    fig_dir = run.run_dir / "figures"
    figs: dict[str, str] = {}

    def rel(p: Path) -> str:
        return p.relative_to(run.run_dir).as_posix()

    who = choose_participant(run, st["paired_participants"], options.participant)
    if who is None:
        st["warnings"].append("no timeseries at all: trajectory and error-over-time figures skipped")
    else:
        series = {m: run.timeseries[(who, m)] for m in ("MC", "CC") if (who, m) in run.timeseries}
        traj = {m: (ts["x_m"], ts["y_m"]) for m, ts in series.items()}
        p = plots.plot_trajectory(run.scenario, traj, who, fig_dir / f"trajectory_p{who}.png")
        figs[f"Participant {who}: trajectories on the top-down scenario map"] = rel(p)
        p = plots.plot_error_timeseries(series, "e2_m", "vis_e2_m", "e2 [m]", who,
                                        fig_dir / f"e2_time_p{who}.png")
        figs[f"Participant {who}: lateral error e2 over time, MC above CC, gaps shaded"] = rel(p)
        p = plots.plot_error_timeseries(series, "e3_rad", "vis_e3_rad", "e3 [rad]", who,
                                        fig_dir / f"e3_time_p{who}.png")
        figs[f"Participant {who}: angular error e3 over time, MC above CC, gaps shaded"] = rel(p)

    def panel(key: str, ylabel: str) -> dict:
        r = st["metrics"][key]
        v = r["values"]
        note = (f"{r['test']}: p = {fmt(r['p'], 3)}" if r["test"] else r["status"]) + f", n = {r['n_pairs']}"
        return {"mc": [np.nan if x is None else x for x in v["MC"]],
                "cc": [np.nan if x is None else x for x in v["CC"]],
                "title": r["label"], "ylabel": ylabel, "note": note}

    p = plots.plot_paired_panels([panel("rmse_e2_m", "RMSE e2 [m]"), panel("rmse_e3_rad", "RMSE e3 [rad]")],
                                 "Path-following RMSE per participant (paired)", fig_dir / FIG_RMSE)
    figs["RMSE of e2 and e3 per condition, each participant's MC and CC joined"] = rel(p)
    subjective = (("tlx_wwl", "WWL (0-100)"), ("vas_attention", "VAS (0 path - 100 objects)"))
    subj = [panel(k, y) for k, y in subjective
            if k in st["metrics"] and st["metrics"][k]["n_pairs"] > 0]
    if subj:
        p = plots.plot_paired_panels(subj, "Subjective responses per participant (paired)",
                                     fig_dir / FIG_SUBJECTIVE)
        figs["NASA-TLX WWL and attention VAS per condition"] = rel(p)
    p = plots.plot_paired_panels([panel("time_s", "time [s]"),
                                  panel("assist_active_fraction", "assist-active fraction")],
                                 "Time to goal and assistance per participant (paired)",
                                 fig_dir / FIG_TIME_ASSIST)
    figs["Time to goal and assist-active fraction per condition"] = rel(p)
    return figs


def write_report(run_dir: Path, options: Options = Options()) -> dict[str, Path]:
    """Load RUN, analyse, draw, write report.md and stats.json; return the paths written."""
    run = runio.load_run(Path(run_dir))
    st = analyze(run, options)
    figs = make_figures(run, st, options)
    st["figures"] = figs
    report = run.run_dir / "report.md"
    report.write_text(render_markdown(run, st, figs), encoding="utf-8")
    stats_path = run.run_dir / "stats.json"
    stats_path.write_text(json.dumps(st, indent=2, allow_nan=False) + "\n", encoding="utf-8")
    return {"report": report, "stats": stats_path,
            **{f"figure:{rel}": run.run_dir / rel for rel in figs.values()}}
