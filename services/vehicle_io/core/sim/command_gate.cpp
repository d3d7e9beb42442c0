#include "services/vehicle_io/core/sim/command_gate.hpp"

#include <algorithm>
#include <cmath>

namespace cohelm::vehicle_io::sim {

const char* to_string(FailsafeReason reason) {
  switch (reason) {
    case FailsafeReason::kNone:
      return "none";
    case FailsafeReason::kNoCommand:
      return "no_command";
    case FailsafeReason::kCommandTimeout:
      return "command_timeout";
    case FailsafeReason::kWriterLost:
      return "writer_lost";
    case FailsafeReason::kDisarmed:
      return "disarmed";
  }
  return "unknown";
}

CommandGate::CommandGate(const CommandGateParams& params) : params_(params), armed_(params.armed_at_start) {}

CommandVerdict CommandGate::validate(const BodyVelocity& c, double t) const {
  if (!std::isfinite(c.u_m_s) || !std::isfinite(c.v_m_s) || !std::isfinite(c.r_rad_s) || !std::isfinite(t)) {
    return CommandVerdict::kNonFinite;
  }
  if (std::abs(c.u_m_s) > params_.max_abs_u_m_s || std::abs(c.v_m_s) > params_.max_abs_v_m_s ||
      std::abs(c.r_rad_s) > params_.max_abs_r_rad_s) {
    return CommandVerdict::kOutOfRange;
  }
  if (have_command_ && t < command_time_s_) return CommandVerdict::kStale;
  return CommandVerdict::kAccepted;
}

CommandVerdict CommandGate::submit(const BodyVelocity& command, double receive_time_s) {
  const CommandVerdict v = validate(command, receive_time_s);
  if (v != CommandVerdict::kAccepted) {
    ++dropped_;
    return v;
  }
  command_ = command;
  command_time_s_ = receive_time_s;
  have_command_ = true;
  ++applied_;
  return v;
}

GateOutput CommandGate::update(double now_s) {
  FailsafeReason reason = FailsafeReason::kNone;
  if (!armed_) {
    reason = FailsafeReason::kDisarmed;
  } else if (!writer_alive_) {
    reason = FailsafeReason::kWriterLost;
  } else if (!have_command_) {
    reason = FailsafeReason::kNoCommand;
  } else if (!std::isfinite(now_s) || now_s - command_time_s_ > params_.timeout_s) {
    reason = FailsafeReason::kCommandTimeout;
  }
  GateOutput out;
  out.reason = reason;
  if (reason != FailsafeReason::kNone) {
    in_failsafe_ = true;
    return out;
  }
  if (in_failsafe_) {
    in_failsafe_ = false;
    resume_start_s_ = now_s;
  }
  out.failsafe = false;
  out.ramp =
      params_.ramp_time_s > 0.0 ? std::clamp((now_s - resume_start_s_) / params_.ramp_time_s, 0.0, 1.0) : 1.0;
  out.setpoint = {out.ramp * command_.u_m_s, out.ramp * command_.v_m_s, out.ramp * command_.r_rad_s};
  return out;
}

}  // namespace cohelm::vehicle_io::sim
