// A whole trial in one process, in lockstep, without DDS: the same cores the services run
// (simulator, camera renderer, vision, control, haptic stick, simulated operator), stepped
// on one 1 kHz clock in the order the live system runs them. Deterministic for a seed;
// used by `trial experiment` for batch studies.
//
// One tick (1 ms) at time t:
//   1. camera (30 Hz): render the view of the current pose -> vision -> observation,
//      available to control from the next control tick on (as over DDS);
//   2. control (50 Hz): the control core on the latest operator sample, observation and
//      vehicle presence -> velocity command (to the vehicle's command gate) and guidance
//      (to the console);
//   3. operator + console (1 kHz): the simulated operator perceives the vehicle and feels
//      the stick -> hand force; the console moves the stick under motor + hand force; an
//      operator sample is taken every 10 ms (100 Hz, as operator/input);
//   4. vehicle: the gate's setpoint -> the simulated vehicle advances 1 ms;
//   5. truth (100 Hz): metrics and time series.
// Ownership: run_lockstep_trial owns every core for the duration of the call. Thread-safe
// for concurrent calls (no shared state); the scenario is only read.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "common/geometry/camera.hpp"
#include "common/scenario/scenario.hpp"
#include "services/control/core/control_params.hpp"
#include "services/haptic_console/core/console.hpp"
#include "services/haptic_console/core/sim_operator.hpp"
#include "services/trial/core/metrics.hpp"
#include "services/trial/core/schedule.hpp"
#include "services/vehicle_io/core/render/renderer.hpp"
#include "services/vehicle_io/core/sim/command_gate.hpp"
#include "services/vehicle_io/core/sim/sim_vehicle.hpp"
#include "services/vision/core/vision_pipeline.hpp"

namespace cohelm::trial {

struct CameraSetup {
  /// Intrinsics and optical-centre offset (the live service's: vehicle_io camera_* keys).
  geometry::CameraModel model{geometry::CameraModel::from_fov(640, 480, 80.0 * geometry::kPi / 180.0)};
  double distance_m{0.7};       ///< camera -> surface, default 0.7, [0.1, 5], m
  double rate_hz{30.0};         ///< default 30, [1, 120], Hz
  bool jpeg{false};             ///< encode + decode JPEG in the loop like the live system, default false
  int jpeg_quality{85};         ///< [10, 100]
  std::uint64_t noise_seed{1};  ///< base of the per-frame noise seeds
};

struct LockstepConfig {
  control::ControlParams control{};
  haptic_console::ConsoleParams console{};
  /// The simulated participants' parameters before the population draw (operator.*).
  haptic_console::OperatorParams operator_base{};
  vehicle_io::sim::SimVehicleParams vehicle{};
  vehicle_io::sim::CommandGateParams gate{};
  vehicle_io::RenderOptions render{};
  vision::VisionConfig vision{};
  CameraSetup camera{};
  MetricsParams metrics{};
  bool vision_in_loop{true};     ///< false: control gets the true errors (an ideal sensor)
  double control_rate_hz{50.0};  ///< [10, 500], Hz
  double time_limit_s{120.0};    ///< a trial not at the goal by then is ended, [1, 3600], s
  double series_rate_hz{20.0};   ///< time-series rows per second, [1, 100], Hz
};

/// One row of a trial's time series (the columns of timeseries/p<id>_<mode>.csv).
/// s_m, e2_m, e3_rad are NaN while the vehicle has no reference (too far from the path).
struct SeriesRow {
  double t_s, x_m, y_m, theta_rad, s_m, e2_m, e3_rad;
  bool in_gap, vis_valid;
  double vis_e2_m, vis_e3_rad;
  bool assist_active;
  double speed_m_s, phi_y_rad, phi_d_rad, omega_rad_s;
};

/// One camera frame: the truth at the pose the frame was rendered from, and what the
/// sensor (vision, or the ideal sensor) reported for it.
struct FrameRecord {
  double t_s;
  double truth_e2_m, truth_e3_rad;
  bool truth_in_gap;
  bool valid;
  double e2_m, e3_rad, rho_1_m;
  bool truth_valid{true};  ///< false: the vehicle had no reference there (truth_* are 0)
  double truth_s_m{0.0};   ///< arc length of the true reference point of the frame, m (0 without one)
};

/// One control step that took a new path sample: the path input the control core got.
struct ControlInputRecord {
  double t_s;
  std::int64_t path_stamp_ns;
  bool valid;
  double e2_m, e3_rad, rho_1_m;
};

struct TrialOutcome {
  ScheduledTrial trial;
  TrialMetrics metrics;
  int targets_total{0};
  int targets_recognised{0};
  int targets_correct{0};
  std::vector<SeriesRow> series;
  std::vector<FrameRecord> frame_log;           ///< every camera frame, in order
  std::vector<ControlInputRecord> control_log;  ///< every control step with a new path sample
  double wall_s{0.0};                           ///< not deterministic: how long the computation took
  std::uint64_t frames{0};
};

/// The operator's view of a scenario (path, gaps, targets).
haptic_console::OperatorWorld operator_world(const scenario::Scenario& sc);
/// The vision tag table of a scenario (tag id -> curvature after it).
vision::TagTable tag_table(const scenario::Scenario& sc);

/// Runs one trial. The renderer may be shared between calls on the same scenario and
/// camera (it is only read); pass nullptr to make one. Throws std::invalid_argument for
/// parameters a core rejects.
TrialOutcome run_lockstep_trial(const LockstepConfig& cfg, const scenario::Scenario& sc,
                                const ScheduledTrial& trial, const haptic_console::OperatorParams& op,
                                const vehicle_io::SurfaceRenderer* renderer = nullptr);

}  // namespace cohelm::trial
