#include "services/vehicle_io/core/sim/velocity_controller.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "services/vehicle_io/core/sim/thrusters.hpp"

using namespace cohelm::vehicle_io::sim;

namespace {

constexpr double kDt = 0.002;

enum class Axis { kSurge, kSway, kYaw };

double component(const BodyVelocity& v, Axis a) {
  return a == Axis::kSurge ? v.u_m_s : a == Axis::kSway ? v.v_m_s : v.r_rad_s;
}

BodyVelocity along(Axis a, double x) {
  BodyVelocity v{};
  (a == Axis::kSurge ? v.u_m_s : a == Axis::kSway ? v.v_m_s : v.r_rad_s) = x;
  return v;
}

// The closed loop hull + thrusters + controller, as SimVehicle runs it, but with a
// controller model that may differ from the hull.
struct Loop {
  RigidBodyModel hull;
  ThrustAllocator alloc;
  ThrusterBank bank;
  VelocityController ctl;

  Loop(const HydroParams& hull_p, const HydroParams& model_p, const VelocityControllerParams& cp = {})
      : hull(hull_p), ctl(model_p, cp) {}

  void step(const BodyVelocity& sp) {
    const Allocation a = alloc.allocate(ctl.update(sp, hull.state().nu, kDt));
    ctl.set_achieved(a.achieved);
    bank.step(a.thrust_n, kDt);
    hull.step(kDt, alloc.force(bank.thrust()));
  }
};

struct StepResponse {
  double rise_s{-1.0};      // 10 % -> 90 %
  double overshoot{0.0};    // fraction of the step
  double final_error{0.0};  // fraction of the step, at the end
  double error_at_2s{0.0};  // fraction of the step, 2 s after the step
};

StepResponse step_response(Loop& loop, Axis axis, double from, double to, double seconds) {
  StepResponse r;
  const double span = to - from;
  double t10 = -1.0;
  double t90 = -1.0;
  double peak = 0.0;
  const int n = static_cast<int>(std::lround(seconds / kDt));
  for (int i = 1; i <= n; ++i) {
    loop.step(along(axis, to));
    const double y = (component(loop.hull.state().nu, axis) - from) / span;
    if (t10 < 0.0 && y >= 0.1) t10 = i * kDt;
    if (t90 < 0.0 && y >= 0.9) t90 = i * kDt;
    peak = std::max(peak, y);
    if (i == static_cast<int>(std::lround(2.0 / kDt))) r.error_at_2s = 1.0 - y;
    r.final_error = 1.0 - y;
  }
  r.rise_s = t90 - t10;
  r.overshoot = peak - 1.0;
  return r;
}

HydroParams scaled(double k) {
  HydroParams p;
  p.mass_kg *= k;
  p.iz_kg_m2 *= k;
  p.x_udot_kg *= k;
  p.y_vdot_kg *= k;
  p.n_rdot_kg_m2 *= k;
  p.x_u_n_s_m *= k;
  p.y_v_n_s_m *= k;
  p.n_r_nm_s_rad *= k;
  p.x_uu_n_s2_m2 *= k;
  p.y_vv_n_s2_m2 *= k;
  p.n_rr_nm_s2_rad2 *= k;
  return p;
}

}  // namespace

// Stated in velocity_controller.hpp: rise 0.30 s, overshoot < 1 % with an exact model.
TEST(VelocityController, StepsInEachAxisWithExactModel) {
  struct Case {
    Axis axis;
    double to;
  };
  for (const Case c : {Case{Axis::kSurge, 0.2}, Case{Axis::kSurge, 0.5}, Case{Axis::kSway, 0.3},
                       Case{Axis::kSway, -0.5}, Case{Axis::kYaw, 0.5}, Case{Axis::kYaw, -1.0}}) {
    Loop loop({}, {});
    const StepResponse r = step_response(loop, c.axis, 0.0, c.to, 4.0);
    SCOPED_TRACE(testing::Message() << "axis " << static_cast<int>(c.axis) << " to " << c.to);
    EXPECT_GT(r.rise_s, 0.25);  // measured 0.29-0.30 s: the reference model sets it
    EXPECT_LT(r.rise_s, 0.32);
    EXPECT_LT(r.overshoot, 0.01);
    EXPECT_LT(std::abs(r.final_error), 1e-3);
  }
}

TEST(VelocityController, StepDownAndReversal) {
  Loop loop({}, {});
  step_response(loop, Axis::kSurge, 0.0, 0.5, 3.0);
  // Reversing asks far more than the 85 N reverse authority: measured 1.0 % overshoot.
  const StepResponse r = step_response(loop, Axis::kSurge, 0.5, -0.3, 4.0);
  EXPECT_LT(r.rise_s, 0.32);
  EXPECT_LT(r.overshoot, 0.02);
  EXPECT_LT(std::abs(r.final_error), 1e-3);
}

// Stated: with the model's inertia and damping off by 0.7-2, rise 0.15-0.37 s, overshoot
// <= 4.3 % (7.8 % at 0.5), error after 2 s < 0.5 %: the PI does the rest.
TEST(VelocityController, ToleratesModelError) {
  for (double k : {0.5, 0.7, 1.5, 2.0}) {
    for (Axis axis : {Axis::kSurge, Axis::kSway, Axis::kYaw}) {
      Loop loop({}, scaled(k));
      const StepResponse r = step_response(loop, axis, 0.0, 0.4, 4.0);
      SCOPED_TRACE(testing::Message() << "model x" << k << " axis " << static_cast<int>(axis));
      EXPECT_GT(r.rise_s, 0.14);
      EXPECT_LT(r.rise_s, k < 0.6 ? 0.44 : 0.37);
      EXPECT_LT(r.overshoot, k < 0.6 ? 0.08 : 0.045);
      EXPECT_LT(std::abs(r.error_at_2s), 0.005);
      EXPECT_LT(std::abs(r.final_error), 1e-4);
    }
  }
}

TEST(VelocityController, IntegratorRemovesSteadyErrorFromWrongModel) {
  // Without the integrator a model 40 % too light in damping leaves a steady error.
  VelocityControllerParams no_i;
  no_i.ki_u_1_s2 = 0.0;
  Loop p_only({}, scaled(0.6), no_i);
  const StepResponse r0 = step_response(p_only, Axis::kSurge, 0.0, 0.4, 6.0);
  EXPECT_GT(r0.final_error, 0.02);
  Loop pi({}, scaled(0.6));
  const StepResponse r1 = step_response(pi, Axis::kSurge, 0.0, 0.4, 6.0);
  EXPECT_LT(std::abs(r1.final_error), 1e-3);
}

TEST(VelocityController, AntiWindupUnderSaturation) {
  // 3 m/s is beyond the top speed (2.38 m/s at 113 N): the allocator saturates for 5 s.
  Loop loop({}, {});
  for (int i = 0; i < 2500; ++i) loop.step({3.0, 0.0, 0.0});
  EXPECT_GT(loop.hull.state().nu.u_m_s, 2.3);
  // The integrator did not wind up toward its 40 N clamp while saturated...
  EXPECT_LT(std::abs(loop.ctl.integral_force().x_n), 5.0);
  // ...so the drop to 0.5 m/s neither undershoots nor lingers.
  const StepResponse r = step_response(loop, Axis::kSurge, loop.hull.state().nu.u_m_s, 0.5, 3.0);
  EXPECT_LT(r.overshoot, 0.01);
  EXPECT_LT(std::abs(r.error_at_2s), 1e-3);
}

TEST(VelocityController, CoriolisFeedForwardPreventsSideslipInTurns) {
  // Turning at 0.4 m/s and 0.5 rad/s needs (m - X_udot) u r = 3.4 N of sway force.
  const BodyVelocity sp{0.4, 0.0, 0.5};
  double slip_with = 0.0;
  double slip_without = 0.0;
  VelocityControllerParams off;
  off.coriolis_feedforward = false;
  Loop with({}, {});
  Loop without({}, {}, off);
  for (int i = 0; i < 2500; ++i) {
    with.step(sp);
    without.step(sp);
    slip_with = std::max(slip_with, std::abs(with.hull.state().nu.v_m_s));
    slip_without = std::max(slip_without, std::abs(without.hull.state().nu.v_m_s));
  }
  // Measured: 1.0 mm/s with the feed-forward, 14 mm/s with only the sway PI to catch it.
  EXPECT_LT(slip_with, 0.002);
  EXPECT_GT(slip_without, 0.01);
  EXPECT_NEAR(with.hull.state().nu.u_m_s, 0.4, 1e-3);
  EXPECT_NEAR(with.hull.state().nu.r_rad_s, 0.5, 1e-3);
}

TEST(VelocityController, NonFiniteInputResetsAndReturnsZero) {
  VelocityController ctl;
  for (int i = 0; i < 100; ++i) ctl.update({0.3, 0.0, 0.0}, {0.0, 0.0, 0.0}, kDt);
  EXPECT_GT(ctl.integral_force().x_n, 0.0);
  const Tau t = ctl.update({std::numeric_limits<double>::quiet_NaN(), 0.0, 0.0}, {}, kDt);
  EXPECT_EQ(t.x_n, 0.0);
  EXPECT_EQ(t.y_n, 0.0);
  EXPECT_EQ(t.n_nm, 0.0);
  EXPECT_EQ(ctl.integral_force().x_n, 0.0);
}

TEST(VelocityController, StartsBumplessFromMeasuredVelocity) {
  // Engaging on a hull already moving at the setpoint asks only for the force that holds it.
  VelocityController ctl;
  const BodyVelocity nu{0.4, 0.0, 0.0};
  const Tau t = ctl.update(nu, nu, kDt);
  EXPECT_NEAR(t.x_n, 4.03 * 0.4 + 18.18 * 0.16, 1e-9);
}
