// What the console needs to set up a trial's simulated participant, pure: the seeds of a
// TRIAL_START, the participant drawn from its population, and the operator's world of a
// mission path. No DDS (the node converts the messages), no clock; thread-compatible.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "common/geometry/path.hpp"
#include "services/haptic_console/core/sim_operator.hpp"

namespace cohelm::haptic_console {

/// The seeds of a TRIAL_START's detail "population_seed=S trial_seed=T" (other words are
/// ignored); nullopt when either is missing or not an unsigned integer.
struct TrialSeeds {
  std::uint64_t population_seed{0};
  std::uint64_t trial_seed{0};
};
std::optional<TrialSeeds> parse_trial_detail(std::string_view detail);

/// The seeds of a TRIAL_START (idl/mission.idl TrialEvent): its typed fields when seeds_set
/// (the trial runner since issue 16), else parse_trial_detail(detail), as events recorded
/// or published before those fields carried them; nullopt when neither has both seeds.
std::optional<TrialSeeds> trial_seeds(bool seeds_set, std::uint64_t population_seed, std::uint64_t trial_seed,
                                      std::string_view detail);

/// The simulated participant's noise seed for a trial seed: mix_seed(T,
/// kOperatorNoiseStream) (common/seeds/seeds.hpp), as the trial service's lockstep runner
/// derives it, so a live trial gives its participant the noise a lockstep run of the same
/// trial gives.
std::uint64_t operator_noise_seed(std::uint64_t trial_seed);

/// Participant `participant` (1-based) of the population `population_seed`, from `base`,
/// with the trial's noise seed: draw_participant({}, S, participant - 1, base).
OperatorParams trial_participant(const OperatorParams& base, std::uint64_t population_seed, int participant,
                                 std::uint64_t trial_seed);

/// The operator's world of a path (start pose and segments), its gaps and targets;
/// nullopt (and why) when the path is empty or malformed, a gap does not have s_start_m <
/// s_end_m, or a target has a bad radius or slit count.
std::optional<OperatorWorld> operator_world(const geometry::Pose2& start,
                                            const std::vector<geometry::SegmentSpec>& segments,
                                            const std::vector<Gap>& gaps, const std::vector<Target>& targets,
                                            std::string* why);

}  // namespace cohelm::haptic_console
