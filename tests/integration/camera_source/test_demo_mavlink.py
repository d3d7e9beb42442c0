"""./cohelm demo --backend mavlink in its short form: the same demo (MC then CC, summary.json,
report) with vehicle_io talking MAVLink to the ArduSub stand-in and vision fed from the
stand-in's H.264 RTP stream through camera_source. CC must still beat MC on lateral RMSE,
and every process must stop cleanly.

The margin is the sim backend's (it_demo: CC/MC e2 < 0.5, e3 < 0.6). A stock BlueROV2 has no
velocity control, so vehicle_io sends feed-forward thrust without velocity feedback; with
the damping alone in it the hull slipped sideways in the turns and lagged seconds behind a
sway command, and CC/MC was 0.72 (world-frame current estimate off) or 1.9 (on). With the
whole inverse hull model along a 0.3 s velocity reference (services/vehicle_io/README.md),
measured on s_curve, participant 1, the default law, 2 runs at load 4.7-5.3: CC/MC e2 0.19
and 0.22, e3 0.30 and 0.32 (MC e2 0.044-0.045 m, CC 0.0084-0.0098 m)."""
import json
import math
import os
import subprocess
import tempfile
import unittest
from pathlib import Path

ROOT = Path(os.environ["COHELM_SOURCE_DIR"])
BIN = Path(os.environ["COHELM_BIN_DIR"])
CC_OVER_MC_MAX = {"rmse_e2_m": 0.5, "rmse_e3_rad": 0.6}


class DemoMavlink(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.TemporaryDirectory(prefix="cohelm_demo_mavlink_")
        cls.run_dir = Path(cls.tmp.name) / "run"
        env = dict(os.environ, COHELM_BUILD_DIR=str(BIN.parent))
        p = subprocess.run([str(ROOT / "tools" / "demo.sh"), "--backend", "mavlink", "--scenario", "s_curve", "--out",
                            str(cls.run_dir)], cwd=ROOT, env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                           text=True, timeout=400)
        cls.rc, cls.out = p.returncode, p.stdout
        print(cls.out[-3000:])

    @classmethod
    def tearDownClass(cls):
        cls.tmp.cleanup()

    def test_demo_succeeds_and_every_process_exits_0(self):
        self.assertEqual(self.rc, 0, self.out[-2000:])
        logs = self.run_dir / "logs"
        for svc in ("vehicle_io", "camera_source", "vision", "control", "haptic_console", "recorder"):
            self.assertIn("stopped (exit 0)", (logs / f"{svc}.log").read_text(errors="replace"), svc)
        self.assertIn("stopping: MANUAL_CONTROL accepted", (logs / "ardusub_sim.log").read_text(errors="replace"))
        self.assertIn("backend mavlink", (logs / "vehicle_io.log").read_text(errors="replace"))

    def test_both_trials_reach_the_goal_and_cc_beats_mc(self):
        self.assertEqual(self.rc, 0, self.out[-2000:])
        summary = json.loads((self.run_dir / "summary.json").read_text())
        self.assertEqual([t["mode"] for t in summary], ["MC", "CC"])
        for t in summary:
            self.assertTrue(t["completed"], t)
            self.assertTrue(math.isfinite(t["rmse_e2_m"]))
        live = {t["mode"]: t for t in summary}
        for key, most in CC_OVER_MC_MAX.items():
            r = live["CC"][key] / live["MC"][key]
            print(f"mavlink demo CC/MC {key}: {r:.3f} (MC {live['MC'][key]:.4f}, CC {live['CC'][key]:.4f}; "
                  f"at most {most})")
            self.assertLess(r, most)
        self.assertGreater(live["CC"]["assist_active_fraction"], 0.5)

    def test_vision_saw_the_stream(self):
        self.assertEqual(self.rc, 0)
        meta = json.loads((self.run_dir / "recording" / "meta.json").read_text())
        for topic in ("camera/image", "camera/status", "vision/path", "sim/truth", "vehicle/state"):
            self.assertGreater(meta["samples"][topic], 0, topic)


if __name__ == "__main__":
    unittest.main()
