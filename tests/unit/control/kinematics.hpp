// Test-side plant for the control tests: planar kinematics of frames.hpp (paper eq. 1)
// and the error measurement the law assumes (reference point where the vehicle's
// lateral axis crosses the path, so e1 = 0). Not part of the core.
#pragma once

#include <algorithm>
#include <cmath>

#include "common/geometry/path.hpp"
#include "common/geometry/se2.hpp"

namespace cohelm::control::test {

struct BodyVelocity {
  double v_xi_m_s{0.0};
  double v_eta_m_s{0.0};
  double omega_rad_s{0.0};
};

/// Integrates q' = R(theta) [v_xi, v_eta], theta' = omega over dt with the body
/// velocities held (one control cycle), by RK4 on `substeps` sub-steps.
inline geometry::Pose2 integrate(const geometry::Pose2& q0, const BodyVelocity& v, double dt_s,
                                 int substeps = 4) {
  auto deriv = [&v](const geometry::Pose2& q) {
    const geometry::Vec2 w = geometry::rotate({v.v_xi_m_s, v.v_eta_m_s}, q.theta);
    return geometry::Pose2{w.x, w.y, v.omega_rad_s};
  };
  auto add = [](const geometry::Pose2& a, const geometry::Pose2& d, double k) {
    return geometry::Pose2{a.x + k * d.x, a.y + k * d.y, a.theta + k * d.theta};
  };
  geometry::Pose2 q = q0;
  const double h = dt_s / substeps;
  for (int i = 0; i < substeps; ++i) {
    const geometry::Pose2 k1 = deriv(q);
    const geometry::Pose2 k2 = deriv(add(q, k1, 0.5 * h));
    const geometry::Pose2 k3 = deriv(add(q, k2, 0.5 * h));
    const geometry::Pose2 k4 = deriv(add(q, k3, h));
    q = {q.x + h / 6.0 * (k1.x + 2.0 * k2.x + 2.0 * k3.x + k4.x),
         q.y + h / 6.0 * (k1.y + 2.0 * k2.y + 2.0 * k3.y + k4.y),
         q.theta + h / 6.0 * (k1.theta + 2.0 * k2.theta + 2.0 * k3.theta + k4.theta)};
  }
  return q;
}

struct LateralError {
  bool ok{false};  ///< Newton converged to a crossing inside the path
  double s_m{0.0};
  double e2_m{0.0};
  double e3_rad{0.0};
  double rho_1_m{0.0};
};

/// The reference point on the vehicle's lateral axis: solves e1(s) = 0 by Newton from
/// s_guess (de1/ds = cos e3 > 0 in the law's domain), so the point is followed
/// continuously as vision would.
inline LateralError lateral_axis_error(const geometry::Path& path, const geometry::Pose2& q, double s_guess) {
  LateralError out;
  double s = std::clamp(s_guess, 0.0, path.length());
  for (int it = 0; it < 50; ++it) {
    const geometry::Pose2 r = path.pose_at(s);
    const geometry::TrackingError e = geometry::tracking_error(q, r);
    const double slope = std::cos(e.e3);
    if (slope < 1e-3) return out;
    const double step = std::clamp(e.e1 / slope, -0.5, 0.5);
    s = std::clamp(s - step, 0.0, path.length());
    if (std::abs(e.e1) < 1e-12) break;
  }
  const geometry::Pose2 r = path.pose_at(s);
  const geometry::TrackingError e = geometry::tracking_error(q, r);
  out.ok = std::abs(e.e1) < 1e-9 && s > 0.0 && s < path.length();
  out.s_m = s;
  out.e2_m = e.e2;
  out.e3_rad = e.e3;
  out.rho_1_m = path.curvature_at(s);
  return out;
}

/// The pose whose errors to the path point at s0 are (e1 = 0, e2, e3).
inline geometry::Pose2 pose_with_error(const geometry::Path& path, double s0_m, double e2_m, double e3_rad) {
  const geometry::Pose2 r = path.pose_at(s0_m);
  const double theta = r.theta - e3_rad;
  const geometry::Vec2 p = r.position() - geometry::rotate({0.0, e2_m}, theta);
  return {p.x, p.y, theta};
}

}  // namespace cohelm::control::test
