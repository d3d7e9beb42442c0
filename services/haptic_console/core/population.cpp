#include "services/haptic_console/core/population.hpp"

#include <algorithm>
#include <cmath>

#include "services/haptic_console/core/rng.hpp"

namespace cohelm::haptic_console {
namespace {

double draw(Rng& r, const NormalDist& d) { return std::clamp(r.normal(d.mean, d.sd), d.lo, d.hi); }
double draw(Rng& r, const LogNormalDist& d) {
  return std::clamp(d.median * std::exp(std::log(d.gsd) * r.normal()), d.lo, d.hi);
}
double draw(Rng& r, const UniformDist& d) { return r.uniform(d.lo, d.hi); }

double lerp(double a, double b, double t) { return a + (b - a) * t; }

}  // namespace

double participant_skill(const PopulationSpec& spec, std::uint64_t seed, std::size_t index) {
  Rng r(derive_seed(seed, index));
  return draw(r, spec.skill);
}

OperatorParams draw_participant(const PopulationSpec& spec, std::uint64_t seed, std::size_t index,
                                const OperatorParams& base) {
  // The draw order is part of the reproducibility contract: append new draws at the end.
  Rng r(derive_seed(seed, index));
  OperatorParams p = base;
  const double skill = draw(r, spec.skill);
  p.reaction_delay_s = draw(r, spec.reaction_delay_s);
  p.neuromuscular_tc_s = draw(r, spec.neuromuscular_tc_s);
  const double crossover = draw(r, spec.crossover_rad_s);
  const double adapted = (0.5 * 3.14159265358979323846 - spec.phase_margin_min_rad) /
                         (p.reaction_delay_s + p.neuromuscular_tc_s);
  p.crossover_rad_s = std::clamp(std::min(crossover, adapted), 0.1, 5.0);
  p.preview_m = std::min(draw(r, spec.preview_m), p.view_ahead_m);
  p.min_aim_m = std::min(p.min_aim_m, p.preview_m);
  p.perception_noise_rad = lerp(spec.noise_at_skill0_rad, spec.noise_at_skill1_rad, skill);
  p.curvature_ff = lerp(spec.curvature_ff_at_skill0, spec.curvature_ff_at_skill1, skill);
  p.arm.stiffness_n_rad = draw(r, spec.arm_stiffness_n_rad);
  p.arm.compliant_stiffness_n_rad = p.arm.stiffness_n_rad * draw(r, spec.compliance_frac);
  p.arm.damping_n_s_rad = draw(r, spec.arm_damping_n_s_rad);
  p.arm.inertia_kg_m2 = draw(r, spec.hand_inertia_kg_m2);
  p.arm.force_max_n = draw(r, spec.hand_force_max_n);
  p.cruise_speed_m_s = draw(r, spec.cruise_speed_m_s);
  p.glance_base_s = draw(r, spec.glance_base_s);
  p.glance_attention = draw(r, spec.glance_attention);
  p.glance_extra_delay_s = draw(r, spec.glance_extra_delay_s);
  p.p_correct = draw(r, spec.p_correct);
  // Skilled participants trust the guidance longer before overriding it.
  p.disagree_dwell_s = base.disagree_dwell_s * (0.5 + skill);
  p.noise_seed = r.next_u64();
  return p;
}

std::vector<OperatorParams> draw_population(const PopulationSpec& spec, std::uint64_t seed, std::size_t n,
                                            const OperatorParams& base) {
  std::vector<OperatorParams> out;
  out.reserve(n);
  for (std::size_t i = 0; i < n; ++i) out.push_back(draw_participant(spec, seed, i, base));
  return out;
}

}  // namespace cohelm::haptic_console
