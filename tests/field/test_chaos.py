"""Crashes across the tether (tests/field/chaos.py): each service SIGKILLed at a random moment
of a CC trial over the shaped tether (10 Mbit/s, deploy/tether/tether-qos.sh) and restarted
as the systemd unit would (RestartSec 100 ms; control kept down 1 s, longer than the command
timeout). Bounds are the issue's: the command path gone -> zero setpoints at the vehicle within
300 ms; no non-finite value reaches a thruster; every restarted service re-discovers and the
loop resumes (bounded here at 5 s; measured 0.01-0.6 s); the recorder loses at most 1 s."""
import os
import sys
import tempfile
import unittest

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import chaos  # noqa: E402
import tether  # noqa: E402


class Chaos(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        tether.skip_unless_runnable()
        seed = int(os.environ.get("COHELM_CHAOS_SEED", "1"))
        cls.f = chaos.run(tempfile.mkdtemp(prefix="cohelm-chaos-test-"), seed=seed)
        print(cls.f, flush=True)

    def test_the_trial_completes_and_every_service_is_back(self):
        self.assertTrue(self.f["trial_completed"], self.f)
        self.assertTrue(self.f["services_alive_at_end"], self.f)

    def test_nothing_non_finite_reaches_a_thruster(self):
        self.assertEqual(self.f["command_nonfinite"], 0, self.f)
        self.assertEqual(self.f["thrust_nonfinite"], 0, self.f)

    def test_the_command_path_gone_zeroes_the_vehicle_within_300_ms(self):
        self.assertLessEqual(self.f["control_kill_to_failsafe_ms"], 300.0, self.f)
        self.assertLessEqual(self.f["console_kill_to_zero_command_ms"], 300.0, self.f)

    def test_every_restarted_service_is_found_again(self):
        for k in ("control_restart_to_command_ms", "console_restart_to_nonzero_command_ms",
                  "vision_restart_to_valid_path_ms", "vehicle_io_restart_to_commands_applied_ms"):
            self.assertLessEqual(self.f[k], 5000.0, (k, self.f))

    def test_the_recorder_loses_at_most_a_second(self):
        self.assertLessEqual(self.f["recorder_gap_ms"], 1000.0, self.f)


if __name__ == "__main__":
    unittest.main()
