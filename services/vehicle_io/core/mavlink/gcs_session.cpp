#include "services/vehicle_io/core/mavlink/gcs_session.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "services/vehicle_io/core/mavlink/stick_map.hpp"

namespace cohelm::vehicle_io::mavlink {
namespace {
constexpr std::uint8_t kResultInProgress = 5;
constexpr std::uint8_t kNoAck = 255;
}  // namespace

GcsSession::GcsSession(const GcsParams& p) : p_(p), sticks_(neutral_sticks(p.target_system)) {}

double GcsSession::link_age_s(double now_s) const {
  return v_.heartbeat_s < 0.0 ? std::numeric_limits<double>::infinity() : now_s - v_.heartbeat_s;
}

void GcsSession::set_sticks(const ManualControl& m) {
  sticks_ = m;
  sticks_.target = p_.target_system;
}

void GcsSession::set_arm_wanted(bool armed) {
  if (armed == arm_wanted_) return;
  arm_wanted_ = armed;
  if (link_up_) enqueue(kCmdComponentArmDisarm, {armed ? 1.0f : 0.0f, 0, 0, 0, 0, 0, 0});
}

void GcsSession::request_arm(bool armed) {
  arm_wanted_ = armed;
  disarm_on_connect_ = !armed;
  if (!link_up_) return;
  std::erase_if(queue_, [](const Pending& q) { return q.cmd.command == kCmdComponentArmDisarm; });
  enqueue(kCmdComponentArmDisarm, {armed ? 1.0f : 0.0f, 0, 0, 0, 0, 0, 0});
  if (!armed) std::rotate(queue_.begin(), queue_.end() - 1, queue_.end());  // first in line
}

CommandLong GcsSession::interval_command(std::uint32_t msgid, double hz) const {
  CommandLong c;
  c.command = kCmdSetMessageInterval;
  c.param[0] = static_cast<float>(msgid);
  c.param[1] = hz > 0.0 ? static_cast<float>(1e6 / hz) : -1.0f;  // us; -1 disables the stream
  return c;
}

void GcsSession::enqueue(std::uint16_t command, std::array<float, 7> param) {
  Pending pend;
  pend.cmd.command = command;
  pend.cmd.param = param;
  pend.cmd.target_system = p_.target_system;
  pend.cmd.target_component = p_.target_component;
  queue_.push_back(pend);
}

void GcsSession::on_connect() {
  queue_.clear();
  // A heartbeat on the next tick, ahead of the commands, unless one already went out after the
  // vehicle's first frame (then it reached the vehicle's address). The ones sent before the
  // vehicle was heard went nowhere (udpin learns its address from its first packet), and an
  // autopilot that last heard a previous GCS session more than its FS_GCS timeout minus the
  // heartbeat period ago would otherwise disarm right after the arming (seen: 0.9 s after it).
  // Two back to back would only skew the vehicle's view of our rate.
  if (!beat_since_heard_) next_heartbeat_s_ = -1.0;
  for (const auto& [id, hz] :
       {std::pair{Attitude::kId, p_.attitude_hz}, std::pair{ScaledPressure2::kId, p_.pressure_hz},
        std::pair{SysStatus::kId, p_.sys_status_hz}}) {
    if (hz <= 0.0) continue;
    const CommandLong c = interval_command(id, hz);
    enqueue(c.command, c.param);
  }
  if (p_.set_mode && v_.mode != p_.mode)
    enqueue(kCmdDoSetMode,
            {static_cast<float>(kMavModeFlagCustomModeEnabled), static_cast<float>(p_.mode), 0, 0, 0, 0, 0});
  // Arm on the first connection only: a vehicle that disarmed while the link was down (its
  // GCS or pilot failsafe) stays disarmed until the operator asks again.
  if (arm_wanted_ && !v_.armed && !ever_connected_) enqueue(kCmdComponentArmDisarm, {1.0f, 0, 0, 0, 0, 0, 0});
  // The pilot asked to disarm while the link was down: a vehicle that is still armed is told.
  if (disarm_on_connect_ && v_.armed) enqueue(kCmdComponentArmDisarm, {0.0f, 0, 0, 0, 0, 0, 0});
  ever_connected_ = true;
}

void GcsSession::on_frame(const Frame& f, double now_s, std::vector<SessionEvent>& events) {
  if (f.sysid != p_.target_system) {
    ++foreign_;
    if (f.sysid != p_.self.sysid || f.msgid != Heartbeat::kId)
      events.push_back({SessionEvent::Kind::kForeignSystem, f.msgid, 0, f.sysid});
    return;
  }
  heard_ = true;                                // any of its components: udpin answers where it came from
  if (f.compid != p_.target_component) return;  // camera manager, mavlink2rest, ...: not the autopilot
  switch (f.msgid) {
    case Heartbeat::kId: {
      const auto hb = f.as<Heartbeat>();
      if (hb.type == kMavTypeGcs) return;
      const bool armed = (hb.base_mode & kMavModeFlagSafetyArmed) != 0;
      const bool first = !link_up_;
      if (!first && armed != v_.armed) events.push_back({SessionEvent::Kind::kArmedChanged, armed ? 1u : 0u});
      if (!first && hb.custom_mode != v_.mode)
        events.push_back({SessionEvent::Kind::kModeChanged, hb.custom_mode});
      v_.armed = armed;
      v_.mode = hb.custom_mode;
      v_.system_status = hb.system_status;
      v_.heartbeat_s = now_s;
      if (first) {
        link_up_ = true;
        events.push_back({SessionEvent::Kind::kLinkUp, hb.custom_mode});
        on_connect();
      }
      break;
    }
    case Attitude::kId:
      v_.attitude = f.as<Attitude>();
      v_.attitude_s = now_s;
      break;
    case ScaledPressure2::kId:
      v_.pressure = f.as<ScaledPressure2>();
      v_.pressure_s = now_s;
      break;
    case SysStatus::kId:
      v_.sys_status = f.as<SysStatus>();
      v_.sys_status_s = now_s;
      break;
    case Statustext::kId:
      status_text_ = f.as<Statustext>();
      events.push_back({SessionEvent::Kind::kStatusText, status_text_.severity});
      break;
    case CommandAck::kId: {
      const auto ack = f.as<CommandAck>();
      // An ACK addressed to another GCS (extension fields set) is not ours.
      if (ack.target_system != 0 && ack.target_system != p_.self.sysid) return;
      if (queue_.empty() || queue_.front().sent_s < 0.0 || queue_.front().cmd.command != ack.command) return;
      if (ack.result == kResultInProgress) {
        queue_.front().sent_s = now_s;  // wait another timeout
        return;
      }
      if (ack.result == kResultAccepted) {
        events.push_back({SessionEvent::Kind::kCommandAccepted, 0, ack.command});
      } else {
        ++commands_failed_;
        events.push_back({SessionEvent::Kind::kCommandFailed, ack.result, ack.command});
      }
      queue_.pop_front();
      break;
    }
    default:
      break;
  }
}

void GcsSession::tick(double now_s, std::vector<Outgoing>& out, std::vector<SessionEvent>& events) {
  if (link_up_ && now_s - v_.heartbeat_s > p_.link_timeout_s) {
    link_up_ = false;                    // the next heartbeat reconnects (intervals, mode, arming again)
    heard_ = beat_since_heard_ = false;  // the vehicle may come back from another address
    events.push_back({SessionEvent::Kind::kLinkLost, 0});
  }
  if (next_heartbeat_s_ < 0.0 || now_s >= next_heartbeat_s_) {
    Heartbeat hb;
    hb.type = kMavTypeGcs;
    hb.autopilot = kMavAutopilotInvalid;
    hb.system_status = kMavStateActive;
    out.emplace_back(hb);
    beat_since_heard_ = heard_;
    const double period = 1.0 / p_.heartbeat_hz;
    next_heartbeat_s_ = next_heartbeat_s_ < 0.0 || now_s - next_heartbeat_s_ > period
                            ? now_s + period
                            : next_heartbeat_s_ + period;
  }
  if (next_manual_s_ < 0.0 || now_s >= next_manual_s_) {
    out.emplace_back(sticks_);
    const double period = 1.0 / p_.manual_hz;
    // Keep the phase (no drift) unless we fell more than a period behind.
    next_manual_s_ =
        next_manual_s_ < 0.0 || now_s - next_manual_s_ > period ? now_s + period : next_manual_s_ + period;
  }
  if (!queue_.empty()) {
    Pending& p = queue_.front();
    if (p.sent_s < 0.0) {
      p.sent_s = now_s;
      p.attempts = 1;
      p.cmd.confirmation = 0;
      out.emplace_back(p.cmd);
    } else if (now_s - p.sent_s >= p_.ack_timeout_s) {
      if (p.attempts > p_.max_retries) {
        ++commands_failed_;
        events.push_back({SessionEvent::Kind::kCommandFailed, kNoAck, p.cmd.command});
        queue_.pop_front();
      } else {
        p.cmd.confirmation = static_cast<std::uint8_t>(std::min(p.attempts, 255));
        ++p.attempts;
        p.sent_s = now_s;
        out.emplace_back(p.cmd);
      }
    }
  }
}

}  // namespace cohelm::vehicle_io::mavlink
