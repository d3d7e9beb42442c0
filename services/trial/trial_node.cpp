#include "services/trial/trial_node.hpp"

#include <atomic>
#include <filesystem>
#include <mutex>
#include <thread>

#include "common/dds/typed.hpp"
#include "services/control/control_config.hpp"
#include "services/haptic_console/core/population.hpp"
#include "services/haptic_console/haptic_console_config.hpp"
#include "services/trial/trial_io.hpp"
#include "services/vehicle_io/vehicle_io_config.hpp"

#ifndef COHELM_VERSION
#define COHELM_VERSION "unknown"
#endif

namespace cohelm::trial {
namespace fs = std::filesystem;

void describe(config::Binder& b, Config& c) {
  b.integer("experiment.participants", c.participants, 1, 1000, "1",
            "simulated participants (each does MC and CC)");
  b.integer("experiment.seed", c.seed, 0, INT64_MAX, "1", "master seed of the population and of every trial");
  b.text("experiment.scenario", c.scenario, "scenario name (deploy/scenarios/<name>.yaml) or file");
  b.integer("experiment.threads", c.threads, 1, 64, "1", "trials computed in parallel");
  b.flag("experiment.vision_in_loop", c.lockstep.vision_in_loop,
         "render every frame and run vision on it (false: control sees the true errors)");
  b.num("experiment.time_limit_s", c.lockstep.time_limit_s, 1.0, 3600.0, "s",
        "a trial not at the goal by then ends");
  b.num("experiment.series_rate_hz", c.lockstep.series_rate_hz, 1.0, 100.0, "Hz",
        "time-series rows per second");
  b.flag("experiment.jpeg", c.lockstep.camera.jpeg,
         "encode and decode every frame as JPEG in the lockstep loop, as the live system does (slower)");
  // --- issue 15: the simulated population, for studies across conditions ---
  haptic_console::PopulationSpec& ps = c.population;
  b.num("experiment.population.skill_lo", ps.skill.lo, 0.0, 1.0, "1",
        "participants' skill is drawn uniformly from [skill_lo, skill_hi] (perception noise, anticipation)");
  b.num("experiment.population.skill_hi", ps.skill.hi, 0.0, 1.0, "1", "upper end of the skill draw");
  b.num("experiment.population.reaction_delay_median_s", ps.reaction_delay_s.median, 0.05, 1.0, "s",
        "median of the log-normal reaction-delay draw");
  b.num("experiment.population.reaction_delay_lo_s", ps.reaction_delay_s.lo, 0.0, 1.5, "s",
        "shortest reaction delay drawn");
  b.num("experiment.population.reaction_delay_hi_s", ps.reaction_delay_s.hi, 0.05, 1.5, "s",
        "longest reaction delay drawn");
  b.text("services.control_config", c.control_config,
         "control config the study uses (empty: deploy/config/control.yaml, what the live service reads)");
  b.text("services.vehicle_io_config", c.vehicle_io_config,
         "vehicle_io config the study uses (empty: deploy/config/vehicle_io.yaml)");
  b.text("services.haptic_console_config", c.haptic_console_config,
         "haptic_console config the study uses: stick, haptics, maps, operator base (empty: "
         "deploy/config/haptic_console.yaml)");
  b.num("metrics.min_episode_s", c.lockstep.metrics.min_episode_s, 0.0, 10.0, "s",
        "shortest path-lost episode counted (vision invalid outside a gap)");
  b.num("live.time_limit_s", c.live_time_limit_s, 1.0, 3600.0, "s",
        "a live trial not at the goal by then is aborted");
  b.num("live.settle_s", c.live_settle_s, 0.0, 10.0, "s",
        "wait after TRIAL_START before measuring (vehicle reset)");
  b.num("live.start_timeout_s", c.live_start_timeout_s, 1.0, 600.0, "s",
        "how long to wait for sim/truth and mission/path before giving up");
  dds::describe(b, c.qos);
  dds::topics::describe(b, c.topics);
}

namespace {

std::string stamp_now() {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y%m%d-%H%M%S", &tm);
  return buf;
}

nlohmann::ordered_json meta_json(const Config& cfg, const Options& o, const std::string& kind,
                                 std::uint64_t seed, const std::string& scenario_file) {
  nlohmann::ordered_json m;
  m["kind"] = kind;
  m["version"] = COHELM_VERSION;
  m["created_utc"] = stamp_now();
  m["seed"] = seed;
  m["scenario_file"] = scenario_file;
  m["vision_in_loop"] = cfg.lockstep.vision_in_loop;
  const auto& cam = cfg.lockstep.camera;
  m["camera"] = {{"width_px", cam.model.width_px}, {"height_px", cam.model.height_px},
                 {"fx_px", cam.model.fx_px},       {"distance_m", cam.distance_m},
                 {"rate_hz", cam.rate_hz},         {"jpeg", cam.jpeg}};
  m["control_rate_hz"] = cfg.lockstep.control_rate_hz;
  nlohmann::ordered_json ann = nlohmann::ordered_json::object();
  for (const auto& kv : o.meta) {
    const auto eq = kv.find('=');
    if (eq != std::string::npos) ann[kv.substr(0, eq)] = kv.substr(eq + 1);
  }
  m["annotations"] = ann;
  return m;
}

fs::path run_dir(const Options& o) {
  fs::path p = o.out.empty() ? fs::path("runs") / stamp_now() : fs::path(o.out);
  fs::create_directories(p);
  return p;
}

std::string service_config(const std::string& given, const std::string& service) {
  if (!given.empty()) return given;
  const std::string p = runtime::default_config_path(service);
  if (p.empty())
    throw config::ConfigError("services." + service + "_config: deploy/config/" + service +
                              ".yaml not found");
  return p;
}

}  // namespace

LockstepConfig lockstep_config(const Config& cfg) {
  LockstepConfig lc = cfg.lockstep;
  // control: the same keys and checks the control service applies.
  const auto cc =
      config::load<control::Config>(service_config(cfg.control_config, "control"), {}, &control::describe);
  lc.control = control::core_params(cc);
  lc.control_rate_hz = cc.rate_hz;
  // vehicle_io (sim): the hull, thrusters, onboard controller, current, gate and camera.
  const auto vc = config::load<vehicle_io::Config>(service_config(cfg.vehicle_io_config, "vehicle_io"), {},
                                                   &vehicle_io::describe);
  const vehicle_io::SimBackendParams sp = vehicle_io::sim_params(vc);
  lc.vehicle = sp.vehicle;
  lc.gate = vc.gate;
  lc.render = sp.render;
  lc.camera.model = sp.camera;
  lc.camera.distance_m = sp.start_depth_m - sp.mount_height_m;
  lc.camera.rate_hz = vc.rates.camera_hz;
  lc.camera.jpeg_quality = sp.jpeg_quality;
  lc.camera.noise_seed = sp.noise_seed;
  // haptic_console (sim device): the stick, the haptic controller and the maps.
  const auto hc_cfg = config::load<haptic_console::Config>(
      service_config(cfg.haptic_console_config, "haptic_console"), {}, &haptic_console::describe);
  haptic_console::validate(hc_cfg);
  lc.console = haptic_console::console_params(hc_cfg);
  lc.operator_base = hc_cfg.op;
  // Both files bind the same stick_map.* keys; their values must agree too, or the
  // operator would aim the stick at a different yaw rate than the vehicle then turns with.
  if (hc_cfg.stick_map != cc.stick_map)
    throw config::ConfigError(
        "stick_map.*: haptic_console's and control's files describe different stick maps; they must be "
        "the same h");
  return lc;
}

int run_experiment(runtime::Context& ctx, const Config& cfg_in, const Options& o) {
  Config cfg = cfg_in;
  if (o.participants > 0) cfg.participants = o.participants;
  if (o.seed >= 0) cfg.seed = o.seed;
  if (!o.scenario.empty()) cfg.scenario = o.scenario;
  cfg.lockstep = lockstep_config(cfg);
  const std::string file = scenario::find_scenario(cfg.scenario);
  const scenario::Scenario sc = scenario::load_scenario(file);
  const auto seed = static_cast<std::uint64_t>(cfg.seed);
  const auto schedule = crossover_schedule(cfg.participants, seed);
  const haptic_console::PopulationSpec& ps = cfg.population;
  if (!(ps.skill.lo <= ps.skill.hi) || !(ps.reaction_delay_s.lo <= ps.reaction_delay_s.median &&
                                         ps.reaction_delay_s.median <= ps.reaction_delay_s.hi)) {
    ctx.log().error(
        "experiment.population: needs skill_lo <= skill_hi and reaction_delay_lo_s <= "
        "reaction_delay_median_s <= "
        "reaction_delay_hi_s");
    return 2;
  }
  const auto population = haptic_console::draw_population(
      cfg.population, seed, static_cast<std::size_t>(cfg.participants), cfg.lockstep.operator_base);
  std::unique_ptr<vehicle_io::SurfaceRenderer> renderer;
  if (cfg.lockstep.vision_in_loop)
    renderer =
        std::make_unique<vehicle_io::SurfaceRenderer>(sc, cfg.lockstep.camera.model, cfg.lockstep.render);
  const fs::path run = run_dir(o);
  ctx.log().info("experiment: {} participants x MC/CC on {} ({} trials, {} threads, vision {}) -> {}",
                 cfg.participants, sc.name, schedule.size(), cfg.threads,
                 cfg.lockstep.vision_in_loop ? "in the loop" : "ideal", run.string());
  ctx.ready();

  std::vector<TrialOutcome> outcomes(schedule.size());
  std::atomic<std::size_t> next{0};
  std::atomic<bool> failed{false};
  std::mutex log_m;
  std::string error;
  const auto t0 = std::chrono::steady_clock::now();
  auto worker = [&] {
    for (;;) {
      const std::size_t i = next.fetch_add(1);
      if (i >= schedule.size() || ctx.stopping() || failed.load()) return;
      try {
        const ScheduledTrial& t = schedule[i];
        outcomes[i] = run_lockstep_trial(
            cfg.lockstep, sc, t, population[static_cast<std::size_t>(t.participant - 1)], renderer.get());
        std::lock_guard<std::mutex> lk(log_m);
        const auto& m = outcomes[i].metrics;
        ctx.log().info(
            "p{:02d} {} ({}): {} in {:.1f} s, rmse e2 {:.4f} m, e3 {:.4f} rad, assist {:.0f} %, lost {} "
            "[{:.1f} s wall]",
            t.participant, to_string(t.mode), t.order, m.completed ? "goal" : "time limit", m.time_s,
            m.rmse_e2_m, m.rmse_e3_rad, 100.0 * m.assist_active_fraction, m.path_lost_episodes,
            outcomes[i].wall_s);
      } catch (const std::exception& e) {
        std::lock_guard<std::mutex> lk(log_m);
        error = e.what();
        failed.store(true);
      }
    }
  };
  std::vector<std::thread> pool;
  for (int k = 0; k < std::max(1, cfg.threads); ++k) pool.emplace_back(worker);
  for (auto& th : pool) th.join();
  if (failed.load()) {
    ctx.log().error("experiment failed: {}", error);
    return 1;
  }
  if (ctx.stopping()) {
    ctx.log().warn("experiment interrupted; nothing written");
    return 0;
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  write_trials(run, outcomes);
  write_json(run / "scenario.json", scenario_json(sc));
  auto meta = meta_json(cfg, o, "experiment (lockstep)", seed, file);
  meta["participants"] = cfg.participants;
  meta["wall_s"] = wall;
  write_json(run / "meta.json", meta);
  ctx.log().info("experiment done: {} trials in {:.1f} s -> {}", outcomes.size(), wall, run.string());
  return 0;
}

}  // namespace cohelm::trial
