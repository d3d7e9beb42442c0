#include "synthetic_scene.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>

#include <opencv2/imgproc.hpp>

extern "C" {
#include <apriltag/apriltag.h>
#include <apriltag/tag36h11.h>
}

namespace cohelm::vision::test {
namespace {

constexpr int kShift = 8;  // sub-pixel bits for the OpenCV polygon fill
constexpr double kScale = 256.0;

cv::Point fixed(geometry::Pixel p) {
  return {static_cast<int>(std::lround(p.u * kScale)), static_cast<int>(std::lround(p.v * kScale))};
}

bool in_gap(const SyntheticScene& sc, double s) {
  return std::any_of(sc.gaps.begin(), sc.gaps.end(),
                     [s](const auto& g) { return s >= g.first && s < g.second; });
}

}  // namespace

cv::Mat paint(const SyntheticScene& sc, const geometry::CameraModel& cam, const geometry::Pose2& q,
              double h_m, std::uint64_t seed) {
  cv::Mat img(cam.height_px, cam.width_px, CV_8UC3, sc.background_bgr);
  const auto px = [&](geometry::Vec2 w) { return fixed(geometry::project_world(cam, q, w, h_m)); };

  // Tape: short quads between consecutive stations, each exactly tape_width_m wide.
  const double ds = 0.004;
  const double half = 0.5 * sc.tape_width_m;
  for (double s = 0.0; s < sc.path.length(); s += ds) {
    const double s1 = std::min(s + ds, sc.path.length());
    const double mid = 0.5 * (s + s1);
    if (in_gap(sc, mid)) continue;
    const geometry::Pose2 a = sc.path.pose_at(s);
    const geometry::Pose2 b = sc.path.pose_at(s1 + 0.0005);  // a hair of overlap hides seams
    const geometry::Vec2 na{-std::sin(a.theta), std::cos(a.theta)};
    const geometry::Vec2 nb{-std::sin(b.theta), std::cos(b.theta)};
    const cv::Point poly[4] = {px(a.position() + half * na), px(b.position() + half * nb),
                               px(b.position() - half * nb), px(a.position() - half * na)};
    // LINE_8: OpenCV's anti-aliased fill grows polygons by about a pixel.
    cv::fillConvexPoly(img, poly, 4, sc.tape_bgr, cv::LINE_8, kShift);
  }

  for (const PaintedDisc& d : sc.discs) {
    const geometry::Pixel c = geometry::project_world(cam, q, d.center, h_m);
    cv::circle(img, fixed(c), static_cast<int>(d.radius_m * cam.fx_px / h_m * kScale), sc.disc_bgr,
               cv::FILLED, cv::LINE_AA, kShift);
  }

  apriltag_family_t* fam = tag36h11_create();
  for (const PaintedTag& t : sc.tags) {
    image_u8_t* bm = apriltag_to_image(fam, t.id);
    const int n = bm->width;  // total_width cells, white ring included
    const double cell = t.size_m / fam->width_at_border;
    for (int r = 0; r < n; ++r) {
      for (int c = 0; c < n; ++c) {
        const std::uint8_t v = bm->buf[r * bm->stride + c];
        // Cell (c, r): column toward the viewer's image right (vehicle left), row toward
        // the image bottom (vehicle backward), for a vehicle heading along yaw.
        const auto corner = [&](double cc, double rr) {
          const geometry::Vec2 body{-(rr - 0.5 * n) * cell, (cc - 0.5 * n) * cell};
          return px(t.center + geometry::rotate(body, t.yaw_rad));
        };
        const cv::Point poly[4] = {corner(c, r), corner(c + 1, r), corner(c + 1, r + 1), corner(c, r + 1)};
        cv::fillConvexPoly(img, poly, 4, cv::Scalar(v, v, v), cv::LINE_8, kShift);
      }
    }
    // libapriltag 3.3 does not export image_u8_destroy; apriltag_to_image allocates the
    // struct and its buffer with calloc.
    std::free(bm->buf);
    std::free(bm);
  }
  tag36h11_destroy(fam);

  if (sc.blur_sigma_px > 0.0) cv::GaussianBlur(img, img, cv::Size(0, 0), sc.blur_sigma_px);
  if (sc.noise_sigma > 0.0) {
    cv::Mat noise(img.size(), CV_16SC3);
    cv::RNG rng(seed);
    rng.fill(noise, cv::RNG::NORMAL, 0.0, sc.noise_sigma);
    cv::Mat acc;
    img.convertTo(acc, CV_16SC3);
    acc += noise;
    acc.convertTo(img, CV_8UC3);
  }
  return img;
}

}  // namespace cohelm::vision::test
