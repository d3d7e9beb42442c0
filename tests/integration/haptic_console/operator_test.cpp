// The simulated operator inside the real haptic_console process: it takes its world from
// mission/path and its participant from TRIAL_START, steers a vehicle the test integrates
// from operator/input (and publishes as sim/truth), and reports the target it judged on
// trial/event. Also the node's pure pieces: seeds, the trial detail, the world conversion.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <regex>

#include "services/haptic_console/console_node.hpp"
#include "services/haptic_console/core/population.hpp"
#include "services/haptic_console/core/yaw_map.hpp"
#include "tests/integration/haptic_console/console_bus.hpp"

using namespace cohelm;
using namespace cohelm::testing;
namespace hc = cohelm::haptic_console;

namespace {

// A straight 6 m path along +x from the origin with one target 1.2 m along, 0.35 m left.
struct StraightMap {
  cohelm_mission_Segment seg{6.0, 0.0};
  cohelm_mission_Target target{7, 1.2, 0.35, 0.08, 3};
  cohelm_mission_PathMap msg{};
  StraightMap() {
    msg.stamp_ns = dds::now_ns();
    std::snprintf(msg.name, sizeof msg.name, "it_straight");
    msg.pool_x_m = 8.0;
    msg.pool_y_m = 3.0;
    msg.tape_width_m = 0.05;
    msg.goal_s_m = 6.0;
    msg.segments = {1, 1, &seg, false};
    msg.targets = {1, 1, &target, false};
  }
};

}  // namespace

TEST(HapticConsolePieces, TheNoiseSeedIsTheTrialServicesMix) {
  // Reference values printed by services/trial/core/schedule.cpp's mix_seed(T, 11).
  EXPECT_EQ(hc::operator_noise_seed(1), 11168034603498703870ULL);
  EXPECT_EQ(hc::operator_noise_seed(99), 13792854428414778878ULL);
  EXPECT_EQ(hc::operator_noise_seed(123456789), 10744133345364735254ULL);
}

TEST(HapticConsolePieces, TheTrialDetailGivesBothSeedsOrNothing) {
  const auto s = hc::parse_trial_detail("population_seed=7 trial_seed=99");
  ASSERT_TRUE(s);
  EXPECT_EQ(s->population_seed, 7u);
  EXPECT_EQ(s->trial_seed, 99u);
  const auto t = hc::parse_trial_detail("  trial_seed=18446744073709551615 extra words population_seed=0 ");
  ASSERT_TRUE(t);
  EXPECT_EQ(t->trial_seed, 18446744073709551615ULL);
  EXPECT_EQ(t->population_seed, 0u);
  EXPECT_FALSE(hc::parse_trial_detail("population_seed=7"));
  EXPECT_FALSE(hc::parse_trial_detail("population_seed=7 trial_seed=-1"));
  EXPECT_FALSE(hc::parse_trial_detail("population_seed=7x trial_seed=1"));
  EXPECT_FALSE(hc::parse_trial_detail(""));
}

TEST(HapticConsolePieces, TheParticipantIsTheTrialsDrawWithTheTrialsNoise) {
  const hc::OperatorParams p = hc::trial_participant({}, 7, 3, 99);
  const hc::OperatorParams d = hc::draw_participant({}, 7, 2);
  EXPECT_EQ(p.reaction_delay_s, d.reaction_delay_s);
  EXPECT_EQ(p.crossover_rad_s, d.crossover_rad_s);
  EXPECT_EQ(p.noise_seed, hc::operator_noise_seed(99));
  EXPECT_NE(hc::trial_participant({}, 7, 4, 99).reaction_delay_s, p.reaction_delay_s)
      << "another participant";
}

TEST(HapticConsolePieces, AMissionMapBecomesTheOperatorsWorld) {
  StraightMap m;
  cohelm_mission_Gap gap{};
  std::snprintf(gap.label, sizeof gap.label, "A");
  gap.s_start_m = 2.0;
  gap.s_end_m = 3.0;
  m.msg.gaps = {1, 1, &gap, false};
  m.msg.start_theta_rad = 0.5;
  std::string why;
  const auto w = hc::operator_world(m.msg, &why);
  ASSERT_TRUE(w) << why;
  EXPECT_NEAR(w->path.length(), 6.0, 1e-12);
  EXPECT_NEAR(w->path.pose_at(6.0).x, 6.0 * std::cos(0.5), 1e-9);
  ASSERT_EQ(w->gaps.size(), 1u);
  EXPECT_EQ(w->gaps[0].s_end_m, 3.0);
  ASSERT_EQ(w->targets.size(), 1u);
  EXPECT_EQ(w->targets[0].slits, 3);
  EXPECT_EQ(w->targets[0].center.y, 0.35);
  gap.s_end_m = 1.0;
  EXPECT_FALSE(hc::operator_world(m.msg, &why));
  EXPECT_NE(why.find("gap 0"), std::string::npos) << why;
  m.msg.gaps._length = 0;
  m.msg.segments._length = 0;
  EXPECT_FALSE(hc::operator_world(m.msg, &why));
}

TEST(HapticConsoleOperator, TheSimulatedOperatorDrivesThePathAndReportsTheTargetItJudged) {
  auto console = start_console({});  // sim device, the operator's hand on the stick
  ASSERT_TRUE(console);
  dds::Participant pp(dds::resolve_domain(std::nullopt));
  ConsoleBus bus(pp);
  dds::Writer<cohelm_mission_PathMap> map_w(pp, "mission/path", dds::Profile::Latched, dds::QosConfig{});
  dds::Writer<EventMsg> event_w(pp, "trial/event", dds::Profile::Latched, dds::QosConfig{});
  dds::Writer<cohelm_sim_SimTruth> truth_w(pp, "sim/truth", dds::Profile::Sensor, dds::QosConfig{});
  StraightMap map;
  ASSERT_TRUE(map_w.write(map.msg));
  ASSERT_TRUE(console->wait_for("mission/path 'it_straight': 6.00 m of path, 0 gaps, 1 targets",
                                std::chrono::seconds(5)));

  EventMsg start{};
  start.stamp_ns = dds::now_ns();
  start.kind = cohelm_mission_EVENT_TRIAL_START;
  start.trial_index = 1;
  start.participant = 3;
  std::snprintf(start.mode, sizeof start.mode, "MC");
  std::snprintf(start.detail, sizeof start.detail, "population_seed=7 trial_seed=99");
  ASSERT_TRUE(event_w.write(start));

  // The participant the console built is the trial's draw (its log line, to 3 decimals).
  const hc::OperatorParams want = hc::trial_participant({}, 7, 3, 99);
  char line[256];
  std::snprintf(
      line, sizeof line,
      "participant 3 of population 7 \\(trial seed 99, noise seed %llu\\): reaction delay %.3f s, crossover "
      "%.3f rad/s, preview %.3f m, arm stiffness %.2f N/rad, cruise %.3f m/s, p_correct %.3f",
      static_cast<unsigned long long>(want.noise_seed), want.reaction_delay_s, want.crossover_rad_s,
      want.preview_m, want.arm.stiffness_n_rad, want.cruise_speed_m_s, want.p_correct);
  ASSERT_TRUE(console->wait_for(line, std::chrono::seconds(5))) << "expected: " << line;

  // A kinematic vehicle driven by operator/input (V from the stick, yaw rate h(phi_y)), as
  // sim/truth at 100 Hz, until the target is judged.
  const hc::YawMap h;
  geometry::Pose2 q{0.0, 0.0, 0.0};
  double max_abs_y = 0.0, max_speed = 0.0;
  const double t_end = now_s() + 25.0;
  bool judged = false;
  while (now_s() < t_end && !judged) {
    double v = 0.0, w = 0.0;
    if (const auto in = bus.last_input()) {
      v = in->msg.speed_m_s;
      w = h.omega(in->msg.phi_y_rad);
      max_speed = std::max(max_speed, v);
      EXPECT_EQ(in->msg.mode_request, cohelm_input_MODE_REQUEST_MC);
    }
    constexpr double kDt = 0.01;
    q.x += kDt * v * std::cos(q.theta);
    q.y += kDt * v * std::sin(q.theta);
    q.theta += kDt * w;
    max_abs_y = std::max(max_abs_y, std::abs(q.y));
    cohelm_sim_SimTruth t{};
    t.stamp_ns = dds::now_ns();
    t.x_m = q.x;
    t.y_m = q.y;
    t.theta_rad = q.theta;
    t.u_m_s = v;
    t.r_rad_s = w;
    t.s_m = q.x;
    t.e2_m = -q.y;
    t.e3_rad = -q.theta;
    truth_w.write(t);
    for (const auto& e : bus.events()) judged = judged || e.msg.kind == cohelm_mission_EVENT_TARGET_SEEN;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  ASSERT_TRUE(judged) << "no TARGET_SEEN; vehicle at x " << q.x;
  std::printf("target judged with the vehicle at x %.2f m; max |e2| %.4f m, top speed %.3f m/s\n", q.x,
              max_abs_y, max_speed);
  EXPECT_GT(max_speed, 0.5 * want.cruise_speed_m_s) << "the operator drives";
  EXPECT_LT(max_abs_y, 0.05) << "it steers along the tape it sees (truth mapped in the right frame)";
  EXPECT_GT(q.x, 0.6) << "the target is fully in view only from x = 0.68 m";

  const auto events = bus.events();
  const auto it = std::find_if(events.begin(), events.end(),
                               [](const auto& e) { return e.msg.kind == cohelm_mission_EVENT_TARGET_SEEN; });
  ASSERT_NE(it, events.end());
  const EventMsg& seen = it->msg;
  EXPECT_EQ(seen.value, 0) << "index into mission/path's targets";
  EXPECT_EQ(seen.participant, 3);
  EXPECT_EQ(seen.trial_index, 1u);
  EXPECT_STREQ(seen.mode, "MC");
  std::cmatch mm;
  ASSERT_TRUE(std::regex_match(seen.detail, mm, std::regex("judged=(\\d+) correct=([01])"))) << seen.detail;
  EXPECT_EQ(mm[2] == "1", std::stoi(mm[1]) == 3) << "correct exactly when it judged the 3 slits";
}
