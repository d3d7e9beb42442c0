// The paper's design (section III-C): every participant does the scenario once in MC and
// once in CC, in a crossover with counterbalanced order. Pure.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "common/seeds/seeds.hpp"

namespace cohelm::trial {

enum class TrialMode { kMc, kCc };
const char* to_string(TrialMode m);

struct ScheduledTrial {
  int participant{0};  ///< 1-based
  int order{1};        ///< 1 or 2: position in the participant's pair
  TrialMode mode{TrialMode::kMc};
  std::uint64_t seed{0};  ///< the trial's own seed (sensor noise, current, ...)
};

/// Participants 1..n; odd participants do MC first, even ones CC first, so each order is
/// used by half of them (n even). The seed of each trial derives from master_seed, the
/// participant and the mode, so a trial is reproducible on its own.
std::vector<ScheduledTrial> crossover_schedule(int n_participants, std::uint64_t master_seed);

/// A 64-bit mix (splitmix64) used to derive seeds (common/seeds/seeds.hpp).
using seeds::mix_seed;

}  // namespace cohelm::trial
