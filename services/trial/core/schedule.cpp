#include "services/trial/core/schedule.hpp"

namespace cohelm::trial {

const char* to_string(TrialMode m) { return m == TrialMode::kMc ? "MC" : "CC"; }

std::vector<ScheduledTrial> crossover_schedule(int n_participants, std::uint64_t master_seed) {
  std::vector<ScheduledTrial> out;
  for (int p = 1; p <= n_participants; ++p) {
    const bool mc_first = (p % 2) == 1;
    for (int order = 1; order <= 2; ++order) {
      const TrialMode m = (order == 1) == mc_first ? TrialMode::kMc : TrialMode::kCc;
      const auto pu = static_cast<std::uint64_t>(p);
      out.push_back({p, order, m, mix_seed(mix_seed(master_seed, pu), m == TrialMode::kMc ? 1u : 2u)});
    }
  }
  return out;
}

}  // namespace cohelm::trial
