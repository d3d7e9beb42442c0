// A directed planar path built from line and arc segments, continuous in position and
// heading by construction, with the closest-point query that gives the ground truth
// (s, curvature, e1, e2, e3) in the convention of frames.hpp. Immutable after
// construction; const methods are thread-safe.
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "common/geometry/se2.hpp"

namespace cohelm::geometry {

/// One segment: a line (curvature 0) or a circular arc of signed curvature
/// (1/m, > 0 turns left). Length is arc length, m, > 0.
struct SegmentSpec {
  double length_m{0.0};
  double curvature_1_m{0.0};
};

/// A segment with its start pose resolved along the chain.
struct Segment {
  Pose2 start;           ///< start point and heading
  double s0_m{0.0};      ///< arc length at the start
  double length_m{0.0};  ///< arc length, m
  double curvature_1_m{0.0};

  /// Pose on the segment at local arc length t in [0, length].
  Pose2 pose_at(double t) const;
};

/// Result of projecting a point onto the path.
struct Projection {
  double s_m{0.0};            ///< arc length of the closest point
  Pose2 ref;                  ///< the closest point with the path heading there
  double curvature_1_m{0.0};  ///< curvature at the closest point
  double distance_m{0.0};     ///< |point - closest point|
  std::size_t segment{0};     ///< index of the segment holding the closest point
};

class Path {
 public:
  Path() = default;
  /// Chains segments from a start pose. Throws std::invalid_argument when a length is
  /// not positive or not finite, or a curvature is not finite.
  Path(const Pose2& start, const std::vector<SegmentSpec>& specs);

  double length() const { return length_; }
  const std::vector<Segment>& segments() const { return segments_; }
  bool empty() const { return segments_.empty(); }

  /// Pose on the path at arc length s (clamped to [0, length]).
  Pose2 pose_at(double s) const;
  /// Curvature at arc length s (clamped); at a joint, the curvature of the segment that starts there.
  double curvature_at(double s) const;
  /// Index of the segment holding arc length s.
  std::size_t segment_at(double s) const;

  /// Global closest point of the path to p. When two parts of the path are almost
  /// equally close (within tie_m), the one nearer in s to s_hint wins, if a hint is given.
  Projection project(Vec2 p, std::optional<double> s_hint = std::nullopt, double tie_m = 0.05) const;

  /// Closest point restricted to arc lengths in [s_lo, s_hi].
  Projection project_window(Vec2 p, double s_lo, double s_hi) const;

 private:
  std::vector<Segment> segments_;
  double length_{0.0};
};

/// Ground-truth errors of pose q to the path at the paper's reference point: where the
/// vehicle's lateral axis crosses the path (e1 = 0, frames.hpp). Among several crossings
/// (a U path crosses the axis twice) the one with the smallest |e2| wins, unless another
/// within tie_m of it is nearer in s to s_hint. When the axis does not cross the path
/// within max_lateral_m, the closest point is used instead and `lateral` is false (then
/// e1 != 0 in general).
struct PathError {
  Projection proj;
  TrackingError err;
  bool lateral{false};  ///< true when proj is the lateral-axis crossing
};
PathError path_error(const Path& path, const Pose2& q, std::optional<double> s_hint = std::nullopt,
                     double max_lateral_m = 2.0, double tie_m = 0.05);

/// All arc lengths where the line through p with direction dir (unit) crosses the path.
std::vector<double> line_crossings(const Path& path, Vec2 p, Vec2 dir);

// --- Reference tracking by continuity (issue 15) -------------------------------------
// path_error() is stateless: from a pose beside the path it may pick a lateral-axis
// crossing with a far leg (up to max_lateral_m away, e.g. the U's last leg seen from its
// start), and s jumps. A ReferenceTracker follows the reference point along the path
// instead: each update looks only within window_m of the previous s, takes there the
// lateral-axis crossing nearest in s to the previous s (e1 = 0, the paper's reference
// robot), else the closest point in that window (lateral = false), and reports no
// reference when that is farther than max_distance_m. Without a previous s (first update,
// or after the reference was lost) it acquires at the global closest point within
// max_distance_m, but never more than window_m beyond the farthest s tracked since
// reset(): a vehicle that leaves the path cannot pick it up again further on. A reversing
// trial (travel toward decreasing s, issue 15) passes Travel::kDecreasing: "further on"
// is then below the smallest s tracked.

/// Which way along the path a trial makes progress.
enum class Travel { kIncreasing, kDecreasing };

struct ReferenceTrackerParams {
  double max_distance_m{
      0.5};              ///< reference point farther from the vehicle: no reference, default 0.5, (0, 5], m
  double window_m{0.5};  ///< largest change of s between two updates, default 0.5, (0, 5], m
};

/// Throws std::invalid_argument naming the field when a value is out of range.
void validate(const ReferenceTrackerParams& p);

class ReferenceTracker {
 public:
  explicit ReferenceTracker(const ReferenceTrackerParams& p = {});
  /// The reference for pose q (nullopt: none), from the tracker's state, which is not changed.
  std::optional<PathError> evaluate(const Path& path, const Pose2& q,
                                    Travel travel = Travel::kIncreasing) const;
  /// evaluate() and keep the result as the new state.
  std::optional<PathError> update(const Path& path, const Pose2& q, Travel travel = Travel::kIncreasing);
  /// Forget the previous s and the farthest s (a new trial).
  void reset();
  /// The last tracked s; empty when there is no reference.
  std::optional<double> s() const { return s_; }
  /// The largest and smallest s tracked since reset().
  std::optional<double> s_max() const { return s_max_; }
  std::optional<double> s_min() const { return s_min_; }
  const ReferenceTrackerParams& params() const { return p_; }

 private:
  ReferenceTrackerParams p_;
  std::optional<double> s_;
  std::optional<double> s_max_;
  std::optional<double> s_min_;
};

}  // namespace cohelm::geometry
