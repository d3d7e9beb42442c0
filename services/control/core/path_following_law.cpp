#include "services/control/core/path_following_law.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "common/geometry/frames.hpp"
#include "services/control/core/smooth_step.hpp"

namespace cohelm::control {
namespace {

double clamp_e3(double e3_rad, const ControlParams& p) {
  const double lim = 0.5 * geometry::kPi - p.e3_margin_rad;
  return std::clamp(e3_rad, -lim, lim);
}

// Moves e2 toward the path until 1 + rho e2 / cos e3 >= curvature_margin; only a
// vehicle on the inner side of a curve, near or past its centre, is affected.
double clamp_e2(double e2_m, double e3_rad, double rho_1_m, const ControlParams& p) {
  const double bound = -(1.0 - p.curvature_margin) * std::cos(e3_rad);  // rho e2 >= bound
  if (rho_1_m * e2_m >= bound) return e2_m;
  return bound / rho_1_m;
}

}  // namespace

ErrorDynamics error_dynamics(double e2_m, double e3_rad, double rho_1_m, double speed_m_s, double beta_rad) {
  const double c3 = std::cos(e3_rad);
  const double t3 = std::tan(e3_rad);
  const double cb = std::cos(beta_rad);
  ErrorDynamics d;
  d.f1_m_s = speed_m_s * (cb * t3 - std::sin(beta_rad));
  d.f2_rad_s = rho_1_m * speed_m_s * cb / c3;
  d.g1_m_rad = -e2_m * t3;
  d.g2 = -(1.0 + rho_1_m * e2_m / c3);
  return d;
}

double translation_direction(double e2_m, double speed_m_s, const ControlParams& p) {
  const double sgn = speed_m_s < 0.0 ? -1.0 : 1.0;
  return std::clamp(sgn * std::atan(p.alpha_1_m * e2_m), -p.beta_max_rad, p.beta_max_rad);
}

double reference_speed(double e2_m, double e3_rad, double speed_m_s, double beta_rad, double omega_rad_s,
                       const ControlParams& p) {
  return (speed_m_s * std::cos(beta_rad) - e2_m * omega_rad_s) / std::cos(clamp_e3(e3_rad, p));
}

double sontag_feedback(double a, double b, double c0) {
  if (b == 0.0) return 0.0;
  const double b2 = b * b;
  if (!(b2 > 0.0)) {
    // b^2 underflowed: the limit of the formula is -c0 b for a <= 0 and unbounded for a > 0.
    return a > 0.0 ? -std::copysign(std::numeric_limits<double>::infinity(), b) : -c0 * b;
  }
  const double r = std::hypot(a, b2);  // sqrt(a^2 + b^4) without overflow
  // For a < 0, a + r cancels; (a + r) / b^2 = b^2 / (r - a) is the same number.
  const double q = a <= 0.0 ? b2 / (r - a) : (a + r) / b2;
  return -(c0 + q) * b;
}

double lyapunov_value(double e2_m, double e3_rad, const ControlParams& p) {
  return 0.5 * p.k2_1_m2 * e2_m * e2_m + 0.5 * p.k3_1_rad2 * e3_rad * e3_rad;
}

LawOutput path_following_law(const LawInput& in, const ControlParams& p) {
  LawOutput out;
  const double V = in.speed_m_s;
  const double rho = in.rho_1_m;
  out.v0 = lyapunov_value(in.e2_m, in.e3_rad, p);
  // beta uses the true e2: clamping only changes the heading law, the translation
  // still points at the path.
  out.beta_rad = translation_direction(in.e2_m, V, p);
  const double e3 = clamp_e3(in.e3_rad, p);
  const double e2 = clamp_e2(in.e2_m, e3, rho, p);
  out.e2_law_m = e2;
  out.e3_law_rad = e3;
  out.fallback = e3 != in.e3_rad || e2 != in.e2_m;

  const ErrorDynamics d = error_dynamics(e2, e3, rho, V, out.beta_rad);
  out.b = p.k2_1_m2 * e2 * d.g1_m_rad + p.k3_1_rad2 * e3 * d.g2;
  // Sontag's formula is applied to the drift f + g u_ff with input u - u_ff. For any
  // u_ff this gives V0' = -c0 b^2 - sqrt(a^2 + b^4) and leaves a at e3 = 0 unchanged, so
  // the CLF condition holds whatever the weight lambda.
  double lambda = 0.0;
  if (p.curvature_feedforward) {
    // lambda = 1 gives e3' = 0 without feedback, so e = 0 is an equilibrium on a curve.
    // It fades to 0 at the edge of D, where u_ff ~ 1 / cos e3 would turn the wrong way.
    const double lim = 0.5 * geometry::kPi - p.e3_margin_rad;
    lambda = quintic_step((lim - std::abs(e3)) / p.feedforward_fade_rad);
  }
  const double cb = std::cos(out.beta_rad);
  const double denom = std::cos(e3) + rho * e2;  // >= curvature_margin cos e3 > 0 in D
  out.u_ff_rad_s = lambda * rho * V * cb / denom;
  // f + g u_ff in closed form: the second component cancels exactly for lambda = 1.
  const double f1 = V * (cb * std::tan(e3) * (1.0 - lambda * rho * e2 / denom) - std::sin(out.beta_rad));
  const double f2 = (1.0 - lambda) * d.f2_rad_s;
  out.a = p.k2_1_m2 * e2 * f1 + p.k3_1_rad2 * e3 * f2;
  out.u_unsat_rad_s = out.u_ff_rad_s + sontag_feedback(out.a, out.b, p.c0_1_s);
  out.saturated = !(std::abs(out.u_unsat_rad_s) <= p.omega_max_rad_s);
  out.u_rad_s = std::clamp(out.u_unsat_rad_s, -p.omega_max_rad_s, p.omega_max_rad_s);
  return out;
}

namespace {
constexpr double kDriftAdaptMaxE2M = 0.15;  // m
}  // namespace

geometry::Vec2 current_regressor(double e2_m, double e3_rad, double rho_1_m, const ControlParams& p) {
  const double c3 = std::cos(e3_rad);
  return {p.k2_1_m2 * e2_m * std::tan(e3_rad) + p.drift_along_gain * p.k3_1_rad2 * e3_rad * rho_1_m / c3,
          -p.k2_1_m2 * e2_m};
}

geometry::Vec2 current_in_body(geometry::Vec2 w_m_s, double yaw_rad) {
  return geometry::rotate(w_m_s, -yaw_rad);
}

double drift_update(double d_m_s, double e2_m, double speed_m_s, double dt_s, const ControlParams& p) {
  if (p.drift_gain_1_s2 <= 0.0 || std::abs(speed_m_s) < p.drift_min_speed_m_s || !(dt_s > 0.0)) return d_m_s;
  // Only near the path, where the linear analysis holds: a transient (a reset vehicle, a
  // path found again far off) must not wind the estimate up.
  if (std::abs(e2_m) > kDriftAdaptMaxE2M) return d_m_s;
  return std::clamp(d_m_s - dt_s * p.drift_gain_1_s2 * e2_m, -p.drift_max_m_s, p.drift_max_m_s);
}

geometry::Vec2 current_update(geometry::Vec2 w_m_s, const LawInput& in, double yaw_rad, double dt_s,
                              const ControlParams& p) {
  if (p.drift_gain_1_s2 <= 0.0 || std::abs(in.speed_m_s) < p.drift_min_speed_m_s || !(dt_s > 0.0))
    return w_m_s;
  // Only near the path, where the analysis holds: a transient (a reset vehicle, a path
  // found again far off) must not wind the estimate up. Outside D the regressor is not
  // that of the dynamics (tan e3 and 1 / cos e3 grow without bound).
  if (std::abs(in.e2_m) > kDriftAdaptMaxE2M) return w_m_s;
  if (std::abs(in.e3_rad) > 0.5 * geometry::kPi - p.e3_margin_rad) return w_m_s;
  if (1.0 + in.rho_1_m * in.e2_m / std::cos(in.e3_rad) < p.curvature_margin) return w_m_s;
  const geometry::Vec2 phi = current_regressor(in.e2_m, in.e3_rad, in.rho_1_m, p);
  const geometry::Vec2 w = w_m_s + (dt_s * p.current_gain_1_s2 / p.k2_1_m2) * geometry::rotate(phi, yaw_rad);
  const double n = geometry::norm(w);
  return n > p.drift_max_m_s ? (p.drift_max_m_s / n) * w : w;
}

}  // namespace cohelm::control
