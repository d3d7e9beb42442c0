// Planar poses and points in the frames of frames.hpp. Value types, thread-compatible.
#pragma once

#include <cmath>

#include "common/geometry/frames.hpp"

namespace cohelm::geometry {

/// A point or vector in the plane, metres.
struct Vec2 {
  double x{0.0};
  double y{0.0};
};

inline Vec2 operator+(Vec2 a, Vec2 b) { return {a.x + b.x, a.y + b.y}; }
inline Vec2 operator-(Vec2 a, Vec2 b) { return {a.x - b.x, a.y - b.y}; }
inline Vec2 operator*(double k, Vec2 a) { return {k * a.x, k * a.y}; }
inline double dot(Vec2 a, Vec2 b) { return a.x * b.x + a.y * b.y; }
inline double cross(Vec2 a, Vec2 b) { return a.x * b.y - a.y * b.x; }
inline double norm(Vec2 a) { return std::hypot(a.x, a.y); }

/// Wraps an angle to [-pi, pi), rad.
inline double wrap_pi(double a) {
  double w = std::fmod(a + kPi, 2.0 * kPi);
  if (w < 0.0) w += 2.0 * kPi;
  return w - kPi;
}

/// Pose of the body frame in the world: position (m) and heading theta (rad, CCW from +x).
struct Pose2 {
  double x{0.0};
  double y{0.0};
  double theta{0.0};

  Vec2 position() const { return {x, y}; }
};

/// Rotates a vector by angle a (rad).
inline Vec2 rotate(Vec2 v, double a) {
  const double c = std::cos(a);
  const double s = std::sin(a);
  return {c * v.x - s * v.y, s * v.x + c * v.y};
}

/// Body-frame point (xi, eta) -> world point.
inline Vec2 body_to_world(const Pose2& q, Vec2 p_body) { return q.position() + rotate(p_body, q.theta); }

/// World point -> body-frame point (xi forward, eta left).
inline Vec2 world_to_body(const Pose2& q, Vec2 p_world) { return rotate(p_world - q.position(), -q.theta); }

/// Errors of the vehicle pose q to a reference pose q_r (paper eq. 3, frames.hpp).
struct TrackingError {
  double e1{0.0};  ///< along the vehicle's forward axis, m
  double e2{0.0};  ///< along the vehicle's left axis, m (> 0: path to the left)
  double e3{0.0};  ///< theta_r - theta wrapped, rad (> 0: path heads CCW of vehicle)
};

inline TrackingError tracking_error(const Pose2& q, const Pose2& q_r) {
  const Vec2 d = world_to_body(q, q_r.position());
  return {d.x, d.y, wrap_pi(q_r.theta - q.theta)};
}

}  // namespace cohelm::geometry
