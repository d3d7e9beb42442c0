// The lateral axis in closed loop: stick model + haptic controller at 1 kHz.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <string>

#include "services/haptic_console/core/arm.hpp"
#include "services/haptic_console/core/console.hpp"
#include "services/haptic_console/core/haptic_controller.hpp"
#include "services/haptic_console/core/stick_model.hpp"

namespace hc = cohelm::haptic_console;

namespace {

constexpr double kDt = 1e-3;

struct StepResponse {
  double overshoot_rad{0.0};  ///< beyond the target, in the direction of the step
  double settle_s{-1.0};      ///< last time |phi - target| left the band
  double final_err_rad{0.0};
  double late_peak_to_peak_rad{0.0};  ///< over the last second: sustained oscillation
  double late_max_err_rad{0.0};       ///< max |phi - target| over the last 0.5 s
  double earlier_max_err_rad{0.0};    ///< the same over [end - 1.5 s, end - 1 s]
};

/// Guidance always fresh and active (blend 1) toward phi_d from t = 0 with the stick at
/// rest at 0; the hand is passive (optionally damping + inertia, no stiffness).
StepResponse step_response(double phi_d, double kp, double kd, double hand_damping, double hand_inertia,
                           double band_rad, double duration_s = 3.0, double kd_floor = 0.2) {
  hc::ConsoleParams cp;
  cp.haptic.kd_min_n_s_rad = kd_floor;
  hc::SimConsole con(cp);
  StepResponse r;
  double late_min = 1e9, late_max = -1e9;
  // Half a second at phi_d = 0 first so the guidance has faded in fully before the step.
  constexpr double kPreroll = 0.5;
  const int n = static_cast<int>((kPreroll + duration_s) / kDt);
  double last_out = 0.0;
  for (int k = 0; k < n; ++k) {
    const double t_abs = k * kDt;
    const double t = t_abs - kPreroll;
    hc::ConsoleInputs in;
    in.t_s = t_abs;
    in.guidance = hc::GuidanceSample{t_abs, t < 0.0 ? 0.0 : phi_d, kp, kd, true, 1.0};
    in.hand_force_n = -hand_damping * con.stick().rate_rad_s;
    in.hand_inertia_kg_m2 = hand_inertia;
    const hc::ConsoleOutputs o = con.step(kDt, in);
    if (t < 0.0) continue;
    const double phi = o.stick.phi_rad;
    r.overshoot_rad = std::max(r.overshoot_rad, (phi - phi_d) * (phi_d > 0 ? 1.0 : -1.0));
    if (std::abs(phi - phi_d) > band_rad) last_out = t + kDt;
    if (t >= duration_s - 1.0) {
      late_min = std::min(late_min, phi);
      late_max = std::max(late_max, phi);
    }
    r.final_err_rad = phi - phi_d;
    if (t >= duration_s - 0.5) r.late_max_err_rad = std::max(r.late_max_err_rad, std::abs(phi - phi_d));
    if (t >= duration_s - 1.5 && t < duration_s - 1.0) {
      r.earlier_max_err_rad = std::max(r.earlier_max_err_rad, std::abs(phi - phi_d));
    }
  }
  r.settle_s = last_out;
  r.late_peak_to_peak_rad = late_max - late_min;
  return r;
}

}  // namespace

// Control's default gains (Kp 4 N/rad, Kd 0.1 N s/rad, raised to the console's damping
// floor 0.2 N s/rad), a 0.2 rad step of phi_d, no hand. Measured: settles into +-2 %
// (4 mrad) in 0.305 s, overshoot 5.5 mrad (2.8 %); without the floor the same step
// overshoots by 41 mrad (20 %).
TEST(HapticLoop, ControlDefaultGainsSettleAtTargetWithoutHand) {
  const StepResponse r = step_response(0.2, 4.0, 0.1, 0.0, 0.0, 0.004);
  RecordProperty("settle_s", std::to_string(r.settle_s));
  RecordProperty("overshoot_rad", std::to_string(r.overshoot_rad));
  EXPECT_LT(r.settle_s, 0.35);
  EXPECT_LT(r.overshoot_rad, 0.008);
  EXPECT_LT(std::abs(r.final_err_rad), 1e-5);  // the device spring is compensated at phi_d
  EXPECT_LT(r.late_peak_to_peak_rad, 1e-4);
  const StepResponse no_floor = step_response(0.2, 4.0, 0.1, 0.0, 0.0, 0.004, 3.0, 0.0);
  EXPECT_GT(no_floor.overshoot_rad, 0.03);
}

// The same with a passive hand on the grip (1 N s/rad damping, 3e-3 kg m^2, no stiffness):
// the hand's damping dominates, measured 1.53 s into +-2 %, no overshoot.
TEST(HapticLoop, ControlDefaultGainsSettleAtTargetWithPassiveHand) {
  const StepResponse r = step_response(-0.2, 4.0, 0.1, 1.0, 3e-3, 0.004);
  RecordProperty("settle_s", std::to_string(r.settle_s));
  RecordProperty("overshoot_rad", std::to_string(r.overshoot_rad));
  EXPECT_LT(r.settle_s, 1.8);
  EXPECT_LT(r.overshoot_rad, 0.002);
  EXPECT_LT(std::abs(r.final_err_rad), 1e-3);
  EXPECT_LT(r.late_peak_to_peak_rad, 3e-3);
}

// The console's own stiffer gains (Kp 15, Kd 0.55): measured 0.132 s, no overshoot.
TEST(HapticLoop, StiffGainsSettleFaster) {
  const StepResponse r = step_response(0.2, 15.0, 0.55, 0.0, 0.0, 0.004);
  RecordProperty("settle_s", std::to_string(r.settle_s));
  EXPECT_LT(r.settle_s, 0.2);
  EXPECT_LT(r.overshoot_rad, 0.002);
  EXPECT_LT(std::abs(r.final_err_rad), 1e-6);
}

// Every gain pair control may send, clamped to the device's range (Kp <= 40 N/rad, Kd in
// [0.2, 1.5] N s/rad), is stable at 1 kHz with and without a passive hand: no sustained
// oscillation (the error still shrinks at the end of 5 s, or is below 0.2 mrad), bounded
// overshoot. Measured worst cases: overshoot 37.9 mrad of the 0.15 rad step (Kp 40 with
// the damping floor), slowest settling into +-2 % 2.9 s for Kp >= 4; at Kp 2 with a hand
// the stick creeps (smoothed Coulomb friction) and has not settled after 5 s.
TEST(HapticLoop, WholeGainRangeIsStable) {
  double worst_os = 0.0;
  double worst_settle = 0.0;
  for (double kp : {2.0, 4.0, 10.0, 15.0, 25.0, 40.0, 80.0}) {
    for (double kd : {0.0, 0.1, 0.55, 1.0, 1.5, 3.0}) {
      for (int hand = 0; hand < 2; ++hand) {
        const StepResponse r = step_response(0.15, kp, kd, hand ? 1.0 : 0.0, hand ? 3e-3 : 0.0, 0.003, 5.0);
        SCOPED_TRACE(testing::Message() << "kp " << kp << " kd " << kd << " hand " << hand);
        worst_os = std::max(worst_os, r.overshoot_rad);
        EXPECT_LT(r.overshoot_rad, 0.045);
        EXPECT_TRUE(r.late_max_err_rad < 2e-4 || r.late_max_err_rad < 0.6 * r.earlier_max_err_rad)
            << r.late_max_err_rad << " vs " << r.earlier_max_err_rad;
        if (kp >= 4.0) {
          worst_settle = std::max(worst_settle, r.settle_s);
          EXPECT_LT(r.settle_s, 3.5);
        }
      }
    }
  }
  RecordProperty("worst_overshoot_rad", std::to_string(worst_os));
  RecordProperty("worst_settle_kp_ge_4_s", std::to_string(worst_settle));
}

// The hand wants +0.2 rad (arm impedance, actively engaged) while the guidance pulls to
// -0.25 rad: the motor saturates at -3.5 N, the hand pushes harder and, by correcting its
// set point, holds the stick where it wants. Measured after 2 s: error 0.55 mrad, hand
// force 3.6 N.
TEST(HapticLoop, HandAboveMotorSaturationHoldsTheStick) {
  hc::SimConsole con;
  hc::ArmImpedance arm;  // 30 N/rad, 1 N s/rad, 15 N max
  hc::ConsoleOutputs o;
  double hand = 0.0;
  for (int k = 0; k < 2000; ++k) {
    const double t = k * kDt;
    hand = arm.step(kDt, 0.2, 1.0, con.stick());
    hc::ConsoleInputs in;
    in.t_s = t;
    in.guidance = hc::GuidanceSample{t, -0.25, 15.0, 0.55, true, 1.0};
    in.hand_force_n = hand;
    in.hand_inertia_kg_m2 = arm.params().inertia_kg_m2;
    o = con.step(kDt, in);
  }
  RecordProperty("hold_error_rad", std::to_string(o.stick.phi_rad - 0.2));
  RecordProperty("hand_force_n", std::to_string(hand));
  EXPECT_NEAR(o.stick.phi_rad, 0.2, 0.002);
  EXPECT_DOUBLE_EQ(o.haptic.motor_force_n, -3.5);
  EXPECT_TRUE(o.haptic.saturated);
  EXPECT_GT(hand, 3.5);
  EXPECT_LT(hand, 5.0);
}

// A constant 5 N push (above the motor's 3.5 N) drives the stick against the stop, where
// it rests: the stop is inelastic and the travel is never exceeded.
TEST(HapticLoop, PushBeyondMotorReachesTheInelasticStop) {
  hc::SimConsole con;
  double max_phi = 0.0;
  hc::ConsoleOutputs o;
  for (int k = 0; k < 1000; ++k) {
    const double t = k * kDt;
    hc::ConsoleInputs in;
    in.t_s = t;
    in.guidance = hc::GuidanceSample{t, 0.0, 15.0, 0.55, true, 1.0};
    in.hand_force_n = 5.0;
    o = con.step(kDt, in);
    max_phi = std::max(max_phi, o.stick.phi_rad);
  }
  EXPECT_DOUBLE_EQ(max_phi, 0.35);
  EXPECT_DOUBLE_EQ(o.stick.phi_rad, 0.35);
  EXPECT_EQ(o.stick.rate_rad_s, 0.0);
  EXPECT_EQ(o.stick.at_limit, 1);
  EXPECT_DOUBLE_EQ(o.haptic.motor_force_n, -3.5);
}

// Guidance received once at t = 0 (active, phi_d 0.2) and never again: after the timeout
// (0.1 s) it is stale, its weight fades out within fade_time (0.25 s), and what remains is
// exactly the centring force; the stick returns to the centre.
TEST(HapticLoop, StaleGuidanceLeavesOnlyCentring) {
  hc::SimConsole con;
  const hc::GuidanceSample once{0.0, 0.2, 15.0, 0.55, true, 1.0};
  hc::ConsoleOutputs o;
  double peak_phi = 0.0;
  for (int k = 0; k < 3000; ++k) {
    const double t = k * kDt;
    hc::ConsoleInputs in;
    in.t_s = t;
    in.guidance = once;
    o = con.step(kDt, in);
    peak_phi = std::max(peak_phi, o.stick.phi_rad);
    if (t < 0.1) {
      EXPECT_TRUE(o.haptic.guidance_fresh) << t;
    }
    if (t > 0.101) {
      EXPECT_FALSE(o.haptic.guidance_fresh) << t;
    }
    if (t > 0.101 + 0.25 + 1e-3) {
      ASSERT_EQ(o.haptic.weight, 0.0) << t;
      ASSERT_DOUBLE_EQ(o.haptic.motor_force_n, o.haptic.centring_force_n) << t;
    }
  }
  EXPECT_GT(peak_phi, 0.02);  // the guidance did act while fresh
  EXPECT_LT(std::abs(o.stick.phi_rad), 1e-3);
}

// Guidance comes and goes every way it can (inactive, active with blend jumping 0 -> 1,
// stale, active again, blend dropping to 0, no sample at all) while the hand holds the
// stick deflected. Switching between guidance and centring without a fade would step the
// force by |F_g - F_c|, measured up to 3.6 N here; with the fade the largest change in one
// 1 ms cycle is 0.016 N (the fade alone allows (F_max + F_c,max) dt / fade_time = 0.022 N,
// plus the stick's own motion).
TEST(HapticLoop, ForceFadeHasNoStep) {
  hc::SimConsole con;
  double prev_f = 0.0;
  double max_df = 0.0;
  double max_switch_jump = 0.0;
  for (int k = 0; k < 6000; ++k) {
    const double t = k * kDt;
    hc::ConsoleInputs in;
    in.t_s = t;
    in.hand_force_n = 1.0;
    const int phase = static_cast<int>(t / 0.75);
    switch (phase) {
      case 0:
        in.guidance = hc::GuidanceSample{t, -0.2, 15.0, 0.55, false, 0.0};
        break;
      case 1:
        in.guidance = hc::GuidanceSample{t, -0.2, 15.0, 0.55, true, 1.0};
        break;  // blend jumps
      case 2:
        in.guidance = hc::GuidanceSample{1.5, -0.2, 15.0, 0.55, true, 1.0};
        break;  // goes stale
      case 3:
        in.guidance = hc::GuidanceSample{t, -0.2, 15.0, 0.55, true, 1.0};
        break;
      case 4:
        in.guidance = hc::GuidanceSample{t, -0.2, 15.0, 0.55, true, 0.0};
        break;  // blend drops
      case 5:
        in.guidance = hc::GuidanceSample{t, -0.2, 15.0, 0.55, true, 1.0};
        break;
      case 6:
        in.guidance = hc::GuidanceSample{t, -0.2, 15.0, 0.55, false, 1.0};
        break;  // inactive
      default:
        in.guidance = std::nullopt;
        break;  // none at all
    }
    const hc::ConsoleOutputs o = con.step(kDt, in);
    // The first half second is the stick starting to move under the hand, not a transition.
    if (t > 0.5) {
      max_df = std::max(max_df, std::abs(o.haptic.motor_force_n - prev_f));
      max_switch_jump =
          std::max(max_switch_jump, std::abs(o.haptic.guidance_force_n - o.haptic.centring_force_n));
    }
    prev_f = o.haptic.motor_force_n;
  }
  RecordProperty("max_step_change_n", std::to_string(max_df));
  RecordProperty("max_switch_jump_n", std::to_string(max_switch_jump));
  EXPECT_LT(max_df, 0.025);
  EXPECT_GT(max_switch_jump, 2.0);
}

// A device error releases all force at once and the guidance fades in again from 0 after.
TEST(HapticLoop, DeviceErrorReleasesAllForce) {
  hc::SimConsole con;
  hc::ConsoleOutputs o;
  for (int k = 0; k < 1500; ++k) {
    const double t = k * kDt;
    hc::ConsoleInputs in;
    in.t_s = t;
    in.guidance = hc::GuidanceSample{t, 0.3, 15.0, 0.55, true, 1.0};
    in.hand_force_n = -1.0;
    in.device_ok = k < 1000 || k >= 1200;
    o = con.step(kDt, in);
    if (k == 999) {
      ASSERT_GT(std::abs(o.haptic.motor_force_n), 1.0);
    }
    if (k >= 1000 && k < 1200) {
      ASSERT_EQ(o.haptic.motor_force_n, 0.0);
    }
    if (k == 1200) {
      EXPECT_LT(o.haptic.weight, 0.01);
    }
  }
  EXPECT_DOUBLE_EQ(o.haptic.weight, 1.0);
}

// A sample with a non-finite field is ignored, never rendered.
TEST(HapticLoop, NonFiniteGuidanceIsRejected) {
  hc::HapticController ctl;
  hc::StickState s{0.1, 0.0, 0};
  const hc::GuidanceSample bad{0.0, std::numeric_limits<double>::quiet_NaN(), 15.0, 0.55, true, 1.0};
  for (int k = 0; k < 500; ++k) {
    const hc::HapticOutput o = ctl.step(k * kDt, kDt, bad, s, true);
    ASSERT_TRUE(o.sample_rejected);
    ASSERT_TRUE(std::isfinite(o.motor_force_n));
    ASSERT_DOUBLE_EQ(o.motor_force_n, o.centring_force_n);
  }
}

// The stick model against closed forms. Viscous only: the rate decays with time constant
// J / (L c) = 1e-3 / (0.1 * 0.05) = 0.2 s. Smoothed Coulomb only: a force of half the
// Coulomb level gives the steady rate w_s atanh(0.5) (no stiction).
TEST(StickModel, MatchesClosedForms) {
  hc::StickParams p;
  p.coulomb_n = 0.0;
  p.spring_n_rad = 0.0;
  hc::StickModel m(p);
  m.reset({0.0, 1.0, 0});
  for (int k = 0; k < 200; ++k) m.step(kDt, {});
  EXPECT_NEAR(m.state().rate_rad_s, std::exp(-1.0), 2e-3);

  hc::StickParams q;
  q.viscous_n_s_rad = 0.0;
  q.spring_n_rad = 0.0;
  hc::StickModel c(q);
  for (int k = 0; k < 2000; ++k) c.step(kDt, {0.0, 0.5 * q.coulomb_n, 0.0});
  EXPECT_NEAR(c.state().rate_rad_s, q.coulomb_smoothing_rad_s * std::atanh(0.5), 1e-6);

  // A long dt is split into 1 ms substeps: the same result as stepping 1 ms at a time.
  hc::StickModel a(hc::StickParams{}), b(hc::StickParams{});
  a.reset({0.1, 0.0, 0});
  b.reset({0.1, 0.0, 0});
  a.step(0.01, {0.3, 0.0, 0.0});
  for (int k = 0; k < 10; ++k) b.step(kDt, {0.3, 0.0, 0.0});
  EXPECT_NEAR(a.state().phi_rad, b.state().phi_rad, 1e-12);
}
