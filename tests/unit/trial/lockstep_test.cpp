// The lockstep trial composes the real cores; these runs check that it closes the loop
// (the vehicle gets to the goal), that it is deterministic, that the modes differ the way
// the method says (assistance only in CC), that the study's headline result holds (CC
// follows the path better than MC), and that vision, judged against the truth of every
// frame, is what drives control.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <functional>
#include <map>

#include "services/haptic_console/core/population.hpp"
#include "services/trial/core/lockstep.hpp"

using namespace cohelm;
using namespace cohelm::trial;

namespace {
scenario::Scenario load(const std::string& name) {
  return scenario::load_scenario(scenario::find_scenario(name));
}
constexpr double kDeg = geometry::kPi / 180.0;

using PairMetrics = std::map<int, std::map<TrialMode, TrialMetrics>>;
// The crossover of 3 participants of a seed (vision in the loop on `renderer`); every
// outcome is handed to `each` as it comes.
PairMetrics crossover_of_three(const LockstepConfig& cfg, const scenario::Scenario& sc,
                               const vehicle_io::SurfaceRenderer& renderer, std::uint64_t seed,
                               const std::function<void(const TrialOutcome&)>& each = {}) {
  const auto schedule = crossover_schedule(3, seed);
  const auto population = haptic_console::draw_population({}, seed, 3, cfg.operator_base);
  PairMetrics m;
  for (const ScheduledTrial& t : schedule) {
    const TrialOutcome r =
        run_lockstep_trial(cfg, sc, t, population[static_cast<std::size_t>(t.participant - 1)], &renderer);
    m[t.participant][t.mode] = r.metrics;
    if (each) each(r);
  }
  return m;
}

// Both trials complete, CC below half of MC's RMSE e2 and 60 % of its RMSE e3, CC e2 below
// 12 mm, the assistance acting most of the CC trial; prints the pair.
// CC beats MC by the study's stated margin; cc_e2_max_m: CC's e2 within 1.5x of its
// measured worst (per test).
void expect_cc_beats_mc(const std::string& label, const TrialMetrics& mc, const TrialMetrics& cc,
                        double cc_e2_max_m) {
  std::printf(
      "%s: e2 MC %.4f CC %.4f m (ratio %.2f), e3 MC %.4f CC %.4f rad (ratio %.2f), time MC %.1f CC %.1f s\n",
      label.c_str(), mc.rmse_e2_m, cc.rmse_e2_m, cc.rmse_e2_m / mc.rmse_e2_m, mc.rmse_e3_rad, cc.rmse_e3_rad,
      cc.rmse_e3_rad / mc.rmse_e3_rad, mc.time_s, cc.time_s);
  EXPECT_TRUE(mc.completed);
  EXPECT_TRUE(cc.completed);
  EXPECT_LT(cc.rmse_e2_m, 0.5 * mc.rmse_e2_m);
  EXPECT_LT(cc.rmse_e3_rad, 0.6 * mc.rmse_e3_rad);
  EXPECT_LT(cc.rmse_e2_m, cc_e2_max_m);
  EXPECT_GT(cc.assist_active_fraction, 0.5);
}
}  // namespace

TEST(Lockstep, IdealSensorTrialReachesTheGoalInBothModes) {
  const auto sc = load("straight");
  LockstepConfig cfg;
  cfg.vision_in_loop = false;
  cfg.time_limit_s = 60.0;
  const auto op = haptic_console::draw_participant({}, 5, 0);
  std::map<TrialMode, TrialMetrics> got;
  for (TrialMode m : {TrialMode::kMc, TrialMode::kCc}) {
    SCOPED_TRACE(to_string(m));
    const TrialOutcome r = run_lockstep_trial(cfg, sc, {1, 1, m, 99}, op);
    got[m] = r.metrics;
    std::printf("ideal straight %s: rmse e2 %.5f m, e3 %.5f rad, max |e2| %.4f m, %.2f s, assist %.3f\n",
                to_string(m), r.metrics.rmse_e2_m, r.metrics.rmse_e3_rad, r.metrics.max_abs_e2_m,
                r.metrics.time_s, r.metrics.assist_active_fraction);
    EXPECT_TRUE(r.metrics.completed);
    EXPECT_GT(r.metrics.time_s, 10.0);
    EXPECT_LT(r.metrics.time_s, 50.0);
    if (m == TrialMode::kMc) {
      EXPECT_EQ(r.metrics.assist_active_fraction, 0.0);
    } else {
      EXPECT_GT(r.metrics.assist_active_fraction, 0.5);
    }
    EXPECT_FALSE(r.series.empty());
    // The ideal sensor hands control the truth of the last 100 Hz sample (up to 9 ms old),
    // invalid in gaps: it disagrees with the frame's own truth at most on the frame that
    // crosses a gap edge.
    int mismatched = 0;
    for (const FrameRecord& f : r.frame_log) mismatched += f.valid == f.truth_in_gap ? 1 : 0;
    EXPECT_LE(mismatched, 2 * static_cast<int>(sc.gaps.size()));
  }
  // Measured (this commit): MC e2 0.0201 m, e3 0.132 rad, max |e2| 0.051 m; CC e2 0.0028 m,
  // e3 0.0166 rad, max |e2| 0.0096 m. Deterministic, so the bounds are 1.5-2x the CC figures.
  const TrialMetrics& mc = got[TrialMode::kMc];
  const TrialMetrics& cc = got[TrialMode::kCc];
  EXPECT_LT(cc.rmse_e2_m, 0.005);
  EXPECT_LT(cc.rmse_e3_rad, 0.03);
  EXPECT_LT(cc.max_abs_e2_m, 0.015);
  EXPECT_LT(cc.rmse_e2_m, 0.3 * mc.rmse_e2_m);
  EXPECT_LT(cc.rmse_e3_rad, 0.3 * mc.rmse_e3_rad);
  EXPECT_LT(mc.max_abs_e2_m, 0.1);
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
  ASSERT_EQ(a.frame_log.size(), b.frame_log.size());
  for (std::size_t i = 0; i < a.frame_log.size(); ++i) {
    ASSERT_EQ(a.frame_log[i].e2_m, b.frame_log[i].e2_m) << i;
    ASSERT_EQ(a.frame_log[i].e3_rad, b.frame_log[i].e3_rad) << i;
  }
  // The gap was seen as a gap: some frames invalid, most valid.
  EXPECT_GT(a.metrics.vision_valid, a.metrics.vision_samples * 8 / 10);
  EXPECT_LT(a.metrics.vision_valid, a.metrics.vision_samples);
  std::printf(
      "lockstep straight CC: %.1f s simulated in %.2f s wall (%lu frames), rmse e2 %.4f m truth / %.4f m "
      "vision\n",
      a.metrics.time_s, a.wall_s, static_cast<unsigned long>(a.frames), a.metrics.rmse_e2_m,
      *a.metrics.rmse_e2_vision_m);
}

// Vision against the truth at each frame's own pose, on the curved scenario, and control
// fed exactly what vision reported (not the truth, not a scaled or stale copy).
TEST(Lockstep, VisionIsRightPerFrameAndIsWhatControlGets) {
  const auto sc = load("s_curve");
  LockstepConfig cfg;
  cfg.time_limit_s = 90.0;
  const auto op = haptic_console::draw_participant({}, 1, 0);
  const TrialOutcome r = run_lockstep_trial(cfg, sc, {1, 1, TrialMode::kCc, 77}, op);
  ASSERT_TRUE(r.metrics.completed);
  ASSERT_EQ(r.frame_log.size(), r.frames);
  double max_de2 = 0.0, max_de3 = 0.0, sum_de2 = 0.0, sum_de3 = 0.0;
  std::size_t n = 0, n_out_of_gap = 0;
  for (const FrameRecord& f : r.frame_log) {
    if (f.truth_in_gap) continue;
    ++n_out_of_gap;
    if (!f.valid) continue;
    const double de2 = f.e2_m - f.truth_e2_m;
    const double de3 = geometry::wrap_pi(f.e3_rad - f.truth_e3_rad);
    max_de2 = std::max(max_de2, std::abs(de2));
    max_de3 = std::max(max_de3, std::abs(de3));
    sum_de2 += de2 * de2;
    sum_de3 += de3 * de3;
    ++n;
  }
  ASSERT_GT(n, 0u);
  const double rms_de2 = std::sqrt(sum_de2 / static_cast<double>(n));
  const double rms_de3 = std::sqrt(sum_de3 / static_cast<double>(n));
  std::printf(
      "vision vs truth per frame (s_curve CC, %zu valid of %zu frames outside gaps): e2 rms %.3f mm max %.3f "
      "mm, e3 rms %.3f deg max %.3f deg\n",
      n, n_out_of_gap, 1e3 * rms_de2, 1e3 * max_de2, rms_de3 / kDeg, max_de3 / kDeg);
  // The metric in the core is the same figure.
  ASSERT_TRUE(r.metrics.vision_error_rms_e2_m.has_value());
  EXPECT_NEAR(*r.metrics.vision_error_rms_e2_m, rms_de2, 1e-12);
  EXPECT_NEAR(*r.metrics.vision_error_max_e3_rad, max_de3, 1e-12);
  EXPECT_GT(n, n_out_of_gap * 95 / 100);
  // Measured (this commit, s_curve CC, 532 valid frames): e2 rms 0.21 mm, max 0.82 mm;
  // e3 rms 0.36 deg, max 2.9 deg (a curve entrance). Deterministic for the seed; the
  // bounds leave about 2-3x for other participants' trajectories.
  EXPECT_LT(rms_de2, 0.6e-3);
  EXPECT_LT(max_de2, 2.5e-3);
  EXPECT_LT(rms_de3, 1.0 * kDeg);
  EXPECT_LT(max_de3, 6.0 * kDeg);
  // Not the truth itself either: a rendered, noisy frame is never exact.
  EXPECT_GT(rms_de2, 1e-5);

  // Control got every frame, in order, with vision's own values, from the next control tick.
  ASSERT_EQ(r.control_log.size(), r.frame_log.size());
  for (std::size_t i = 0; i < r.control_log.size(); ++i) {
    const ControlInputRecord& c = r.control_log[i];
    const FrameRecord& f = r.frame_log[i];
    ASSERT_EQ(c.path_stamp_ns, std::llround(f.t_s * 1e9)) << i;
    ASSERT_EQ(c.valid, f.valid) << i;
    ASSERT_EQ(c.e2_m, f.e2_m) << i;
    ASSERT_EQ(c.e3_rad, f.e3_rad) << i;
    ASSERT_EQ(c.rho_1_m, f.rho_1_m) << i;
    ASSERT_GE(c.t_s, f.t_s) << i;
    ASSERT_LT(c.t_s - f.t_s, 1.0 / cfg.control_rate_hz + 1e-9) << i;
  }
}

// The study's headline: on the real cores, with vision in the loop, CC keeps the vehicle
// closer to the path than MC, laterally and in heading, for every participant and seed.
TEST(Lockstep, CooperativeControlFollowsThePathBetterThanManual) {
  const auto sc = load("s_curve");
  LockstepConfig cfg;
  cfg.time_limit_s = 90.0;
  const vehicle_io::SurfaceRenderer renderer(sc, cfg.camera.model, cfg.render);
  for (std::uint64_t seed : {1u, 2u}) {
    const PairMetrics m = crossover_of_three(cfg, sc, renderer, seed);
    for (const auto& [p, mm] : m) {
      const TrialMetrics& mc = mm.at(TrialMode::kMc);
      const TrialMetrics& cc = mm.at(TrialMode::kCc);
      SCOPED_TRACE("seed " + std::to_string(seed) + " participant " + std::to_string(p));
      // Measured over these 6 participant pairs (this commit, issue 15's world-frame
      // current estimate): CC/MC ratio of RMSE e2 0.19-0.34, of RMSE e3 0.24-0.44; CC e2
      // 0.0068-0.0133 m, CC e3 0.043-0.063 rad; MC e2 0.031-0.046 m (before it, with the
      // lateral-only estimate: 0.13-0.21, 0.22-0.41, CC e2 0.0047-0.0082 m, e3 0.041-0.061
      // rad). The stated margin: CC at most half of MC in e2 and at most 60 % of MC in e3,
      // for every pair; CC within 1.5x of its measured worst.
      expect_cc_beats_mc("headline s_curve seed " + std::to_string(seed) + " p" + std::to_string(p), mc, cc,
                         0.020);
      EXPECT_LT(cc.rmse_e3_rad, 0.095);
      EXPECT_EQ(mc.assist_active_fraction, 0.0);
    }
  }
}

// issue 15: a stock BlueROV2 (no velocity sensor) in 0.1 m/s of current across u_path's
// start, which is head-on on the leg between the curves and through gap B. The study's
// 16 participants, seed 1, vision off (control sees the true errors). With the law before
// the world-frame estimate (lateral-only, its compensation fading in gaps) 5 of 16 CC
// trials stalled in gap B; now every CC trial completes and beats MC on both RMSEs.
TEST(Lockstep, HeadOnCurrentWithoutVelocitySensorCcCompletesAndBeatsManual) {
  const auto sc = load("u_path");
  LockstepConfig cfg;
  cfg.vision_in_loop = false;
  cfg.time_limit_s = 120.0;
  cfg.vehicle.velocity_sensor.kind = vehicle_io::sim::VelocitySensorKind::kNone;
  cfg.control.current_gain_1_s2 = 0.3;  // the world-frame estimate (the default)
  cfg.control.drift_hold_s = 10.0;
  const double h0 = sc.path.pose_at(0.0).theta;
  cfg.vehicle.current.mean_x_m_s = -0.1 * std::sin(h0);  // 0.1 m/s to the left of the start
  cfg.vehicle.current.mean_y_m_s = 0.1 * std::cos(h0);
  const int n = 16;
  const auto schedule = crossover_schedule(n, 1);
  const auto population = haptic_console::draw_population({}, 1, n, cfg.operator_base);
  auto run = [&](const LockstepConfig& c) {
    std::map<int, std::map<TrialMode, TrialMetrics>> m;
    for (const ScheduledTrial& t : schedule)
      m[t.participant][t.mode] =
          run_lockstep_trial(c, sc, t, population[static_cast<std::size_t>(t.participant - 1)]).metrics;
    return m;
  };
  LockstepConfig before = cfg;
  before.control.current_gain_1_s2 = 0.0;
  before.control.drift_hold_s = 0.0;
  int cc_done = 0, cc_done_before = 0, e2_better = 0, e3_better = 0;
  double cc_e2 = 0.0, mc_e2 = 0.0;
  const auto now = run(cfg);
  const auto old = run(before);
  for (const auto& [p, mm] : now) {
    const TrialMetrics& mc = mm.at(TrialMode::kMc);
    const TrialMetrics& cc = mm.at(TrialMode::kCc);
    cc_done += cc.completed ? 1 : 0;
    cc_done_before += old.at(p).at(TrialMode::kCc).completed ? 1 : 0;
    e2_better += cc.rmse_e2_m < mc.rmse_e2_m ? 1 : 0;
    e3_better += cc.rmse_e3_rad < mc.rmse_e3_rad ? 1 : 0;
    cc_e2 += cc.rmse_e2_m / n;
    mc_e2 += mc.rmse_e2_m / n;
  }
  std::printf(
      "head-on current u_path, sensor none: CC completed %d/16 (lateral-only law %d/16), CC better e2 %d/16, "
      "e3 "
      "%d/16, mean RMSE e2 MC %.4f CC %.4f m\n",
      cc_done, cc_done_before, e2_better, e3_better, mc_e2, cc_e2);
  EXPECT_EQ(cc_done, n);
  EXPECT_EQ(e2_better, n);
  EXPECT_EQ(e3_better, n);
  EXPECT_LT(cc_done_before, n);  // the case the change is for: it failed before
}

namespace {
// A reversing scenario's crossover of three (seed 1, vision in the loop), each trial
// checked to be driven backwards all the way (V < 0 once under way, from the path's end
// down to its goal) before `each` sees it.
PairMetrics reverse_crossover(const scenario::Scenario& sc, double time_limit_s,
                              const std::function<void(const TrialOutcome&)>& each = {}) {
  LockstepConfig cfg;
  cfg.time_limit_s = time_limit_s;
  const vehicle_io::SurfaceRenderer renderer(sc, cfg.camera.model, cfg.render);
  return crossover_of_three(cfg, sc, renderer, 1, [&](const TrialOutcome& r) {
    SCOPED_TRACE(std::string(to_string(r.trial.mode)) + " participant " +
                 std::to_string(r.trial.participant));
    ASSERT_FALSE(r.series.empty());
    int forward_rows = 0;
    double s_first = std::nan(""), s_min = std::nan("");
    for (const SeriesRow& row : r.series) {
      if (row.t_s > 2.0 && row.speed_m_s > 0.0) ++forward_rows;
      if (!std::isfinite(row.s_m)) continue;
      if (!std::isfinite(s_first)) s_first = row.s_m;
      s_min = std::isfinite(s_min) ? std::min(s_min, row.s_m) : row.s_m;
    }
    EXPECT_EQ(forward_rows, 0);
    EXPECT_GT(s_first, sc.path.length() - 0.1);
    EXPECT_LT(s_min, sc.goal_s_m + 0.05);
    if (each) each(r);
  });
}
}  // namespace

TEST(Lockstep, ReversingTrialCompletesAndCooperativeControlBeatsManual) {
  // Issue 15, V < 0: s_curve driven backwards from its end to its start, vision in the
  // loop (tags passed in reverse give the curvature of the segment before them), the
  // simulated operator pulling the stick back and steering by what it sees behind.
  const auto sc = load("s_curve_reverse");
  ASSERT_TRUE(sc.reverse);
  const PairMetrics m = reverse_crossover(sc, 120.0, [&](const TrialOutcome& r) {
    const ScheduledTrial& t = r.trial;
    // Vision applied a tag's travel-direction curvature on the arcs.
    int arc_frames = 0, arc_right = 0;
    for (const FrameRecord& f : r.frame_log) {
      if (!f.valid || !(f.truth_s_m > 1.1 && f.truth_s_m < 3.4)) continue;
      ++arc_frames;
      arc_right += std::abs(f.rho_1_m - sc.path.curvature_at(f.truth_s_m)) < 1e-9 ? 1 : 0;
    }
    if (arc_frames > 0)
      std::printf("reverse %s p%d: %d of %d arc frames carry the arc's curvature\n", to_string(t.mode),
                  t.participant, arc_right, arc_frames);
    EXPECT_GT(arc_right, arc_frames * 9 / 10);
  });
  for (const auto& [p, mm] : m) {
    SCOPED_TRACE("participant " + std::to_string(p));
    // Measured (this commit, seed 1): CC/MC of RMSE e2 0.08-0.17, of RMSE e3 0.17-0.27;
    // CC e2 2.8-5.1 mm, e3 0.026-0.044 rad; MC e2 0.030-0.042 m; 29.7-30.2 s per trial.
    // The stated margin is the forward study's: CC at most half of MC in e2, 60 % in e3.
    expect_cc_beats_mc("reverse s_curve seed 1 p" + std::to_string(p), mm.at(TrialMode::kMc),
                       mm.at(TrialMode::kCc), 0.012);
  }
}

TEST(Lockstep, ReversingTheUPathCompletesAndCooperativeControlBeatsManual) {
  // Issue 15, V < 0 on the paper's own path: u_path from its end back to its start through
  // both curves and both gaps, vision in the loop, 3 participants of seed 1.
  const auto sc = load("u_path_reverse");
  ASSERT_TRUE(sc.reverse);
  const PairMetrics m = reverse_crossover(sc, 150.0);
  for (const auto& [p, mm] : m) {
    SCOPED_TRACE("participant " + std::to_string(p));
    // Measured (seed 1, the world-frame current estimate on): CC/MC of RMSE e2 0.22-0.26,
    // of RMSE e3 0.30-0.39; CC e2 5.3-6.3 mm; MC e2 0.023-0.024 m; 58-63 s per trial.
    expect_cc_beats_mc("reverse u_path seed 1 p" + std::to_string(p), mm.at(TrialMode::kMc),
                       mm.at(TrialMode::kCc), 0.0095);
  }
}
