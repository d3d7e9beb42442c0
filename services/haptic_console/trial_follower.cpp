#include "services/haptic_console/trial_follower.hpp"

#include <cstdio>
#include <memory>
#include <stdexcept>

#include "common/dds/text.hpp"
#include "common/dds/typed.hpp"
#include "services/haptic_console/core/population.hpp"

namespace cohelm::haptic_console {

using dds::set_text;
using dds::text_of;

TrialFollower::TrialFollower(const Config& cfg, SimDevice* sim, spdlog::logger& log)
    : cfg_(cfg), sim_(sim), log_(log) {
  trial_.participant = cfg.participant;
  trial_.population_seed = static_cast<std::uint64_t>(cfg.population_seed);
  trial_.trial_seed = static_cast<std::uint64_t>(cfg.trial_seed);
}

bool TrialFollower::on_map(const cohelm_mission_PathMap& m, std::string* why) {
  std::optional<OperatorWorld> w = operator_world(m, why);
  if (!w) return false;
  log_.info("{} '{}': {:.2f} m of path, {} gaps, {} targets{}", cfg_.topics.mission_path, text_of(m.name),
            w->path.length(), w->gaps.size(), w->targets.size(), w->reverse ? ", driven in reverse" : "");
  world_ = std::move(w);
  build_participant();
  return true;
}

ModeRequest TrialFollower::on_trial_start(const cohelm_mission_TrialEvent& m,
                                          std::vector<std::string>* problems) {
  TrialInfo t = trial_;
  t.trial_index = m.trial_index;
  ModeRequest request = ModeRequest::kNone;
  const std::string mode = text_of(m.mode);
  if (mode == "MC" || mode == "CC") {
    t.mode = mode;
    request = mode == "CC" ? ModeRequest::kCc : ModeRequest::kMc;
  } else {
    problems->push_back("TRIAL_START mode '" + mode + "' is not MC or CC: mode request unchanged");
  }
  if (m.participant >= 1) {
    t.participant = m.participant;
  } else {
    problems->push_back("TRIAL_START participant < 1: keeping participant " + std::to_string(t.participant));
  }
  const std::string detail = text_of(m.detail);
  if (const auto seeds = trial_seeds(m.seeds_set, m.population_seed, m.trial_seed, detail)) {
    t.population_seed = seeds->population_seed;
    t.trial_seed = seeds->trial_seed;
  } else {
    problems->push_back("TRIAL_START has no seeds (seeds_set false, detail '" + detail +
                        "' lacks population_seed=S trial_seed=T): keeping the seeds");
  }
  trial_ = t;
  log_.info("trial {} ({}) started: participant {}, population seed {}, trial seed {}", t.trial_index,
            t.mode.empty() ? "mode unchanged" : t.mode, t.participant, t.population_seed, t.trial_seed);
  build_participant();
  return request;
}

void TrialFollower::build_participant() {
  if (sim_ == nullptr || !sim_->params().operator_enabled || !world_) return;
  const OperatorParams op =
      trial_participant(cfg_.op, trial_.population_seed, trial_.participant, trial_.trial_seed);
  const ConsoleParams cp = console_params(cfg_);
  std::unique_ptr<SimParticipant> p;
  try {
    p.reset(new SimParticipant{SimOperator(op, *world_, YawMap(cp.yaw), SpeedMap(cp.speed)), ++generation_});
  } catch (const std::invalid_argument& e) {
    log_.error("simulated participant rejected: {}", e.what());
    return;
  }
  generations_.emplace_back(generation_, trial_);
  while (generations_.size() > 8) generations_.pop_front();
  sim_->offer(std::move(p));
  log_.info(
      "participant {} of population {} (trial seed {}, noise seed {}): reaction delay {:.3f} s, crossover "
      "{:.3f} rad/s, preview {:.3f} m, arm stiffness {:.2f} N/rad, cruise {:.3f} m/s, p_correct {:.3f}",
      trial_.participant, trial_.population_seed, trial_.trial_seed, op.noise_seed, op.reaction_delay_s,
      op.crossover_rad_s, op.preview_m, op.arm.stiffness_n_rad, op.cruise_speed_m_s, op.p_correct);
}

std::vector<cohelm_mission_TrialEvent> TrialFollower::take_recognitions() {
  std::vector<cohelm_mission_TrialEvent> out;
  if (sim_ == nullptr) return out;
  RecognitionEvent e;
  while (sim_->pop_recognition(e)) {
    TrialInfo t = trial_;
    for (const auto& [gen, info] : generations_)
      if (gen == e.generation) t = info;
    cohelm_mission_TrialEvent ev{};
    ev.stamp_ns = dds::now_ns();
    ev.kind = cohelm_mission_EVENT_TARGET_SEEN;
    ev.trial_index = t.trial_index;
    ev.participant = t.participant;
    set_text(ev.mode, t.mode);
    ev.seeds_set = true;  // the judging participant's seeds
    ev.population_seed = t.population_seed;
    ev.trial_seed = t.trial_seed;
    ev.value = static_cast<std::int32_t>(e.target);
    char detail[64];
    std::snprintf(detail, sizeof detail, "judged=%d correct=%d", e.judged_slits, e.correct ? 1 : 0);
    set_text(ev.detail, detail);
    out.push_back(ev);
    log_.info("target {} seen: {} slits judged ({} true, {}{})", e.target, e.judged_slits, e.true_slits,
              e.correct ? "right" : "wrong", e.complete ? "" : ", glance cut short");
  }
  if (sim_->recognitions_dropped() != recognitions_dropped_) {
    recognitions_dropped_ = sim_->recognitions_dropped();
    log_.warn("{} judged targets lost (event ring full)", recognitions_dropped_);
  }
  return out;
}

}  // namespace cohelm::haptic_console
