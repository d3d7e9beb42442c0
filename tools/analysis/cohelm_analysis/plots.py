"""Figures of a run (matplotlib, Agg backend: no display needed), written as PNG files.

Each ``plot_*`` function draws one figure from plain arrays/dicts into ``out_path`` and
returns the path; nothing here reads run folders or computes statistics.
"""

from __future__ import annotations

import math
from pathlib import Path

import matplotlib

matplotlib.use("Agg")  # before pyplot: the analysis runs headless (CI, ssh, the demo)
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.patches import Circle, Rectangle  # noqa: E402
import numpy as np  # noqa: E402

COLOURS = {"MC": "tab:orange", "CC": "tab:blue"}
TAPE_COLOUR = "#d22828"
DPI = 110


def _cumulative_s(path_xy: np.ndarray) -> np.ndarray:
    return np.concatenate([[0.0], np.cumsum(np.hypot(*np.diff(path_xy, axis=0).T))])


def point_at_s(path_xy: np.ndarray, s: float) -> np.ndarray:
    """The point at arc length s along the polyline (clamped to its ends)."""
    cs = _cumulative_s(path_xy)
    return np.array([np.interp(s, cs, path_xy[:, 0]), np.interp(s, cs, path_xy[:, 1])])


def path_pieces(path_xy: np.ndarray, gaps: list[dict]) -> list[np.ndarray]:
    """The polyline cut at the gaps: the pieces of tape that exist, each (k, 2), with the
    cut points interpolated at s_start_m / s_end_m so that a gap is exactly its length."""
    cs = _cumulative_s(path_xy)
    total = float(cs[-1])
    intervals = sorted((g["s_start_m"], g["s_end_m"]) for g in gaps)
    keep, s = [], 0.0
    for s0, s1 in intervals:
        if s0 > s:
            keep.append((s, s0))
        s = max(s, s1)
    if s < total:
        keep.append((s, total))
    pieces = []
    for a, b in keep:
        inner = (cs > a) & (cs < b)
        pts = np.vstack([point_at_s(path_xy, a), path_xy[inner], point_at_s(path_xy, b)])
        pieces.append(pts)
    return pieces


def plot_trajectory(scenario: dict, trajectories: dict[str, tuple[np.ndarray, np.ndarray]],
                    participant: int, out_path: Path) -> Path:
    """Top-down map: pool, tape with gaps A-C, tags, targets, start/goal, and the
    trajectory (x_m, y_m) of each mode in ``trajectories``."""
    w, h = scenario["pool_x_m"], scenario["pool_y_m"]
    fig, ax = plt.subplots(figsize=(9.0, 9.0 * h / w * 0.85 + 1.2))
    ax.add_patch(Rectangle((0.0, 0.0), w, h, fill=False, lw=2.0, ec="0.25", label="pool wall"))
    path = scenario["path"]
    for i, piece in enumerate(path_pieces(path, scenario["gaps"])):
        ax.plot(piece[:, 0], piece[:, 1], color=TAPE_COLOUR, lw=4.0, alpha=0.55, solid_capstyle="butt",
                label="tape" if i == 0 else None)
    for g in scenario["gaps"]:
        mid = point_at_s(path, 0.5 * (g["s_start_m"] + g["s_end_m"]))
        if len(g["polyline"]):
            ax.plot(g["polyline"][:, 0], g["polyline"][:, 1], ls=":", color="0.4", lw=1.2)
        ax.annotate(f"gap {g['label']}", mid, xytext=(0, 14), textcoords="offset points", ha="center",
                    fontsize=9, fontweight="bold",
                    bbox=dict(boxstyle="round,pad=0.2", fc="white", ec="0.5", alpha=0.9))
    for tg in scenario["tags"]:
        sz = tg["size_m"]
        ax.add_patch(Rectangle((tg["x_m"] - sz / 2, tg["y_m"] - sz / 2), sz, sz, fc="0.15", ec="k"))
        ax.annotate(f"tag {tg['id']}", (tg["x_m"], tg["y_m"]), xytext=(0, -12), textcoords="offset points",
                    ha="center", fontsize=7)
    for tg in scenario["targets"]:
        ax.add_patch(Circle((tg["x_m"], tg["y_m"]), tg["radius_m"], fc="none", ec="k", lw=1.2))
        ax.annotate(f"T{tg['id']} ({tg['slits']})", (tg["x_m"], tg["y_m"]), xytext=(0, 9),
                    textcoords="offset points", ha="center", fontsize=7)
    sx, sy, sth = scenario["start"]
    ax.plot([sx], [sy], marker="o", color="k", ms=6, ls="none", label="start")
    ax.annotate("", (sx + 0.25 * math.cos(sth), sy + 0.25 * math.sin(sth)), (sx, sy),
                arrowprops=dict(arrowstyle="->", color="k"))
    ax.plot([scenario["goal"][0]], [scenario["goal"][1]], marker="*", color="k", ms=12, ls="none",
            label="goal")
    for mode, (x, y) in trajectories.items():
        ax.plot(x, y, color=COLOURS.get(mode, "k"), lw=1.4, label=f"{mode} trajectory")
    ax.set_aspect("equal")
    ax.set_xlim(-0.1, w + 0.1)
    ax.set_ylim(-0.1, h + 0.1)
    ax.set_xlabel("world x [m]")
    ax.set_ylabel("world y [m]")
    ax.set_title(f"Participant {participant}: trajectories over the scenario map ({scenario['name']})")
    ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=8)
    fig.text(0.01, 0.01, "Top-down map (world x right, y up), not the camera view: the upward camera "
             "sees it mirrored (image right = vehicle left). Target labels: T<id> (<slits>).",
             fontsize=7, color="0.3")
    return _save(fig, out_path)


def flag_spans(t: np.ndarray, flag: np.ndarray) -> list[tuple[float, float]]:
    """Time spans of the runs of consecutive samples with flag == 1. Each sample stands
    for the time up to half-way to its neighbours, so a one-sample gap still shows."""
    f = np.concatenate([[0], (flag > 0.5).astype(int), [0]])
    starts = np.flatnonzero(np.diff(f) == 1)
    ends = np.flatnonzero(np.diff(f) == -1) - 1
    edges = np.concatenate([[t[0]], 0.5 * (t[1:] + t[:-1]), [t[-1]]])
    return [(float(edges[a]), float(edges[b + 1])) for a, b in zip(starts, ends)]


def plot_error_timeseries(series: dict[str, dict[str, np.ndarray]], column: str, vision_column: str,
                          ylabel: str, participant: int, out_path: Path) -> Path:
    """One error over time per mode, MC above CC (the paper's Figs. 9 and 10); gap
    intervals (in_gap) shaded; vision's estimate as dots where vis_valid."""
    modes = [m for m in ("MC", "CC") if m in series]
    fig, axes = plt.subplots(len(modes), 1, figsize=(8.0, 2.4 * len(modes) + 0.6), sharex=True,
                             sharey=True, squeeze=False)
    for ax, mode in zip(axes[:, 0], modes):
        ts = series[mode]
        t = ts["t_s"]
        for i, (a, b) in enumerate(flag_spans(t, ts["in_gap"])):
            ax.axvspan(a, b, color="0.85", label="in gap" if i == 0 else None)
        ax.axhline(0.0, color="0.5", lw=0.7)
        ax.plot(t, ts[column], color=COLOURS[mode], lw=1.3, label="ground truth")
        valid = (ts["vis_valid"] > 0.5) & np.isfinite(ts[vision_column])
        if np.any(valid):
            ax.plot(t[valid], ts[vision_column][valid], ls="none", marker=".", ms=2.5, color="0.2",
                    label="vision (valid)")
        ax.set_ylabel(f"{mode}: {ylabel}")
        ax.legend(loc="upper right", fontsize=7)
        ax.grid(alpha=0.3)
    axes[-1, 0].set_xlabel("time [s]")
    fig.suptitle(f"Participant {participant}: {ylabel} over time")
    return _save(fig, out_path)


def plot_paired(ax, mc: np.ndarray, cc: np.ndarray, title: str, ylabel: str, note: str = "") -> None:
    """Each participant's MC and CC value joined by a line, a box plot of each condition
    beside its column (the paper's Fig. 12 layout)."""
    ok = np.isfinite(mc) & np.isfinite(cc)
    for a, b in zip(mc[ok], cc[ok]):
        ax.plot([0.0, 1.0], [a, b], color="0.6", lw=0.9, zorder=1)
    ax.scatter(np.zeros(ok.sum()), mc[ok], color=COLOURS["MC"], zorder=2, s=18)
    ax.scatter(np.ones(ok.sum()), cc[ok], color=COLOURS["CC"], zorder=2, s=18)
    if ok.sum() >= 1:
        bp = ax.boxplot([mc[ok], cc[ok]], positions=[-0.3, 1.3], widths=0.2, patch_artist=True,
                        showmeans=True, meanprops=dict(marker="D", mfc="white", mec="k", ms=4))
        for patch, mode in zip(bp["boxes"], ("MC", "CC")):
            patch.set_facecolor(COLOURS[mode])
            patch.set_alpha(0.35)
    ax.set_xticks([0.0, 1.0], ["MC", "CC"])
    ax.set_xlim(-0.6, 1.6)
    ax.set_title(title, fontsize=10)
    ax.set_ylabel(ylabel)
    ax.grid(axis="y", alpha=0.3)
    if note:
        ax.text(0.5, -0.16, note, transform=ax.transAxes, ha="center", va="top", fontsize=7, color="0.25")


def plot_paired_panels(panels: list[dict], suptitle: str, out_path: Path) -> Path:
    """Side-by-side ``plot_paired`` panels; each panel dict has mc, cc, title, ylabel, note."""
    fig, axes = plt.subplots(1, len(panels), figsize=(4.2 * len(panels), 4.4), squeeze=False)
    for ax, p in zip(axes[0], panels):
        plot_paired(ax, np.asarray(p["mc"], float), np.asarray(p["cc"], float), p["title"], p["ylabel"],
                    p.get("note", ""))
    fig.suptitle(suptitle)
    return _save(fig, out_path)


def _save(fig, out_path: Path) -> Path:
    out_path = Path(out_path)
    out_path.parent.mkdir(parents=True, exist_ok=True)
    fig.tight_layout()
    fig.savefig(out_path, dpi=DPI)
    plt.close(fig)
    return out_path
