#include "services/trial/trial_io.hpp"

#include <cstdio>
#include <fstream>
#include <set>
#include <stdexcept>

namespace cohelm::trial {
namespace fs = std::filesystem;

namespace {
std::string num(double v) {
  char b[40];
  std::snprintf(b, sizeof b, "%.9g", v);
  return b;
}
std::string opt(const std::optional<double>& v) { return v ? num(*v) : ""; }
}  // namespace

std::string series_name(const ScheduledTrial& t) {
  // snprintf rather than string concatenation: GCC 12 -O3 reports a false -Wrestrict there.
  char b[48];
  std::snprintf(b, sizeof b, "p%d_%s.csv", t.participant, to_string(t.mode));
  return b;
}

void write_series(const fs::path& file, const std::vector<SeriesRow>& rows) {
  fs::create_directories(file.parent_path());
  std::ofstream f(file);
  if (!f) throw std::runtime_error("cannot write " + file.string());
  f << "t_s,x_m,y_m,theta_rad,s_m,e2_m,e3_rad,in_gap,vis_valid,vis_e2_m,vis_e3_rad,assist_active,speed_m_s,"
       "phi_y_rad,phi_d_rad,omega_rad_s\n";
  for (const SeriesRow& r : rows) {
    f << num(r.t_s) << ',' << num(r.x_m) << ',' << num(r.y_m) << ',' << num(r.theta_rad) << ',' << num(r.s_m)
      << ',' << num(r.e2_m) << ',' << num(r.e3_rad) << ',' << (r.in_gap ? 1 : 0) << ','
      << (r.vis_valid ? 1 : 0) << ',' << num(r.vis_e2_m) << ',' << num(r.vis_e3_rad) << ','
      << (r.assist_active ? 1 : 0) << ',' << num(r.speed_m_s) << ',' << num(r.phi_y_rad) << ','
      << num(r.phi_d_rad) << ',' << num(r.omega_rad_s) << '\n';
  }
}

nlohmann::ordered_json scenario_json(const scenario::Scenario& sc) {
  nlohmann::ordered_json j;
  j["name"] = sc.name;
  j["pool_x_m"] = sc.pool_x_m;
  j["pool_y_m"] = sc.pool_y_m;
  j["tape_width_m"] = sc.tape_width_m;
  const double step = 0.01;
  auto poly = [&](double s0, double s1) {
    nlohmann::ordered_json p = nlohmann::ordered_json::array();
    for (double s = s0; s < s1; s += step) {
      const auto q = sc.path.pose_at(s);
      p.push_back({q.x, q.y});
    }
    const auto q = sc.path.pose_at(s1);
    p.push_back({q.x, q.y});
    return p;
  };
  j["path"] = poly(0.0, sc.path.length());
  j["path_length_m"] = sc.path.length();
  nlohmann::ordered_json gaps = nlohmann::ordered_json::array();
  for (const auto& g : sc.gaps)
    gaps.push_back({{"label", g.label},
                    {"s_start_m", g.s_start_m},
                    {"s_end_m", g.s_end_m},
                    {"polyline", poly(g.s_start_m, g.s_end_m)}});
  j["gaps"] = gaps;
  nlohmann::ordered_json tags = nlohmann::ordered_json::array();
  for (const auto& t : sc.tags)
    tags.push_back({{"id", t.id},
                    {"x_m", t.center.x},
                    {"y_m", t.center.y},
                    {"size_m", t.size_m},
                    {"curvature_after_1_m", t.curvature_after_1_m},
                    {"curvature_before_1_m", t.curvature_before_1_m}});
  j["tags"] = tags;
  nlohmann::ordered_json targets = nlohmann::ordered_json::array();
  for (const auto& t : sc.targets)
    targets.push_back({{"id", t.id},
                       {"x_m", t.center.x},
                       {"y_m", t.center.y},
                       {"radius_m", t.radius_m},
                       {"slits", t.slits}});
  j["targets"] = targets;
  j["start"] = {sc.vehicle_start.x, sc.vehicle_start.y, sc.vehicle_start.theta};
  const auto g = sc.path.pose_at(sc.goal_s_m);
  j["goal"] = {g.x, g.y};
  j["goal_s_m"] = sc.goal_s_m;
  j["direction"] = sc.reverse ? "reverse" : "forward";
  return j;
}

void write_json(const fs::path& file, const nlohmann::ordered_json& j) {
  fs::create_directories(file.parent_path());
  const fs::path tmp = file.string() + ".tmp";
  {
    std::ofstream f(tmp);
    if (!f) throw std::runtime_error("cannot write " + file.string());
    f << j.dump(2) << '\n';
  }
  fs::rename(tmp, file);
}

void write_trials(const fs::path& run, const std::vector<TrialOutcome>& outcomes,
                  const std::vector<ExtraColumns>& extras) {
  fs::create_directories(run);
  std::set<std::string> extra_cols;
  for (const auto& e : extras)
    for (const auto& [k, v] : e) extra_cols.insert(k);
  std::ofstream f(run / "trials.csv");
  if (!f) throw std::runtime_error("cannot write " + (run / "trials.csv").string());
  f << "participant,order,mode,seed,completed,time_s,rmse_e2_m,rmse_e3_rad,rmse_e2_vision_m,rmse_e3_vision_"
       "rad,"
       "max_abs_e2_m,assist_active_fraction,path_lost_episodes,targets_total,targets_recognised,targets_"
       "correct";
  for (const auto& c : extra_cols) f << ',' << c;
  f << '\n';
  nlohmann::ordered_json summary = nlohmann::ordered_json::array();
  for (std::size_t i = 0; i < outcomes.size(); ++i) {
    const TrialOutcome& o = outcomes[i];
    const TrialMetrics& m = o.metrics;
    f << o.trial.participant << ',' << o.trial.order << ',' << to_string(o.trial.mode) << ',' << o.trial.seed
      << ',' << (m.completed ? 1 : 0) << ',' << num(m.time_s) << ',' << num(m.rmse_e2_m) << ','
      << num(m.rmse_e3_rad) << ',' << opt(m.rmse_e2_vision_m) << ',' << opt(m.rmse_e3_vision_rad) << ','
      << num(m.max_abs_e2_m) << ',' << num(m.assist_active_fraction) << ',' << m.path_lost_episodes << ','
      << o.targets_total << ',' << o.targets_recognised << ',' << o.targets_correct;
    for (const auto& c : extra_cols) {
      std::string v;
      if (i < extras.size())
        if (auto it = extras[i].find(c); it != extras[i].end()) v = it->second;
      f << ',' << v;
    }
    f << '\n';
    nlohmann::ordered_json s;
    s["participant"] = o.trial.participant;
    s["order"] = o.trial.order;
    s["mode"] = to_string(o.trial.mode);
    s["seed"] = o.trial.seed;
    s["completed"] = m.completed;
    s["rmse_e2_m"] = m.rmse_e2_m;
    s["rmse_e3_rad"] = m.rmse_e3_rad;
    s["time_s"] = m.time_s;
    s["assist_active_fraction"] = m.assist_active_fraction;
    s["rmse_e2_vision_m"] =
        m.rmse_e2_vision_m ? nlohmann::ordered_json(*m.rmse_e2_vision_m) : nlohmann::ordered_json();
    s["rmse_e3_vision_rad"] =
        m.rmse_e3_vision_rad ? nlohmann::ordered_json(*m.rmse_e3_vision_rad) : nlohmann::ordered_json();
    // Vision against the truth of each frame's pose: lockstep only (null in live trials).
    const auto opt_json = [](const std::optional<double>& v) {
      return v ? nlohmann::ordered_json(*v) : nlohmann::ordered_json();
    };
    s["vision_error_rms_e2_m"] = opt_json(m.vision_error_rms_e2_m);
    s["vision_error_max_e2_m"] = opt_json(m.vision_error_max_e2_m);
    s["vision_error_rms_e3_rad"] = opt_json(m.vision_error_rms_e3_rad);
    s["vision_error_max_e3_rad"] = opt_json(m.vision_error_max_e3_rad);
    s["max_abs_e2_m"] = m.max_abs_e2_m;
    s["path_lost_episodes"] = m.path_lost_episodes;
    s["no_reference_fraction"] = m.no_reference_fraction;  // issue 15: samples too far from the path
    s["targets_total"] = o.targets_total;
    s["targets_recognised"] = o.targets_recognised;
    s["targets_correct"] = o.targets_correct;
    s["series"] = "timeseries/" + series_name(o.trial);
    summary.push_back(s);
    write_series(run / "timeseries" / series_name(o.trial), o.series);
  }
  write_json(run / "summary.json", summary);
}

}  // namespace cohelm::trial
