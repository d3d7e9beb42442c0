"""The latency budget (cohelm_analysis.latency, tools/latency.py) on a small synthetic
recording whose every hop is known: frames captured every 33 ms, received by vision
2 ms later (published by the camera 0.6 ms after capture), observations 3 ms after that, the first command 0.5 ms later (and a second,
operator-triggered one carrying the same frame 5 ms later), applied 4 ms after it."""

import csv
import json
import subprocess
import tempfile
import unittest
from pathlib import Path

import numpy as np
from analysis_test_paths import PYTHON, TOOLS_DIR
from cohelm_analysis import latency

MS = 1_000_000
T0 = 1_797_000_000_000_000_000
N = 50


def write(path: Path, header, rows):
    with path.open("w", newline="") as f:
        w = csv.writer(f)
        w.writerow(header)
        w.writerows(rows)


def make_recording(root: Path, drop_column: str | None = None, with_src: bool = True) -> Path:
    rec = root / "recording"
    rec.mkdir()
    cam, obs, cmd, gd, st = [], [], [], [], []
    seq = 0
    for i in range(N):
        cap = T0 + i * 33 * MS
        cam.append([cap + 1 * MS, cap, i, cap + 6 * MS // 10])
        recv = cap + 2 * MS
        pub = recv + 3 * MS
        obs.append([pub + 100, pub, cap, i, recv])
        seq += 1
        first = pub + MS // 2
        cmd.append([first + 100, first, seq, cap, i])
        gd.append([first + MS // 5, first])
        st.append([seq, first + 4 * MS])  # the first command's application
        seq += 1
        cmd.append([first + 5 * MS + 100, first + 5 * MS, seq, cap, i])  # same frame, later
        st.append([seq, first + 9 * MS])
    if with_src:
        write(rec / "camera_image.csv", ["recv_ns", "stamp_ns", "seq", "src_ns"], cam)
    else:  # a recording made before the recorder kept the source timestamp
        write(rec / "camera_image.csv", ["recv_ns", "stamp_ns", "seq"], [r[:3] for r in cam])
    obs_header = ["recv_ns", "stamp_ns", "frame_stamp_ns", "frame_seq", "frame_recv_ns"]
    if drop_column:
        i = obs_header.index(drop_column)
        obs_header.pop(i)
        obs = [r[:i] + r[i + 1:] for r in obs]
    write(rec / "vision_path.csv", obs_header, obs)
    write(rec / "control_command.csv", ["recv_ns", "stamp_ns", "seq", "frame_stamp_ns", "frame_seq"], cmd)
    write(rec / "control_guidance.csv", ["recv_ns", "stamp_ns"], gd)
    write(rec / "vehicle_state.csv", ["command_seq", "command_applied_ns"], st)
    return rec


class Budget(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()
        self.root = Path(self.tmp.name)

    def tearDown(self):
        self.tmp.cleanup()

    def test_every_hop_is_measured_from_its_own_stamps(self):
        make_recording(self.root)
        hops = {h.name: h.stats() for h in latency.hops(latency.recording_dir(self.root))}
        expect = {
            "capture -> camera/image at the recorder": 1.0,
            "capture -> camera/image published (render, encode)": 0.6,
            "camera/image published -> at the recorder": 0.4,
            "camera/image published -> received by vision": 1.4,
            "capture -> received by vision": 2.0,
            "vision: received -> vision/path": 3.0,
            "vision/path -> control/command": 0.5,  # the first command of the frame only
            "control/command -> applied by vehicle_io": 4.0,
            "control/guidance -> at the recorder": 0.2,
            "capture -> control/command (total)": 5.5,
            "capture -> applied (total)": 9.5,  # not the later command's 18.5 ms
        }
        self.assertEqual(set(hops), set(expect))
        for name, ms in expect.items():
            s = hops[name]
            self.assertAlmostEqual(s["p50_ms"], ms, places=6, msg=name)
            self.assertAlmostEqual(s["max_ms"], ms, places=6, msg=name)
        self.assertEqual(hops["vision/path -> control/command"]["n"], N)
        self.assertEqual(hops["control/command -> applied by vehicle_io"]["n"], 2 * N)  # both commands, 4 ms each
        self.assertEqual(hops["capture -> applied (total)"]["n"], N)

    def test_an_older_recording_without_source_stamps_has_the_other_hops(self):
        make_recording(self.root, with_src=False)
        hops = {h.name: h.stats() for h in latency.hops(latency.recording_dir(self.root))}
        self.assertEqual(len(hops), 8)
        self.assertNotIn("camera/image published -> received by vision", hops)
        self.assertAlmostEqual(hops["capture -> received by vision"]["p50_ms"], 2.0, places=6)

    def test_percentiles_and_table(self):
        h = latency.Hop("x", np.arange(1, 101, dtype=float))
        s = h.stats()
        self.assertAlmostEqual(s["p50_ms"], 50.5)
        self.assertAlmostEqual(s["p99_ms"], 99.01)
        self.assertEqual(s["max_ms"], 100.0)
        text = latency.table([h, latency.Hop("empty", np.zeros(0))])
        self.assertIn("| x | 100 | 50.50 | 99.01 | 100.00 |", text)
        self.assertIn("| empty | 0 | nan |", text)

    def test_a_missing_column_is_named(self):
        make_recording(self.root, drop_column="frame_recv_ns")
        with self.assertRaisesRegex(latency.LatencyError, r"vision_path.csv: no column frame_recv_ns"):
            latency.hops(latency.recording_dir(self.root))

    def test_cli_prints_the_table_writes_plot_and_json_and_exits_2_on_bad_input(self):
        make_recording(self.root)
        png, js = self.root / "lat.png", self.root / "lat.json"
        r = subprocess.run([PYTHON, str(TOOLS_DIR / "latency.py"), str(self.root), "--plot", str(png),
                            "--json", str(js)], capture_output=True, text=True, timeout=60)
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertIn("| capture -> control/command (total) | 50 | 5.50 | 5.50 | 5.50 |", r.stdout)
        self.assertIn("markers: none", r.stdout, "no operator/input recorded")
        self.assertGreater(png.stat().st_size, 1000)
        self.assertEqual(len(json.loads(js.read_text())), 11)
        r = subprocess.run([PYTHON, str(TOOLS_DIR / "latency.py"), str(self.root / "nothing")],
                           capture_output=True, text=True, timeout=60)
        self.assertEqual(r.returncode, 2)
        self.assertIn("latency: error:", r.stderr)
        self.assertIn("camera_image.csv: missing", r.stderr)

    def test_markers_are_where_marker_count_steps_up(self):
        rec = make_recording(self.root)
        # operator/input at 100 Hz; the pilot presses the marker at 1.0 s and 2.5 s.
        rows = [[T0 + i * 10 * MS, i + 1, (i >= 100) + (i >= 250)] for i in range(300)]
        write(rec / "operator_input.csv", ["recv_ns", "seq", "marker_count"], rows)
        self.assertEqual(latency.markers(rec), [(1, T0 + 1000 * MS), (2, T0 + 2500 * MS)])
        self.assertEqual(latency.markers_line(rec), "markers: 2 (#1 at 1.00 s, #2 at 2.50 s)\n")
        r = subprocess.run([PYTHON, str(TOOLS_DIR / "latency.py"), str(self.root)], capture_output=True, text=True,
                           timeout=60)
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertIn("markers: 2 (#1 at 1.00 s, #2 at 2.50 s)", r.stdout)
        # A recording from before the field: no column, no markers, no error.
        write(rec / "operator_input.csv", ["recv_ns", "seq"], [[T0, 1]])
        self.assertEqual(latency.markers(rec), [])


if __name__ == "__main__":
    unittest.main()
