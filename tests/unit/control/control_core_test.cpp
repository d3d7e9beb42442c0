// ControlCore: modes, reasons, dead man, hand-over continuity, input validation.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <stdexcept>
#include <vector>

#include "common/stickmap/guidance_range.hpp"
#include "services/control/core/control_core.hpp"
#include "services/control/core/stick_map.hpp"
#include "tests/unit/control/kinematics.hpp"

namespace cohelm::control {
namespace {

using geometry::kPi;

constexpr std::int64_t kCycleNs = 20'000'000;  // 20 ms
constexpr double kDt = 0.02;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

std::int64_t at(double t_s) { return static_cast<std::int64_t>(std::llround(t_s * 1e9)); }

OperatorSample op_at(std::int64_t t, double V, double phi, ModeRequest req = ModeRequest::kCc) {
  OperatorSample s;
  s.stamp_ns = t;
  s.speed_m_s = V;
  s.phi_y_rad = phi;
  s.mode_request = req;
  return s;
}

PathSample path_at(std::int64_t t, double e2, double e3, double rho, bool valid = true) {
  return {t, valid, e2, e3, rho};
}

ControlInputs inputs(const OperatorSample& op, const PathSample& path, std::int64_t vehicle_t) {
  ControlInputs in;
  in.op = op;
  in.path = path;
  in.vehicle = VehicleSample{vehicle_t};
  return in;
}

// Runs a core in CC with fresh inputs until the blend is complete.
ControlOutputs engage(ControlCore& core, std::int64_t& t, double V, double phi, const PathSample& path) {
  ControlOutputs o;
  for (int i = 0; i < 100; ++i) {
    t += kCycleNs;
    PathSample ps = path;
    ps.stamp_ns = t;
    o = core.step(inputs(op_at(t, V, phi), ps, t), t);
  }
  return o;
}

// The core checks only the rules between fields (each key's own range is declared and
// enforced by control's describe(): unit_control_config) and names the key it rejects.
TEST(ControlCore, RejectsParamsThatBreakARuleBetweenFields) {
  ControlParams p;
  EXPECT_NO_THROW(check_params(p));
  auto key_of = [](const ControlParams& q) {
    try {
      check_params(q);
    } catch (const config::KeyError& e) {
      return e.key();
    }
    return std::string();
  };
  p.phi_deadband_rad = 0.3;  // more than half the travel
  EXPECT_EQ(key_of(p), "stick_map.phi_deadband_rad");
  EXPECT_THROW(ControlCore{p}, std::invalid_argument);
  p = {};
  p.guidance_bridge_rad_s = 0.06;  // more than omega_max / 10
  EXPECT_EQ(key_of(p), "guidance.guidance_bridge_rad_s");
  p = {};
  p.phi_input_max_rad = 0.3;  // less than the travel
  EXPECT_EQ(key_of(p), "inputs.phi_input_max_rad");
  p = {};
  p.e3_margin_rad = 1.0;  // leaves less than feedforward_fade_rad = 0.3 for the fade
  EXPECT_EQ(key_of(p), "law.feedforward_fade_rad");
  p = {};
  p.phi_deadband_rad = kNaN;
  EXPECT_EQ(key_of(p), "stick_map.phi_deadband_rad");
}

TEST(ControlCore, ManualModeOutputIsTheStick) {
  const ControlParams p;
  ControlCore core(p);
  EXPECT_EQ(core.mode(), Mode::kMc);
  std::int64_t t = at(1.0);
  for (double V : {-0.3, 0.0, 0.12, 0.3}) {
    for (double phi : {-0.4, -0.1, 0.0, 0.01, 0.2}) {
      t += kCycleNs;
      const ControlOutputs o =
          core.step(inputs(op_at(t, V, phi, ModeRequest::kNone), path_at(t, 0.3, 0.2, 0.5), t), t);
      EXPECT_EQ(o.command.v_xi_m_s, V);
      EXPECT_EQ(o.command.v_eta_m_s, 0.0);
      EXPECT_EQ(o.command.omega_rad_s, stick_to_yaw_rate(phi, p));
      EXPECT_EQ(o.command.mode, Mode::kMc);
      EXPECT_FALSE(o.guidance.active);
      EXPECT_EQ(o.guidance.kp_n_rad, 0.0);
      EXPECT_EQ(o.guidance.phi_d_rad, 0.0);
      EXPECT_EQ(o.status.reason, AssistReason::kManualMode);
      EXPECT_FALSE(o.status.assist_active);
    }
  }
}

TEST(ControlCore, CooperativeModeTranslatesByBetaAndTurnsWithTheStick) {
  ControlParams p;
  p.drift_gain_1_s2 = 0.0;  // the exact formulas of the paper's law (the drift estimate: closed_loop_test)
  ControlCore core(p);
  std::int64_t t = at(1.0);
  const PathSample path = path_at(0, 0.15, 0.1, 0.4);
  const ControlOutputs o = engage(core, t, 0.2, 0.05, path);
  const LawOutput law = path_following_law({0.15, 0.1, 0.4, 0.2}, p);
  EXPECT_EQ(o.status.reason, AssistReason::kActive);
  EXPECT_TRUE(o.status.assist_active);
  EXPECT_EQ(o.status.blend, 1.0);
  EXPECT_DOUBLE_EQ(o.command.v_xi_m_s, 0.2 * std::cos(law.beta_rad));
  EXPECT_DOUBLE_EQ(o.command.v_eta_m_s, 0.2 * std::sin(law.beta_rad));
  EXPECT_GT(o.command.v_eta_m_s, 0.0);                           // path on the left: slide left
  EXPECT_EQ(o.command.omega_rad_s, stick_to_yaw_rate(0.05, p));  // the stick, not u
  EXPECT_TRUE(o.guidance.active);
  EXPECT_DOUBLE_EQ(o.guidance.phi_d_rad, yaw_rate_to_stick(law.u_rad_s, p));
  EXPECT_EQ(o.guidance.kp_n_rad, p.guidance_kp_n_rad);
  EXPECT_EQ(o.guidance.kd_n_s_rad, p.guidance_kd_n_s_rad);
  EXPECT_DOUBLE_EQ(o.status.u_rad_s, law.u_rad_s);
  EXPECT_DOUBLE_EQ(o.status.v_r_m_s,
                   (0.2 * std::cos(law.beta_rad) - 0.15 * o.command.omega_rad_s) / std::cos(0.1));
  EXPECT_DOUBLE_EQ(o.status.omega_r_rad_s, 0.4 * o.status.v_r_m_s);
  EXPECT_DOUBLE_EQ(o.status.v0, 0.5 * 0.15 * 0.15 + 0.5 * 0.1 * 0.1);
  // A reversing operator: still toward the path.
  const ControlOutputs r = engage(core, t, -0.2, 0.0, path);
  EXPECT_LT(r.command.v_xi_m_s, 0.0);
  EXPECT_GT(r.command.v_eta_m_s, 0.0);
}

TEST(ControlCore, SpeedIsSaturatedKeepingDirection) {
  ControlParams p;
  p.drift_gain_1_s2 = 0.0;  // the exact formulas of the paper's law (the drift estimate: closed_loop_test)
  ControlCore core(p);
  std::int64_t t = at(1.0);
  const ControlOutputs o = engage(core, t, 0.8, 0.0, path_at(0, 0.4, 0.0, 0.0));
  EXPECT_DOUBLE_EQ(std::max(std::abs(o.command.v_xi_m_s), std::abs(o.command.v_eta_m_s)), p.v_max_m_s);
  EXPECT_NEAR(std::atan2(o.command.v_eta_m_s, o.command.v_xi_m_s), o.status.beta_rad, 1e-12);
}

TEST(ControlCore, ReasonsForAssistanceOff) {
  const ControlParams p;
  std::int64_t t = at(10.0);
  struct Case {
    const char* what;
    ControlInputs in;
    AssistReason reason;
  };
  const OperatorSample op = op_at(t, 0.2, 0.0);
  const PathSample path = path_at(t, 0.2, 0.1, 0.0);
  ControlInputs no_vehicle = inputs(op, path, t);
  no_vehicle.vehicle.reset();
  ControlInputs old_vehicle = inputs(op, path, t - at(p.vehicle_timeout_s + 0.01));
  ControlInputs no_path = inputs(op, path, t);
  no_path.path.reset();
  ControlInputs old_path = inputs(op, path_at(t - at(p.path_timeout_s + 0.01), 0.2, 0.1, 0.0), t);
  ControlInputs invalid = inputs(op, path_at(t, kNaN, kNaN, kNaN, false), t);
  OperatorSample off = op;
  off.assist_off = true;
  const Case cases[] = {
      {"active", inputs(op, path, t), AssistReason::kActive},
      {"no vehicle", no_vehicle, AssistReason::kNoVehicle},
      {"old vehicle", old_vehicle, AssistReason::kNoVehicle},
      {"no path", no_path, AssistReason::kPathStale},
      {"old path", old_path, AssistReason::kPathStale},
      {"invalid path", invalid, AssistReason::kPathInvalid},
      {"operator off", inputs(off, path, t), AssistReason::kOperatorOff},
  };
  for (const Case& c : cases) {
    ControlCore core(p);
    const ControlOutputs o = core.step(c.in, t);
    EXPECT_EQ(o.status.reason, c.reason) << c.what;
    EXPECT_EQ(o.status.assist_active, c.reason == AssistReason::kActive) << c.what;
    EXPECT_EQ(o.status.mode, Mode::kCc) << c.what;
    if (c.reason != AssistReason::kActive) {
      // MC-like translation, guidance inactive (nothing to fade out from a cold start).
      EXPECT_EQ(o.command.v_xi_m_s, 0.2) << c.what;
      EXPECT_EQ(o.command.v_eta_m_s, 0.0) << c.what;
      EXPECT_FALSE(o.guidance.active) << c.what;
    }
  }
}

TEST(ControlCore, DeadManZeroesEverything) {
  const ControlParams p;
  struct Case {
    const char* what;
    double age_s;
    bool device_ok;
    bool present;
  };
  const Case cases[] = {{"stale", p.operator_timeout_s + 0.001, true, true},
                        {"from the future", -(p.future_tolerance_s + 0.01), true, true},
                        {"device fault", 0.0, false, true},
                        {"never received", 0.0, true, false}};
  for (const Case& c : cases) {
    ControlCore core(p);
    std::int64_t t = at(5.0);
    const ControlOutputs before = engage(core, t, 0.25, 0.1, path_at(0, 0.3, 0.2, 0.5));
    ASSERT_EQ(before.status.reason, AssistReason::kActive);
    t += kCycleNs;
    ControlInputs in = inputs(op_at(t - at(c.age_s), 0.25, 0.1), path_at(t, 0.3, 0.2, 0.5), t);
    in.op->device_ok = c.device_ok;
    if (!c.present) in.op.reset();
    const ControlOutputs o = core.step(in, t);
    EXPECT_EQ(o.status.reason, AssistReason::kDeadman) << c.what;
    EXPECT_EQ(o.command.v_xi_m_s, 0.0) << c.what;
    EXPECT_EQ(o.command.v_eta_m_s, 0.0) << c.what;
    EXPECT_EQ(o.command.omega_rad_s, 0.0) << c.what;
    EXPECT_FALSE(o.guidance.active) << c.what;
    EXPECT_EQ(o.guidance.kp_n_rad, 0.0) << c.what;
    EXPECT_EQ(o.command.mode, Mode::kCc) << c.what;  // the mode survives the dead man
    // Back from the dead man the assistance blends in from zero again.
    t += kCycleNs;
    const ControlOutputs back = core.step(inputs(op_at(t, 0.25, 0.1), path_at(t, 0.3, 0.2, 0.5), t), t);
    EXPECT_EQ(back.status.reason, AssistReason::kActive) << c.what;
    EXPECT_LT(back.status.blend, 1e-4) << c.what;
  }
  // Just inside the timeout is not a dead man.
  ControlCore core(p);
  const std::int64_t t = at(5.0);
  EXPECT_NE(
      core.step(inputs(op_at(t - at(p.operator_timeout_s - 0.001), 0.2, 0.0), path_at(t, 0, 0, 0), t), t)
          .status.reason,
      AssistReason::kDeadman);
}

// The closed loop with the core: kinematics, errors measured on a path, the stick ideal
// (phi_y = last phi_d, or the operator's own angle when the guidance is off), and a
// script of hand-over events. Records every commanded quantity.
struct Trace {
  std::vector<std::array<double, 7>> cmd;  // v_xi, v_eta, omega, phi_d, kp, kd, beta
  std::vector<AssistReason> reason;
  std::vector<double> blend;
};

Trace run_script(const ControlParams& p, bool with_events) {
  // One curvature: a segment joint would step u_ff by rho V, which is not a hand-over.
  const geometry::Path path({0, 0, 0}, {{12.0, 0.5}});
  ControlCore core(p);
  geometry::Pose2 q = test::pose_with_error(path, 0.2, 0.35, 0.4);
  double s = 0.2;
  double phi_y = 0.0;
  Trace tr;
  for (int k = 0; k < static_cast<int>(22.0 / kDt); ++k) {
    const double time = k * kDt;
    const std::int64_t t = at(100.0 + time);
    const test::LateralError m = test::lateral_axis_error(path, q, s);
    s = m.s_m;
    OperatorSample op = op_at(t, 0.2, phi_y, ModeRequest::kCc);
    bool valid = true;
    if (with_events) {
      op.assist_off = time < 2.0 || (time > 12.0 && time < 12.5);          // held off, then a short press
      valid = !(time > 6.0 && time < 6.1) && !(time > 8.0 && time < 9.0);  // a flicker and a gap
      if (time > 15.0 && time < 17.0) op.mode_request = ModeRequest::kMc;
    }
    const ControlOutputs o = core.step(inputs(op, path_at(t, m.e2_m, m.e3_rad, m.rho_1_m, valid), t), t);
    tr.cmd.push_back({o.command.v_xi_m_s, o.command.v_eta_m_s, o.command.omega_rad_s, o.guidance.phi_d_rad,
                      o.guidance.kp_n_rad, o.guidance.kd_n_s_rad, o.status.beta_rad});
    tr.reason.push_back(o.status.reason);
    tr.blend.push_back(o.status.blend);
    // Ideal stick: follows the guidance when there is some, else a hand centring it.
    phi_y = o.guidance.active ? o.guidance.phi_d_rad : 0.0;
    q = test::integrate(q, {o.command.v_xi_m_s, o.command.v_eta_m_s, o.command.omega_rad_s}, kDt);
  }
  return tr;
}

std::array<double, 7> max_step(const Trace& tr, std::size_t from = 1) {
  std::array<double, 7> m{};
  for (std::size_t k = from; k < tr.cmd.size(); ++k) {
    for (std::size_t i = 0; i < 7; ++i) m[i] = std::max(m[i], std::abs(tr.cmd[k][i] - tr.cmd[k - 1][i]));
  }
  return m;
}

double max_second_difference(const Trace& tr, std::size_t i) {
  double m = 0.0;
  for (std::size_t k = 2; k < tr.cmd.size(); ++k) {
    m = std::max(m, std::abs(tr.cmd[k][i] - 2.0 * tr.cmd[k - 1][i] + tr.cmd[k - 2][i]));
  }
  return m;
}

TEST(ControlCore, HandOverNeverStepsACommand) {
  // The same script with the default blend (1 s in, 0.3 s out) and with instant
  // switching. Measured largest per-cycle changes, default vs instant: v_eta 0.010 vs
  // 0.144 m/s, omega 0.036 vs 0.5 rad/s, phi_d 0.035 vs 0.35 rad, kp 0.50 vs 4 N/rad,
  // beta 0.052 vs 0.8 rad; second difference of v_eta 0.0021 vs 0.144 m/s.
  // Bound for a blended quantity x: |x| * max S' * dt / T with max S' = 15/8, and for its
  // second difference |x| * max S'' * (dt / T)^2 with max S'' = 10 / sqrt(3).
  ControlParams p;
  p.drift_gain_1_s2 = 0.0;  // the exact formulas of the paper's law (the drift estimate: closed_loop_test)
  const Trace smooth = run_script(p, true);
  // The script must really switch: all these reasons occur.
  for (AssistReason r : {AssistReason::kOperatorOff, AssistReason::kPathInvalid, AssistReason::kManualMode,
                         AssistReason::kActive}) {
    EXPECT_NE(std::find(smooth.reason.begin(), smooth.reason.end(), r), smooth.reason.end());
  }
  const double slope_out = 15.0 / 8.0 * kDt / p.fade_out_s;
  const std::array<double, 7> ms = max_step(smooth);
  EXPECT_LE(ms[1], 0.2 * std::sin(p.beta_max_rad) * slope_out + 0.002);          // v_eta
  EXPECT_LE(ms[0], 0.2 * (1.0 - std::cos(p.beta_max_rad)) * slope_out + 0.002);  // v_xi
  EXPECT_LE(ms[6], p.beta_max_rad * slope_out + 0.01);                           // beta
  EXPECT_LE(ms[3], p.phi_max_rad * slope_out);                                   // phi_d
  EXPECT_LE(ms[4], p.guidance_kp_n_rad * slope_out * (1.0 + 1e-9));
  EXPECT_LE(ms[5], p.guidance_kd_n_s_rad * slope_out * (1.0 + 1e-9));
  EXPECT_LE(ms[2], 0.05);  // omega follows the stick, which follows phi_d
  const double jerk_bound =
      0.2 * std::sin(p.beta_max_rad) * 10.0 / std::sqrt(3.0) * (kDt / p.fade_out_s) * (kDt / p.fade_out_s);
  const double j_smooth = max_second_difference(smooth, 1);
  EXPECT_LE(j_smooth, jerk_bound + 0.001);

  p.blend_time_s = 0.0;
  p.fade_out_s = 0.0;
  const Trace instant = run_script(p, true);
  const std::array<double, 7> mi = max_step(instant);
  const double j_instant = max_second_difference(instant, 1);
  EXPECT_GT(j_instant, 20.0 * j_smooth);
  std::printf("second difference of v_eta: %.4f (blend) %.4f (instant) m/s\n", j_smooth, j_instant);
  EXPECT_GT(mi[1], 5.0 * ms[1]);
  EXPECT_EQ(mi[4], p.guidance_kp_n_rad);
  // Without events, after the first blend-in, the loop itself changes slowly: the steps
  // above are the hand-over's.
  const std::array<double, 7> quiet = max_step(run_script(p, false), 75);
  EXPECT_LT(quiet[1], 0.003);
  for (const auto* m : {&ms, &mi, &quiet}) {
    std::printf("per-cycle max: v_xi %.4f v_eta %.4f omega %.4f phi_d %.4f kp %.3f kd %.4f beta %.4f\n",
                (*m)[0], (*m)[1], (*m)[2], (*m)[3], (*m)[4], (*m)[5], (*m)[6]);
  }
}

TEST(ControlCore, BlendIsC2AtItsEnds) {
  EXPECT_EQ(blend_profile(0.0), 0.0);
  EXPECT_EQ(blend_profile(1.0), 1.0);
  EXPECT_EQ(blend_profile(-3.0), 0.0);
  EXPECT_EQ(blend_profile(2.0), 1.0);
  const double h = 1e-4;
  for (double x : {0.0, 1.0}) {
    const double d1 = (blend_profile(x + h) - blend_profile(x - h)) / (2 * h);
    const double d2 = (blend_profile(x + h) - 2 * blend_profile(x) + blend_profile(x - h)) / (h * h);
    EXPECT_NEAR(d1, 0.0, 1e-6);
    EXPECT_NEAR(d2, 0.0, 1e-3);
  }
  EXPECT_NEAR((blend_profile(0.5 + h) - blend_profile(0.5 - h)) / (2 * h), 15.0 / 8.0, 1e-6);
}

TEST(ControlCore, GuidanceStaysInsideTheConsolesRangesAtAnyStep) {
  // The console dropped guidance samples as "out-of-range gain, blend or phi_d": the
  // quintic rounds to up to 2e-15 above 1 for sigma just below 1, which a variable step
  // (a shaped tether, or the event-driven node) reaches. Before the clamp 4127 of these
  // 25 million phases gave a blend > 1.
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> near_one(0.99, 1.0);
  int bad = 0;
  for (int i = 0; i < 2'000'000; ++i) {
    if (!stickmap::guidance_out_of_range(0.0, 0.0, 0.0, blend_profile(near_one(rng))).empty()) ++bad;
  }
  EXPECT_EQ(bad, 0);
  // The core itself, stepped 1-20 ms apart through repeated hand-overs.
  const ControlParams p;
  ControlCore core(p);
  std::uniform_real_distribution<double> dt_s(0.001, 0.02);
  std::int64_t t = 0;
  int outputs = 0;
  int active = 0;
  for (int i = 0; i < 200'000; ++i) {
    t += at(dt_s(rng));
    const bool valid = (i / 300) % 2 == 0;  // path valid for a few seconds, then lost
    const ControlOutputs o =
        core.step(inputs(op_at(t, 0.2, 0.1 * std::sin(i * 1e-3)), path_at(t, 0.1, 0.3, 0.5, valid), t), t);
    const GuidanceOut& g = o.guidance;
    const std::string_view field =
        stickmap::guidance_out_of_range(g.phi_d_rad, g.kp_n_rad, g.kd_n_s_rad, g.blend);
    EXPECT_TRUE(field.empty()) << field << " at step " << i;
    ++outputs;
    if (g.blend == 1.0) ++active;
  }
  EXPECT_EQ(outputs, 200'000);
  EXPECT_GT(active, 1000);  // the blend really reached 1 many times
}

TEST(ControlCore, PathBackDuringFadeOutWaitsForZeroThenBlendsIn) {
  // Held values fade to zero before live ones blend in, so the command never jumps
  // between the old and the new law output.
  ControlParams p;
  p.drift_gain_1_s2 = 0.0;  // the exact formulas of the paper's law (the drift estimate: closed_loop_test)
  ControlCore core(p);
  std::int64_t t = at(3.0);
  engage(core, t, 0.2, 0.0, path_at(0, 0.3, 0.0, 0.0));
  t += kCycleNs;
  ControlOutputs o = core.step(inputs(op_at(t, 0.2, 0.0), path_at(t, 0, 0, 0, false), t), t);
  EXPECT_EQ(o.status.source, LawSource::kHeld);
  const double beta_held = o.status.beta_rad / o.status.blend;
  // The path is back, now with the opposite error.
  int cycles_down = 0;
  double prev = o.command.v_eta_m_s;
  do {
    t += kCycleNs;
    o = core.step(inputs(op_at(t, 0.2, 0.0), path_at(t, -0.3, 0.0, 0.0), t), t);
    if (o.status.source == LawSource::kHeld) {
      EXPECT_NEAR(o.status.beta_rad / o.status.blend, beta_held, 1e-12);
      EXPECT_EQ(o.status.reason, AssistReason::kActive);
      EXPECT_FALSE(o.status.assist_active);
    }
    EXPECT_LE(std::abs(o.command.v_eta_m_s - prev), 0.2 * 15.0 / 8.0 * kDt / p.fade_out_s);
    prev = o.command.v_eta_m_s;
    ++cycles_down;
  } while (o.status.source != LawSource::kLive && cycles_down < 100);
  EXPECT_EQ(cycles_down, static_cast<int>(std::ceil(p.fade_out_s / kDt)));
  EXPECT_LT(o.command.v_eta_m_s, 0.0);
  EXPECT_LT(o.status.blend, 1e-3);
}

TEST(ControlCore, TimeGoingBackwardsDoesNotAdvanceTheBlend) {
  ControlCore core(ControlParams{});
  std::int64_t t = at(50.0);
  core.step(inputs(op_at(t, 0.2, 0.0), path_at(t, 0.2, 0.0, 0.0), t), t);
  const double b0 =
      core.step(inputs(op_at(t, 0.2, 0.0), path_at(t, 0.2, 0.0, 0.0), t), t - at(1.0)).status.blend;
  EXPECT_EQ(b0, 0.0);
  // A stalled node advances by dt_max at most.
  t += at(5.0);
  const double b1 = core.step(inputs(op_at(t, 0.2, 0.0), path_at(t, 0.2, 0.0, 0.0), t), t).status.blend;
  EXPECT_DOUBLE_EQ(b1, blend_profile(0.1));
}

TEST(InputChecks, NonFiniteAndOutOfRangeAreRejectedByName) {
  const ControlParams p;
  EXPECT_TRUE(check_operator(op_at(0, 0.2, 0.1), p).ok());
  struct Case {
    OperatorSample s;
    InputFault fault;
    const char* field;
  };
  std::vector<Case> cases;
  for (double bad : {kNaN, kInf, -kInf}) {
    OperatorSample s = op_at(0, 0.2, 0.1);
    s.stick_x = bad;
    cases.push_back({s, InputFault::kNonFinite, "stick_x"});
    s = op_at(0, 0.2, bad);
    cases.push_back({s, InputFault::kNonFinite, "phi_y_rad"});
    s = op_at(0, bad, 0.0);
    cases.push_back({s, InputFault::kNonFinite, "speed_m_s"});
  }
  OperatorSample s = op_at(0, 0.2, 0.0);
  s.stick_x = 1.5;
  cases.push_back({s, InputFault::kOutOfRange, "stick_x"});
  cases.push_back({op_at(0, 0.2, 2.0), InputFault::kOutOfRange, "phi_y_rad"});
  cases.push_back({op_at(0, -1.5, 0.0), InputFault::kOutOfRange, "speed_m_s"});
  s = op_at(0, 0.2, 0.0);
  s.mode_request = static_cast<ModeRequest>(7);
  cases.push_back({s, InputFault::kOutOfRange, "mode_request"});
  for (const Case& c : cases) {
    const InputCheck r = check_operator(c.s, p);
    EXPECT_EQ(r.fault, c.fault) << c.field;
    EXPECT_STREQ(r.field, c.field);
  }

  EXPECT_TRUE(check_path(path_at(0, 0.3, 0.2, 1.0), p).ok());
  EXPECT_TRUE(check_path(path_at(0, kNaN, kInf, kNaN, false), p).ok());  // invalid: fields unused
  EXPECT_EQ(check_path(path_at(0, kNaN, 0, 0), p).fault, InputFault::kNonFinite);
  EXPECT_STREQ(check_path(path_at(0, 0, kInf, 0), p).field, "e3_rad");
  EXPECT_EQ(check_path(path_at(0, 0, 0, -kInf), p).fault, InputFault::kNonFinite);
  EXPECT_EQ(check_path(path_at(0, 2.5, 0, 0), p).fault, InputFault::kOutOfRange);
  EXPECT_EQ(check_path(path_at(0, 0, 3.2, 0), p).fault, InputFault::kOutOfRange);
  EXPECT_STREQ(check_path(path_at(0, 0, 0, 11.0), p).field, "rho_1_m");
}

TEST(InputChecks, StepIgnoresBadSamplesAndStaysFinite) {
  const ControlParams p;
  {
    ControlCore core(p);
    std::int64_t t = at(2.0);
    engage(core, t, 0.2, 0.0, path_at(0, 0.2, 0.1, 0.3));
    t += kCycleNs;
    // A NaN path sample counts as no path: assistance fades, nothing non-finite leaves.
    const ControlOutputs o = core.step(inputs(op_at(t, 0.2, 0.0), path_at(t, kNaN, 0.1, 0.3), t), t);
    EXPECT_EQ(o.status.reason, AssistReason::kPathStale);
    EXPECT_TRUE(std::isfinite(o.command.v_eta_m_s));
    // A NaN operator sample counts as no operator: dead man.
    t += kCycleNs;
    const ControlOutputs d = core.step(inputs(op_at(t, kNaN, 0.0), path_at(t, 0.2, 0.1, 0.3), t), t);
    EXPECT_EQ(d.status.reason, AssistReason::kDeadman);
  }
  // Random inputs, a quarter of the fields non-finite or absurd: outputs always finite
  // and within the limits.
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::uniform_int_distribution<int> pick(0, 11);
  // Each kind of bad value is drawn (counted below, so a generator that never draws one
  // fails instead of passing quietly).
  int n_nan = 0, n_pos_inf = 0, n_neg_inf = 0, n_huge = 0;
  auto wild = [&](double scale) {
    const int k = pick(rng);
    if (k == 0) return ++n_nan, kNaN;
    if (k == 1) return ++n_pos_inf, kInf;
    if (k == 2) return ++n_neg_inf, -kInf;
    if (k == 3) return ++n_huge, 1e300 * u(rng);
    return scale * u(rng);
  };
  ControlCore core(p);
  std::int64_t t = at(1.0);
  for (int i = 0; i < 20000; ++i) {
    t += kCycleNs;
    OperatorSample op = op_at(t, wild(0.5), wild(0.5), static_cast<ModeRequest>(pick(rng) % 3));
    op.stick_x = wild(1.0);
    op.assist_off = pick(rng) == 0;
    const PathSample ps = path_at(t, wild(1.0), wild(3.0), wild(3.0), pick(rng) != 0);
    const ControlOutputs o = core.step(inputs(op, ps, t), t);
    ASSERT_TRUE(std::isfinite(o.command.v_xi_m_s) && std::isfinite(o.command.v_eta_m_s) &&
                std::isfinite(o.command.omega_rad_s) && std::isfinite(o.guidance.phi_d_rad) &&
                std::isfinite(o.status.v_r_m_s) && std::isfinite(o.status.v0));
    ASSERT_LE(std::abs(o.command.v_xi_m_s), p.v_max_m_s);
    ASSERT_LE(std::abs(o.command.v_eta_m_s), p.v_max_m_s);
    ASSERT_LE(std::abs(o.command.omega_rad_s), p.omega_max_rad_s);
    ASSERT_LE(std::abs(o.guidance.phi_d_rad), p.phi_max_rad);
  }
  // 20000 steps x 6 wild fields, 1/12 each: about 10000 of every kind.
  EXPECT_GT(n_nan, 5000);
  EXPECT_GT(n_pos_inf, 5000);
  EXPECT_GT(n_neg_inf, 5000);
  EXPECT_GT(n_huge, 5000);
}

}  // namespace
}  // namespace cohelm::control

namespace cohelm::control {
namespace {

// issue 15: the current compensation is held through a gap for drift_hold_s (the water
// does not change with the tape), then fades; it is never applied in MC, and the
// assistance-off button fades it like the assistance.
TEST(ControlCore, CurrentCompensationIsHeldThroughAGapThenFades) {
  ControlParams p;
  p.initial_mode = Mode::kCc;
  p.drift_hold_s = 2.0;  // the world-frame estimate on (the default)
  ControlCore core(p);
  std::int64_t t = 0;
  // 2 s with the path 0.1 m to the left: d and w adapt (both toward v_eta > 0).
  engage(core, t, 0.2, 0.0, path_at(0, 0.1, 0.0, 0.0));
  const double d = core.drift_m_s();
  const geometry::Vec2 w = core.current_m_s();
  EXPECT_LT(d, -0.01);
  EXPECT_LT(w.y, -0.01);  // heading 0: body eta = world y
  // A gap: path invalid. The assistance fades (beta -> 0), the compensation stays.
  auto gap_step = [&](ModeRequest req = ModeRequest::kCc, bool assist_off = false) {
    t += kCycleNs;
    OperatorSample op = op_at(t, 0.2, 0.0, req);
    op.assist_off = assist_off;
    return core.step(inputs(op, path_at(t, 0.0, 0.0, 0.0, false), t), t);
  };
  ControlOutputs o;
  for (int i = 0; i < 50; ++i) o = gap_step();  // 1 s
  EXPECT_EQ(o.status.reason, AssistReason::kPathInvalid);
  EXPECT_EQ(o.guidance.blend, 0.0);
  EXPECT_EQ(o.status.beta_rad, 0.0);
  EXPECT_DOUBLE_EQ(o.command.v_eta_m_s, -(d + w.y));  // the estimate is frozen in the gap
  EXPECT_DOUBLE_EQ(o.command.v_xi_m_s, 0.2 - w.x);
  EXPECT_EQ(core.current_weight(), 1.0);
  // control/status carries the estimates and their weight (what the recorder keeps).
  EXPECT_EQ(o.status.drift_m_s, d);
  EXPECT_EQ(o.status.current_m_s.x, w.x);
  EXPECT_EQ(o.status.current_m_s.y, w.y);
  EXPECT_EQ(o.status.compensation_weight, 1.0);
  // After drift_hold_s it fades over fade_out_s (0.3 s) and is gone.
  for (int i = 0; i < 50; ++i) o = gap_step();  // 2 s in the gap
  EXPECT_GT(o.command.v_eta_m_s, 0.0);
  for (int i = 0; i < 20; ++i) o = gap_step();  // 0.4 s more
  EXPECT_EQ(o.command.v_eta_m_s, 0.0);
  EXPECT_EQ(o.command.v_xi_m_s, 0.2);
  EXPECT_EQ(o.status.compensation_weight, 0.0);
  EXPECT_EQ(o.status.current_m_s.y, w.y);  // held, not applied

  // The assistance-off button: the compensation fades with the assistance, no hold.
  core = ControlCore(p);
  t = 0;
  engage(core, t, 0.2, 0.0, path_at(0, 0.1, 0.0, 0.0));
  for (int i = 0; i < 20; ++i) o = gap_step(ModeRequest::kNone, true);  // 0.4 s > fade_out_s
  EXPECT_EQ(o.status.reason, AssistReason::kOperatorOff);
  EXPECT_EQ(o.command.v_eta_m_s, 0.0);
  // MC: a mode change resets the estimates; nothing lateral is commanded.
  for (int i = 0; i < 5; ++i) o = gap_step(ModeRequest::kMc);
  EXPECT_EQ(core.drift_m_s(), 0.0);
  EXPECT_EQ(o.command.v_eta_m_s, 0.0);
  EXPECT_EQ(o.command.v_xi_m_s, 0.2);
}

// issue 15: a vehicle lost (vehicle/state stale: a failsafe, a cut tether) comes back
// displaced; the estimates must not learn that recovery as a current (it was held through
// the next gap and doubled the error there, field_tether) for law.drift_resume_s.
TEST(ControlCore, EstimatesDoNotLearnTheRecoveryAfterTheVehicleWasLost) {
  ControlParams p;
  p.initial_mode = Mode::kCc;
  ControlCore core(p);
  std::int64_t t = 0;
  engage(core, t, 0.2, 0.0, path_at(0, 0.0, 0.0, 0.0));  // on the path: nothing to learn
  const double d0 = core.drift_m_s();
  const geometry::Vec2 w0 = core.current_m_s();
  const std::int64_t lost_at = t;
  // (The path stays on the tape until vehicle/state has gone stale: no learning before.)
  auto step = [&](std::int64_t vehicle_t, double e2_m = 0.1) {
    t += kCycleNs;
    return core.step(inputs(op_at(t, 0.2, 0.0, ModeRequest::kNone), path_at(t, e2_m, 0.0, 0.0), vehicle_t),
                     t);
  };
  ControlOutputs o;
  for (int i = 0; i < 50; ++i) o = step(lost_at, 0.0);  // 1 s without vehicle/state
  EXPECT_EQ(o.status.reason, AssistReason::kNoVehicle);
  // Back, 0.1 m off the path: the assistance acts at once, the estimates wait 3 s.
  for (int i = 0; i < 145; ++i) o = step(t + kCycleNs);  // 2.9 s
  EXPECT_TRUE(o.status.assist_active);
  EXPECT_EQ(core.drift_m_s(), d0);
  EXPECT_EQ(core.current_m_s().x, w0.x);
  EXPECT_EQ(core.current_m_s().y, w0.y);
  for (int i = 0; i < 50; ++i) o = step(t + kCycleNs);  // 1 s more: now they adapt
  EXPECT_LT(core.drift_m_s(), d0 - 0.005);
  EXPECT_LT(core.current_m_s().y, w0.y - 0.005);

  // Without a loss the same offset is learned at once (and drift_resume_s 0 never waits).
  for (const double resume_s : {3.0, 0.0}) {
    ControlParams q = p;
    q.drift_resume_s = resume_s;
    ControlCore fresh(q);
    std::int64_t u = 0;
    engage(fresh, u, 0.2, 0.0, path_at(0, 0.0, 0.0, 0.0));
    const double before = fresh.drift_m_s();
    for (int i = 0; i < 50; ++i) {
      u += kCycleNs;
      fresh.step(inputs(op_at(u, 0.2, 0.0, ModeRequest::kNone), path_at(u, 0.1, 0.0, 0.0), u), u);
    }
    EXPECT_LT(fresh.drift_m_s(), before - 0.005) << resume_s;
  }
}

}  // namespace
}  // namespace cohelm::control
