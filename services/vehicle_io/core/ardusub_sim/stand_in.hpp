// The ArduSub stand-in's vehicle side, without sockets or clocks: the simulator's hull and
// thrusters (core/sim) behind ArduSub's MAVLink behaviour, so that `vehicle_io --backend
// mavlink` can be tested on this machine as it would fly a BlueROV2 (FIELD.md section 1):
// - HEARTBEAT at 1 Hz as sysid 1 / compid 1, type SUBMARINE, autopilot ARDUPILOTMEGA,
//   custom_mode = mode, base_mode bit 128 = armed; boots in MANUAL (19), disarmed.
// - MANUAL_CONTROL only from SYSID_MYGCS (255) with target 1; anything else is dropped
//   silently (counted). x, y: thrust fractions (ardusub.hpp) of max_surge_n / max_sway_n;
//   r: a yaw-rate demand (ardusub.hpp) followed by a rate controller; z in ALT_HOLD: a
//   climb rate (z - 500) / 500 * pilot_speed outside a dead band. Depth is held otherwise.
//   (Real ArduSub passes yaw as thrust in MANUAL; the stand-in treats every mode alike.)
// - COMMAND_LONG: DO_SET_MODE (0, 1, 2, 19 accepted; 3 AUTO, 4 GUIDED, 16 POSHOLD need a
//   position estimate: denied), COMPONENT_ARM_DISARM, SET_MESSAGE_INTERVAL (ATTITUDE,
//   SCALED_PRESSURE2, SYS_STATUS), each answered with COMMAND_ACK; others unsupported.
// - Failsafes as ArduSub's defaults: no MANUAL_CONTROL for pilot_timeout_s (FS_PILOT_TIMEOUT
//   3 s) while armed -> disarm; no GCS heartbeat for gcs_timeout_s (5 s) after one was seen
//   -> disarm. Each says so in a STATUSTEXT.
// - Telemetry at the requested intervals (defaults: ATTITUDE 4 Hz, SCALED_PRESSURE2 2 Hz,
//   SYS_STATUS 1 Hz, like ArduSub's SR defaults).
// Pure and deterministic; not thread-safe (one owner).
#pragma once

#include <cstdint>
#include <variant>
#include <vector>

#include "services/vehicle_io/core/mavlink/ardusub.hpp"
#include "services/vehicle_io/core/mavlink/codec.hpp"
#include "services/vehicle_io/core/mavlink/messages.hpp"
#include "services/vehicle_io/core/sim/hydrodynamics.hpp"
#include "services/vehicle_io/core/sim/thrusters.hpp"

namespace cohelm::vehicle_io::ardusub_sim {

struct StandInParams {
  sim::HydroParams hydro{};
  sim::ThrusterParams thrusters{};
  mavlink::ArduSubInputParams ardusub{};
  double max_surge_n{113.14};     ///< force at thrust fraction 1 (as the backend's feed-forward), N
  double max_sway_n{84.85};       ///< N
  double yaw_rate_gain_1_s{8.0};  ///< bandwidth of the yaw-rate controller, 1/s
  std::uint8_t sysid{1};
  std::uint8_t compid{1};
  std::uint8_t gcs_sysid{255};  ///< SYSID_MYGCS
  double pilot_timeout_s{3.0};  ///< FS_PILOT_TIMEOUT
  double gcs_timeout_s{5.0};    ///< FS_GCS timeout
  double pilot_speed_m_s{0.5};  ///< PILOT_SPEED_UP / _DN, m/s
  double start_depth_m{0.8};    ///< m
  geometry::Pose2 start{};      ///< world frame
  double surface_pressure_hpa{1013.25};
  double water_density_kg_m3{997.0};
  double heading_offset_rad{1.5707963267948966};  ///< yaw_NED = offset - theta
  double battery_v{15.8};
  double integration_rate_hz{500.0};
};

using StandInOut = std::variant<mavlink::Heartbeat, mavlink::Attitude, mavlink::ScaledPressure2,
                                mavlink::SysStatus, mavlink::CommandAck, mavlink::Statustext>;

class StandIn {
 public:
  explicit StandIn(const StandInParams& p);

  /// A frame received at now_s; replies (COMMAND_ACK) are appended to out.
  void on_frame(const mavlink::Frame& f, double now_s, std::vector<StandInOut>& out);
  /// Advances the vehicle by dt_s and appends the telemetry and failsafe texts due at now_s.
  void step(double dt_s, double now_s, std::vector<StandInOut>& out);

  /// The simulator's privilege, for trials (a real vehicle cannot be moved): puts the hull at
  /// rest at `pose` and the start depth; arming, mode, streams and failsafe timers stay.
  void reset(const geometry::Pose2& pose);

  bool armed() const { return armed_; }
  std::uint32_t mode() const { return mode_; }
  const sim::RigidBodyState& body() const { return model_.state(); }
  double depth_m() const { return depth_m_; }
  const sim::Thrusts& thrusts() const { return bank_.thrust(); }
  double time_s() const { return time_s_; }  ///< simulated time since start, s
  std::uint64_t manual_accepted() const { return manual_ok_; }
  std::uint64_t manual_dropped() const { return manual_dropped_; }
  std::uint64_t pilot_failsafes() const { return pilot_failsafes_; }
  std::uint64_t gcs_failsafes() const { return gcs_failsafes_; }
  const mavlink::ManualControl& sticks() const { return sticks_; }

 private:
  struct Stream {
    double period_s;
    double next_s{0.0};
  };
  void arm(bool on, double now_s);
  void text(std::vector<StandInOut>& out, std::uint8_t severity, const char* msg) const;
  void substep(double h);
  std::uint8_t handle_command(const mavlink::CommandLong& c, double now_s);

  StandInParams p_;
  sim::RigidBodyModel model_;
  sim::ThrustAllocator allocator_;
  sim::ThrusterBank bank_;
  bool armed_{false};
  std::uint32_t mode_{19};
  double depth_m_;
  mavlink::ManualControl sticks_{};
  double last_pilot_s_{-1.0};
  double last_gcs_s_{-1.0};
  Stream heartbeat_{1.0};
  Stream attitude_{0.25};
  Stream pressure_{0.5};
  Stream sys_status_{1.0};
  std::uint64_t manual_ok_{0};
  std::uint64_t manual_dropped_{0};
  std::uint64_t pilot_failsafes_{0};
  std::uint64_t gcs_failsafes_{0};
  double time_s_{0.0};
};

}  // namespace cohelm::vehicle_io::ardusub_sim
