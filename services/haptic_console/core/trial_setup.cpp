#include "services/haptic_console/core/trial_setup.hpp"

#include <algorithm>
#include <charconv>
#include <stdexcept>
#include <system_error>

#include "common/seeds/seeds.hpp"
#include "services/haptic_console/core/population.hpp"

namespace cohelm::haptic_console {

std::optional<TrialSeeds> parse_trial_detail(std::string_view detail) {
  std::optional<std::uint64_t> pop, trial;
  std::size_t i = 0;
  while (i < detail.size()) {
    while (i < detail.size() && detail[i] == ' ') ++i;
    std::size_t j = i;
    while (j < detail.size() && detail[j] != ' ') ++j;
    const std::string_view word = detail.substr(i, j - i);
    const std::size_t eq = word.find('=');
    if (eq != std::string_view::npos) {
      const std::string_view key = word.substr(0, eq);
      const std::string_view val = word.substr(eq + 1);
      std::uint64_t v = 0;
      const auto [end, ec] = std::from_chars(val.data(), val.data() + val.size(), v);
      const bool ok = ec == std::errc() && end == val.data() + val.size() && !val.empty();
      if (key == "population_seed") pop = ok ? std::optional<std::uint64_t>(v) : std::nullopt;
      if (key == "trial_seed") trial = ok ? std::optional<std::uint64_t>(v) : std::nullopt;
    }
    i = j;
  }
  if (!pop || !trial) return std::nullopt;
  return TrialSeeds{*pop, *trial};
}

std::optional<TrialSeeds> trial_seeds(bool seeds_set, std::uint64_t population_seed, std::uint64_t trial_seed,
                                      std::string_view detail) {
  if (seeds_set) return TrialSeeds{population_seed, trial_seed};
  return parse_trial_detail(detail);
}

std::uint64_t operator_noise_seed(std::uint64_t trial_seed) {
  return seeds::mix_seed(trial_seed, seeds::kOperatorNoiseStream);
}

OperatorParams trial_participant(const OperatorParams& base, std::uint64_t population_seed, int participant,
                                 std::uint64_t trial_seed) {
  OperatorParams p =
      draw_participant({}, population_seed, static_cast<std::size_t>(std::max(1, participant) - 1), base);
  p.noise_seed = operator_noise_seed(trial_seed);
  return p;
}

std::optional<OperatorWorld> operator_world(const geometry::Pose2& start,
                                            const std::vector<geometry::SegmentSpec>& segments,
                                            const std::vector<Gap>& gaps, const std::vector<Target>& targets,
                                            std::string* why) {
  auto fail = [&](const std::string& s) -> std::optional<OperatorWorld> {
    if (why != nullptr) *why = s;
    return std::nullopt;
  };
  if (segments.empty()) return fail("the path has no segments");
  OperatorWorld w;
  try {
    w.path = geometry::Path(start, segments);
  } catch (const std::invalid_argument& e) {
    return fail(e.what());
  }
  for (std::size_t i = 0; i < gaps.size(); ++i) {
    if (!(gaps[i].s_start_m < gaps[i].s_end_m))
      return fail("gap " + std::to_string(i) + " does not have s_start_m < s_end_m");
  }
  w.gaps = gaps;
  for (std::size_t i = 0; i < targets.size(); ++i) {
    if (!(targets[i].radius_m > 0.0) || targets[i].slits < 0)
      return fail("target " + std::to_string(i) + " has a bad radius or slit count");
  }
  w.targets = targets;
  return w;
}

}  // namespace cohelm::haptic_console
