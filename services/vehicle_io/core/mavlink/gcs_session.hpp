// The topside's side of a MAVLink link to ArduSub, without sockets or clocks: what to send
// when, and what the vehicle said. The backend feeds it every decoded frame with its
// receive time, sets the sticks and the arming wish, and calls tick() each step; tick()
// returns the messages to send now.
//
// - HEARTBEAT at heartbeat_hz as a GCS (type 6, autopilot 8) from our sysid (255).
// - MANUAL_CONTROL at manual_hz with target = the vehicle, always (neutral when idle or in
//   failsafe): ArduSub then holds depth instead of disarming on its pilot-input failsafe.
// - When the vehicle's heartbeat first arrives (and again after the link was lost):
//   SET_MESSAGE_INTERVAL for ATTITUDE, SCALED_PRESSURE2 and SYS_STATUS, the mode (ALT_HOLD by
//   default) when the vehicle is in another one, and (first connection only) ARM when
//   arming is wanted. An arming
//   wish that changes later sends ARM / DISARM once. A vehicle disarmed by its own side
//   (its failsafe, its pilot) stays disarmed until the wish changes: we never re-arm behind
//   the operator's back.
// - COMMAND_LONG one at a time, COMMAND_ACK checked: resent every ack_timeout_s with
//   confirmation 1, 2, ... up to max_retries, then given up (an event says so).
// - Only the vehicle (target_system / target_component) sets the state; frames of other
//   systems are counted and reported as events (the node logs them once per burst), and
//   never change where we send.
// Pure and deterministic; not thread-safe (the backend's control thread owns it).
#pragma once

#include <cstdint>
#include <deque>
#include <variant>
#include <vector>

#include "services/vehicle_io/core/mavlink/codec.hpp"
#include "services/vehicle_io/core/mavlink/messages.hpp"

namespace cohelm::vehicle_io::mavlink {

inline constexpr std::uint32_t kModeAltHold = 2;

struct GcsParams {
  Endpoint self{255, 190};           ///< our sysid (SYSID_MYGCS) and compid
  std::uint8_t target_system{1};     ///< the vehicle's sysid
  std::uint8_t target_component{1};  ///< the autopilot's compid
  double heartbeat_hz{1.0};          ///< default 1, [0.2, 10], Hz
  double manual_hz{50.0};            ///< default 50, [25, 100], Hz
  std::uint32_t mode{kModeAltHold};  ///< mode to set on connection, default 2 (ALT_HOLD)
  bool set_mode{true};               ///< send the mode on connection
  double ack_timeout_s{0.5};         ///< resend a command without ACK after this, s
  int max_retries{4};                ///< resends before giving up
  double link_timeout_s{3.0};        ///< no vehicle heartbeat for this long: link lost, s
  double attitude_hz{50.0};          ///< requested ATTITUDE rate, Hz (0: not requested)
  double pressure_hz{25.0};          ///< requested SCALED_PRESSURE2 rate, Hz
  double sys_status_hz{2.0};         ///< requested SYS_STATUS rate, Hz
};

/// What the vehicle last said, with receive times (s, the caller's monotonic clock; < 0: never).
struct VehicleView {
  bool armed{false};
  std::uint32_t mode{0};
  std::uint8_t system_status{0};
  double heartbeat_s{-1.0};
  Attitude attitude{};
  double attitude_s{-1.0};
  ScaledPressure2 pressure{};
  double pressure_s{-1.0};
  SysStatus sys_status{};
  double sys_status_s{-1.0};
};

struct SessionEvent {
  enum class Kind : std::uint8_t {
    kLinkUp,           ///< first vehicle heartbeat (or first after a loss)
    kLinkLost,         ///< no vehicle heartbeat for link_timeout_s
    kArmedChanged,     ///< value: 1 armed, 0 disarmed
    kModeChanged,      ///< value: the new mode
    kCommandAccepted,  ///< command: the MAV_CMD
    kCommandFailed,    ///< command, value: MAV_RESULT, or 255 when no ACK came after all retries
    kForeignSystem,    ///< a frame from another system: sysid, value: its msgid
    kStatusText,       ///< the vehicle's STATUSTEXT (text in VehicleView is not kept; see status_text)
  };
  Kind kind;
  std::uint32_t value{0};
  std::uint16_t command{0};
  std::uint8_t sysid{0};
};

using Outgoing = std::variant<Heartbeat, ManualControl, CommandLong>;

class GcsSession {
 public:
  explicit GcsSession(const GcsParams& p);

  /// A decoded frame received at now_s. Events go to `events` (appended).
  void on_frame(const Frame& f, double now_s, std::vector<SessionEvent>& events);
  /// The sticks to send from now on (target is overwritten with target_system).
  void set_sticks(const ManualControl& m);
  /// The arming wish; a change sends ARM / DISARM (once connected).
  void set_arm_wanted(bool armed);
  /// The pilot's explicit request: sets the wish and sends ARM / DISARM even when the wish
  /// did not change (the vehicle may have disarmed on its own side), replacing an ARM /
  /// DISARM still waiting for its ACK. A DISARM goes ahead of every other queued command.
  /// While the link is down: the wish only (a DISARM is sent when the link comes back and
  /// the vehicle is armed).
  void request_arm(bool armed);
  /// Messages due at now_s (appended to out), link-loss and command-timeout events.
  void tick(double now_s, std::vector<Outgoing>& out, std::vector<SessionEvent>& events);

  const VehicleView& vehicle() const { return v_; }
  bool link_up() const { return link_up_; }
  /// The arming wish (set_arm_wanted / request_arm).
  bool arm_wanted() const { return arm_wanted_; }
  /// Seconds since the last vehicle heartbeat at now_s; infinity before the first.
  double link_age_s(double now_s) const;
  std::uint64_t foreign_frames() const { return foreign_; }
  std::uint64_t commands_failed() const { return commands_failed_; }
  const Statustext& last_status_text() const { return status_text_; }
  const GcsParams& params() const { return p_; }

 private:
  struct Pending {
    CommandLong cmd;
    double sent_s{-1.0};
    int attempts{0};
  };
  void enqueue(std::uint16_t command, std::array<float, 7> param);
  void on_connect();
  CommandLong interval_command(std::uint32_t msgid, double hz) const;

  GcsParams p_;
  VehicleView v_;
  bool link_up_{false};
  bool ever_connected_{false};
  bool arm_wanted_{false};
  bool disarm_on_connect_{false};  // the pilot's last request was DISARM
  ManualControl sticks_{};
  double next_heartbeat_s_{-1.0};
  // A frame from the vehicle since start or the last link loss; a heartbeat emitted after it.
  bool heard_{false};
  bool beat_since_heard_{false};
  double next_manual_s_{-1.0};
  std::deque<Pending> queue_;
  std::uint64_t foreign_{0};
  std::uint64_t commands_failed_{0};
  Statustext status_text_{};
};

}  // namespace cohelm::vehicle_io::mavlink
