// The console's side of live trials: the mode each TRIAL_START asks for (every device), and
// for the simulated participant (the sim device with its operator) the world it drives in
// from mission/path, the participant each TRIAL_START names (its typed seeds, or the detail
// text of runners from before them) and its target judgements as TARGET_SEEN events. The
// node feeds it the samples it takes and writes the events it returns; TrialFollower itself
// touches no DDS entity.
// Threads: the node's DDS thread only (the participant goes to the loop thread through the
// sim device's hand-off).
#pragma once

#include <spdlog/logger.h>

#include <cstdint>
#include <deque>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "services/haptic_console/console_node.hpp"
#include "services/haptic_console/devices/sim_device.hpp"
#include "services/haptic_console/haptic_console_config.hpp"

namespace cohelm::haptic_console {

/// The trial a simulated participant belongs to (as the events name it).
struct TrialInfo {
  std::uint32_t trial_index{0};
  int participant{1};
  std::string mode;  ///< "MC", "CC" or "" before any trial
  std::uint64_t population_seed{1};
  std::uint64_t trial_seed{1};
};

class TrialFollower {
 public:
  /// cfg and sim must outlive this. sim null (an SDL device): only the trial's mode is
  /// followed; the participant is built only when sim's operator is on.
  TrialFollower(const Config& cfg, SimDevice* sim, spdlog::logger& log);

  /// mission/path: the world the operator drives in (a new participant is offered); false,
  /// with *why, when the sample is unusable (the previous world stays).
  bool on_map(const cohelm_mission_PathMap& m, std::string* why);

  /// TRIAL_START: the trial's mode, participant and seeds; a part that is invalid keeps the
  /// previous value and is described in *problems. Returns the mode the loop should request
  /// (kNone when the event's mode is not MC or CC).
  ModeRequest on_trial_start(const cohelm_mission_TrialEvent& m, std::vector<std::string>* problems);

  /// The operator's target judgements since the last call, as TARGET_SEEN events stamped
  /// now, each with the trial of the participant that judged (not necessarily the current).
  std::vector<cohelm_mission_TrialEvent> take_recognitions();

 private:
  void build_participant();

  const Config& cfg_;
  SimDevice* sim_;
  spdlog::logger& log_;
  std::optional<OperatorWorld> world_;
  TrialInfo trial_;
  std::uint32_t generation_{0};
  std::deque<std::pair<std::uint32_t, TrialInfo>> generations_;  // the last 8 participants' trials
  std::uint64_t recognitions_dropped_{0};
};

}  // namespace cohelm::haptic_console
