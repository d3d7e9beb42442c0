// ardusub_sim's simulator side on DDS (--bus), for the demo and trials through MAVLink: a
// real vehicle has no ground truth and cannot be teleported, but the stand-in is the
// simulator, so it publishes sim/truth (the paper's reference point above the camera, as
// the sim backend does) and puts the hull back at the scenario's start on each trial/event
// TRIAL_START. Nothing of the vehicle's control passes here: that stays MAVLink.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include "common/dds/participant.hpp"
#include "common/dds/typed.hpp"
#include "common/scenario/scenario.hpp"
#include "services/vehicle_io/core/ardusub_sim/stand_in.hpp"

namespace cohelm::vehicle_io {

class StandInBus {
 public:
  StandInBus(std::optional<int> domain, const scenario::Scenario& sc);
  /// Publishes the stand-in's truth stamped now_ns (CLOCK_REALTIME).
  void publish_truth(const ardusub_sim::StandIn& v, std::int64_t now_ns);
  /// True once for each new TRIAL_START (then the caller resets the stand-in and calls reset()).
  bool trial_started();
  /// Forgets the path progress and the goal (after the hull was moved back to the start).
  void reset();

 private:
  const scenario::Scenario& sc_;
  dds::Participant pp_;
  dds::QosConfig qos_{};
  dds::Writer<cohelm_sim_SimTruth> truth_w_;
  dds::Reader<cohelm_mission_TrialEvent> events_r_;
  scenario::TruthTracker tracker_;  // the reference followed along the path (no jump to a far crossing)
  scenario::Truth last_{};          // held while there is no reference
  bool goal_{false};
  bool have_start_{false};
  std::int64_t last_start_stamp_{0};
  std::uint32_t last_start_index_{0};
};

}  // namespace cohelm::vehicle_io
