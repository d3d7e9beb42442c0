#include "services/haptic_console/core/stick_model.hpp"

#include <algorithm>
#include <cmath>

#include "services/haptic_console/core/param_check.hpp"

namespace cohelm::haptic_console {
namespace {

constexpr double kMaxSubstepS = 1.0e-3;

double finite_or_zero(double v) { return std::isfinite(v) ? v : 0.0; }

}  // namespace

StickModel::StickModel(const StickParams& p) : p_(p) {
  constexpr const char* kWhere = "stick";
  require_key(in_range(p.inertia_kg_m2, 1e-5, 0.1), kWhere, "inertia_kg_m2", "must be in [1e-5, 0.1]");
  require_key(in_range(p.grip_lever_m, 0.02, 0.3), kWhere, "grip_lever_m", "must be in [0.02, 0.3]");
  require_key(in_range(p.viscous_n_s_rad, 0.0, 2.0), kWhere, "viscous_n_s_rad", "must be in [0, 2]");
  require_key(in_range(p.coulomb_n, 0.0, 1.0), kWhere, "coulomb_n", "must be in [0, 1]");
  require_key(p.coulomb_smoothing_rad_s > 0.0 && p.coulomb_smoothing_rad_s <= 1.0, kWhere,
              "coulomb_smoothing_rad_s", "must be in (0, 1]");
  require_key(in_range(p.spring_n_rad, 0.0, 20.0), kWhere, "spring_n_rad", "must be in [0, 20]");
  // The stick's travel is configured as stick_map.phi_max_rad (one key for both).
  require_key(p.phi_max_rad > 0.0 && p.phi_max_rad <= 1.0, "stick_map", "phi_max_rad", "must be in (0, 1]");
}

void StickModel::reset(const StickState& s) {
  s_.phi_rad = std::clamp(finite_or_zero(s.phi_rad), -p_.phi_max_rad, p_.phi_max_rad);
  s_.rate_rad_s = finite_or_zero(s.rate_rad_s);
  s_.at_limit = s_.phi_rad >= p_.phi_max_rad ? 1 : (s_.phi_rad <= -p_.phi_max_rad ? -1 : 0);
}

const StickState& StickModel::step(double dt_s, const StickForces& f) {
  if (!(dt_s > 0.0) || !std::isfinite(dt_s)) return s_;
  const int n = std::max(1, static_cast<int>(std::ceil(dt_s / kMaxSubstepS - 1e-9)));
  const double h = dt_s / n;
  for (int i = 0; i < n; ++i) substep(h, f);
  return s_;
}

void StickModel::substep(double dt_s, const StickForces& f) {
  const double j = p_.inertia_kg_m2 + std::max(0.0, finite_or_zero(f.hand_inertia_kg_m2));
  const double l = p_.grip_lever_m;
  const double force = finite_or_zero(f.motor_n) + finite_or_zero(f.hand_n) -
                       p_.coulomb_n * std::tanh(s_.rate_rad_s / p_.coulomb_smoothing_rad_s) -
                       p_.spring_n_rad * s_.phi_rad;
  // Viscous friction implicit: rate_new = rate + dt (L/J)(force - c rate_new).
  double rate = (s_.rate_rad_s + dt_s * l * force / j) / (1.0 + dt_s * l * p_.viscous_n_s_rad / j);
  double phi = s_.phi_rad + dt_s * rate;
  int limit = 0;
  if (phi >= p_.phi_max_rad) {
    phi = p_.phi_max_rad;
    rate = std::min(rate, 0.0);
    limit = 1;
  } else if (phi <= -p_.phi_max_rad) {
    phi = -p_.phi_max_rad;
    rate = std::max(rate, 0.0);
    limit = -1;
  }
  s_ = {phi, rate, limit};
}

}  // namespace cohelm::haptic_console
