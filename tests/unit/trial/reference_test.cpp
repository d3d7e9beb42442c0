// Issue 15: the reference point is tracked by continuity along the path. A start beside
// the tape, an approach at an angle, or a vehicle that leaves the path must never give a
// far crossing, a jump in s or a false goal.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "services/haptic_console/core/population.hpp"
#include "services/trial/core/lockstep.hpp"

using namespace cohelm;
using namespace cohelm::trial;

namespace {
constexpr double kDeg = geometry::kPi / 180.0;

scenario::Scenario load(const std::string& name) {
  return scenario::load_scenario(scenario::find_scenario(name));
}

// The start pose `beside_m` to the left of the path's start (the vehicle's left when it
// heads along the path; < 0: to the right, inside the U) and turned `toward_deg` toward
// the tape.
geometry::Pose2 start_beside(const scenario::Scenario& sc, double beside_m, double toward_deg) {
  const geometry::Pose2 p0 = sc.path.pose_at(0.0);
  const geometry::Vec2 left{-std::sin(p0.theta), std::cos(p0.theta)};
  return {p0.x + beside_m * left.x, p0.y + beside_m * left.y,
          geometry::wrap_pi(p0.theta - (beside_m > 0 ? 1.0 : -1.0) * toward_deg * kDeg)};
}

struct Steps {
  double largest{0.0};  // largest step of s between two consecutive series rows, m
  int over_5cm{0};      // steps larger than 5 cm
};
Steps s_steps(const TrialOutcome& r) {
  Steps st;
  for (std::size_t i = 1; i < r.series.size(); ++i) {
    const double d = std::abs(r.series[i].s_m - r.series[i - 1].s_m);
    st.largest = std::max(st.largest, d);
    st.over_5cm += d > 0.05 ? 1 : 0;
  }
  return st;
}
}  // namespace

// The field report of issue 15: 0.25 m beside the tape heading 20 deg toward it, the
// trial ended after 1.2 s as "goal reached" with RMSE e2 0.28 m (the reference had jumped
// to the U's last leg, 1.5 m away, near the end of the path).
TEST(Reference, StartBesideTheTapeIsNoFalseGoal) {
  scenario::Scenario sc = load("u_path");
  // Inside the U: the lateral axis misses the first leg (its line is crossed behind the
  // path's start) and meets the last leg 1.6 m away.
  sc.vehicle_start = start_beside(sc, -0.25, 20.0);
  LockstepConfig cfg;
  cfg.vision_in_loop = false;
  cfg.time_limit_s = 90.0;
  const auto op = haptic_console::draw_participant({}, 5, 0);
  for (TrialMode m : {TrialMode::kMc, TrialMode::kCc}) {
    SCOPED_TRACE(to_string(m));
    const TrialOutcome r = run_lockstep_trial(cfg, sc, {1, 1, m, 7}, op);
    const Steps st = s_steps(r);
    std::printf(
        "start beside %s: %.2f s, completed %d, rmse e2 %.4f m, max |e2| %.3f m, largest s step %.3f m\n",
        to_string(m), r.metrics.time_s, r.metrics.completed ? 1 : 0, r.metrics.rmse_e2_m,
        r.metrics.max_abs_e2_m, st.largest);
    EXPECT_TRUE(r.metrics.completed);
    // The path is 9.3 m at about 0.23 m/s: no real run takes less than 25 s.
    EXPECT_GT(r.metrics.time_s, 25.0);
    // The reference never jumps to another leg (that was 7.8-8.9 m): a few cm between 20 Hz
    // rows, except once, when the lateral axis first meets the tape and the reference
    // passes from the closest point to the crossing (by e2 tan e3: measured 0.16 m in MC).
    EXPECT_LT(st.largest, 0.3);
    EXPECT_LE(st.over_5cm, 1);
    // The start offset is the largest error; it never includes the other leg's 1.7 m.
    EXPECT_LT(r.metrics.max_abs_e2_m, 0.4);
    EXPECT_LT(r.metrics.rmse_e2_m, 0.12);
  }
}

TEST(Reference, TheGoalNeedsTheVehicleNearThePathsEnd) {
  const scenario::Scenario sc = load("u_path");
  scenario::TruthTracker tr;
  // Followed along the whole path 0.1 m beside it: the goal comes at goal_s_m, not before.
  bool goal_early = false, goal = false;
  for (double s = 0.0; s <= sc.path.length(); s += 0.005) {
    const geometry::Pose2 on = sc.path.pose_at(s);
    const geometry::Pose2 q{on.x - 0.1 * std::sin(on.theta), on.y + 0.1 * std::cos(on.theta), on.theta};
    const std::optional<scenario::Truth> t = tr.update(sc, q);
    ASSERT_TRUE(t.has_value()) << s;
    const bool g = tr.at_goal(sc, *t, q);
    if (g && s < sc.goal_s_m - 0.01) goal_early = true;
    goal = goal || g;
  }
  EXPECT_FALSE(goal_early);
  EXPECT_TRUE(goal);
  // A truth with s past the goal (as a far crossing gave it) is no goal away from the end.
  scenario::TruthTracker fresh;
  const geometry::Pose2 start{4.9, 0.8, geometry::kPi + 20.0 * kDeg};
  const std::optional<scenario::Truth> t0 = fresh.update(sc, start);
  ASSERT_TRUE(t0.has_value());
  EXPECT_LT(t0->s_m, 0.3);
  scenario::Truth forged = *t0;
  forged.s_m = sc.goal_s_m + 0.05;
  EXPECT_FALSE(fresh.at_goal(sc, forged, start));
}
