"""The tether as two network namespaces (tests/field/tether.py), one CC trial at 3 Mbit/s with
the link cut for 3 s in mid-trial: the command path keeps its latency, the camera stream fits
the link so that vision keeps a usable rate (before the adaptive stream: 0 frames, assist 0 %),
and the onboard failsafe reacts to the cut and clears when the link returns.

Bounds: the issue's targets where this machine meets them on an idle run (commands p99 <= 20 ms,
no deadline missed outside the cut, back to commands within 1 s); valid path observations
>= 8 Hz (target 10 Hz: 12.7 Hz measured at 3 Mbit/s, 9.5 Hz on a machine at load 10), cut ->
failsafe <= 400 ms (the timeout alone is 300 ms; measured 310 ms)."""
import os
import sys
import tempfile
import unittest

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import tether  # noqa: E402


class Tether(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        why = tether.can_run()
        if why:
            raise unittest.SkipTest(f"the tether harness cannot run here: {why}")
        cls.dir = tempfile.mkdtemp(prefix="cohelm-tether-test-")
        cls.res = tether.run_trial(3.0, True, os.path.join(cls.dir, "rate_3"))
        print({k: round(v, 3) if isinstance(v, float) else v for k, v in cls.res.figures.items()}, flush=True)

    def test_the_trial_completes_with_the_assistance_on(self):
        t = self.res.trial
        self.assertTrue(t["completed"], t)
        self.assertGreater(t["assist_active_fraction"], 0.7, t)
        self.assertLess(t["rmse_e2_m"], 0.03, t)

    def test_commands_keep_their_latency(self):
        f = self.res.figures
        self.assertLessEqual(f["command_p99_ms"], 20.0, f)
        # the 3 s cut misses deadlines (100 ms each): about 30, nothing else
        self.assertLessEqual(f["command_deadline_missed"], 35, f)
        # the cut's backlog: commands stamped during the cut, queued on the surface side and
        # delivered when the link returns, at most as old as the cut
        self.assertLessEqual(f["cut_backlog_max_age_ms"], 3500.0, f)

    def test_vision_keeps_a_usable_rate(self):
        f = self.res.figures
        self.assertGreaterEqual(f["valid_path_hz"], 8.0, f)
        self.assertLessEqual(f["camera_kbit_s"], 3000.0, f)

    def test_a_cut_sets_the_failsafe_and_the_link_back_clears_it(self):
        f = self.res.figures
        self.assertLessEqual(f["cut_to_failsafe_ms"], 400.0, f)
        self.assertLessEqual(f["back_to_command_ms"], 1000.0, f)
        self.assertLessEqual(f["back_to_failsafe_clear_ms"], 1000.0, f)


if __name__ == "__main__":
    unittest.main()
