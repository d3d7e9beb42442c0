// The trial runner: batch studies in lockstep (`trial experiment`) and trials live over
// DDS (`trial live`), both writing the run folder of trial_io.hpp.
#pragma once

#include <string>
#include <vector>

#include "common/config/config.hpp"
#include "common/dds/qos.hpp"
#include "common/dds/topics.hpp"
#include "common/runtime/runtime.hpp"
#include "services/haptic_console/core/population.hpp"
#include "services/trial/core/lockstep.hpp"

namespace cohelm::trial {

struct Config {
  // experiment (lockstep)
  int participants{16};
  int64_t seed{1};
  std::string scenario{"u_path"};
  int threads{2};
  bool vision_in_loop{true};
  LockstepConfig lockstep{};
  std::string control_config;         ///< empty: deploy/config/control.yaml
  std::string vehicle_io_config;      ///< empty: deploy/config/vehicle_io.yaml
  std::string haptic_console_config;  ///< empty: deploy/config/haptic_console.yaml
  // live
  double live_time_limit_s{120.0};
  double live_settle_s{1.0};
  double live_start_timeout_s{30.0};
  // --- issue 15: the simulated population (experiment.population.*), for studies across conditions ---
  haptic_console::PopulationSpec population{};
  dds::QosConfig qos;
  dds::topics::Names topics;
};
void describe(config::Binder& b, Config& c);

struct Options {
  std::string command;                         ///< experiment | live
  std::string out;                             ///< run folder
  std::vector<std::string> modes{"MC", "CC"};  ///< live: the trials to run, in order
  int participant{1};                          ///< live: the simulated participant
  int participants{0};                         ///< experiment: overrides the config when > 0
  int64_t seed{-1};                            ///< overrides the config when >= 0
  std::string scenario;                        ///< overrides the config when not empty
  std::vector<std::string> meta;               ///< KEY=VALUE stored in meta.json
};

/// The lockstep parameters: the trial's own keys, and the cores' parameters loaded from the
/// services' config files through the services' own describe() and checks, so a lockstep
/// study runs the system the live services run. Throws config::ConfigError.
LockstepConfig lockstep_config(const Config& cfg);

int run_experiment(runtime::Context& ctx, const Config& cfg, const Options& o);
int run_live(runtime::Context& ctx, const Config& cfg, const Options& o);

}  // namespace cohelm::trial
