// A seeded generator of simulated participants: each draw is one OperatorParams whose
// human parameters come from the distributions below (sources in README.md). Participant
// i of seed S is the same whatever the population size. Pure functions; thread-safe.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "services/haptic_console/core/sim_operator.hpp"

namespace cohelm::haptic_console {

/// Normal(mean, sd) truncated by clamping to [lo, hi].
struct NormalDist {
  double mean{0.0};
  double sd{0.0};
  double lo{0.0};
  double hi{0.0};
};
/// Log-normal with the given median and geometric standard deviation (>= 1), clamped.
struct LogNormalDist {
  double median{1.0};
  double gsd{1.0};
  double lo{0.0};
  double hi{0.0};
};
struct UniformDist {
  double lo{0.0};
  double hi{0.0};
};

struct PopulationSpec {
  /// Skill 0..1: scales perception noise, curvature anticipation and the CC dwell.
  UniformDist skill{0.0, 1.0};
  /// Reaction delay, s (McRuer effective delay 0.2-0.4 s; visual RT ~0.25 s).
  LogNormalDist reaction_delay_s{0.25, 1.25, 0.15, 0.5};
  /// Crossover gain before the participant's adaptation to its delay, rad/s.
  NormalDist crossover_rad_s{1.8, 0.3, 1.0, 2.6};
  /// Smallest phase margin a participant keeps: it lowers its crossover to
  /// (pi/2 - margin) / (reaction delay + neuromuscular lag) if needed ("crossover
  /// regression", McRuer & Jex 1967), rad.
  double phase_margin_min_rad{0.7};
  /// Aim point distance, m.
  UniformDist preview_m{0.35, 0.55};
  /// Bearing noise at skill 0 and at skill 1, rad (interpolated linearly).
  double noise_at_skill0_rad{0.035};
  double noise_at_skill1_rad{0.012};
  /// Curvature feed-forward at skill 0 and 1, 1.
  double curvature_ff_at_skill0{0.2};
  double curvature_ff_at_skill1{0.8};
  /// Neuromuscular lag, s (McRuer's T_N ~ 0.1 s).
  NormalDist neuromuscular_tc_s{0.1, 0.02, 0.06, 0.16};
  /// Active arm stiffness at the grip, N/rad (endpoint 100-800 N/m at 0.1 m).
  LogNormalDist arm_stiffness_n_rad{30.0, 1.4, 10.0, 80.0};
  /// Compliant stiffness as a share of the active one, 1.
  UniformDist compliance_frac{0.03, 0.1};
  /// Arm damping at the grip, N s/rad (endpoint 5-20 N s/m at 0.1 m).
  LogNormalDist arm_damping_n_s_rad{1.0, 1.3, 0.5, 2.0};
  /// Hand inertia about the pivot, kg m^2 (0.2-0.4 kg at 0.1 m).
  UniformDist hand_inertia_kg_m2{2.0e-3, 4.0e-3};
  /// Largest hand force on the grip, N.
  UniformDist hand_force_max_n{10.0, 20.0};
  /// Cruise speed, m/s.
  NormalDist cruise_speed_m_s{0.27, 0.04, 0.15, 0.36};
  /// Glance base duration, s.
  NormalDist glance_base_s{0.8, 0.2, 0.4, 1.5};
  /// Attention left for steering during a glance, 1.
  UniformDist glance_attention{0.15, 0.5};
  /// Extra perceptual delay during a glance, s.
  UniformDist glance_extra_delay_s{0.2, 0.5};
  /// Probability of judging a target right, 1 (the paper: 94 % / 96 % correct).
  NormalDist p_correct{0.95, 0.03, 0.8, 0.995};
};

/// Participant `index` of the population `seed`, starting from `base` for everything the
/// spec does not draw (view, speed slow-downs, thresholds, ...).
OperatorParams draw_participant(const PopulationSpec& spec, std::uint64_t seed, std::size_t index,
                                const OperatorParams& base = {});

/// Participants 0..n-1 of the population `seed`.
std::vector<OperatorParams> draw_population(const PopulationSpec& spec, std::uint64_t seed, std::size_t n,
                                            const OperatorParams& base = {});

/// The skill drawn for participant `index` (for reports; draw_participant applies it).
double participant_skill(const PopulationSpec& spec, std::uint64_t seed, std::size_t index);

}  // namespace cohelm::haptic_console
