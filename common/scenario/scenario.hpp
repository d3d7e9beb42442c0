// A scenario: the pool, the path tape with its gaps, the AprilTags that announce the
// curvature, the visual targets, the vehicle's start and the goal. Loaded from the YAML
// files under deploy/scenarios (format: deploy/scenarios/README.md), validated on load.
//
// All positions are in the world frame of common/geometry/frames.hpp (top-down map,
// x right, y up, angles CCW), lengths in m, angles in rad unless a name says _deg.
// A Scenario is a plain value: copyable, immutable after loading by convention; its
// const methods are thread-safe. parse_scenario is pure; load_scenario and
// find_scenario touch the file system (and find_scenario reads one environment variable).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "common/geometry/path.hpp"
#include "common/geometry/se2.hpp"

namespace YAML {
class Node;
}

namespace cohelm::scenario {

/// A stretch of the path where the tape is missing (the paper's gaps A-C), arc length in m,
/// s_start_m < s_end_m, both inside [0, path length].
struct Gap {
  std::string label;
  double s_start_m;
  double s_end_m;
};

/// An AprilTag on the surface beside the path, printed face DOWN (toward the camera).
///
/// size_m is the edge of the tag's outer BLACK square: the square whose corners the
/// detector reports (libapriltag's width_at_border cells). The printed tag is larger by the
/// white ring the family defines: printed edge = size_m * total_width / width_at_border
/// (tag36h11: 10/8, so a 0.1 m tag is printed 0.125 m wide; see tag_printed_size_m).
///
/// yaw_rad orients the tag in the world: a camera whose vehicle heads along yaw_rad sees
/// the tag upright (bitmap row 0 at the image top, bitmap column 0 at the image left).
/// From the loader, yaw_rad = path heading at s_m + the file's yaw_deg.
///
/// s_m is the arc length of the path point the tag stands beside; the loader snaps an s_m
/// within 1 mm of a segment joint onto the joint. curvature_after_1_m is the curvature of
/// the path from this tag on (1/m, > 0 turns left): that of the segment starting at s_m, or
/// of the segment holding s_m if the tag is not at a joint.
struct Tag {
  int id;
  double s_m;
  geometry::Vec2 center;
  double yaw_rad;
  double size_m;
  double curvature_after_1_m;
  /// Curvature of the path up to this tag (the segment ending at s_m, or holding it), 1/m:
  /// what a vehicle reversing past the tag (toward decreasing s) meets after it.
  double curvature_before_1_m{0.0};
};

/// A circular visual target with `slits` radial slits (the paper's object-recognition task).
struct Target {
  int id;
  geometry::Vec2 center;
  double radius_m;
  int slits;
};

/// Ground truth of a pose against the path (frames.hpp conventions, geometry::path_error).
struct Truth {
  double s_m;           ///< arc length of the closest path point
  double e1_m, e2_m;    ///< errors in the vehicle frame, m (e2 > 0: path to the left)
  double e3_rad;        ///< theta_r - theta wrapped to [-pi, pi)
  double rho_1_m;       ///< path curvature at the closest point, 1/m
  bool in_gap;          ///< the closest point lies in a gap (no tape there)
  std::size_t segment;  ///< index of the segment holding the closest point
  geometry::Pose2 ref;  ///< the closest point with the path heading
};

// --- Ground truth tracked by continuity (issue 15) -----------------------------------
/// The truth of a trial, sample after sample: the reference point follows the path
/// (geometry::ReferenceTracker), so it never jumps to a far leg; nullopt when the vehicle
/// is too far from the path for a reference (then no metric sample is taken). Holds no
/// reference to the scenario: pass the same one to every call.
struct Scenario;
class TruthTracker {
 public:
  explicit TruthTracker(const geometry::ReferenceTrackerParams& p = {}) : tr_(p) {}
  /// The truth for pose q (the reference point's pose) without changing the state.
  std::optional<Truth> evaluate(const Scenario& sc, const geometry::Pose2& q) const;
  /// evaluate() and keep the result as the state.
  std::optional<Truth> update(const Scenario& sc, const geometry::Pose2& q);
  /// The goal: a tracked reference at s >= goal_s_m (a reversing scenario: s <= goal_s_m)
  /// with the reference point q within max_distance_m of the path's goal point (s alone is
  /// not enough).
  bool at_goal(const Scenario& sc, const Truth& t, const geometry::Pose2& q) const;
  void reset() { tr_.reset(); }
  const geometry::ReferenceTracker& tracker() const { return tr_; }

 private:
  geometry::ReferenceTracker tr_;
};

/// A colour, 8-bit BGR (OpenCV channel order).
struct Bgr {
  std::uint8_t b{0};
  std::uint8_t g{0};
  std::uint8_t r{0};
};

/// Colours of the surface as seen from below. Defaults are those of the deploy scenarios.
struct Colours {
  Bgr tape{40, 40, 210};          ///< the path tape: saturated red
  Bgr background{225, 205, 180};  ///< the lit pool surface: bright, bluish
  Bgr wall{70, 60, 50};           ///< outside the pool: dark walls
  Bgr target{35, 35, 35};         ///< target discs: near black
};

struct Scenario {
  std::string name, tag_family;  // tag_family e.g. "tag36h11"
  double pool_x_m, pool_y_m;     // pool spans [0,pool_x] x [0,pool_y] in the world frame
  geometry::Pose2 path_start;
  std::vector<geometry::SegmentSpec> segments;
  geometry::Path path;
  geometry::Pose2 vehicle_start;
  double goal_s_m;  ///< arc length at which a run is finished, in (0, path length]; reverse: [0, length)
  /// Issue 15, reversing: the trial is driven backwards (V < 0) along the path toward
  /// decreasing s, heading along the path (e3 = 0 as forward), from its end to goal_s_m
  /// near its start (file key `direction: reverse`).
  bool reverse{false};
  double tape_width_m;          ///< width of the tape, m, centred on the path
  std::vector<Gap> gaps;        ///< sorted by s_start_m, not overlapping
  std::vector<Tag> tags;        ///< in file order, ids unique
  std::vector<Target> targets;  ///< in file order, ids unique
  Colours colours;

  /// True when arc length s lies in a gap (s_start_m <= s < s_end_m).
  bool in_gap(double s_m) const;
  /// Ground truth for pose q (pass the pose of the point whose errors are wanted: the
  /// vehicle's reference point, i.e. the surface point above the camera's optical centre).
  /// s_hint (the previous s) keeps the reference on the same leg where two legs are
  /// about equally close (geometry::Path::project).
  Truth truth(const geometry::Pose2& q, std::optional<double> s_hint = std::nullopt) const;
  /// +1 when the trial travels toward increasing s, -1 when it reverses.
  double travel_sign() const { return reverse ? -1.0 : 1.0; }
  /// The curvature a vehicle meets once past the tag in the trial's direction of travel
  /// (mission/path's Tag.curvature_1_m): curvature_after_1_m forward, curvature_before_1_m
  /// reversing. Signs are the path's (> 0 turns left along increasing s), which is also
  /// the vehicle's heading when it reverses.
  double travel_curvature(const Tag& t) const {
    return reverse ? t.curvature_before_1_m : t.curvature_after_1_m;
  }
  /// The tag with this id, or nullptr. The pointer lives as long as this Scenario.
  const Tag* find_tag(int id) const;
};

/// Cell layout of a supported AprilTag family (values as libapriltag defines them).
struct TagFamilyLayout {
  int width_at_border;  ///< cells across the outer black square (the detected corners)
  int total_width;      ///< cells across the printed tag, white ring included
  int ncodes;           ///< number of ids: valid ids are 0 .. ncodes-1
};
/// Layout of "tag36h11", "tag25h9" or "tag16h5"; nullopt for any other name.
std::optional<TagFamilyLayout> tag_family_layout(const std::string& family);
/// Printed edge of a tag of this family, white ring included, m.
double tag_printed_size_m(const TagFamilyLayout& layout, double size_m);

/// World positions of the tag's four black-square corners, in the order libapriltag
/// reports them (apriltag_detection_t::p[0..3]) when the camera sees the printed face:
/// bitmap bottom-left, bottom-right, top-right, top-left.
std::array<geometry::Vec2, 4> tag_corners_world(const Tag& tag);

/// A scenario file failed to load or validate. what() is "<file>: <key path>: <problem>",
/// e.g. "u_path.yaml: gaps[1].s_end_m: must be > s_start_m (1.2)".
class ScenarioError : public std::runtime_error {
 public:
  ScenarioError(const std::string& file, const std::string& key, const std::string& problem);
  const std::string& file() const { return file_; }
  /// Dotted key path, e.g. "path.segments[2].radius_m"; empty for whole-file problems.
  const std::string& key() const { return key_; }

 private:
  std::string file_;
  std::string key_;
};

Scenario load_scenario(const std::string& yaml_path);                             // throws ScenarioError
Scenario parse_scenario(const YAML::Node& root, const std::string& source_name);  // throws ScenarioError
/// "u_path" or "u_path.yaml" or a path -> an existing file. Searched: the argument as given
/// (with ".yaml" appended if it has no extension), $COHELM_SOURCE_DIR/deploy/scenarios,
/// then <directory of the executable>/../../deploy/scenarios. Throws ScenarioError listing
/// the places searched.
std::string find_scenario(const std::string& name_or_path);

}  // namespace cohelm::scenario
