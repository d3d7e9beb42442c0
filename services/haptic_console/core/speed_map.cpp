#include "services/haptic_console/core/speed_map.hpp"

#include <algorithm>
#include <cmath>

#include "services/haptic_console/core/param_check.hpp"

namespace cohelm::haptic_console {

SpeedMap::SpeedMap(const SpeedMapParams& p) : p_(p) {
  constexpr const char* kWhere = "speed";
  require_key(p.deadband >= 0.0 && p.deadband < 0.5, kWhere, "deadband", "must be in [0, 0.5)");
  require_key(p.v_forward_max_m_s > 0.0 && p.v_forward_max_m_s <= 1.0, kWhere, "v_forward_max_m_s",
              "must be in (0, 1]");
  require_key(in_range(p.v_reverse_max_m_s, 0.0, 1.0), kWhere, "v_reverse_max_m_s", "must be in [0, 1]");
  require_key(in_range(p.expo, 0.0, 1.0), kWhere, "expo", "must be in [0, 1]");
}

double SpeedMap::speed(double stick_x) const {
  if (!std::isfinite(stick_x)) return 0.0;
  const double a = std::min(std::abs(stick_x), 1.0);
  if (a <= p_.deadband) return 0.0;
  const double z = (a - p_.deadband) / (1.0 - p_.deadband);
  const double shape = (1.0 - p_.expo) * z + p_.expo * z * z * z;
  return stick_x > 0.0 ? p_.v_forward_max_m_s * shape : -p_.v_reverse_max_m_s * shape;
}

double SpeedMap::stick(double speed_m_s) const {
  if (!std::isfinite(speed_m_s) || speed_m_s == 0.0) return 0.0;
  const double vmax = speed_m_s > 0.0 ? p_.v_forward_max_m_s : p_.v_reverse_max_m_s;
  if (vmax <= 0.0) return 0.0;
  const double y = std::min(std::abs(speed_m_s) / vmax, 1.0);
  // The shape is increasing on [0, 1] but its slope vanishes at 0 when expo = 1, so
  // bisection (always converging, 2^-52 after 52 halvings) rather than Newton.
  double lo = 0.0;
  double hi = 1.0;
  for (int i = 0; i < 52; ++i) {
    const double z = 0.5 * (lo + hi);
    const double f = (1.0 - p_.expo) * z + p_.expo * z * z * z;
    (f < y ? lo : hi) = z;
  }
  const double z = 0.5 * (lo + hi);
  return std::copysign(p_.deadband + z * (1.0 - p_.deadband), speed_m_s);
}

}  // namespace cohelm::haptic_console
