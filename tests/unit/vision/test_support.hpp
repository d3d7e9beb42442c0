// Shared helpers of the vision tests: the default camera, JPEG bytes, frame views,
// vehicle poses placed at a wanted (e2, e3) from a path point. Test code.
#pragma once

#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include <opencv2/imgcodecs.hpp>

#include "common/geometry/camera.hpp"
#include "common/geometry/path.hpp"
#include "services/vision/core/frame_decoder.hpp"

namespace cohelm::vision::test {

inline constexpr double kDeg = geometry::kPi / 180.0;
inline constexpr double kH = 0.7;  // camera below the surface, m

inline geometry::CameraModel default_camera(geometry::Vec2 offset = {}, int w = 640, int h = 480) {
  return geometry::CameraModel::from_fov(w, h, 80.0 * kDeg, offset);
}

inline std::vector<std::uint8_t> to_jpeg(const cv::Mat& img, int quality = 90) {
  std::vector<std::uint8_t> out;
  cv::imencode(".jpg", img, out, {cv::IMWRITE_JPEG_QUALITY, quality});
  return out;
}

inline FrameView jpeg_view(const std::vector<std::uint8_t>& bytes) {
  return FrameView{bytes, Encoding::kJpeg, 0, 0};
}

inline FrameView bgr_view(const cv::Mat& img) {
  return FrameView{std::span<const std::uint8_t>(img.data, img.total() * img.elemSize()), Encoding::kBgr8,
                   img.cols, img.rows};
}

/// Vehicle pose whose REFERENCE point (the surface point above the optical centre,
/// cam.offset_body_m) sees the path point at arc length s with lateral error e2 (> 0:
/// path to the left) and heading error e3 = theta_r - theta.
inline geometry::Pose2 pose_for(const geometry::Path& path, double s, double e2, double e3,
                                geometry::Vec2 offset = {}) {
  const geometry::Pose2 p = path.pose_at(s);
  // The reference point sits e2 to the RIGHT of the path point, measured along the
  // vehicle's lateral axis, so that world_to_body gives (0, e2) for the path point.
  const double th = p.theta - e3;
  const geometry::Vec2 ref = p.position() - geometry::rotate({0.0, e2}, th);
  const geometry::Vec2 veh = ref - geometry::rotate(offset, th);
  return {veh.x, veh.y, th};
}

/// The pose of the reference point itself (what the ground truth is computed for).
inline geometry::Pose2 reference_pose(const geometry::Pose2& q, geometry::Vec2 offset) {
  const geometry::Vec2 r = geometry::body_to_world(q, offset);
  return {r.x, r.y, q.theta};
}

}  // namespace cohelm::vision::test
