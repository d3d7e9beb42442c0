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
  // The turn's Coriolis and centripetal forces at the rate the hull turns (the gyro's, else
  // the commanded one); a non-finite axis stays neutral and adds nothing.
  const double r = in.yaw_rate_known && std::isfinite(in.yaw_rate_rad_s) ? in.yaw_rate_rad_s
                   : std::isfinite(in.omega_rad_s)                       ? in.omega_rad_s
                                                                         : 0.0;
  const double u = std::isfinite(in.v_xi_m_s) ? in.v_xi_m_s : 0.0;
  const double v = std::isfinite(in.v_eta_m_s) ? in.v_eta_m_s : 0.0;
  if (std::isfinite(in.v_xi_m_s)) {
    const double a = std::isfinite(in.a_xi_m_s2) ? in.a_xi_m_s2 : 0.0;
    const double fx = ff.surge_mass_kg * a + damping_force(in.v_xi_m_s, ff.x_u_n_s_m, ff.x_uu_n_s2_m2) -
                      ff.sway_mass_kg * v * r;
    m.x = stick_for_thrust_fraction(fx / ff.max_surge_n, ardusub);
  }
  if (std::isfinite(in.v_eta_m_s)) {
    const double a = std::isfinite(in.a_eta_m_s2) ? in.a_eta_m_s2 : 0.0;
    const double fy = ff.sway_mass_kg * a + damping_force(in.v_eta_m_s, ff.y_v_n_s_m, ff.y_vv_n_s2_m2) +
                      ff.surge_mass_kg * u * r;
    m.y = stick_for_thrust_fraction(-fy / ff.max_sway_n, ardusub);  // MAVLink y is to the right
  }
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

VelocityReference::Out VelocityReference::update(double u_d_m_s, double v_d_m_s, double dt_s) {
  const bool ok = std::isfinite(u_d_m_s) && std::isfinite(v_d_m_s) && std::isfinite(dt_s) && dt_s > 0.0;
  if (!(time_s_ > 0.0)) {
    if (ok) {
      u_ = u_d_m_s;
      v_ = v_d_m_s;
    }
    return {u_, v_, 0.0, 0.0};
  }
  if (ok) {
    const double k = 1.0 - std::exp(-dt_s / time_s_);
    u_ += k * (u_d_m_s - u_);
    v_ += k * (v_d_m_s - v_);
  }
  // The model's acceleration at the new state, toward the setpoint held.
  const double ud = std::isfinite(u_d_m_s) ? u_d_m_s : u_;
  const double vd = std::isfinite(v_d_m_s) ? v_d_m_s : v_;
  return {u_, v_, (ud - u_) / time_s_, (vd - v_) / time_s_};
}

}  // namespace cohelm::vehicle_io::mavlink
