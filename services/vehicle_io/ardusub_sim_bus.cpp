#include "services/vehicle_io/ardusub_sim_bus.hpp"

#include "common/dds/topics.hpp"
#include "services/vehicle_io/truth_msg.hpp"

namespace cohelm::vehicle_io {

namespace topics = dds::topics;

StandInBus::StandInBus(std::optional<int> domain, const scenario::Scenario& sc)
    : sc_(sc),
      pp_(dds::resolve_domain(domain)),
      truth_w_(pp_, std::string(topics::kSimTruth), topics::find(topics::kSimTruth)->profile, qos_),
      events_r_(pp_, std::string(topics::kTrialEvent), topics::find(topics::kTrialEvent)->profile, qos_) {}

void StandInBus::publish_truth(const ardusub_sim::StandIn& v, std::int64_t now_ns) {
  const auto& b = v.body();
  const std::optional<scenario::Truth> tracked = tracker_.update(sc_, b.pose);
  if (tracked) {
    last_ = *tracked;
    goal_ = goal_ || tracker_.at_goal(sc_, *tracked, b.pose);
  }
  const scenario::Truth& t = last_;
  GroundTruth g;
  g.has_reference = tracked.has_value();
  g.time_s = v.time_s();
  g.pose = b.pose;
  g.u_m_s = b.nu.u_m_s;
  g.v_m_s = b.nu.v_m_s;
  g.r_rad_s = b.nu.r_rad_s;
  g.s_m = t.s_m;
  g.e1_m = t.e1_m;
  g.e2_m = t.e2_m;
  g.e3_rad = t.e3_rad;
  g.rho_1_m = t.rho_1_m;
  g.in_gap = t.in_gap;
  g.goal_reached = goal_;
  for (std::size_t i = 0; i < 4; ++i) g.thrust_n[i] = v.thrusts()[i];
  truth_w_.write(to_truth_msg(g, now_ns));
}

bool StandInBus::trial_started() {
  bool started = false;
  events_r_.take_each([&](const cohelm_mission_TrialEvent& e, const dds_sample_info_t&) {
    if (e.kind != cohelm_mission_EVENT_TRIAL_START) return;
    // Latched: the same start may come again after a rediscovery.
    if (have_start_ && e.stamp_ns == last_start_stamp_ && e.trial_index == last_start_index_) return;
    have_start_ = true;
    last_start_stamp_ = e.stamp_ns;
    last_start_index_ = e.trial_index;
    started = true;
  });
  return started;
}

void StandInBus::reset() {
  tracker_.reset();
  last_ = {};
  goal_ = false;
}

}  // namespace cohelm::vehicle_io
