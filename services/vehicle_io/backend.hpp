// The boundary between the vehicle_io node and the vehicle it drives. The node owns the
// DDS side, the onboard failsafe (the command gate) and the pacing; a Backend owns the
// vehicle: today `sim` (sim_backend.hpp: dynamics + rendered camera), later `mavlink`
// (ArduSub). Nothing here may assume a simulator: ground truth and teleporting are
// optional capabilities a backend may lack.
//
// Frames and units follow common/geometry/frames.hpp (body xi forward, eta LEFT, yaw CCW).
//
// Thread-safety: the node calls every Backend method from its one control thread; only
// CameraSource::grab runs on the node's camera thread, concurrently with them, so a
// backend must make that path safe (the sim one hands a snapshot across under a mutex).
#pragma once

#include <array>
#include <cstdint>
#include <string_view>
#include <vector>

#include "common/geometry/camera.hpp"
#include "common/geometry/se2.hpp"

namespace cohelm::vehicle_io {

/// What the vehicle is asked to do at this step, after the command gate: zero velocity
/// and a held depth in failsafe.
struct Setpoint {
  double v_xi_m_s{0.0};     ///< forward, body frame, m/s
  double v_eta_m_s{0.0};    ///< leftward, body frame, m/s
  double omega_rad_s{0.0};  ///< yaw rate, CCW positive, rad/s
  double depth_m{-1.0};     ///< depth target, positive down, m; < 0 holds the present depth
  /// The command gate's failsafe (the velocities above are then zero): the backend stops
  /// the vehicle the safest way it can and never disarms it. sim: brakes to zero velocity
  /// on a measured velocity (sensor ideal, dvl), zero thrust without one (none); mavlink:
  /// neutral sticks (x = y = r = 0, z = 500: ALT_HOLD holds depth), still armed.
  bool failsafe{false};
};

/// What the vehicle reports of itself (what a real vehicle's sensors can tell).
struct Measurement {
  int64_t stamp_ns{0};            ///< wall time the state belongs to, CLOCK_REALTIME, ns
  double time_s{0.0};             ///< the backend's own clock (sim time for `sim`), s
  double depth_m{0.0};            ///< depth of the vehicle origin, positive down, m
  double camera_distance_m{0.0};  ///< camera optical centre to the surface plane, m
  double roll_rad{0.0};           ///< rad
  double pitch_rad{0.0};          ///< rad
  double yaw_rad{0.0};            ///< heading, world frame, CCW from +x, rad
  double yaw_rate_rad_s{0.0};     ///< CCW positive, rad/s
  double v_xi_m_s{0.0};           ///< body velocity estimate, forward, m/s
  double v_eta_m_s{0.0};          ///< body velocity estimate, left, m/s
  bool armed{false};              ///< the thrusters may run
  double battery_v{0.0};          ///< V
  // The link to the vehicle (a simulator's is always up).
  bool link_ok{true};             ///< the vehicle was heard within the link timeout
  double link_age_s{0.0};         ///< since the vehicle was last heard (heartbeat), s; large before the first
  bool telemetry_stale{false};    ///< attitude or depth older than the telemetry timeout
  std::uint32_t vehicle_mode{0};  ///< the autopilot's mode number (ArduSub custom_mode); 0 for sim
  std::uint32_t link_errors{0};   ///< frames rejected (bad CRC, truncated, signed, ...) or from other systems
};

/// The true state, for backends that know it (a simulator). Path terms are those of the
/// vehicle's reference point (the surface point above the camera's optical centre) at the
/// paper's reference robot (e1 = 0 where the lateral axis crosses), tracked by continuity
/// along the path (scenario::TruthTracker, issue 15).
struct GroundTruth {
  double time_s{0.0};        ///< simulated time, s
  geometry::Pose2 pose{};    ///< vehicle origin, world frame
  double u_m_s{0.0};         ///< body velocity over ground, forward, m/s
  double v_m_s{0.0};         ///< leftward, m/s
  double r_rad_s{0.0};       ///< yaw rate, rad/s
  double s_m{0.0};           ///< arc length of the reference point, m
  double e1_m{0.0};          ///< m
  double e2_m{0.0};          ///< > 0: path to the left, m
  double e3_rad{0.0};        ///< theta_r - theta, rad
  double rho_1_m{0.0};       ///< curvature at the reference point, 1/m
  bool in_gap{false};        ///< the reference point lies in a tape gap
  bool goal_reached{false};  ///< reached the goal (s and near the goal point) since the last reset (latched)
  bool has_reference{true};  ///< false: too far from the path, the path terms hold their last values
  std::array<double, 4> thrust_n{};  ///< front-right, front-left, rear-right, rear-left, N
};

/// One camera frame as the backend produced it.
struct CameraFrame {
  enum class Encoding : std::uint8_t { kJpeg = 0, kGray8 = 1, kBgr8 = 2 };  ///< as camera::Encoding
  int64_t stamp_ns{0};  ///< capture time, CLOCK_REALTIME, ns
  uint32_t seq{0};      ///< frame counter since the camera started
  Encoding encoding{Encoding::kJpeg};
  geometry::CameraModel model{};    ///< intrinsics and the optical centre's offset on the vehicle
  std::vector<std::uint8_t> bytes;  ///< the image, as `encoding` says
};

/// A camera. grab() is called from the node's camera thread only (one caller).
class CameraSource {
 public:
  virtual ~CameraSource() = default;
  /// Fills `out` with the newest frame (reusing its buffer); false when there is none or
  /// it failed (counted in errors()). Never throws.
  virtual bool grab(CameraFrame& out) = 0;
  virtual uint64_t errors() const = 0;
  /// Asks for this JPEG quality (1..100) from the next frame on; false when the source
  /// cannot change it (its frames come encoded). Camera thread only, like grab().
  virtual bool set_jpeg_quality(int /*quality*/) { return false; }
  /// Asks for the image reduced by this factor (1..4: width and height divided by it, the
  /// intrinsics with them) from the next frame on; false when the source cannot. Camera thread only.
  virtual bool set_reduce(int /*factor*/) { return false; }
};

class Backend {
 public:
  virtual ~Backend() = default;
  /// "sim", "mavlink", ... for logs.
  virtual std::string_view name() const = 0;

  /// The setpoint and arming to act on until the next call. A disarmed vehicle ignores
  /// the setpoint and its thrusters stop.
  virtual void apply(const Setpoint& sp, bool armed) = 0;
  /// The pilot asked to arm or disarm (operator/input), on top of apply()'s arming: a real
  /// vehicle is told again even when the node's arming did not change (it may have disarmed
  /// on its own side). The sim has nothing to tell beyond apply().
  virtual void request_arm(bool /*armed*/) {}
  /// Moves the vehicle on by dt_s of its own time (a simulator integrates; a real vehicle
  /// exchanges its messages and ignores dt_s). now_ns stamps the state that results.
  virtual void advance(double dt_s, int64_t now_ns) = 0;
  /// The state after the last advance().
  virtual Measurement state() const = 0;

  /// The true state, when the backend knows it (has_truth()).
  virtual bool has_truth() const { return false; }
  virtual bool truth(GroundTruth& /*out*/) const { return false; }

  /// Puts the vehicle at rest at `pose`, for a new trial. False when the backend cannot
  /// (a real vehicle cannot be teleported).
  virtual bool reset(const geometry::Pose2& /*pose*/) { return false; }

  /// The camera, or nullptr. Owned by the backend, lives as long as it.
  virtual CameraSource* camera() { return nullptr; }
};

}  // namespace cohelm::vehicle_io
