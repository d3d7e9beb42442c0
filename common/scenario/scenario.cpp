#include "common/scenario/scenario.hpp"

#include "common/config/config.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <system_error>

namespace cohelm::scenario {

ScenarioError::ScenarioError(const std::string& file, const std::string& key, const std::string& problem)
    : std::runtime_error(file + ": " + (key.empty() ? std::string() : key + ": ") + problem),
      file_(file),
      key_(key) {}

bool Scenario::in_gap(double s_m) const {
  for (const Gap& g : gaps) {
    if (s_m >= g.s_start_m && s_m < g.s_end_m) return true;
  }
  return false;
}

Truth Scenario::truth(const geometry::Pose2& q, std::optional<double> s_hint) const {
  const geometry::PathError pe = geometry::path_error(path, q, s_hint);
  return {pe.proj.s_m,           pe.err.e1,           pe.err.e2,       pe.err.e3,
          pe.proj.curvature_1_m, in_gap(pe.proj.s_m), pe.proj.segment, pe.proj.ref};
}

// --- Ground truth tracked by continuity (issue 15) -----------------------------------

namespace {
geometry::Travel travel(const Scenario& sc) {
  return sc.reverse ? geometry::Travel::kDecreasing : geometry::Travel::kIncreasing;
}
Truth to_truth(const Scenario& sc, const geometry::PathError& pe) {
  return {pe.proj.s_m,     pe.err.e1,  pe.err.e2, pe.err.e3, pe.proj.curvature_1_m, sc.in_gap(pe.proj.s_m),
          pe.proj.segment, pe.proj.ref};
}
}  // namespace

std::optional<Truth> TruthTracker::evaluate(const Scenario& sc, const geometry::Pose2& q) const {
  const std::optional<geometry::PathError> pe = tr_.evaluate(sc.path, q, travel(sc));
  if (!pe) return std::nullopt;
  return to_truth(sc, *pe);
}

std::optional<Truth> TruthTracker::update(const Scenario& sc, const geometry::Pose2& q) {
  const std::optional<geometry::PathError> pe = tr_.update(sc.path, q, travel(sc));
  if (!pe) return std::nullopt;
  return to_truth(sc, *pe);
}

bool TruthTracker::at_goal(const Scenario& sc, const Truth& t, const geometry::Pose2& q) const {
  if (sc.reverse ? t.s_m > sc.goal_s_m : t.s_m < sc.goal_s_m) return false;
  return geometry::norm(q.position() - sc.path.pose_at(sc.goal_s_m).position()) <=
         tr_.params().max_distance_m;
}

const Tag* Scenario::find_tag(int id) const {
  for (const Tag& t : tags) {
    if (t.id == id) return &t;
  }
  return nullptr;
}

std::optional<TagFamilyLayout> tag_family_layout(const std::string& family) {
  // The classic families: a white ring one cell wide around a black ring, code inside.
  if (family == "tag36h11") return TagFamilyLayout{8, 10, 587};
  if (family == "tag25h9") return TagFamilyLayout{7, 9, 35};
  if (family == "tag16h5") return TagFamilyLayout{6, 8, 30};
  return std::nullopt;
}

double tag_printed_size_m(const TagFamilyLayout& layout, double size_m) {
  return size_m * layout.total_width / layout.width_at_border;
}

std::array<geometry::Vec2, 4> tag_corners_world(const Tag& tag) {
  // Seen from below, the bitmap's columns run to the viewer's right = the left of a vehicle
  // heading along yaw, and its rows run down the image = backward (frames.hpp).
  const double a = 0.5 * tag.size_m;
  const geometry::Vec2 fwd{std::cos(tag.yaw_rad), std::sin(tag.yaw_rad)};
  const geometry::Vec2 left{-fwd.y, fwd.x};
  const geometry::Vec2 c = tag.center;
  return {c - a * left - a * fwd, c + a * left - a * fwd, c + a * left + a * fwd, c - a * left + a * fwd};
}

Scenario load_scenario(const std::string& yaml_path) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(yaml_path);
  } catch (const YAML::BadFile&) {
    throw ScenarioError(yaml_path, "", "cannot open the file");
  } catch (const YAML::ParserException& e) {
    throw ScenarioError(yaml_path, "",
                        "YAML syntax error at line " + std::to_string(e.mark.line + 1) + ": " + e.msg);
  }
  return parse_scenario(root, yaml_path);
}

std::string find_scenario(const std::string& name_or_path) {
  std::string searched;
  std::string found = config::find_deploy_file("scenarios", name_or_path, searched);
  if (found.empty()) throw ScenarioError(name_or_path, "", "no such scenario (searched: " + searched + ")");
  return found;
}

}  // namespace cohelm::scenario
