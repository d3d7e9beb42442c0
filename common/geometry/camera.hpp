// The pinhole model of the upward-looking camera (frames.hpp). Value type.
#pragma once

#include <cstdint>

#include "common/geometry/se2.hpp"

namespace cohelm::geometry {

/// Intrinsics in pixels and the camera's position on the vehicle.
struct CameraModel {
  int width_px{640};
  int height_px{480};
  double fx_px{0.0};
  double fy_px{0.0};
  double cx_px{0.0};
  double cy_px{0.0};
  /// Optical centre in the body frame (xi forward, eta left), m. The vehicle's
  /// reference point for path following is the point of the surface straight above it.
  Vec2 offset_body_m{};

  /// A camera with square pixels whose horizontal field of view is hfov_rad.
  static CameraModel from_fov(int width_px, int height_px, double hfov_rad, Vec2 offset_body_m = {});
};

/// The model of the same camera with its image reduced by an integer factor (pixel i of the
/// reduced image covers pixels factor*i .. factor*i+factor-1 of the full one; pixel centres at
/// integer coordinates): size / factor (rounded down), focal lengths / factor, principal
/// point (c - (factor - 1) / 2) / factor. factor 1 is the model itself.
CameraModel reduced(const CameraModel& cam, int factor);

/// Pixel coordinates (u right, v down), px.
struct Pixel {
  double u{0.0};
  double v{0.0};
};

/// Body-frame surface point (relative to the vehicle origin) -> pixel, for a camera at
/// distance h_m (> 0) below the surface. Inline: vision's tape profiles call it per sample.
inline Pixel project_body(const CameraModel& cam, Vec2 p_body, double h_m) {
  const Vec2 d = p_body - cam.offset_body_m;
  // Looking up: image right is the vehicle's left, image down is backward.
  return {cam.cx_px + cam.fx_px * d.y / h_m, cam.cy_px - cam.fy_px * d.x / h_m};
}
/// Pixel -> body-frame surface point.
inline Vec2 unproject_body(const CameraModel& cam, Pixel px, double h_m) {
  const double xi = -(px.v - cam.cy_px) * h_m / cam.fy_px;
  const double eta = (px.u - cam.cx_px) * h_m / cam.fx_px;
  return cam.offset_body_m + Vec2{xi, eta};
}
/// World surface point -> pixel for a vehicle at pose q.
Pixel project_world(const CameraModel& cam, const Pose2& q, Vec2 p_world, double h_m);
/// Pixel -> world surface point.
Vec2 unproject_world(const CameraModel& cam, const Pose2& q, Pixel px, double h_m);

/// Identifies the intrinsics and offsets of a camera (FNV-1a over their bytes; never 0), so
/// that a receiver can cache what it derives from them (CameraImage.intrinsics_id).
std::uint32_t intrinsics_id(const CameraModel& m);

}  // namespace cohelm::geometry
