// The lockstep trial composes the real cores; these runs check that it closes the loop
// (the vehicle gets to the goal), that it is deterministic, and that the modes differ
// the way the method says (assistance only in CC).
#include <gtest/gtest.h>

#include "services/haptic_console/core/population.hpp"
#include "services/trial/core/lockstep.hpp"

using namespace cohelm;
using namespace cohelm::trial;

namespace {
scenario::Scenario load(const std::string& name) {
  return scenario::load_scenario(scenario::find_scenario(name));
}
}  // namespace

TEST(Lockstep, IdealSensorTrialReachesTheGoalInBothModes) {
  const auto sc = load("straight");
  LockstepConfig cfg;
  cfg.vision_in_loop = false;
  cfg.time_limit_s = 60.0;
  const auto op = haptic_console::draw_participant({}, 5, 0);
  for (TrialMode m : {TrialMode::kMc, TrialMode::kCc}) {
    SCOPED_TRACE(to_string(m));
    const TrialOutcome r = run_lockstep_trial(cfg, sc, {1, 1, m, 99}, op);
    EXPECT_TRUE(r.metrics.completed);
    EXPECT_GT(r.metrics.time_s, 10.0);
    EXPECT_LT(r.metrics.time_s, 50.0);
    EXPECT_LT(r.metrics.rmse_e2_m, 0.1);
    EXPECT_LT(r.metrics.max_abs_e2_m, 0.3);
    if (m == TrialMode::kMc) {
      EXPECT_EQ(r.metrics.assist_active_fraction, 0.0);
    } else {
      EXPECT_GT(r.metrics.assist_active_fraction, 0.5);
    }
    EXPECT_FALSE(r.series.empty());
  }
}

TEST(Lockstep, VisionInTheLoopIsDeterministicForASeed) {
  const auto sc = load("straight");
  LockstepConfig cfg;
  cfg.time_limit_s = 60.0;
  const auto op = haptic_console::draw_participant({}, 5, 1);
  const TrialOutcome a = run_lockstep_trial(cfg, sc, {2, 1, TrialMode::kCc, 1234}, op);
  const TrialOutcome b = run_lockstep_trial(cfg, sc, {2, 1, TrialMode::kCc, 1234}, op);
  EXPECT_TRUE(a.metrics.completed);
  EXPECT_GT(a.frames, 300u);
  ASSERT_TRUE(a.metrics.rmse_e2_vision_m.has_value());
  EXPECT_EQ(a.metrics.rmse_e2_m, b.metrics.rmse_e2_m);
  EXPECT_EQ(a.metrics.rmse_e3_rad, b.metrics.rmse_e3_rad);
  EXPECT_EQ(a.metrics.time_s, b.metrics.time_s);
  ASSERT_EQ(a.series.size(), b.series.size());
  EXPECT_EQ(a.series.back().x_m, b.series.back().x_m);
  // Vision's own errors track the truth it was rendered from.
  EXPECT_NEAR(*a.metrics.rmse_e2_vision_m, a.metrics.rmse_e2_m, 0.02);
  // The gap was seen as a gap: some frames invalid, most valid.
  EXPECT_GT(a.metrics.vision_valid, a.metrics.vision_samples * 8 / 10);
  EXPECT_LT(a.metrics.vision_valid, a.metrics.vision_samples);
  std::printf(
      "lockstep straight CC: %.1f s simulated in %.2f s wall (%lu frames), rmse e2 %.4f m truth / %.4f m "
      "vision\n",
      a.metrics.time_s, a.wall_s, static_cast<unsigned long>(a.frames), a.metrics.rmse_e2_m,
      *a.metrics.rmse_e2_vision_m);
}
