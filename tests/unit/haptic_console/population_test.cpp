// The seeded population of simulated participants.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "services/haptic_console/core/population.hpp"
#include "services/haptic_console/core/rng.hpp"

namespace hc = cohelm::haptic_console;

namespace {

std::vector<double> fields(const hc::OperatorParams& p) {
  return {p.reaction_delay_s,     p.neuromuscular_tc_s,
          p.crossover_rad_s,      p.preview_m,
          p.perception_noise_rad, p.curvature_ff,
          p.arm.stiffness_n_rad,  p.arm.compliant_stiffness_n_rad,
          p.arm.damping_n_s_rad,  p.arm.inertia_kg_m2,
          p.arm.force_max_n,      p.cruise_speed_m_s,
          p.glance_base_s,        p.glance_attention,
          p.glance_extra_delay_s, p.p_correct,
          p.disagree_dwell_s,     static_cast<double>(p.noise_seed)};
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

double mean(const std::vector<double>& v) {
  double s = 0.0;
  for (double x : v) s += x;
  return s / static_cast<double>(v.size());
}

}  // namespace

TEST(Population, ReproducibleForASeedAndDifferentAcrossSeeds) {
  const hc::PopulationSpec spec;
  const auto a = hc::draw_population(spec, 2024, 12);
  const auto b = hc::draw_population(spec, 2024, 12);
  const auto c = hc::draw_population(spec, 2025, 12);
  ASSERT_EQ(a.size(), 12u);
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(fields(a[i]), fields(b[i])) << i;
    EXPECT_NE(fields(a[i]), fields(c[i])) << i;
    if (i > 0) {
      EXPECT_NE(fields(a[i]), fields(a[i - 1])) << i;
    }
  }
  // Participant 5 is the same whether 6 or 12 are drawn.
  EXPECT_EQ(fields(hc::draw_population(spec, 2024, 6)[5]), fields(a[5]));
  EXPECT_EQ(fields(hc::draw_participant(spec, 2024, 5)), fields(a[5]));
}

// 4000 draws against the stated distributions: medians / means where clamping is rare,
// bounds everywhere, and the crossover adapted to each participant's own delay.
TEST(Population, FollowsTheStatedDistributions) {
  const hc::PopulationSpec spec;
  const auto pop = hc::draw_population(spec, 7, 4000);
  std::vector<double> delay, cruise, stiff, pc, skill;
  for (std::size_t i = 0; i < pop.size(); ++i) {
    const hc::OperatorParams& p = pop[i];
    delay.push_back(p.reaction_delay_s);
    cruise.push_back(p.cruise_speed_m_s);
    stiff.push_back(p.arm.stiffness_n_rad);
    pc.push_back(p.p_correct);
    skill.push_back(hc::participant_skill(spec, 7, i));
    ASSERT_GE(p.reaction_delay_s, 0.15);
    ASSERT_LE(p.reaction_delay_s, 0.5);
    ASSERT_GE(p.cruise_speed_m_s, 0.15);
    ASSERT_LE(p.cruise_speed_m_s, 0.36);
    ASSERT_GE(p.arm.force_max_n, 10.0);
    ASSERT_LE(p.arm.force_max_n, 20.0);
    ASSERT_LE(p.arm.compliant_stiffness_n_rad, 0.1 * p.arm.stiffness_n_rad + 1e-12);
    ASSERT_LE(p.preview_m, p.view_ahead_m);
    ASSERT_GE(p.perception_noise_rad, spec.noise_at_skill1_rad - 1e-12);
    ASSERT_LE(p.perception_noise_rad, spec.noise_at_skill0_rad + 1e-12);
    // Crossover regression: a phase margin of at least 0.7 rad against its own delay.
    ASSERT_LE(p.crossover_rad_s * (p.reaction_delay_s + p.neuromuscular_tc_s),
              0.5 * 3.14159265358979 - 0.7 + 1e-9);
    ASSERT_GE(p.crossover_rad_s, 1.0 - 1e-12);
  }
  EXPECT_NEAR(median(delay), 0.25, 0.006);
  EXPECT_NEAR(mean(cruise), 0.27, 0.003);
  EXPECT_NEAR(median(stiff), 30.0, 1.0);
  EXPECT_NEAR(mean(pc), 0.95, 0.003);
  EXPECT_NEAR(mean(skill), 0.5, 0.015);
}

// The generator's own stream: a fixed number for a fixed seed (a change of the algorithm
// changes every stored study, so it must show up here), and a sane normal.
TEST(Population, RngIsStableAndNormal) {
  // SplitMix64's first output for state 1, computed independently (Python, 64-bit masks).
  hc::Rng r(1);
  EXPECT_EQ(r.next_u64(), 0x910a2dec89025cc1ULL);
  EXPECT_NE(hc::derive_seed(1, 0), hc::derive_seed(1, 1));
  EXPECT_NE(hc::derive_seed(1, 0), hc::derive_seed(2, 0));
  hc::Rng n(99);
  double s = 0.0, s2 = 0.0;
  const int k = 100000;
  for (int i = 0; i < k; ++i) {
    const double x = n.normal();
    s += x;
    s2 += x * x;
  }
  EXPECT_NEAR(s / k, 0.0, 0.015);
  EXPECT_NEAR(s2 / k, 1.0, 0.015);
}
