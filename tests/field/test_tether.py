"""The tether as two network namespaces (tests/field/tether.py), shaped with the shipped
deploy/tether/tether-qos.sh: one CC trial of u_path unshaped (the baseline), at 10, 3 and
1 Mbit/s, each with the link cut for 3 s in mid-trial (the baseline too, so that the RMSE
comparison is the bandwidth's: the cut alone, the vehicle coasting in failsafe and recovering
just before gap B, cost 1.38x and 1.43x at 3 Mbit/s, 1.28x at 10, with the world-frame current
estimate against an uncut baseline), and at 10 Mbit/s with 1 % and 5 %
of the packets lost on send (Cyclone's Internal/Test/XmitLossiness, every process of both
sides). The issue's targets are the bounds, except where a figure says otherwise:
- commands p99 <= 20 ms at every rate; no deadline missed outside the cuts (100 ms each:
  a 3 s cut misses about 30);
- valid path observations >= 10 Hz at 3 Mbit/s and >= 5 Hz at 1 Mbit/s;
- RMSE e2 at 3 Mbit/s within 1.5x of the unshaped trial (with the same cut) of the same run;
- cut -> failsafe in vehicle/state <= 300 ms, link back -> commands within 1 s;
- under loss: deadline misses < 1 % of the commands, the trial completes, vision keeps a rate
  (>= 5 Hz at 5 %: the stream steps down to frames with fewer fragments, it does not stop).
Every figure is printed, so a run shows how close to its bound it is."""
import os
import sys
import tempfile
import unittest

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import tether  # noqa: E402

RATES = (0.0, 10.0, 3.0, 1.0)  # Mbit/s; 0 = unshaped, the baseline
LOSSES = (10, 50)  # per mille, at 10 Mbit/s


def show(label: str, res: tether.Result) -> None:
    t = res.trial
    print(label, {"rmse_e2_m": round(t.get("rmse_e2_m", float("nan")), 4),
                  "assist": round(t.get("assist_active_fraction", float("nan")), 2),
                  **{k: round(v, 2) if isinstance(v, float) else v for k, v in res.figures.items()}}, flush=True)


class Tether(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        tether.skip_unless_runnable()
        cls.dir = tempfile.mkdtemp(prefix="cohelm-tether-test-")
        cls.rate = {}
        for r in RATES:
            cls.rate[r] = tether.run_trial(r or None, True, os.path.join(cls.dir, f"rate_{r:g}"))
            show(f"{r:g} Mbit/s" if r else "unshaped", cls.rate[r])
        cls.loss = {}
        for pm in LOSSES:
            cls.loss[pm] = tether.run_trial(10.0, False, os.path.join(cls.dir, f"loss_{pm}"), loss_permille=pm)
            show(f"10 Mbit/s, {pm / 10:g} % loss", cls.loss[pm])

    def test_every_trial_completes_with_the_assistance_on(self):
        for label, res in [*self.rate.items(), *self.loss.items()]:
            t = res.trial
            self.assertTrue(t["completed"], (label, t))
            self.assertGreater(t["assist_active_fraction"], 0.6, (label, t))

    def test_commands_keep_their_latency_at_every_rate(self):
        for r in RATES[1:]:
            f = self.rate[r].figures
            self.assertLessEqual(f["command_p99_ms"], 20.0, (r, f))
            # the 3 s cut misses deadlines (100 ms each): about 30, nothing else
            self.assertLessEqual(f["command_deadline_missed"], 33, (r, f))
            # commands stamped during the cut are queued on the surface side and delivered
            # when the link returns, at most as old as the cut
            self.assertLessEqual(f["cut_backlog_max_age_ms"], 3500.0, (r, f))

    def test_vision_keeps_a_usable_rate(self):
        self.assertGreaterEqual(self.rate[3.0].figures["valid_path_hz"], 10.0, self.rate[3.0].figures)
        self.assertGreaterEqual(self.rate[1.0].figures["valid_path_hz"], 5.0, self.rate[1.0].figures)
        for r in RATES[1:]:
            f = self.rate[r].figures
            self.assertLessEqual(f["camera_kbit_s"], 1000.0 * r, (r, f))

    def test_the_trial_at_3_mbit_is_as_good_as_unshaped(self):
        base, narrow = self.rate[0.0].trial["rmse_e2_m"], self.rate[3.0].trial["rmse_e2_m"]
        self.assertLessEqual(narrow, 1.5 * base, (narrow, base))

    def test_a_cut_sets_the_failsafe_and_the_link_back_clears_it(self):
        for r in RATES[1:]:
            f = self.rate[r].figures
            self.assertLessEqual(f["cut_to_failsafe_ms"], 300.0, (r, f))
            self.assertLessEqual(f["back_to_command_ms"], 1000.0, (r, f))
            self.assertLessEqual(f["back_to_failsafe_clear_ms"], 1000.0, (r, f))

    def test_loss_costs_video_rate_not_commands(self):
        for pm, res in self.loss.items():
            f = res.figures
            self.assertLess(f["command_deadline_missed"], 0.01 * f["commands"], (pm, f))
            self.assertGreaterEqual(f["valid_path_hz"], 5.0, (pm, f))
        self.assertLessEqual(self.loss[50].figures["valid_path_hz"], self.rate[10.0].figures["valid_path_hz"] + 2.0)


if __name__ == "__main__":
    unittest.main()
