// A minimal painter of upward camera frames for the vision tests that must not depend
// on the simulator's renderer: a tape polygon along a geometry::Path (with gaps),
// tag36h11 bitmaps, dark discs, noise. Geometry goes through geometry::project_world
// only, so it shares the frames.hpp conventions with everything else. Test code.
#pragma once

#include <cstdint>
#include <vector>

#include <opencv2/core.hpp>

#include "common/geometry/camera.hpp"
#include "common/geometry/path.hpp"

namespace cohelm::vision::test {

struct PaintedTag {
  int id{0};
  geometry::Vec2 center;
  double yaw_rad{0.0};  ///< a vehicle heading along yaw sees the tag upright
  double size_m{0.1};   ///< edge of the black square, m
};

struct PaintedDisc {
  geometry::Vec2 center;
  double radius_m{0.1};
};

struct SyntheticScene {
  geometry::Path path;
  double tape_width_m{0.05};
  std::vector<std::pair<double, double>> gaps;  ///< [s_start, s_end), m
  std::vector<PaintedTag> tags;
  std::vector<PaintedDisc> discs;
  cv::Scalar tape_bgr{40, 40, 210};
  cv::Scalar background_bgr{225, 205, 180};
  cv::Scalar disc_bgr{35, 35, 35};
  double noise_sigma{2.0};  ///< grey levels
  double blur_sigma_px{0.6};
};

/// Paints the view from pose q with the camera h_m below the surface (CV_8UC3).
cv::Mat paint(const SyntheticScene& scene, const geometry::CameraModel& cam, const geometry::Pose2& q,
              double h_m, std::uint64_t seed);

}  // namespace cohelm::vision::test
