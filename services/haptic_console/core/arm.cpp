#include "services/haptic_console/core/arm.hpp"

#include <algorithm>
#include <cmath>

#include "services/haptic_console/core/param_check.hpp"

namespace cohelm::haptic_console {

ArmImpedance::ArmImpedance(const ArmParams& p) : p_(p), k_(p.stiffness_n_rad) {
  constexpr const char* kWhere = "operator.arm";
  require_key(in_range(p.stiffness_n_rad, 1.0, 200.0), kWhere, "stiffness_n_rad", "must be in [1, 200]");
  require_key(in_range(p.compliant_stiffness_n_rad, 0.0, p.stiffness_n_rad), kWhere,
              "compliant_stiffness_n_rad", "must be in [0, stiffness_n_rad]");
  require_key(in_range(p.damping_n_s_rad, 0.0, 5.0), kWhere, "damping_n_s_rad", "must be in [0, 5]");
  require_key(in_range(p.inertia_kg_m2, 0.0, 0.05), kWhere, "inertia_kg_m2", "must be in [0, 0.05]");
  require_key(in_range(p.force_max_n, 1.0, 50.0), kWhere, "force_max_n", "must be in [1, 50]");
  require_key(in_range(p.stiffness_tc_s, 0.01, 1.0), kWhere, "stiffness_tc_s", "must be in [0.01, 1]");
  require_key(in_range(p.correction_ti_s, 0.05, 5.0), kWhere, "correction_ti_s", "must be in [0.05, 5]");
  require_key(in_range(p.correction_max_rad, 0.0, 1.0), kWhere, "correction_max_rad", "must be in [0, 1]");
}

double ArmImpedance::step(double dt_s, double phi_ref_rad, double engagement, const StickState& stick) {
  if (!(dt_s > 0.0) || !std::isfinite(dt_s)) dt_s = 0.0;
  const double e = std::isfinite(engagement) ? std::clamp(engagement, 0.0, 1.0) : 0.0;
  const double ref = std::isfinite(phi_ref_rad) ? phi_ref_rad : 0.0;
  const double k_target =
      p_.compliant_stiffness_n_rad + e * (p_.stiffness_n_rad - p_.compliant_stiffness_n_rad);
  k_ += (dt_s / (p_.stiffness_tc_s + dt_s)) * (k_target - k_);

  const double err = ref - stick.phi_rad;
  const double dz = (e * err - (1.0 - e) * z_) * dt_s / p_.correction_ti_s;
  // Integrating further into a saturated force only winds up; letting it unwind is fine.
  const double f_now = k_ * (err + z_) - p_.damping_n_s_rad * stick.rate_rad_s;
  if (!(saturated_ && dz * f_now > 0.0)) {
    z_ = std::clamp(z_ + dz, -p_.correction_max_rad, p_.correction_max_rad);
  }
  const double f = k_ * (err + z_) - p_.damping_n_s_rad * stick.rate_rad_s;
  saturated_ = std::abs(f) >= p_.force_max_n;
  return std::clamp(f, -p_.force_max_n, p_.force_max_n);
}

}  // namespace cohelm::haptic_console
