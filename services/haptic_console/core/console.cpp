#include "services/haptic_console/core/console.hpp"

#include <algorithm>
#include <cmath>

#include "services/haptic_console/core/param_check.hpp"

namespace cohelm::haptic_console {

SimConsole::SimConsole(const ConsoleParams& p)
    : stick_(p.stick), haptic_(p.haptic), speed_(p.speed), yaw_(p.yaw) {
  require_key(std::abs(p.stick.phi_max_rad - p.yaw.phi_max_rad) <= 1e-9, "stick_map", "phi_max_rad",
              "must equal the simulated stick's travel (stick.phi_max_rad)");
}

ConsoleOutputs SimConsole::step(double dt_s, const ConsoleInputs& in) {
  ConsoleOutputs out;
  out.haptic = haptic_.step(in.t_s, dt_s, in.guidance, stick_.state(), in.device_ok);
  out.hand_force_n = std::isfinite(in.hand_force_n) ? in.hand_force_n : 0.0;
  stick_.step(dt_s, {out.haptic.motor_force_n, out.hand_force_n, in.hand_inertia_kg_m2});
  out.stick = stick_.state();
  out.stick_x = std::isfinite(in.stick_x) ? std::clamp(in.stick_x, -1.0, 1.0) : 0.0;
  out.speed_m_s = speed_.speed(out.stick_x);
  out.omega_d_rad_s = yaw_.omega(out.stick.phi_rad);
  out.assist_off = in.assist_off;
  out.device_ok = in.device_ok;
  return out;
}

}  // namespace cohelm::haptic_console
