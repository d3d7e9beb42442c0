"""The latency budget of a recording: how long each hop from camera capture to the
thrusters took, per hop median / p99 / max.

A recording (services/recorder) is a folder of CSVs, one per topic, ``recv_ns`` (the
recorder's receipt, CLOCK_REALTIME) first and then every IDL field. All stamps are
CLOCK_REALTIME, so the hops are only meaningful when every service ran on one machine
(or on machines with synchronised clocks).

Hops (each row of the table), matched by the frame a sample came from:

- capture -> camera/image at the recorder: CameraImage.recv_ns - stamp_ns (render/encode
  and DDS to one subscriber; the sim's capture is the time of the state it renders)
- capture -> camera/image published (render, encode): CameraImage.src_ns - stamp_ns, where
  src_ns is the DDS source timestamp the writer's dds_write took (the recorder keeps it as
  the last column since this was added; older recordings lack the three src_ns hops)
- camera/image published -> at the recorder: recv_ns - src_ns
- camera/image published -> received by vision: PathObservation.frame_recv_ns minus the
  src_ns of its frame (matched by stamp and seq)
- capture -> received by vision: PathObservation.frame_recv_ns - frame_stamp_ns
- vision: received -> vision/path published: stamp_ns - frame_recv_ns (decode, tape, tags)
- vision/path -> control/command: the first command carrying the observation's frame
  (frame_stamp_ns, frame_seq) minus the observation's stamp_ns
- control/command -> applied by vehicle_io: VehicleState.command_applied_ns minus the stamp
  of the command with seq = command_seq (one sample per vehicle/state row)
- control/guidance -> at the recorder: HapticGuidance.recv_ns - stamp_ns (the console's
  1 kHz loop takes it within 1 ms more)
- capture -> control/command (total); capture -> applied (total, for the commands that were
  the first to use their frame and whose application a vehicle/state row reports)
"""

from __future__ import annotations

import csv
from dataclasses import dataclass
from pathlib import Path

import numpy as np


class LatencyError(Exception):
    """A recording that lacks a topic or a column the budget needs."""


@dataclass
class Hop:
    name: str
    ms: np.ndarray  # one value per matched sample, ms

    def stats(self) -> dict:
        if self.ms.size == 0:
            return {"hop": self.name, "n": 0, "p50_ms": float("nan"), "p99_ms": float("nan"),
                    "max_ms": float("nan")}
        return {"hop": self.name, "n": int(self.ms.size), "p50_ms": float(np.percentile(self.ms, 50)),
                "p99_ms": float(np.percentile(self.ms, 99)), "max_ms": float(self.ms.max())}


def recording_dir(run: Path) -> Path:
    """RUN/recording when it exists, else RUN itself (a bare recording folder)."""
    rec = run / "recording"
    return rec if (rec / "camera_image.csv").exists() else run


def read_columns(path: Path, columns: tuple[str, ...]) -> dict[str, np.ndarray]:
    """The named integer columns of one topic CSV (stamps are int64 ns)."""
    if not path.exists():
        raise LatencyError(f"{path}: missing (was the recorder running?)")
    with path.open(newline="") as f:
        rows = csv.reader(f)
        try:
            header = next(rows)
        except StopIteration as e:
            raise LatencyError(f"{path}: empty") from e
        missing = [c for c in columns if c not in header]
        if missing:
            raise LatencyError(f"{path}: no column {', '.join(missing)} (recorded by an older build?)")
        idx = [header.index(c) for c in columns]
        data: list[list[int]] = [[] for _ in columns]
        for line_no, row in enumerate(rows, start=2):
            try:
                for k, i in enumerate(idx):
                    data[k].append(int(row[i]))
            except (ValueError, IndexError) as e:
                raise LatencyError(f"{path}:{line_no}: column {columns[k]}: not an integer") from e
    return {c: np.asarray(v, dtype=np.int64) for c, v in zip(columns, data)}


def _first_by_key(keys: np.ndarray, values: np.ndarray) -> dict:
    """key -> value of its first row (rows in recording order)."""
    out: dict = {}
    for k, v in zip(keys.tolist(), values.tolist()):
        out.setdefault(k, v)
    return out


def hops(rec: Path) -> list[Hop]:
    cam = read_columns(rec / "camera_image.csv", ("recv_ns", "stamp_ns"))
    try:
        cam_src = read_columns(rec / "camera_image.csv", ("stamp_ns", "seq", "src_ns"))
    except LatencyError:
        cam_src = None  # recorded before the recorder kept the source timestamp
    obs = read_columns(rec / "vision_path.csv", ("stamp_ns", "frame_stamp_ns", "frame_seq", "frame_recv_ns"))
    cmd = read_columns(rec / "control_command.csv", ("stamp_ns", "seq", "frame_stamp_ns", "frame_seq"))
    gd = read_columns(rec / "control_guidance.csv", ("recv_ns", "stamp_ns"))
    st = read_columns(rec / "vehicle_state.csv", ("command_seq", "command_applied_ns"))
    ms = 1e-6

    out = [Hop("capture -> camera/image at the recorder", (cam["recv_ns"] - cam["stamp_ns"]) * ms)]
    got = (obs["frame_recv_ns"] > 0) & (obs["frame_stamp_ns"] > 0)
    if cam_src is not None:
        ok = cam_src["src_ns"] > 0
        out.append(Hop("capture -> camera/image published (render, encode)",
                       (cam_src["src_ns"] - cam_src["stamp_ns"])[ok] * ms))
        out.append(Hop("camera/image published -> at the recorder", (cam["recv_ns"] - cam_src["src_ns"])[ok] * ms))
        src_of = {(st, sq): src for st, sq, src in zip(cam_src["stamp_ns"].tolist(), cam_src["seq"].tolist(),
                                                       cam_src["src_ns"].tolist()) if src > 0}
        to_vision = [r - src_of[(st, sq)] for st, sq, r, g in zip(obs["frame_stamp_ns"].tolist(),
                                                                   obs["frame_seq"].tolist(),
                                                                   obs["frame_recv_ns"].tolist(), got.tolist())
                     if g and (st, sq) in src_of]
        out.append(Hop("camera/image published -> received by vision", np.asarray(to_vision, dtype=np.float64) * ms))
    out.append(Hop("capture -> received by vision", (obs["frame_recv_ns"] - obs["frame_stamp_ns"])[got] * ms))
    out.append(Hop("vision: received -> vision/path", (obs["stamp_ns"] - obs["frame_recv_ns"])[got] * ms))

    # The first command that used each observation's frame.
    first_cmd: dict = {}
    for t, fstamp, fseq in zip(cmd["stamp_ns"].tolist(), cmd["frame_stamp_ns"].tolist(),
                               cmd["frame_seq"].tolist()):
        if fstamp > 0:
            first_cmd.setdefault((fstamp, fseq), t)
    obs_to_cmd, cap_to_cmd = [], []
    for stamp, fstamp, fseq in zip(obs["stamp_ns"].tolist(), obs["frame_stamp_ns"].tolist(),
                                   obs["frame_seq"].tolist()):
        c = first_cmd.get((fstamp, fseq)) if fstamp > 0 else None
        if c is None:
            continue
        obs_to_cmd.append(c - stamp)
        cap_to_cmd.append(c - fstamp)
    out.append(Hop("vision/path -> control/command", np.asarray(obs_to_cmd, dtype=np.float64) * ms))

    cmd_stamp = _first_by_key(cmd["seq"], cmd["stamp_ns"])
    # Commands that were the first to use their frame: only for those is capture -> applied
    # the frame's own latency (later commands, triggered by operator input or the floor,
    # carry an older frame).
    first_of_frame = {}
    seen_frames = set()
    for seq, t, fstamp, fseq in zip(cmd["seq"].tolist(), cmd["stamp_ns"].tolist(),
                                    cmd["frame_stamp_ns"].tolist(), cmd["frame_seq"].tolist()):
        if fstamp > 0 and (fstamp, fseq) not in seen_frames:
            seen_frames.add((fstamp, fseq))
            first_of_frame[seq] = fstamp
    applied, cap_to_applied = [], []
    seen = set()
    for seq, t in zip(st["command_seq"].tolist(), st["command_applied_ns"].tolist()):
        if t <= 0 or seq in seen or seq not in cmd_stamp:
            continue
        seen.add(seq)
        applied.append(t - cmd_stamp[seq])
        if seq in first_of_frame:
            cap_to_applied.append(t - first_of_frame[seq])
    out.append(Hop("control/command -> applied by vehicle_io", np.asarray(applied, dtype=np.float64) * ms))
    out.append(Hop("control/guidance -> at the recorder", (gd["recv_ns"] - gd["stamp_ns"]) * ms))
    out.append(Hop("capture -> control/command (total)", np.asarray(cap_to_cmd, dtype=np.float64) * ms))
    out.append(Hop("capture -> applied (total)", np.asarray(cap_to_applied, dtype=np.float64) * ms))
    return out


def markers(rec: Path) -> list[tuple[int, int]]:
    """The pilot's markers (issue 20): (marker number, recv_ns) of each operator/input sample
    where marker_count steps up. Empty when the recording has no operator/input, or one from
    a build before the field (no marker_count column)."""
    path = rec / "operator_input.csv"
    try:
        cols = read_columns(path, ("recv_ns", "marker_count"))
    except LatencyError:
        return []
    out = []
    last = None
    for t, n in zip(cols["recv_ns"], cols["marker_count"]):
        if last is not None and n > last:
            out.append((int(n), int(t)))
        last = n if last is None else max(last, n)
    return out


def markers_line(rec: Path, t0_ns: int | None = None) -> str:
    """'markers: none' or 'markers: 2 (#1 at 12.30 s, #2 at 15.10 s)', seconds from t0_ns
    (default: the first operator/input sample)."""
    m = markers(rec)
    if not m:
        return "markers: none\n"
    if t0_ns is None:
        t0_ns = int(read_columns(rec / "operator_input.csv", ("recv_ns",))["recv_ns"][0])
    return f"markers: {len(m)} (" + ", ".join(f"#{n} at {(t - t0_ns) * 1e-9:.2f} s" for n, t in m) + ")\n"


def table(hop_list: list[Hop]) -> str:
    """A markdown table: hop, n, median, p99, max."""
    lines = ["| hop | n | median ms | p99 ms | max ms |", "|---|---|---|---|---|"]
    for h in hop_list:
        s = h.stats()
        lines.append(f"| {s['hop']} | {s['n']} | {s['p50_ms']:.2f} | {s['p99_ms']:.2f} | {s['max_ms']:.2f} |")
    return "\n".join(lines) + "\n"


def plot(hop_list: list[Hop], path: Path) -> None:
    """Box plot (whiskers at p1/p99) of every hop, one row each, on a log axis."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    shown = [h for h in hop_list if h.ms.size > 0]
    fig, ax = plt.subplots(figsize=(8, 0.5 * len(shown) + 1.2))
    ax.boxplot([np.clip(h.ms, 1e-3, None) for h in shown], vert=False, whis=(1, 99), showfliers=False,
               labels=[h.name for h in shown])
    ax.set_xscale("log")
    ax.set_xlabel("latency, ms (box: quartiles, whiskers: p1-p99)")
    ax.invert_yaxis()
    ax.grid(True, axis="x", which="both", alpha=0.3)
    fig.tight_layout()
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=100)
    plt.close(fig)
