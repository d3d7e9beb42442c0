#include "common/geometry/camera.hpp"

#include <cmath>

namespace cohelm::geometry {

CameraModel reduced(const CameraModel& cam, int factor) {
  if (factor <= 1) return cam;
  const double s = factor;
  CameraModel c = cam;
  c.width_px = cam.width_px / factor;
  c.height_px = cam.height_px / factor;
  c.fx_px = cam.fx_px / s;
  c.fy_px = cam.fy_px / s;
  c.cx_px = (cam.cx_px - 0.5 * (s - 1.0)) / s;
  c.cy_px = (cam.cy_px - 0.5 * (s - 1.0)) / s;
  return c;
}

CameraModel CameraModel::from_fov(int width_px, int height_px, double hfov_rad, Vec2 offset_body_m) {
  CameraModel c;
  c.width_px = width_px;
  c.height_px = height_px;
  c.fx_px = 0.5 * width_px / std::tan(0.5 * hfov_rad);
  c.fy_px = c.fx_px;
  // Pixel centres are at integer coordinates, so the image centre is (w-1)/2.
  c.cx_px = 0.5 * (width_px - 1);
  c.cy_px = 0.5 * (height_px - 1);
  c.offset_body_m = offset_body_m;
  return c;
}

Pixel project_world(const CameraModel& cam, const Pose2& q, Vec2 p_world, double h_m) {
  return project_body(cam, world_to_body(q, p_world), h_m);
}

Vec2 unproject_world(const CameraModel& cam, const Pose2& q, Pixel px, double h_m) {
  return body_to_world(q, unproject_body(cam, px, h_m));
}

std::uint32_t intrinsics_id(const CameraModel& m) {
  std::uint32_t h = 2166136261u;
  auto mix = [&](const void* p, std::size_t n) {
    const auto* b = static_cast<const unsigned char*>(p);
    for (std::size_t i = 0; i < n; ++i) h = (h ^ b[i]) * 16777619u;
  };
  const double d[] = {m.fx_px, m.fy_px, m.cx_px, m.cy_px, m.offset_body_m.x, m.offset_body_m.y};
  mix(&m.width_px, sizeof m.width_px);
  mix(&m.height_px, sizeof m.height_px);
  mix(d, sizeof d);
  return h == 0 ? 1 : h;
}

}  // namespace cohelm::geometry
