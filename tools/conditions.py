#!/usr/bin/python3
"""The MC-vs-CC crossover for each condition of a YAML grid (issue 15).

  ./cohelm experiment --conditions FILE [--out DIR] [--participants N] [--jobs J]

FILE (format: deploy/experiments/README.md) names the factors and their levels; every
combination is one condition. Each condition is one `trial experiment` run (lockstep,
no DDS) in DIR/conditions/cNN with the services' configs overridden for it; J runs go in
parallel (default: `experiment.threads` trials each, 2 cores in all: J = 1 x 2 threads).
Afterwards, per condition and metric: MC and CC means, the paired test the paper used
(Shapiro-Wilk -> paired t or Wilcoxon, cohelm_analysis.stats), Cohen's d_z of MC - CC
with its exact 95 % interval, and the participants a real study needs for 80 % power
(cohelm_analysis.power). Writes DIR/conditions.json, DIR/conditions.md and
DIR/figures/effect_vs_factors.png (d_z against each factor's levels).

Exit status: 0 done, 1 a run failed, 2 a bad grid file (one message naming the key).
"""

from __future__ import annotations

import argparse
import itertools
import json
import math
import os
import subprocess
import sys
import threading
import time
from pathlib import Path

import yaml

sys.path.insert(0, str(Path(__file__).resolve().parent / "analysis"))

from cohelm_analysis import power as pw  # noqa: E402
from cohelm_analysis import stats  # noqa: E402

ROOT = Path(__file__).resolve().parent.parent
METRICS = (("rmse_e2_m", "RMSE e2", "m"), ("rmse_e3_rad", "RMSE e3", "rad"), ("time_s", "task time", "s"))

# factor name -> (service, key or None for special handling, value check)
SERVICE_FACTORS = {
    "velocity_sensor": ("vehicle_io", "sim.velocity_sensor.kind"),
    "current_sigma_m_s": ("vehicle_io", "sim.current.sigma_m_s"),
    "vision_noise_sigma": ("vehicle_io", "render.noise_sigma"),
    "skill_lo": ("trial", "experiment.population.skill_lo"),
    "skill_hi": ("trial", "experiment.population.skill_hi"),
    "reaction_delay_median_s": ("trial", "experiment.population.reaction_delay_median_s"),
    "trust_concern_e2_m": ("haptic_console", "operator.concern_e2_m"),
    "vision_in_loop": ("trial", "experiment.vision_in_loop"),
}
SPECIAL_FACTORS = ("scenario", "current_cross_m_s", "current_along_m_s", "start_offset_m", "start_heading_deg")
SERVICES = ("vehicle_io", "control", "haptic_console", "trial")


class GridError(Exception):
    pass


def load_grid(path: Path) -> dict:
    try:
        doc = yaml.safe_load(path.read_text())
    except (OSError, yaml.YAMLError) as e:
        raise GridError(f"{path}: cannot read: {e}") from None
    if not isinstance(doc, dict):
        raise GridError(f"{path}: must be a map")
    known = {"participants", "seed", "factors", "fixed", "description"}
    for k in doc:
        if k not in known:
            raise GridError(f"{path}: {k}: unknown key (known: {', '.join(sorted(known))})")
    factors = doc.get("factors")
    if not isinstance(factors, dict) or not factors:
        raise GridError(f"{path}: factors: must be a non-empty map of factor -> list of levels")
    fixed = doc.get("fixed") or {}
    if not isinstance(fixed, dict):
        raise GridError(f"{path}: fixed: must be a map")
    for section, m in (("factors", factors), ("fixed", fixed)):
        for name, v in m.items():
            if name not in SERVICE_FACTORS and name not in SPECIAL_FACTORS and ":" not in name:
                raise GridError(f"{path}: {section}.{name}: unknown factor (known: "
                                f"{', '.join(sorted([*SERVICE_FACTORS, *SPECIAL_FACTORS]))}, or SERVICE:KEY)")
            if ":" in name and name.split(":", 1)[0] not in SERVICES:
                raise GridError(f"{path}: {section}.{name}: service must be one of {', '.join(SERVICES)}")
            if section == "factors" and (not isinstance(v, list) or not v):
                raise GridError(f"{path}: factors.{name}: must be a non-empty list of levels")
    participants = doc.get("participants", 16)
    if not isinstance(participants, int) or not 3 <= participants <= 1000:
        raise GridError(f"{path}: participants: must be an integer in [3, 1000]")
    seed = doc.get("seed", 1)
    if not isinstance(seed, int) or seed < 0:
        raise GridError(f"{path}: seed: must be an integer >= 0")
    return {"participants": participants, "seed": seed, "factors": factors, "fixed": fixed,
            "description": str(doc.get("description", ""))}


def conditions(grid: dict) -> list[dict]:
    names = list(grid["factors"])
    out = []
    for levels in itertools.product(*(grid["factors"][n] for n in names)):
        c = dict(grid["fixed"])
        c.update(dict(zip(names, levels)))
        out.append(c)
    return out


def find_scenario(name: str) -> Path:
    p = Path(name)
    for cand in (p, p.with_suffix(".yaml"), ROOT / "deploy" / "scenarios" / f"{name}.yaml"):
        if cand.is_file():
            return cand
    raise GridError(f"scenario {name!r}: no such file (looked in deploy/scenarios)")


def set_nested(doc: dict, dotted: str, value) -> None:
    parts = dotted.split(".")
    for p in parts[:-1]:
        doc = doc.setdefault(p, {})
    doc[parts[-1]] = value


def prepare(cond: dict, cdir: Path) -> tuple[list[str], str]:
    """Config files for one condition; returns the trial arguments and the scenario file."""
    cdir.mkdir(parents=True, exist_ok=True)
    docs: dict[str, dict] = {s: {} for s in SERVICES}
    for name, v in cond.items():
        if name in SERVICE_FACTORS:
            svc, key = SERVICE_FACTORS[name]
            set_nested(docs[svc], key, v)
        elif ":" in name:
            svc, key = name.split(":", 1)
            set_nested(docs[svc], key, v)
    sc_file = find_scenario(str(cond.get("scenario", "u_path")))
    sc = yaml.safe_load(sc_file.read_text())
    start = sc["path"]["start"]
    h0 = math.radians(float(start.get("heading_deg", 0.0)))
    # Current across (to the left of) and along the path's start direction, world frame.
    cross, along = float(cond.get("current_cross_m_s", 0.0)), float(cond.get("current_along_m_s", 0.0))
    if cross or along:
        set_nested(docs["vehicle_io"], "sim.current.mean_x_m_s", along * math.cos(h0) - cross * math.sin(h0))
        set_nested(docs["vehicle_io"], "sim.current.mean_y_m_s", along * math.sin(h0) + cross * math.cos(h0))
    off = float(cond.get("start_offset_m", 0.0))
    dh = float(cond.get("start_heading_deg", 0.0))
    if off or dh:
        vs = sc["vehicle_start"]
        vh = math.radians(float(vs.get("heading_deg", 0.0)))
        # To the vehicle's left of its start (the tape is then on its right).
        vs["x_m"] = float(vs["x_m"]) - off * math.sin(vh)
        vs["y_m"] = float(vs["y_m"]) + off * math.cos(vh)
        vs["heading_deg"] = float(vs.get("heading_deg", 0.0)) + dh
        sc_out = cdir / f"{sc['name']}.yaml"
        sc_out.write_text(yaml.safe_dump(sc, sort_keys=False))
        sc_file = sc_out
    args = ["--scenario", str(sc_file)]
    for svc in ("vehicle_io", "control", "haptic_console"):
        if docs[svc]:
            f = cdir / f"{svc}.yaml"
            f.write_text(yaml.safe_dump(docs[svc], sort_keys=False))
            args += ["--set", f"services.{svc}_config={f}"]
    for key, v in flatten(docs["trial"]):
        args += ["--set", f"{key}={json.dumps(v) if isinstance(v, bool) else v}"]
    return args, str(sc_file)


def flatten(doc: dict, prefix: str = ""):
    for k, v in doc.items():
        if isinstance(v, dict):
            yield from flatten(v, f"{prefix}{k}.")
        else:
            yield f"{prefix}{k}", v


class Progress:
    """A one-line progress bar on stderr, counting finished trials."""

    def __init__(self, total: int, stream=sys.stderr):
        self.total, self.done, self.t0, self.stream = total, 0, time.monotonic(), stream
        self.lock = threading.Lock()
        self.tty = stream.isatty()
        self.last_print = -1

    def add(self, n: int = 1, note: str = "") -> None:
        with self.lock:
            self.done += n
            el = time.monotonic() - self.t0
            eta = el / self.done * (self.total - self.done) if self.done else float("nan")
            width = 30
            fill = int(width * self.done / max(self.total, 1))
            line = (f"[{'#' * fill}{'.' * (width - fill)}] {self.done}/{self.total} trials, "
                    f"{el:5.0f} s, ETA {eta:5.0f} s {note}")
            pct = int(100 * self.done / max(self.total, 1))
            if self.tty:
                self.stream.write("\r" + line)
            elif pct // 5 != self.last_print // 5 or self.done == self.total:  # a line every 5 %
                self.stream.write(line + "\n")
            self.last_print = pct
            self.stream.flush()

    def close(self) -> None:
        if self.tty:
            self.stream.write("\n")


def run_condition(trial_bin: Path, idx: int, cond: dict, grid: dict, out: Path, progress: Progress) -> dict:
    cdir = out / "conditions" / f"c{idx:02d}"
    args, sc_file = prepare(cond, cdir)
    run_dir = cdir / "run"
    cmd = [str(trial_bin), "experiment", "--participants", str(grid["participants"]), "--seed",
           str(grid["seed"]), "--out", str(run_dir), *args]
    (cdir / "command.txt").write_text(" ".join(cmd) + "\n")
    env = dict(os.environ, COHELM_SOURCE_DIR=str(ROOT))
    with open(cdir / "trial.log", "w") as log:
        p = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, env=env)
        for line in p.stdout:
            log.write(line)
            if "] p" in line and ("goal in" in line or "time limit in" in line):
                progress.add(1, f"(condition {idx + 1})")
        rc = p.wait()
    if rc != 0:
        raise RuntimeError(f"condition {idx + 1} failed (exit {rc}): see {cdir / 'trial.log'}")
    return {"index": idx + 1, "condition": cond, "run_dir": str(run_dir), "scenario_file": sc_file}


def analyse(cond_run: dict) -> dict:
    trials = json.loads((Path(cond_run["run_dir"]) / "summary.json").read_text())
    by_p: dict[int, dict[str, dict]] = {}
    for t in trials:
        by_p.setdefault(int(t["participant"]), {})[t["mode"]] = t
    res = {"completed": {m: sum(1 for t in trials if t["mode"] == m and t["completed"]) for m in ("MC", "CC")},
           "n_participants": len(by_p), "metrics": {}}
    for key, _, _ in METRICS:
        # Pairs where both trials reached the goal, as the paper analysed them; with fewer
        # than 3 such pairs every pair (the RMSE up to the time limit), flagged.
        ps = sorted(p for p, d in by_p.items() if all(d.get(m, {}).get("completed") for m in ("MC", "CC")))
        all_pairs = len(ps) < 3
        if all_pairs:
            ps = sorted(p for p, d in by_p.items() if all(m in d for m in ("MC", "CC")))
        mc = [by_p[p]["MC"][key] for p in ps]
        cc = [by_p[p]["CC"][key] for p in ps]
        r = stats.compare_paired(mc, cc)
        dz = r.get("cohen_dz")
        ci = pw.dz_ci(dz, r["n_pairs"]) if dz is not None else None
        res["metrics"][key] = {
            "n_pairs": r["n_pairs"], "incomplete_included": all_pairs, "mc_mean": r["mc"]["mean"], "cc_mean": r["cc"]["mean"], "mean_diff": r["mean_diff"],
            "ci95_diff": r["ci95"], "dz": dz, "dz_ci95": list(ci) if ci else None, "test": r["test"], "p": r["p"],
            "cc_better": (r["mean_diff"] is not None and r["mean_diff"] > 0 and r["p"] is not None and r["p"] < 0.05),
            "n_for_80_power": pw.n_for_power(dz) if dz is not None else None,
            "power_at_16": pw.paired_power(dz, 16) if dz is not None else None,
        }
    return res


def fmt(x, d=4):
    if x is None:
        return "n/a"
    if isinstance(x, float):
        return f"{x:.{d}g}"
    return str(x)


def write_report(out: Path, grid: dict, results: list[dict], wall_s: float, jobs: int) -> None:
    names = list(grid["factors"])
    lines = [f"# Study across conditions ({len(results)} conditions x {grid['participants']} participants)", ""]
    if grid["description"]:
        lines += [grid["description"], ""]
    lines += [f"Wall time {wall_s:.0f} s ({jobs} condition(s) at a time). Effect = MC - CC (> 0: CC better); "
              "d_z = mean difference / its SD, 95 % CI exact (noncentral t); n80 = participants for 80 % power "
              "(two-sided paired t, alpha 0.05); test as the paper (Shapiro-Wilk -> paired t or Wilcoxon). goal MC/CC: "
              "trials that reached the goal; pairs: both reached it (the paper's analysis), '(all)': fewer than 3 "
              "did, so every pair is compared up to the time limit.", ""]
    fixed = ", ".join(f"{k} = {v}" for k, v in grid["fixed"].items())
    if fixed:
        lines += [f"Fixed: {fixed}.", ""]
    for key, label, unit in METRICS:
        lines += [f"## {label} ({unit})", "",
                  "| # | " + " | ".join(names) +
                  " | goal MC/CC | pairs | MC | CC | d_z [95 % CI] | test | p | n80 | CC better |",
                  "|---|" + "---|" * len(names) + "---|---|---|---|---|---|---|---|---|"]
        for r in results:
            m = r["analysis"]["metrics"][key]
            ci = m["dz_ci95"]
            dz = f"{fmt(m['dz'], 3)} [{fmt(ci[0], 3)}, {fmt(ci[1], 3)}]" if ci else fmt(m["dz"], 3)
            done = r["analysis"]["completed"]
            pairs = f"{m['n_pairs']}{' (all)' if m['incomplete_included'] else ''}"
            lines.append(f"| {r['index']} | " + " | ".join(str(r["condition"][n]) for n in names) +
                         f" | {done['MC']}/{done['CC']} | {pairs} | {fmt(m['mc_mean'])} | {fmt(m['cc_mean'])} | {dz} | "
                         f"{m['test'] or 'n/a'} | {fmt(m['p'], 3)} | {fmt(m['n_for_80_power'])} | "
                         f"{'yes' if m['cc_better'] else 'NO'} |")
        lines.append("")
    not_better = [(r["index"], key) for r in results for key, _, _ in METRICS[:2]
                  if not r["analysis"]["metrics"][key]["cc_better"]]
    lines += ["## Where CC does not beat MC (RMSE e2, e3)", ""]
    lines += [f"- condition {i}, {k}" for i, k in not_better] or ["- nowhere: CC beats MC on both RMSEs in every "
                                                                   "condition (p < 0.05)"]
    lines.append("")
    (out / "conditions.md").write_text("\n".join(lines))


def plot(out: Path, grid: dict, results: list[dict]) -> Path:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    names = list(grid["factors"])
    fig, axes = plt.subplots(1, len(names), figsize=(3.6 * len(names), 3.4), squeeze=False)
    for ax, n in zip(axes[0], names):
        levels = grid["factors"][n]
        for j, (key, label, _) in enumerate(METRICS[:2]):
            xs, ys, lo, hi = [], [], [], []
            for r in results:
                m = r["analysis"]["metrics"][key]
                if m["dz"] is None:
                    continue
                x = levels.index(r["condition"][n]) + (j - 0.5) * 0.15
                xs.append(x)
                ys.append(m["dz"])
                ci = m["dz_ci95"] or (m["dz"], m["dz"])
                lo.append(m["dz"] - ci[0])
                hi.append(ci[1] - m["dz"])
            ax.errorbar(xs, ys, yerr=[lo, hi], fmt="o", ms=3, capsize=2, alpha=0.7, label=label)
        ax.axhline(0.0, color="k", lw=0.8)
        ax.set_xticks(range(len(levels)))
        ax.set_xticklabels([str(v) for v in levels])
        ax.set_xlabel(n)
        ax.set_ylabel("d_z (MC - CC)")
        ax.grid(alpha=0.3)
    axes[0][0].legend(fontsize=8)
    fig.suptitle("Effect size of CC over MC per condition, 95 % CI")
    fig.tight_layout()
    (out / "figures").mkdir(parents=True, exist_ok=True)
    path = out / "figures" / "effect_vs_factors.png"
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--conditions", type=Path, required=True, help="the grid (YAML)")
    ap.add_argument("--out", type=Path, default=None, help="run folder (default runs/conditions-<UTC stamp>)")
    ap.add_argument("--participants", type=int, default=None, help="override the grid's participants")
    ap.add_argument("--jobs", type=int, default=1, help="conditions run at once (each uses experiment.threads)")
    ap.add_argument("--bin", type=Path, default=Path(os.environ.get("COHELM_BUILD_DIR", ROOT / "build")) / "bin")
    a = ap.parse_args(argv)
    try:
        grid = load_grid(a.conditions)
        if a.participants is not None:
            if not 3 <= a.participants <= 1000:
                raise GridError("--participants must be in [3, 1000]")
            grid["participants"] = a.participants
        conds = conditions(grid)
        for c in conds:
            find_scenario(str(c.get("scenario", "u_path")))
    except GridError as e:
        print(f"conditions: {e}", file=sys.stderr)
        return 2
    out = a.out
    if out is None:
        stamp = time.strftime("%Y%m%d-%H%M%S", time.gmtime())
        out = ROOT / "runs" / f"conditions-{stamp}"
        (ROOT / "runs").mkdir(exist_ok=True)
        latest = ROOT / "runs" / "latest"
        if latest.is_symlink() or not latest.exists():
            latest.unlink(missing_ok=True)
            latest.symlink_to(out.name)
    out.mkdir(parents=True, exist_ok=True)
    trial_bin = a.bin / "trial"
    print(f"conditions: {len(conds)} conditions x {grid['participants']} participants x MC/CC "
          f"= {len(conds) * grid['participants'] * 2} trials -> {out}", file=sys.stderr)
    progress = Progress(len(conds) * grid["participants"] * 2)
    t0 = time.monotonic()
    results: list[dict | None] = [None] * len(conds)
    errors: list[str] = []
    next_i = [0]
    lock = threading.Lock()

    def worker():
        while True:
            with lock:
                if next_i[0] >= len(conds) or errors:
                    return
                i = next_i[0]
                next_i[0] += 1
            try:
                results[i] = run_condition(trial_bin, i, conds[i], grid, out, progress)
            except (RuntimeError, GridError, OSError) as e:
                with lock:
                    errors.append(str(e))

    threads = [threading.Thread(target=worker) for _ in range(max(1, a.jobs))]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    progress.close()
    if errors:
        print(f"conditions: {errors[0]}", file=sys.stderr)
        return 1
    wall = time.monotonic() - t0
    for r in results:
        r["analysis"] = analyse(r)
    (out / "conditions.json").write_text(json.dumps(
        {"grid": grid, "wall_s": wall, "jobs": a.jobs, "results": results}, indent=1, default=str))
    write_report(out, grid, results, wall, a.jobs)
    fig = plot(out, grid, results)
    print(f"conditions: {len(conds)} conditions in {wall:.0f} s; report {out / 'conditions.md'}, figure {fig}",
          file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
