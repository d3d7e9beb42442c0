#include "services/vehicle_io/core/mavlink/stick_map.hpp"

#include <algorithm>
#include <cmath>

namespace cohelm::vehicle_io::mavlink {

double damping_force(double speed, double linear, double quadratic) {
  return -(linear * speed + quadratic * speed * std::abs(speed));
}

ManualControl neutral_sticks(std::uint8_t target) {
  ManualControl m;
  m.x = 0;
  m.y = 0;
  m.z = 500;
  m.r = 0;
  m.target = target;
  return m;
}

ManualControl sticks_for(const StickInput& in, const FeedForwardParams& ff, const ArduSubInputParams& ardusub,
                         std::uint8_t target) {
  ManualControl m = neutral_sticks(target);
  if (std::isfinite(in.v_xi_m_s))
    m.x = stick_for_thrust_fraction(
        damping_force(in.v_xi_m_s, ff.x_u_n_s_m, ff.x_uu_n_s2_m2) / ff.max_surge_n, ardusub);
  if (std::isfinite(in.v_eta_m_s))
    m.y = stick_for_thrust_fraction(
        -damping_force(in.v_eta_m_s, ff.y_v_n_s_m, ff.y_vv_n_s2_m2) / ff.max_sway_n, ardusub);
  if (std::isfinite(in.omega_rad_s)) m.r = stick_for_yaw_rate_cw(-in.omega_rad_s, ardusub);
  if (in.depth_known && std::isfinite(in.depth_m) && std::isfinite(in.depth_target_m) &&
      in.depth_target_m >= 0.0) {
    const double err = in.depth_m - in.depth_target_m;  // > 0: too deep, climb (z > 500)
    if (std::abs(err) > ff.depth_band_m) {
      const double dz = std::clamp(ff.depth_gain_per_m * err, -ff.max_climb_stick, ff.max_climb_stick);
      m.z = static_cast<std::int16_t>(500 + std::lround(dz));
    }
  }
  return m;
}

}  // namespace cohelm::vehicle_io::mavlink
