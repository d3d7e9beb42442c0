// The vehicle_io service's configuration: Config, every key with default, range and unit
// (describe(), declared here once), the rules between keys, and its mapping to the
// backends' parameters. No DDS: linked by the vehicle_io node and by the trial service's
// lockstep runner, so a study simulates the vehicle the live service simulates.
#pragma once

#include <cstdint>
#include <string>

#include "common/config/config.hpp"
#include "common/dds/qos_config.hpp"
#include "common/dds/topics.hpp"
#include "services/vehicle_io/core/sim/command_gate.hpp"
#include "services/vehicle_io/core/video/video_budget.hpp"
#include "services/vehicle_io/mavlink_backend.hpp"
#include "services/vehicle_io/sim_backend.hpp"

namespace cohelm::vehicle_io {

/// Loop and publication rates. Publications are decimated from the step loop, so each is
/// at most step_hz; all are wall-clock rates whatever sim.rate_factor is.
struct Rates {
  double step_hz{100.0};   ///< control/simulation loop, default 100, [20, 1000], Hz
  double truth_hz{100.0};  ///< sim/truth, default 100, [1, step_hz], Hz
  double state_hz{50.0};   ///< vehicle/state, default 50, [1, step_hz], Hz (plus one on each failsafe change)
  double camera_hz{30.0};  ///< camera/image, default 30, [1, 120], Hz
  int camera_nice{5};      ///< nice increment of the camera thread, default 5, [0, 19], 1
  double stats_period_s{30.0};  ///< loop statistics log line, default 30, [0, 3600], s; 0 = never
};

/// Validity of the depth field of a command (the gate checks the velocities).
struct DepthLimits {
  double min_m{0.3};  ///< shallowest accepted depth target, default 0.3, [0, 10], m
  double max_m{1.5};  ///< deepest accepted depth target, default 1.5 (pool 1.6 m), [0, 10], m
};

struct Config {
  std::string scenario{"u_path"};  ///< scenario name or file (scenario::find_scenario)
  double rate_factor{1.0};         ///< sim time per wall time, default 1, [0.05, 20], 1
  SimBackendParams sim{};          ///< bound key by key; the camera model is built from the camera_* fields
  double thruster_max_forward_n{40.0};  ///< every thruster's forward limit, default 40, (0, 100], N
  double thruster_max_reverse_n{30.0};  ///< every thruster's reverse limit, default 30, (0, 100], N
  int64_t current_seed{1};              ///< water current generator seed, default 1, [0, 2^53]
  int camera_width_px{640};             ///< default 640, [16, 4096], px
  int camera_height_px{480};            ///< default 480, [16, 4096], px
  double camera_hfov_deg{80.0};         ///< horizontal field of view, default 80, [10, 170], deg
  double camera_offset_xi_m{0.0};       ///< optical centre ahead of the vehicle origin, default 0, [-1, 1], m
  double camera_offset_eta_m{0.0};      ///< optical centre left of the vehicle origin, default 0, [-1, 1], m
  int64_t texture_seed{1};              ///< surface texture seed, default 1, [0, 2^53]
  int64_t noise_seed{1};                ///< frame noise seed base, default 1, [0, 2^53]
  sim::CommandGateParams gate{};
  DepthLimits depth{};
  Rates rates{};
  /// camera/image fitted to the link (keys video.*): rate and quality from the budget and
  /// the receiver's camera/feedback; the ladder is built from rates.camera_hz and
  /// sim.jpeg_quality's cap.
  video::BudgetParams video{};
  dds::QosConfig qos{};
  dds::topics::Names topics{};
  MavlinkBackendParams mavlink{};  ///< --backend mavlink (the mavlink.* keys)
  int mavlink_sysid{255};
  int mavlink_compid{190};
  int mavlink_target_system{1};
  int mavlink_target_component{1};
  int mavlink_mode{2};
  // --- issue 15: the velocity sensor of the onboard controller (sim.velocity_sensor.*) ---
  std::string velocity_sensor{"none"};  ///< ideal | dvl | none, default none (a stock BlueROV2)
  int64_t velocity_sensor_seed{1};      ///< noise and dropout generator seed, default 1, [0, 2^53]
};

/// Binds every key (README.md lists them).
void describe(config::Binder& b, Config& c);

/// The Config folded into the mavlink backend's parameters (ids, camera mount height).
MavlinkBackendParams mavlink_params(const Config& c);
/// The Config folded into the sim backend's parameters (camera model, thruster limits, seeds).
SimBackendParams sim_params(const Config& c);

/// The rules between keys (rates.truth_hz <= rates.step_hz, the depth limits against the
/// camera mount, video.*) and --rate-factor's range. Throws config::ConfigError naming the key.
void check_consistent(const Config& c, double rate_factor);

}  // namespace cohelm::vehicle_io
