#include "services/haptic_console/devices/sim_device.hpp"

namespace cohelm::haptic_console {

SimDevice::SimDevice(const ConsoleParams& console, const SimDeviceParams& p, const ButtonParams& buttons)
    : console_(console), p_(p), actions_(buttons, PilotArmParams{false}) {}

SimDevice::~SimDevice() { delete current_; }

DeviceOutputs SimDevice::step(const DeviceInputs& in) {
  if (SimParticipant* next = handoff_.take(current_)) {
    // A new participant starts from a centred, resting stick, as a person sitting down.
    current_ = next;
    reported_ = 0;
    console_.stick_model().reset({});
    generation_.store(next->generation, std::memory_order_relaxed);
  }

  if (script_t0_s_ < 0.0) script_t0_s_ = in.t_s;
  const std::uint32_t pressed = scripted_buttons(p_.button_script, in.t_s - script_t0_s_);
  const PadActionOutputs a = actions_.step(in.t_s, pressed, true, true, in.vehicle_armed);

  ConsoleInputs ci;
  ci.t_s = in.t_s;
  ci.guidance = in.guidance;
  ci.device_ok = true;
  ci.stick_x = p_.operator_enabled ? 0.0 : p_.fixed_stick_x;
  const bool sees = in.truth.has_value() && in.t_s - in.truth->received_s <= p_.truth_timeout_s;
  if (p_.operator_enabled && current_ != nullptr && sees) {
    OperatorInputs oi;
    oi.t_s = in.t_s;
    oi.pose = in.truth->pose;
    oi.velocity_body_m_s = in.truth->velocity_body_m_s;
    oi.yaw_rate_rad_s = in.truth->yaw_rate_rad_s;
    oi.stick = console_.stick();
    oi.assist = in.assist;
    const OperatorOutputs o = current_->op.step(in.dt_s, oi);
    ci.hand_force_n = o.hand_force_n;
    ci.hand_inertia_kg_m2 = o.hand_inertia_kg_m2;
    ci.stick_x = o.stick_x;
    ci.assist_off = o.assist_off;
    const auto& rec = current_->op.recognitions();
    while (reported_ < rec.size()) {
      const Recognition& r = rec[reported_];
      events_.push({current_->generation, static_cast<std::uint32_t>(r.target), r.true_slits, r.judged_slits,
                    r.correct, r.complete});
      ++reported_;
    }
  }

  ci.assist_off = ci.assist_off || a.assist_off;
  const ConsoleOutputs co = console_.step(in.dt_s, ci);
  DeviceOutputs out;
  out.stick_x = co.stick_x;
  out.speed_m_s = co.speed_m_s;
  out.phi_y_rad = co.stick.phi_rad;
  out.phi_rate_rad_s = co.stick.rate_rad_s;
  out.omega_d_rad_s = co.omega_d_rad_s;
  out.hand_force_n = co.hand_force_n;
  out.assist_off = co.assist_off;
  out.device_ok = co.device_ok;
  out.armed = true;
  put_pad_actions(a, out);
  out.haptic = co.haptic;
  return out;
}

}  // namespace cohelm::haptic_console
