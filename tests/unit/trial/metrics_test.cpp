#include <gtest/gtest.h>

#include <cmath>

#include "services/trial/core/metrics.hpp"
#include "services/trial/core/schedule.hpp"

using namespace cohelm::trial;

TEST(Metrics, RmseMaxAndTimeFromKnownSamples) {
  MetricsAccumulator m;
  m.start(1.0);
  m.add_truth(0.5, 9.0, 9.0, false);  // before the start: ignored
  m.add_truth(1.0, 0.3, 0.1, false);
  m.add_truth(1.1, -0.4, -0.2, false);
  m.add_truth(1.2, 0.0, 0.0, false);
  m.add_status(1.0, true);
  m.add_status(1.1, false);
  m.add_status(1.2, true);
  m.add_status(1.3, true);
  m.finish(3.5, true);
  m.add_truth(3.6, 5.0, 5.0, false);  // after the end: ignored
  const TrialMetrics r = m.result();
  EXPECT_TRUE(r.completed);
  EXPECT_DOUBLE_EQ(r.time_s, 2.5);
  EXPECT_NEAR(r.rmse_e2_m, std::sqrt((0.09 + 0.16) / 3.0), 1e-12);
  EXPECT_NEAR(r.rmse_e3_rad, std::sqrt((0.01 + 0.04) / 3.0), 1e-12);
  EXPECT_DOUBLE_EQ(r.max_abs_e2_m, 0.4);
  EXPECT_DOUBLE_EQ(r.assist_active_fraction, 0.75);
  EXPECT_FALSE(r.rmse_e2_vision_m.has_value());
}

TEST(Metrics, PathLostEpisodesCountOnlyOutsideGapsAndLongEnough) {
  MetricsParams p;
  p.min_episode_s = 0.3;
  MetricsAccumulator m(p);
  m.start(0.0);
  double t = 0.0;
  auto run = [&](double dur, bool valid, bool gap) {
    for (double end = t + dur; t < end - 1e-9; t += 0.01) {
      m.add_truth(t, 0.0, 0.0, gap);
      m.add_vision(t, valid, 0.01, 0.02);
    }
  };
  run(0.5, false, false);  // before the path was first seen: not lost
  run(1.0, true, false);
  run(0.5, false, false);  // lost for 0.5 s: counts
  run(1.0, true, false);
  run(0.2, false, false);  // 0.2 s: too short
  run(1.0, true, false);
  run(2.0, false, true);  // in a gap: expected, not lost
  run(1.0, true, false);
  m.finish(t, false);
  const TrialMetrics r = m.result();
  EXPECT_EQ(r.path_lost_episodes, 1);
  EXPECT_NEAR(r.path_lost_s, 0.5, 0.011);
  ASSERT_TRUE(r.rmse_e2_vision_m.has_value());
  EXPECT_NEAR(*r.rmse_e2_vision_m, 0.01, 1e-12);
  EXPECT_NEAR(*r.rmse_e3_vision_rad, 0.02, 1e-12);
  EXPECT_FALSE(r.completed);
}

TEST(Metrics, VisionErrorAgainstTruthFromKnownSamples) {
  MetricsAccumulator m;
  m.start(0.0);
  EXPECT_FALSE(m.result().vision_error_rms_e2_m.has_value());
  m.add_vision_error(-1.0, 5.0, 5.0);  // before the start: ignored
  m.add_vision_error(0.1, 0.003, -0.02);
  m.add_vision_error(0.2, -0.004, 0.01);
  m.add_vision_error(0.3, 0.0, 0.0);
  m.finish(1.0, true);
  m.add_vision_error(1.1, 9.0, 9.0);  // after the end: ignored
  const TrialMetrics r = m.result();
  ASSERT_TRUE(r.vision_error_rms_e2_m.has_value());
  // sqrt((9 + 16 + 0) e-6 / 3) and sqrt((4 + 1 + 0) e-4 / 3)
  EXPECT_NEAR(*r.vision_error_rms_e2_m, 0.0028867513459481, 1e-12);
  EXPECT_NEAR(*r.vision_error_rms_e3_rad, 0.0129099444873581, 1e-12);
  EXPECT_DOUBLE_EQ(*r.vision_error_max_e2_m, 0.004);
  EXPECT_DOUBLE_EQ(*r.vision_error_max_e3_rad, 0.02);
}

TEST(Schedule, CrossoverIsCounterbalancedAndReproducible) {
  const auto s = crossover_schedule(16, 7);
  ASSERT_EQ(s.size(), 32u);
  int mc_first = 0;
  for (int p = 1; p <= 16; ++p) {
    const auto& a = s[static_cast<std::size_t>(2 * (p - 1))];
    const auto& b = s[static_cast<std::size_t>(2 * (p - 1) + 1)];
    EXPECT_EQ(a.participant, p);
    EXPECT_EQ(a.order, 1);
    EXPECT_EQ(b.order, 2);
    EXPECT_NE(a.mode, b.mode);
    EXPECT_NE(a.seed, b.seed);
    mc_first += a.mode == TrialMode::kMc ? 1 : 0;
  }
  EXPECT_EQ(mc_first, 8);
  EXPECT_EQ(crossover_schedule(16, 7)[5].seed, s[5].seed);
  EXPECT_NE(crossover_schedule(16, 8)[5].seed, s[5].seed);
}
