// The law in closed loop with the kinematics of frames.hpp: the true pose is integrated
// against a geometry::Path and the errors are re-measured from it every 20 ms cycle.
// Ideal stick: the vehicle turns at h(h^-1(u)). Default parameters (so the default
// saturation omega_max = 0.5 rad/s acts) unless a test says otherwise.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include "services/control/core/path_following_law.hpp"
#include "services/control/core/stick_map.hpp"
#include "tests/unit/control/kinematics.hpp"

namespace cohelm::control {
namespace {

using geometry::kPi;

constexpr double kDeg = kPi / 180.0;
constexpr double kDt = 0.02;  // control cycle, s
constexpr double kConvergedE2 = 0.01;
constexpr double kConvergedE3 = 1.0 * kDeg;

struct RunResult {
  bool measured{true};        // the reference point was found every cycle
  double settle_s{-1.0};      // from then on |e2| < 1 cm and |e3| < 1 deg; -1 never
  double v0_rise_max{0.0};    // largest one-cycle increase of V0
  double v0_rise_clean{0.0};  // ... on cycles neither saturated, clamped nor in the bridge
  double v0_rise_joint{0.0};  // ... on cycles whose step carried the reference over a segment joint
  int saturated_cycles{0};
  double late_du_max{0.0};  // largest one-cycle change of omega over the last third
  double final_e2{0.0};
  double final_e3{0.0};
};

// The step lengths of the event-driven node: a step on every new input, at most
// 1/max_rate_hz and at least 1/rate_hz apart. Null: the fixed 20 ms cycle.
struct StepJitter {
  std::mt19937 rng{7};
  std::uniform_real_distribution<double> dt_s{0.001, kDt};
  double min_s{1.0}, max_s{0.0};
  double next() {
    const double d = dt_s(rng);
    min_s = std::min(min_s, d);
    max_s = std::max(max_s, d);
    return d;
  }
};

RunResult simulate(const geometry::Path& path, double s0, double e2_0, double e3_0, double V,
                   double duration_s, const ControlParams& p, StepJitter* jitter = nullptr) {
  RunResult run;
  geometry::Pose2 q = test::pose_with_error(path, s0, e2_0, e3_0);
  double s = s0;
  double v0_prev = -1.0;
  double omega_prev = 0.0;
  double t = 0.0;
  for (int k = 0; t <= duration_s + 1e-9; ++k) {
    const double dt = jitter != nullptr ? jitter->next() : kDt;
    const test::LateralError m = test::lateral_axis_error(path, q, s);
    if (!m.ok) {
      run.measured = false;
      return run;
    }
    const bool joint = path.segment_at(m.s_m) != path.segment_at(s);
    s = m.s_m;
    const LawOutput law = path_following_law({m.e2_m, m.e3_rad, m.rho_1_m, V}, p);
    const double omega = stick_to_yaw_rate(yaw_rate_to_stick(law.u_rad_s, p), p);
    if (v0_prev >= 0.0) {
      const double rise = law.v0 - v0_prev;
      run.v0_rise_max = std::max(run.v0_rise_max, rise);
      // The law held the previous segment's curvature over a step that crossed a joint
      // (zero-order hold): the continuous-time CLF says nothing about that cycle.
      if (joint) run.v0_rise_joint = std::max(run.v0_rise_joint, rise);
      const bool clean =
          !joint && !law.saturated && !law.fallback && std::abs(law.u_rad_s) >= p.guidance_bridge_rad_s;
      if (clean) run.v0_rise_clean = std::max(run.v0_rise_clean, rise);
    }
    if (law.saturated) ++run.saturated_cycles;
    if (t > 2.0 * duration_s / 3.0) run.late_du_max = std::max(run.late_du_max, std::abs(omega - omega_prev));
    omega_prev = omega;
    v0_prev = law.v0;
    const bool in = std::abs(m.e2_m) < kConvergedE2 && std::abs(m.e3_rad) < kConvergedE3;
    if (!in) run.settle_s = -1.0;
    if (in && run.settle_s < 0.0) run.settle_s = t;
    run.final_e2 = m.e2_m;
    run.final_e3 = m.e3_rad;
    q = test::integrate(q, {V * std::cos(law.beta_rad), V * std::sin(law.beta_rad), omega}, dt);
    t += dt;
  }
  return run;
}

struct Summary {
  int runs{0};
  int settled{0};
  double worst_settle_s{0.0};
  double worst_v0_rise{0.0};
  double worst_clean_rise{0.0};
  double worst_joint_rise{0.0};
  int runs_saturating{0};
};

// 7 x 9 initial conditions, |e2| <= 0.5 m, |e3| <= 60 deg.
Summary sweep(const geometry::Path& path, double s0, double V, double duration_s, const ControlParams& p,
              StepJitter* jitter = nullptr) {
  Summary sum;
  for (double e2 : {-0.5, -0.3, -0.1, 0.0, 0.1, 0.3, 0.5}) {
    for (double e3 : {-60.0, -40.0, -20.0, -5.0, 0.0, 5.0, 20.0, 40.0, 60.0}) {
      const RunResult r = simulate(path, s0, e2, e3 * kDeg, V, duration_s, p, jitter);
      EXPECT_TRUE(r.measured) << "e2 " << e2 << " e3 " << e3;
      ++sum.runs;
      if (r.settle_s >= 0.0) ++sum.settled;
      EXPECT_GE(r.settle_s, 0.0) << "no convergence from e2 " << e2 << " e3 " << e3 << " V " << V
                                 << ": final " << r.final_e2 << " " << r.final_e3;
      sum.worst_settle_s = std::max(sum.worst_settle_s, r.settle_s);
      sum.worst_v0_rise = std::max(sum.worst_v0_rise, r.v0_rise_max);
      sum.worst_clean_rise = std::max(sum.worst_clean_rise, r.v0_rise_clean);
      sum.worst_joint_rise = std::max(sum.worst_joint_rise, r.v0_rise_joint);
      if (r.saturated_cycles > 0) ++sum.runs_saturating;
    }
  }
  std::printf(
      "V %+.2f rho %+.3f: %d/%d settled, worst %.2f s, V0 rise max %.2g (clean %.2g, at joints %.2g), %d "
      "saturating\n",
      V, path.curvature_at(s0), sum.settled, sum.runs, sum.worst_settle_s, sum.worst_v0_rise,
      sum.worst_clean_rise, sum.worst_joint_rise, sum.runs_saturating);
  return sum;
}

// V0 may only grow by rounding (1e-12) unless the law is saturated or clamped, or the
// ideal stick is inside the guidance bridge (|u| < 5 mrad/s, where h(h^-1(u)) < u): there
// it grows by up to kV0Bridge (measured 5.4e-11 at 0.15 m/s, near the end of a run).
constexpr double kV0Rounding = 1e-12;
constexpr double kV0Bridge = 1e-9;
// On a cycle whose 20 ms step crosses a curvature joint: measured up to 1.9e-4 at 0.3 m/s
// (2.8e-5 at 0.15 m/s), reversing or forward on s_curve.
constexpr double kV0JointRise = 5e-4;

geometry::Path line() { return geometry::Path({0, 0, 0.4}, {{12.0, 0.0}}); }
geometry::Path arc(double rho) { return geometry::Path({0, 0, -0.2}, {{6.0 / std::abs(rho), rho}}); }

TEST(ClosedLoop, StraightLineFromManyStartsAtTypicalSpeeds) {
  // Measured: worst settling 7.6 s at 0.2 m/s, 10.1 s at 0.15 m/s, 5.6 s at 0.3 m/s.
  ControlParams p;
  for (double V : {0.15, 0.2, 0.3}) {
    const Summary s = sweep(line(), 0.5, V, 30.0, p);
    EXPECT_EQ(s.settled, 63);
    EXPECT_LT(s.worst_settle_s, 12.0) << "V " << V;
    EXPECT_LE(s.worst_v0_rise, kV0Bridge) << "V " << V;
    EXPECT_LE(s.worst_clean_rise, kV0Rounding) << "V " << V;
    EXPECT_GT(s.runs_saturating, 10);  // the claim covers saturated starts too
  }
  // With the exact inverse (no bridge) V0 never rises, saturation included.
  p.guidance_bridge_rad_s = 0.0;
  for (double V : {0.15, 0.2, 0.3}) {
    const Summary s = sweep(line(), 0.5, V, 30.0, p);
    EXPECT_EQ(s.settled, 63);
    EXPECT_LE(s.worst_v0_rise, kV0Rounding) << "V " << V;
  }
}

TEST(ClosedLoop, ArcsOfBothSignsRadius1p5) {
  // R = 1.5 m, 6 m travelled in 30 s at 0.2 m/s. Measured worst settling 7.8 s (6.6 s at
  // 0.3 m/s); V0 never rose beyond rounding, default limits, from any of the 63 starts.
  const ControlParams p;
  for (double rho : {1.0 / 1.5, -1.0 / 1.5}) {
    for (double V : {0.2, 0.3}) {
      const Summary s = sweep(arc(rho), 0.3, V, V > 0.25 ? 20.0 : 30.0, p);
      EXPECT_EQ(s.settled, 63);
      EXPECT_LT(s.worst_settle_s, 12.0) << "rho " << rho << " V " << V;
      EXPECT_LE(s.worst_v0_rise, kV0Bridge) << "rho " << rho << " V " << V;
      EXPECT_LE(s.worst_clean_rise, kV0Rounding) << "rho " << rho << " V " << V;
    }
  }
}

TEST(ClosedLoop, TightArcsSaturationIsTheOnlyCauseOfV0Rising) {
  // R = 1 m at 0.3 m/s: starting 0.5 m inside the curve with e3 = 60 deg puts the start
  // on the edge of D, where the law asks more than omega_max. Measured: V0 rises by up
  // to 0.012 per cycle there (from V0 = 0.67) and only on saturated or clamped cycles;
  // every start still settles (worst 8.2 s). With omega_max = 3 rad/s it never rises.
  ControlParams p;
  for (double rho : {1.0, -1.0}) {
    const Summary s = sweep(arc(rho), 0.5, 0.3, 15.0, p);
    EXPECT_EQ(s.settled, 63);
    EXPECT_LT(s.worst_settle_s, 12.0);
    EXPECT_GT(s.worst_v0_rise, 1e-3);
    EXPECT_LE(s.worst_clean_rise, kV0Rounding);
  }
  p.omega_max_rad_s = 3.0;
  for (double rho : {1.0, -1.0}) {
    const Summary s = sweep(arc(rho), 0.5, 0.3, 15.0, p);
    EXPECT_EQ(s.settled, 63);
    EXPECT_LE(s.worst_clean_rise, kV0Rounding);
    EXPECT_LE(s.worst_v0_rise, kV0Bridge);
  }
}

TEST(ClosedLoop, ReversingConverges) {
  // V < 0: beta = sgn(V) atan(alpha e2) keeps the lateral motion toward the path.
  const ControlParams p;
  const Summary straight = sweep(line(), 11.5, -0.2, 30.0, p);
  EXPECT_EQ(straight.settled, 63);
  EXPECT_LE(straight.worst_clean_rise, kV0Rounding);
  for (double rho : {1.0 / 1.5, -1.0 / 1.5}) {
    const geometry::Path a = arc(rho);
    const Summary s = sweep(a, a.length() - 0.3, -0.2, 30.0, p);
    EXPECT_EQ(s.settled, 63);
    EXPECT_LT(s.worst_settle_s, 12.0);
    EXPECT_LE(s.worst_clean_rise, kV0Rounding);
    EXPECT_LE(s.worst_v0_rise, kV0Bridge);
  }
}

TEST(ClosedLoop, ReversingAlongTheSCurveThroughItsCurvatureChanges) {
  // Issue 15's reversing trial: deploy/scenarios/s_curve_reverse's path (line, left arc
  // rho +1.25, right arc -1.25, line) driven from its end toward its start at the full
  // reverse stick (-0.15 m/s) and at -0.3 m/s. s decreases, so the law meets rho 0, then
  // -1.25, +1.25, 0 (signs along increasing s, the vehicle's heading). From all 63 starts
  // 0.3 m before the end: every one settles and stays settled through both curvature
  // changes, and V0 never rises on clean cycles. It rises only on the cycle whose step
  // carries the reference over a joint, where the law held the old curvature for that
  // step (zero-order hold); the same happens forward (checked below).
  const geometry::Path s_curve({0.5, 0.6, 0.0},
                               {{1.0, 0.0}, {0.4 * kPi, 1.25}, {0.4 * kPi, -1.25}, {1.0, 0.0}});
  const ControlParams p;
  for (double V : {-0.15, -0.3}) {
    // Stop 0.4 m before the start.
    const double duration_s = (s_curve.length() - 0.3 - 0.4) / std::abs(V);
    const Summary s = sweep(s_curve, s_curve.length() - 0.3, V, duration_s, p);
    EXPECT_EQ(s.settled, 63) << "V " << V;
    // The first joint (s = 3.51) is 0.7 m from the start, 4.7 s at 0.15 m/s, 2.3 s at 0.3.
    EXPECT_LT(s.worst_settle_s, 0.7 / std::abs(V) + 8.0) << "V " << V;
    EXPECT_LE(s.worst_clean_rise, kV0Rounding) << "V " << V;
    EXPECT_LT(s.worst_joint_rise, kV0JointRise) << "V " << V;
  }
  const Summary fw = sweep(s_curve, 0.3, 0.3, (s_curve.length() - 0.7) / 0.3, p);
  EXPECT_EQ(fw.settled, 63);
  EXPECT_LE(fw.worst_clean_rise, kV0Rounding);
  EXPECT_LT(fw.worst_joint_rise, kV0JointRise);
}

TEST(ClosedLoop, VariableStepOfTheEventDrivenNodeSettlesAsTheFixedStep) {
  // The node steps on every new input: steps 1-20 ms apart (uniform, seeded) instead of
  // a fixed 20 ms. The law is a static feedback of the errors measured at the step, so a
  // shorter step only holds each command for less time. The same claims as above hold,
  // and the worst settling moves by less than 1 s against the fixed step.
  const ControlParams p;
  struct Case {
    geometry::Path path;
    double s0;
  };
  for (const Case& c : {Case{line(), 0.5}, Case{arc(1.0 / 1.5), 0.3}, Case{arc(-1.0 / 1.5), 0.3}}) {
    StepJitter jitter;
    const Summary fixed = sweep(c.path, c.s0, 0.2, 30.0, p);
    const Summary var = sweep(c.path, c.s0, 0.2, 30.0, p, &jitter);
    std::printf("steps %.1f-%.1f ms: worst settling %.2f s (fixed 20 ms: %.2f s)\n", jitter.min_s * 1e3,
                jitter.max_s * 1e3, var.worst_settle_s, fixed.worst_settle_s);
    EXPECT_LT(jitter.min_s, 0.002);
    EXPECT_GT(jitter.max_s, 0.018);
    EXPECT_EQ(var.settled, 63);
    EXPECT_LT(var.worst_settle_s, 12.0);
    EXPECT_LT(std::abs(var.worst_settle_s - fixed.worst_settle_s), 1.0);
    EXPECT_LE(var.worst_v0_rise, kV0Bridge);
    EXPECT_LE(var.worst_clean_rise, kV0Rounding);
  }
}

TEST(ClosedLoop, CurvatureFeedforwardRemovesChatterOnArcs) {
  // Without the feedforward, e = 0 is not an equilibrium on an arc (e3' = rho V there)
  // and the Sontag formula slides on e3 = 0: omega flips between about 0 and 2 rho V
  // every cycle. Measured over the last 10 s from e2 = 0.2, e3 = 20 deg on R = 1.5 m at
  // 0.2 m/s: 0.267 rad/s per cycle (2 rho V = 0.267) without, 1.7e-9 with.
  ControlParams p;
  const geometry::Path a = arc(1.0 / 1.5);
  const RunResult with = simulate(a, 0.3, 0.2, 20 * kDeg, 0.2, 30.0, p);
  p.curvature_feedforward = false;
  const RunResult without = simulate(a, 0.3, 0.2, 20 * kDeg, 0.2, 30.0, p);
  EXPECT_GE(with.settle_s, 0.0);
  EXPECT_GE(without.settle_s, 0.0);  // it does converge, by sliding
  std::printf("late per-cycle |d omega|: %.3g with feedforward, %.3g without\n", with.late_du_max,
              without.late_du_max);
  EXPECT_LT(with.late_du_max, 1e-5);
  EXPECT_GT(without.late_du_max, 0.2);
}

TEST(ClosedLoop, HoveringTurnsInPlaceToThePathHeading) {
  // V = 0: no translation at all, and the heading aligns, also from the fallback region
  // |e3| > 84 deg (there the errors come from the closest point: the lateral axis does
  // not cross the line).
  const ControlParams p;
  const geometry::Path path = line();
  for (double e3_0 : {-170.0, -120.0, -60.0, -20.0, 30.0, 89.0, 120.0, 175.0}) {
    const geometry::Pose2 q0 = test::pose_with_error(path, 5.0, 0.0, 0.0);
    geometry::Pose2 q{q0.x - 0.3 * std::sin(q0.theta), q0.y + 0.3 * std::cos(q0.theta),
                      q0.theta - e3_0 * kDeg};
    const double x0 = q.x, y0 = q.y;
    double s = 5.0;
    double e3 = 0.0;
    double settle = -1.0;
    for (int k = 0; k < static_cast<int>(20.0 / kDt); ++k) {
      test::LateralError m = test::lateral_axis_error(path, q, s);
      if (!m.ok) {
        const geometry::PathError pe = geometry::path_error(path, q);
        m = {true, pe.proj.s_m, pe.err.e2, pe.err.e3, 0.0};
      }
      s = m.s_m;
      e3 = m.e3_rad;
      const LawOutput law = path_following_law({m.e2_m, m.e3_rad, m.rho_1_m, 0.0}, p);
      const double omega = stick_to_yaw_rate(yaw_rate_to_stick(law.u_rad_s, p), p);
      q = test::integrate(q, {0.0 * std::cos(law.beta_rad), 0.0 * std::sin(law.beta_rad), omega}, kDt);
      if (std::abs(e3) < kConvergedE3 && settle < 0.0) settle = k * kDt;
    }
    EXPECT_EQ(q.x, x0);
    EXPECT_EQ(q.y, y0);
    EXPECT_LT(std::abs(e3), kConvergedE3) << "from " << e3_0;
    EXPECT_LT(settle, 12.0) << "from " << e3_0;
    std::printf("hover from %+.0f deg: aligned to 1 deg after %.2f s\n", e3_0, settle);
  }
}

}  // namespace
}  // namespace cohelm::control

// --- issue 15: a water current, and the drift estimate that compensates it ------------

namespace cohelm::control {
namespace {

struct DriftRun {
  double final_e2{0.0};
  double rms_e2_late{0.0};   // RMS of e2 over the last half
  double v1_rise_max{0.0};   // largest one-cycle rise of V1 = V0 + K2 |w - w_hat|^2 / (2 k_d), unsaturated
  geometry::Vec2 final_w{};  // the estimate at the end, world frame
  double final_d{0.0};       // the body-fixed lateral estimate at the end
  double final_s{0.0};
};

// The kinematics with a world-fixed current w added to the commanded body velocity
// V (cos beta, sin beta) - R^T w_hat: what a vehicle without velocity sensor does.
DriftRun simulate_current(const geometry::Path& path, double s0, double V, geometry::Vec2 w,
                          double duration_s, const ControlParams& p) {
  DriftRun run;
  geometry::Pose2 q = test::pose_with_error(path, s0, 0.0, 0.0);
  double s = s0, v1_prev = -1.0, sum = 0.0;
  geometry::Vec2 w_hat{};
  double d_hat = 0.0;  // the body-fixed lateral part (no such bias here: its truth is 0)
  int n = 0;
  for (double t = 0.0; t <= duration_s; t += kDt) {
    const test::LateralError m = test::lateral_axis_error(path, q, s);
    if (!m.ok) break;
    s = m.s_m;
    const LawInput in{m.e2_m, m.e3_rad, m.rho_1_m, V};
    const LawOutput law = path_following_law(in, p);
    const double omega = stick_to_yaw_rate(yaw_rate_to_stick(law.u_rad_s, p), p);
    const geometry::Vec2 wb = geometry::rotate(w, -q.theta);  // current in the body frame
    if (p.drift_gain_1_s2 > 0.0) {
      const geometry::Vec2 err = w - w_hat;
      double v1 = law.v0 + p.k2_1_m2 * d_hat * d_hat / (2.0 * p.drift_gain_1_s2);
      if (p.current_gain_1_s2 > 0.0) v1 += p.k2_1_m2 * geometry::dot(err, err) / (2.0 * p.current_gain_1_s2);
      if (v1_prev >= 0.0 && !law.saturated) run.v1_rise_max = std::max(run.v1_rise_max, v1 - v1_prev);
      v1_prev = v1;
    }
    const geometry::Vec2 c = current_in_body(w_hat, q.theta) + geometry::Vec2{0.0, d_hat};
    w_hat = current_update(w_hat, in, q.theta, kDt, p);
    d_hat = drift_update(d_hat, m.e2_m, V, kDt, p);
    if (t > 0.5 * duration_s) {
      sum += m.e2_m * m.e2_m;
      ++n;
    }
    run.final_e2 = m.e2_m;
    q = test::integrate(
        q, {V * std::cos(law.beta_rad) - c.x + wb.x, V * std::sin(law.beta_rad) - c.y + wb.y, omega}, kDt);
  }
  run.rms_e2_late = n > 0 ? std::sqrt(sum / n) : 1e9;
  run.final_w = w_hat;
  run.final_d = d_hat;
  run.final_s = s;
  return run;
}

}  // namespace

TEST(ClosedLoop, DriftEstimateRemovesTheOffsetOfACrossCurrent) {
  // 0.1 m/s across a straight path at V = 0.2 m/s: without compensation the law settles
  // where V sin(atan(alpha e2)) cancels the current, e2 = tan(asin(0.5)) / alpha = 9.6 cm.
  ControlParams off;
  off.drift_gain_1_s2 = 0.0;
  off.current_gain_1_s2 = 0.0;
  ControlParams on;
  on.current_gain_1_s2 = 0.3;  // the world-frame estimate on (the default)
  on.drift_hold_s = 10.0;
  const geometry::Path l = line();
  const geometry::Vec2 w{-0.1 * std::sin(0.4), 0.1 * std::cos(0.4)};  // to the path's left
  const DriftRun a = simulate_current(l, 1.0, 0.2, w, 50.0, off);
  const DriftRun b = simulate_current(l, 1.0, 0.2, w, 50.0, on);
  std::printf(
      "line, 0.1 m/s cross current: e2 %.4f m without, %.5f m with the current estimate (lateral %.4f m/s), "
      "V1 rise %.2g\n",
      a.final_e2, b.final_e2, current_in_body(b.final_w, 0.4).y + b.final_d, b.v1_rise_max);
  EXPECT_NEAR(std::abs(a.final_e2), std::tan(std::asin(0.5)) / off.alpha_1_m, 0.005);
  EXPECT_LT(std::abs(b.final_e2), 0.002);
  // Together d and w cancel the lateral current (the line heads 0.4 rad); on a line the two
  // cannot be told apart (the same e2 drives both).
  EXPECT_NEAR(current_in_body(b.final_w, 0.4).y + b.final_d, 0.1, 0.005);
  // V1 = V0 + K2 d~^2 / (2 k_d) does not grow on unsaturated cycles (the adaptive law
  // cancels the cross term K2 e2 d~ of V0'), up to the discretisation of the 20 ms cycle.
  EXPECT_LT(b.v1_rise_max, 1e-5);  // measured 2e-6
  // Reversing the same way: sgn(V) in beta, and w' does not depend on V's sign.
  const DriftRun r = simulate_current(l, 11.0, -0.2, w, 50.0, on);
  EXPECT_LT(std::abs(r.final_e2), 0.002);
  // On an arc the body-frame current turns with the vehicle: the estimate tracks it.
  for (double rho : {1.0 / 1.5, -1.0 / 1.5}) {
    const geometry::Path arc_path = arc(rho);
    const DriftRun c = simulate_current(arc_path, 0.2, 0.2, {0.0, 0.05}, 25.0, off);
    const DriftRun d = simulate_current(arc_path, 0.2, 0.2, {0.0, 0.05}, 25.0, on);
    std::printf("arc rho %+.3f, 0.05 m/s current: late RMS e2 %.4f m without, %.4f m with\n", rho,
                c.rms_e2_late, d.rms_e2_late);
    EXPECT_LT(d.rms_e2_late, 0.5 * c.rms_e2_late);
  }
}

}  // namespace cohelm::control

namespace cohelm::control {

TEST(ClosedLoop, CurrentEstimateLearnedAcrossKeepsTheSpeedOverGroundHeadOn) {
  // issue 15: a 0.1 m/s current across the first leg is head-on on the second, after a
  // 90 deg turn. The lateral-only estimate (current_gain 0) cannot see it there, and the
  // vehicle makes V - 0.1 over ground; the world-frame estimate learned it across the
  // first leg (and in the turn) and keeps V (0.15 m/s) over ground.
  const geometry::Path l({0, 0, 0.0}, {{4.0, 0.0}, {0.5 * geometry::kPi * 0.7, 1.0 / 0.7}, {3.0, 0.0}});
  const geometry::Vec2 w{0.0, -0.1};  // to the right of the first leg = against the last
  ControlParams lateral_only;
  lateral_only.current_gain_1_s2 = 0.0;
  ControlParams on;
  on.current_gain_1_s2 = 0.3;  // the world-frame estimate on (the default)
  on.drift_hold_s = 10.0;
  const double V = 0.15;
  const double s_leg2 = 4.0 + 0.5 * geometry::kPi * 0.7;
  const DriftRun a = simulate_current(l, 0.2, V, w, 60.0, lateral_only);
  const DriftRun b = simulate_current(l, 0.2, V, w, 60.0, on);
  std::printf(
      "head-on after a turn, 60 s at V = %.2f: s %.2f m lateral-only, %.2f m with w (w_hat %.3f, %.3f)\n", V,
      a.final_s, b.final_s, b.final_w.x, b.final_w.y);
  // Over ground on the last leg: lateral-only about V - 0.1, with w close to V.
  EXPECT_GT(b.final_s, s_leg2 + 1.5);
  EXPECT_LT(a.final_s, s_leg2 + 1.0);
  // Measured: s 6.08 m lateral-only, 7.84 m with w; w_hat (-0.028, -0.058): d took part
  // of the lateral current on the first leg (the two share e2 there), w the rest, and
  // the head-on leg keeps adapting it.
  EXPECT_LT(b.final_w.y, -0.04);
  EXPECT_LT(std::abs(b.final_e2), 0.01);
}

}  // namespace cohelm::control
