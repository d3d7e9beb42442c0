"""The demo secured end to end (./cohelm demo --secure): fresh material from
tools/security.sh, every service and the trial runner as its own role over DDS Security on
loopback, one CC trial on s_curve that must complete with the assistance on, and a recording
of every stream (the recorder's least-privilege role reads them all)."""
import json
import os
import subprocess
import tempfile
import unittest
from pathlib import Path

ROOT = Path(os.environ["COHELM_SOURCE_DIR"])
BIN = Path(os.environ["COHELM_BIN_DIR"])
ROLES = ("vehicle_io", "vision", "control", "haptic_console", "recorder", "trial")


class SecureDemo(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.TemporaryDirectory(prefix="cohelm_secure_demo_")
        cls.run_dir = Path(cls.tmp.name) / "run"
        env = dict(os.environ, COHELM_BUILD_DIR=str(BIN.parent))
        env.pop("COHELM_SECURITY_DIR", None)
        p = subprocess.run([str(ROOT / "tools" / "demo.sh"), "--secure", "--modes", "CC", "--scenario", "s_curve",
                            "--out", str(cls.run_dir)], cwd=ROOT, env=env, stdout=subprocess.PIPE,
                           stderr=subprocess.STDOUT, text=True, timeout=300)
        cls.rc, cls.out = p.returncode, p.stdout
        print(cls.out[-3000:])

    @classmethod
    def tearDownClass(cls):
        cls.tmp.cleanup()

    def test_every_process_ran_secured_as_its_role_and_stopped_cleanly(self):
        self.assertEqual(self.rc, 0, self.out[-2000:])
        sec = self.run_dir / "security"
        for role in ROLES:
            log = (self.run_dir / "logs" / f"{role}.log").read_text(errors="replace")
            self.assertIn(f"secured as {role} from {sec}", log, role)
            self.assertIn("stopped (exit 0)", log, role)
        self.assertEqual((sec / "control" / "key.pem").stat().st_mode & 0o077, 0)

    def test_cc_trial_completes_with_assistance(self):
        summary = json.loads((self.run_dir / "summary.json").read_text())
        self.assertEqual([t["mode"] for t in summary], ["CC"])
        self.assertTrue(summary[0]["completed"], summary[0])
        self.assertGreater(summary[0]["assist_active_fraction"], 0.5)
        self.assertLess(summary[0]["rmse_e2_m"], 0.05)

    def test_recording_holds_every_stream(self):
        meta = json.loads((self.run_dir / "recording" / "meta.json").read_text())
        for topic in ("camera/image", "vehicle/state", "vision/path", "operator/input", "control/command",
                      "control/status", "control/guidance", "sim/truth", "trial/event", "mission/path"):
            self.assertGreater(meta["samples"].get(topic, 0), 0, topic)


if __name__ == "__main__":
    unittest.main()
