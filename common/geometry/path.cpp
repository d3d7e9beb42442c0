#include "common/geometry/path.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace cohelm::geometry {
namespace {

// Below this curvature an arc is treated as a line: the arc formulas divide by it.
constexpr double kStraightCurvature = 1e-9;

struct Local {
  double t{0.0};
  double dist{0.0};
};

Local closest_on_segment(const Segment& sg, Vec2 p) {
  const double L = sg.length_m;
  if (std::abs(sg.curvature_1_m) < kStraightCurvature) {
    const Vec2 dir{std::cos(sg.start.theta), std::sin(sg.start.theta)};
    const double t = std::clamp(dot(p - sg.start.position(), dir), 0.0, L);
    return {t, norm(p - sg.pose_at(t).position())};
  }
  const double k = sg.curvature_1_m;
  const Vec2 normal{-std::sin(sg.start.theta), std::cos(sg.start.theta)};
  const Vec2 c = sg.start.position() + (1.0 / k) * normal;
  const Vec2 d = p - c;
  double best_t = 0.0;
  if (norm(d) > 1e-12) {
    // The heading at the circle point nearest p; the arc parameter follows from it.
    const double h = std::atan2(d.y, d.x) + (k > 0 ? 0.5 * kPi : -0.5 * kPi);
    double sweep = std::fmod((k > 0 ? 1.0 : -1.0) * (h - sg.start.theta), 2.0 * kPi);
    if (sweep < 0.0) sweep += 2.0 * kPi;
    const double t = sweep / std::abs(k);
    if (t <= L) {
      best_t = t;
    } else {
      // Past the arc's end: the nearer end point wins.
      best_t = norm(p - sg.pose_at(L).position()) < norm(p - sg.start.position()) ? L : 0.0;
    }
  }
  return {best_t, norm(p - sg.pose_at(best_t).position())};
}

}  // namespace

Pose2 Segment::pose_at(double t) const {
  const double k = curvature_1_m;
  if (std::abs(k) < kStraightCurvature) {
    return {start.x + t * std::cos(start.theta), start.y + t * std::sin(start.theta), start.theta};
  }
  const double h = start.theta + k * t;
  return {start.x + (std::sin(h) - std::sin(start.theta)) / k,
          start.y - (std::cos(h) - std::cos(start.theta)) / k, wrap_pi(h)};
}

Path::Path(const Pose2& start, const std::vector<SegmentSpec>& specs) {
  Pose2 at = start;
  at.theta = wrap_pi(at.theta);
  for (const SegmentSpec& sp : specs) {
    if (!std::isfinite(sp.length_m) || sp.length_m <= 0.0) {
      throw std::invalid_argument("path segment length must be finite and > 0");
    }
    if (!std::isfinite(sp.curvature_1_m)) {
      throw std::invalid_argument("path segment curvature must be finite");
    }
    Segment sg{at, length_, sp.length_m, sp.curvature_1_m};
    segments_.push_back(sg);
    length_ += sp.length_m;
    at = sg.pose_at(sp.length_m);
  }
}

std::size_t Path::segment_at(double s) const {
  if (segments_.empty()) return 0;
  for (std::size_t i = 0; i + 1 < segments_.size(); ++i) {
    if (s < segments_[i + 1].s0_m) return i;
  }
  return segments_.size() - 1;
}

Pose2 Path::pose_at(double s) const {
  if (segments_.empty()) return {};
  s = std::clamp(s, 0.0, length_);
  const Segment& sg = segments_[segment_at(s)];
  return sg.pose_at(std::clamp(s - sg.s0_m, 0.0, sg.length_m));
}

double Path::curvature_at(double s) const {
  if (segments_.empty()) return 0.0;
  return segments_[segment_at(std::clamp(s, 0.0, length_))].curvature_1_m;
}

Projection Path::project_window(Vec2 p, double s_lo, double s_hi) const {
  Projection best;
  best.distance_m = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < segments_.size(); ++i) {
    const Segment& sg = segments_[i];
    const double lo = std::max(s_lo, sg.s0_m);
    const double hi = std::min(s_hi, sg.s0_m + sg.length_m);
    if (lo > hi) continue;
    Local loc = closest_on_segment(sg, p);
    double t = std::clamp(loc.t, lo - sg.s0_m, hi - sg.s0_m);
    const Pose2 ref = sg.pose_at(t);
    const double dist = norm(p - ref.position());
    if (dist < best.distance_m) {
      best = {sg.s0_m + t, ref, sg.curvature_1_m, dist, i};
    }
  }
  return best;
}

Projection Path::project(Vec2 p, std::optional<double> s_hint, double tie_m) const {
  Projection best;
  best.distance_m = std::numeric_limits<double>::infinity();
  std::vector<Projection> candidates;
  candidates.reserve(segments_.size());
  for (std::size_t i = 0; i < segments_.size(); ++i) {
    const Segment& sg = segments_[i];
    const Local loc = closest_on_segment(sg, p);
    Projection c{sg.s0_m + loc.t, sg.pose_at(loc.t), sg.curvature_1_m, loc.dist, i};
    candidates.push_back(c);
    if (c.distance_m < best.distance_m) best = c;
  }
  if (s_hint && !candidates.empty()) {
    // Among near-ties prefer continuity with the previous arc length, so that the
    // reference does not jump between two legs of the path that are about as close.
    const Projection* pick = &best;
    for (const Projection& c : candidates) {
      if (c.distance_m <= best.distance_m + tie_m &&
          std::abs(c.s_m - *s_hint) < std::abs(pick->s_m - *s_hint)) {
        pick = &c;
      }
    }
    best = *pick;
  }
  return best;
}

PathError path_error(const Path& path, const Pose2& q, std::optional<double> s_hint) {
  PathError pe;
  pe.proj = path.project(q.position(), s_hint);
  pe.err = tracking_error(q, pe.proj.ref);
  return pe;
}

}  // namespace cohelm::geometry
