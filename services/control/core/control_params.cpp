#include "services/control/core/control_params.hpp"

#include <cmath>

#include "common/geometry/frames.hpp"
#include "common/stickmap/guidance_range.hpp"

namespace cohelm::control {
namespace {

// lo < v <= hi (open_lo) or lo <= v <= hi; false also for NaN.
bool in_range(double v, double lo, double hi, bool open_lo) {
  if (!std::isfinite(v)) return false;
  return (open_lo ? v > lo : v >= lo) && v <= hi;
}

}  // namespace

std::string validate_params(const ControlParams& p) {
  struct Rule {
    const char* name;
    double value;
    double lo;
    double hi;
    bool open_lo;
  };
  const Rule rules[] = {
      {"k2_1_m2", p.k2_1_m2, 0.0, 100.0, true},
      {"k3_1_rad2", p.k3_1_rad2, 0.0, 100.0, true},
      {"c0_1_s", p.c0_1_s, 0.0, 100.0, true},
      {"alpha_1_m", p.alpha_1_m, 0.0, 50.0, true},
      {"beta_max_rad", p.beta_max_rad, 0.0, 1.5, true},
      {"e3_margin_rad", p.e3_margin_rad, 0.01, 1.0, false},
      {"feedforward_fade_rad", p.feedforward_fade_rad, 0.01, 0.5 * (0.5 * geometry::kPi - p.e3_margin_rad),
       false},
      {"curvature_margin", p.curvature_margin, 0.01, 0.9, false},
      {"v_max_m_s", p.v_max_m_s, 0.0, 2.0, true},
      {"omega_max_rad_s", p.omega_max_rad_s, 0.0, 3.0, true},
      {"phi_max_rad", p.phi_max_rad, 0.0, 1.5, true},
      {"phi_deadband_rad", p.phi_deadband_rad, 0.0, 0.5 * p.phi_max_rad, false},
      {"stick_rounding", p.stick_rounding, 0.01, 0.5, false},
      {"guidance_bridge_rad_s", p.guidance_bridge_rad_s, 0.0, 0.1 * p.omega_max_rad_s, false},
      {"guidance_kp_n_rad", p.guidance_kp_n_rad, 0.0, 100.0, false},
      {"guidance_kd_n_s_rad", p.guidance_kd_n_s_rad, 0.0, 10.0, false},
      {"operator_timeout_s", p.operator_timeout_s, 0.0, 5.0, true},
      {"path_timeout_s", p.path_timeout_s, 0.0, 5.0, true},
      {"vehicle_timeout_s", p.vehicle_timeout_s, 0.0, 10.0, true},
      {"future_tolerance_s", p.future_tolerance_s, 0.0, 1.0, false},
      {"blend_time_s", p.blend_time_s, 0.0, 10.0, false},
      {"fade_out_s", p.fade_out_s, 0.0, 5.0, false},
      {"dt_max_s", p.dt_max_s, 0.0, 1.0, true},
      {"speed_input_max_m_s", p.speed_input_max_m_s, 0.0, 5.0, true},
      {"e2_input_max_m", p.e2_input_max_m, 0.0, 20.0, true},
      {"rho_input_max_1_m", p.rho_input_max_1_m, 0.0, 100.0, true},
      {"phi_input_max_rad", p.phi_input_max_rad, p.phi_max_rad, stickmap::kGuidancePhiMaxRad, false},
      // issue 15: drift compensation
      {"drift_gain_1_s2", p.drift_gain_1_s2, 0.0, 5.0, false},
      {"drift_max_m_s", p.drift_max_m_s, 0.0, 1.0, false},
      {"drift_min_speed_m_s", p.drift_min_speed_m_s, 0.0, 1.0, false},
  };
  for (const Rule& r : rules) {
    if (!in_range(r.value, r.lo, r.hi, r.open_lo)) {
      return std::string(r.name) + ": " + std::to_string(r.value) + " outside " + (r.open_lo ? "(" : "[") +
             std::to_string(r.lo) + ", " + std::to_string(r.hi) + "]";
    }
  }
  return {};
}

}  // namespace cohelm::control
