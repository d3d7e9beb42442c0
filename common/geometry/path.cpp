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
  // No allocation (the haptic console's 1 kHz loop projects through the simulated operator):
  // the candidates are computed again in a second pass instead of being kept.
  const auto candidate = [&](std::size_t i) {
    const Segment& sg = segments_[i];
    const Local loc = closest_on_segment(sg, p);
    return Projection{sg.s0_m + loc.t, sg.pose_at(loc.t), sg.curvature_1_m, loc.dist, i};
  };
  Projection best;
  best.distance_m = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < segments_.size(); ++i) {
    const Projection c = candidate(i);
    if (c.distance_m < best.distance_m) best = c;
  }
  if (s_hint && !segments_.empty()) {
    // Among near-ties prefer continuity with the previous arc length, so that the
    // reference does not jump between two legs of the path that are about as close.
    // Only another LEG counts: a candidate close to the best in s is the same stretch of
    // path (e.g. the clamped end of the previous segment at a joint), and preferring it
    // would freeze s at the joint.
    const double same_leg_m = std::max(4.0 * tie_m, 0.2);
    Projection pick = best;
    for (std::size_t i = 0; i < segments_.size(); ++i) {
      const Projection c = candidate(i);
      if (c.distance_m <= best.distance_m + tie_m && std::abs(c.s_m - best.s_m) > same_leg_m &&
          std::abs(c.s_m - *s_hint) < std::abs(pick.s_m - *s_hint)) {
        pick = c;
      }
    }
    best = pick;
  }
  return best;
}

std::vector<double> line_crossings(const Path& path, Vec2 p, Vec2 dir) {
  // Crossings are the zeros of the path's offset across the line: n . (c(s) - p) = 0
  // with n the line's normal.
  const Vec2 n{-dir.y, dir.x};
  std::vector<double> out;
  for (const Segment& sg : path.segments()) {
    const double L = sg.length_m;
    const double k = sg.curvature_1_m;
    if (std::abs(k) < kStraightCurvature) {
      const Vec2 t{std::cos(sg.start.theta), std::sin(sg.start.theta)};
      const double a = dot(n, sg.start.position() - p);
      const double b = dot(n, t);
      if (std::abs(b) < 1e-12) continue;  // parallel
      const double u = -a / b;
      if (u >= 0.0 && u <= L) out.push_back(sg.s0_m + u);
      continue;
    }
    // Arc: c(s) = C + r (sin h, -cos h) with h = theta0 + k s, r = 1/k. The offset is
    // n.(C - p) + r (n.x sin h - n.y cos h) = A + r R sin(h - phi).
    const double r = 1.0 / k;
    const Vec2 C = sg.start.position() + r * Vec2{-std::sin(sg.start.theta), std::cos(sg.start.theta)};
    const double A = dot(n, C - p);
    const double R = std::hypot(n.x, n.y);
    const double phi = std::atan2(n.y, n.x);
    const double x = -A / (r * R);
    if (x < -1.0 || x > 1.0) continue;
    const double base = std::asin(x);
    for (double hs : {phi + base, phi + kPi - base}) {
      // Solutions h = hs + 2 pi m; map to s = (h - theta0)/k within [0, L].
      double sw = (hs - sg.start.theta) / k;
      const double period = 2.0 * kPi / std::abs(k);
      sw = std::fmod(sw, period);
      if (sw < 0.0) sw += period;
      for (; sw <= L + 1e-12; sw += period) {
        if (sw >= -1e-12) out.push_back(sg.s0_m + std::clamp(sw, 0.0, L));
      }
    }
  }
  std::sort(out.begin(), out.end());
  // A crossing exactly at a joint is reported by both segments.
  out.erase(std::unique(out.begin(), out.end(), [](double a, double b) { return std::abs(a - b) < 1e-9; }),
            out.end());
  return out;
}

PathError path_error(const Path& path, const Pose2& q, std::optional<double> s_hint, double max_lateral_m,
                     double tie_m) {
  PathError pe;
  const Vec2 lateral{-std::sin(q.theta), std::cos(q.theta)};
  std::optional<double> best_s;
  double best_abs = std::numeric_limits<double>::infinity();
  std::vector<std::pair<double, double>> cands;  // (s, |e2|)
  for (double s : line_crossings(path, q.position(), lateral)) {
    const double e2 = std::abs(dot(path.pose_at(s).position() - q.position(), lateral));
    if (e2 > max_lateral_m) continue;
    cands.emplace_back(s, e2);
    if (e2 < best_abs) {
      best_abs = e2;
      best_s = s;
    }
  }
  if (best_s && s_hint) {
    for (const auto& [s, e2] : cands) {
      if (e2 <= best_abs + tie_m && std::abs(s - *s_hint) < std::abs(*best_s - *s_hint)) best_s = s;
    }
  }
  if (best_s) {
    const Pose2 ref = path.pose_at(*best_s);
    pe.proj = {*best_s, ref, path.curvature_at(*best_s), norm(ref.position() - q.position()),
               path.segment_at(*best_s)};
    pe.lateral = true;
  } else {
    pe.proj = path.project(q.position(), s_hint);
  }
  pe.err = tracking_error(q, pe.proj.ref);
  return pe;
}

// --- Reference tracking by continuity (issue 15) -------------------------------------

void validate(const ReferenceTrackerParams& p) {
  if (!(p.max_distance_m > 0.0 && p.max_distance_m <= 5.0))
    throw std::invalid_argument("reference tracker: max_distance_m must be in (0, 5] m");
  if (!(p.window_m > 0.0 && p.window_m <= 5.0))
    throw std::invalid_argument("reference tracker: window_m must be in (0, 5] m");
}

ReferenceTracker::ReferenceTracker(const ReferenceTrackerParams& p) : p_(p) { validate(p_); }

void ReferenceTracker::reset() {
  s_.reset();
  s_max_.reset();
  s_min_.reset();
}

std::optional<PathError> ReferenceTracker::evaluate(const Path& path, const Pose2& q, Travel travel) const {
  if (path.empty()) return std::nullopt;
  const Vec2 pos = q.position();
  double centre = 0.0;
  if (s_) {
    centre = *s_;
  } else {
    // (Re-)acquisition: the global closest point, if near enough and not ahead of where
    // the vehicle has been (in its direction of travel).
    const bool up = travel == Travel::kIncreasing;
    const std::optional<double> farthest = up ? s_max_ : s_min_;
    const Projection near = path.project(pos, farthest);
    if (near.distance_m > p_.max_distance_m) return std::nullopt;
    if (farthest && (up ? near.s_m > *farthest + p_.window_m : near.s_m < *farthest - p_.window_m))
      return std::nullopt;
    centre = near.s_m;
  }
  const double lo = std::max(0.0, centre - p_.window_m);
  const double hi = std::min(path.length(), centre + p_.window_m);

  PathError pe;
  const Vec2 lateral{-std::sin(q.theta), std::cos(q.theta)};
  std::optional<double> best_s;
  for (double s : line_crossings(path, pos, lateral)) {
    if (s < lo || s > hi) continue;
    if (norm(path.pose_at(s).position() - pos) > p_.max_distance_m) continue;
    if (!best_s || std::abs(s - centre) < std::abs(*best_s - centre)) best_s = s;
  }
  if (best_s) {
    const Pose2 ref = path.pose_at(*best_s);
    pe.proj = {*best_s, ref, path.curvature_at(*best_s), norm(ref.position() - pos),
               path.segment_at(*best_s)};
    pe.lateral = true;
  } else {
    pe.proj = path.project_window(pos, lo, hi);
    if (!(pe.proj.distance_m <= p_.max_distance_m)) return std::nullopt;
  }
  pe.err = tracking_error(q, pe.proj.ref);
  return pe;
}

std::optional<PathError> ReferenceTracker::update(const Path& path, const Pose2& q, Travel travel) {
  std::optional<PathError> pe = evaluate(path, q, travel);
  if (pe) {
    s_ = pe->proj.s_m;
    s_max_ = s_max_ ? std::max(*s_max_, *s_) : *s_;
    s_min_ = s_min_ ? std::min(*s_min_, *s_) : *s_;
  } else {
    s_.reset();
  }
  return pe;
}

}  // namespace cohelm::geometry
