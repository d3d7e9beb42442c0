// Trials over DDS against the running services: the runner announces each trial on
// trial/event (TRIAL_START: participant, mode, seeds in typed fields), vehicle_io puts the vehicle at the
// start, the console takes the participant and the mode, and the runner measures from
// sim/truth, vision/path and control/status until the goal or the time limit.
#include <cstdio>
#include <filesystem>
#include <thread>

#include "common/dds/json.hpp"
#include "common/dds/text.hpp"

#include "common/dds/typed.hpp"
#include "services/trial/trial_io.hpp"
#include "services/trial/trial_node.hpp"

namespace cohelm::trial {
namespace fs = std::filesystem;

using dds::set_text;

int run_live(runtime::Context& ctx, const Config& cfg, const Options& o) {
  using namespace std::chrono;
  const dds::Participant& pp = ctx.participant();
  dds::Reader<cohelm_sim_SimTruth> truth_r(pp, cfg.topics.sim_truth, dds::Profile::Sensor, cfg.qos);
  dds::Reader<cohelm_perception_PathObservation> vis_r(pp, cfg.topics.vision_path, dds::Profile::Command,
                                                       cfg.qos, true, 64);
  dds::Reader<cohelm_control_ControlStatus> status_r(pp, cfg.topics.control_status, dds::Profile::Sensor,
                                                     cfg.qos, true, 64);
  dds::Reader<cohelm_mission_PathMap> map_r(pp, cfg.topics.mission_path, dds::Profile::Latched, cfg.qos);
  dds::Reader<cohelm_mission_TrialEvent> event_r(pp, cfg.topics.trial_event, dds::Profile::Latched, cfg.qos,
                                                 true, 64);
  dds::Writer<cohelm_mission_TrialEvent> event_w(pp, cfg.topics.trial_event, dds::Profile::Latched, cfg.qos);
  dds::WaitSet ws(pp);
  ws.attach(ctx.stop_condition(), 0);
  ws.attach(truth_r.data_condition(), 1);
  ctx.ready();

  // The scenario comes from mission/path (whoever publishes it); its name finds the file
  // for the map in the report.
  dds::Owned<cohelm_mission_PathMap> map;
  bool have_map = false, have_truth = false;
  const auto t_wait = steady_clock::now();
  // Woken by the latched map, the truth or the stop condition (no polling).
  ws.attach(map_r.data_condition(), 2);
  while (!ctx.stopping()) {
    have_map = have_map || map_r.take_latest(map);
    dds::Owned<cohelm_sim_SimTruth> t;
    have_truth = have_truth || truth_r.take_latest(t);
    if (have_map && have_truth) break;
    const double left_s = cfg.live_start_timeout_s - duration<double>(steady_clock::now() - t_wait).count();
    if (left_s <= 0.0) {
      ctx.log().error("no {} within {} s: are vehicle_io (sim) and the other services running on domain {}?",
                      have_map ? cfg.topics.sim_truth : cfg.topics.mission_path, cfg.live_start_timeout_s,
                      ctx.domain());
      return 1;
    }
    ws.wait(duration_cast<nanoseconds>(duration<double>(left_s)));
  }
  if (ctx.stopping()) return 0;
  const std::string scenario_name = map->name;
  std::optional<scenario::Scenario> sc;
  try {
    sc = scenario::load_scenario(scenario::find_scenario(o.scenario.empty() ? scenario_name : o.scenario));
  } catch (const std::exception& e) {
    ctx.log().warn("scenario '{}' not found locally ({}); the report will have no map", scenario_name,
                   e.what());
  }
  const auto seed = static_cast<std::uint64_t>(o.seed >= 0 ? o.seed : cfg.seed);
  const fs::path run = o.out.empty() ? fs::path("runs") / "live" : fs::path(o.out);
  fs::create_directories(run);

  std::vector<TrialOutcome> outcomes;
  uint32_t index = 0;
  for (const std::string& mode_s : o.modes) {
    if (ctx.stopping()) break;
    ++index;
    TrialOutcome out;
    out.trial = {
        o.participant, static_cast<int>(index), mode_s == "CC" ? TrialMode::kCc : TrialMode::kMc,
        mix_seed(mix_seed(seed, static_cast<std::uint64_t>(o.participant)), mode_s == "CC" ? 2u : 1u)};
    out.targets_total = static_cast<int>(map->targets._length);
    cohelm_mission_TrialEvent ev{};
    ev.stamp_ns = dds::now_ns();
    ev.kind = cohelm_mission_EVENT_TRIAL_START;
    ev.trial_index = index;
    ev.participant = o.participant;
    set_text(ev.mode, mode_s);
    ev.value = static_cast<int32_t>(index);
    ev.seeds_set = true;
    ev.population_seed = seed;
    ev.trial_seed = out.trial.seed;
    // The same seeds as text for consoles from before the typed fields (they parse it).
    set_text(ev.detail,
             "population_seed=" + std::to_string(seed) + " trial_seed=" + std::to_string(out.trial.seed));
    event_w.write(ev);
    ctx.log().info("trial {} ({}): started, participant {}", index, mode_s, o.participant);

    // Settle: the vehicle is reset to the start and at rest; drop what came before.
    const auto t_settle =
        steady_clock::now() + duration_cast<steady_clock::duration>(duration<double>(cfg.live_settle_s));
    while (!ctx.stopping() && steady_clock::now() < t_settle) {
      ws.wait(milliseconds(20));
      truth_r.take_each([](const cohelm_sim_SimTruth&, const dds_sample_info_t&) {});
      vis_r.take_each([](const cohelm_perception_PathObservation&, const dds_sample_info_t&) {});
      status_r.take_each([](const cohelm_control_ControlStatus&, const dds_sample_info_t&) {});
      event_r.take_each([](const cohelm_mission_TrialEvent&, const dds_sample_info_t&) {});
    }
    MetricsAccumulator metrics(cfg.lockstep.metrics);
    const double t0 = runtime::mono_s();
    metrics.start(0.0);
    bool goal = false;
    double t = 0.0;
    cohelm_sim_SimTruth last_truth{};
    bool last_vis_valid = false;
    double vis_e2 = 0.0, vis_e3 = 0.0;
    cohelm_control_ControlStatus last_status{};
    const double series_period = 1.0 / cfg.lockstep.series_rate_hz;
    double next_series = 0.0;
    while (!ctx.stopping() && !goal && t < cfg.live_time_limit_s) {
      ws.wait(milliseconds(20));
      t = runtime::mono_s() - t0;
      truth_r.take_each([&](const cohelm_sim_SimTruth& s, const dds_sample_info_t&) {
        if (!dds::all_finite(s)) return;
        last_truth = s;
        if (s.has_reference) {
          metrics.add_truth(t, s.e2_m, s.e3_rad, s.in_gap);
        } else {
          metrics.add_no_reference(t);
        }
        goal = goal || s.goal_reached;
      });
      vis_r.take_each([&](const cohelm_perception_PathObservation& s, const dds_sample_info_t&) {
        if (!dds::all_finite(s)) return;
        last_vis_valid = s.valid;
        vis_e2 = s.e2_m;
        vis_e3 = s.e3_rad;
        metrics.add_vision(t, s.valid, s.e2_m, s.e3_rad);
      });
      status_r.take_each([&](const cohelm_control_ControlStatus& s, const dds_sample_info_t&) {
        if (!dds::all_finite(s)) return;
        last_status = s;
        metrics.add_status(t, s.assist_active);
      });
      event_r.take_each([&](const cohelm_mission_TrialEvent& e, const dds_sample_info_t&) {
        // Only this trial's judgements: one the console made for its default participant before
        // the TRIAL_START (or for an earlier trial) carries another trial_index.
        if (e.kind != cohelm_mission_EVENT_TARGET_SEEN || e.trial_index != index) return;
        ++out.targets_recognised;
        if (std::string(e.detail).find("correct=1") != std::string::npos) ++out.targets_correct;
      });
      if (t >= next_series) {
        next_series += series_period;
        out.series.push_back({t, last_truth.x_m, last_truth.y_m, last_truth.theta_rad, last_truth.s_m,
                              last_truth.e2_m, last_truth.e3_rad, last_truth.in_gap, last_vis_valid, vis_e2,
                              vis_e3, last_status.assist_active, last_status.speed_m_s, 0.0, 0.0,
                              last_status.omega_rad_s});
      }
    }
    metrics.finish(t, goal);
    out.metrics = metrics.result();
    cohelm_mission_TrialEvent end{};
    end.stamp_ns = dds::now_ns();
    end.kind = goal ? cohelm_mission_EVENT_TRIAL_FINISH : cohelm_mission_EVENT_TRIAL_ABORT;
    end.trial_index = index;
    end.participant = o.participant;
    set_text(end.mode, mode_s);
    end.seeds_set = true;
    end.population_seed = seed;
    end.trial_seed = out.trial.seed;
    set_text(end.detail, goal ? "goal reached" : (ctx.stopping() ? "stopped" : "time limit"));
    event_w.write(end);
    const auto& m = out.metrics;
    ctx.log().info("trial {} ({}): {} in {:.1f} s, rmse e2 {:.4f} m, e3 {:.4f} rad, assist {:.0f} %", index,
                   mode_s, goal ? "goal" : "not completed", m.time_s, m.rmse_e2_m, m.rmse_e3_rad,
                   100.0 * m.assist_active_fraction);
    outcomes.push_back(std::move(out));
  }
  write_trials(run, outcomes);
  if (sc) write_json(run / "scenario.json", scenario_json(*sc));
  nlohmann::ordered_json meta;
  meta["kind"] = "live";
  meta["scenario"] = scenario_name;
  meta["participant"] = o.participant;
  meta["seed"] = seed;
  meta["domain"] = ctx.domain();
  write_json(run / "meta.json", meta);
  // Let reliable readers get the last event before the writer goes.
  std::this_thread::sleep_for(milliseconds(300));
  return 0;
}

}  // namespace cohelm::trial
