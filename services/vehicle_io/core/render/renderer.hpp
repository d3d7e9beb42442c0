// The simulator's camera: what the upward-looking camera of the vehicle sees of the pool
// surface (path tape with its gaps, AprilTags printed face down, targets with slits, the lit
// surface and the dark walls beyond it), with lighting variation, blur and sensor noise.
//
// The surface is drawn once, at construction, into a top-down texture of the pool; a frame
// is an affine warp of that texture into the camera (the camera looks straight up at a plane
// parallel to its sensor, so the homography of geometry::project_world is affine), then
// blur, brightness variation and noise, all seeded. Pure: no clock, no I/O, no globals.
//
// Thread-safety: a SurfaceRenderer is immutable after construction; render() is const and
// may be called from several threads at once with different output images.
#pragma once

#include <cstdint>
#include <vector>

#include <opencv2/core.hpp>

#include "common/geometry/camera.hpp"
#include "common/geometry/se2.hpp"
#include "common/scenario/scenario.hpp"

namespace cohelm::vehicle_io {

struct RenderOptions {
  /// Resolution of the pre-rendered surface, px/m. Default 500, range [100, 2000]. At the
  /// default camera (640 px over 80 deg, 0.7 m below the surface) one image pixel covers
  /// 1.8 mm, so 500 px/m (2 mm) is about one texel per pixel; memory grows with its square
  /// (5.4 x 2.7 m at 500 px/m: 11 MB).
  double texture_px_per_m = 500;
  /// Standard deviation of the additive Gaussian sensor noise, grey levels (8 bit), drawn
  /// in whole grey levels. Default 2.0, range [0, 50]; 0 turns noise off.
  double noise_sigma = 2.0;
  /// Standard deviation of the Gaussian blur of the optics, image px. Default 0.6,
  /// range [0, 5]; 0 turns blur off. Kernel radius max(1, round(2 sigma)) px.
  double blur_sigma_px = 0.6;
  /// Per-frame lighting variation, fraction of the brightness. Default 0.1, range [0, 0.5].
  /// Each frame draws a global gain in [1 - v, 1 + v] and a linear gradient that changes
  /// the gain by up to +-v/2 from the image centre to its corners (light from one side).
  double brightness_variation = 0.1;
  /// Static low-frequency brightness texture of the pool surface (ripples, uneven light),
  /// fraction of the background brightness. Default 0.08, range [0, 0.5].
  double background_texture_amplitude = 0.08;
  /// Feature size of that texture, m. Default 0.35, range [0.05, 5].
  double background_texture_scale_m = 0.35;
  /// Seed of the static background texture (the frame noise has its own seed per frame).
  /// Default 1, any value.
  std::uint64_t texture_seed = 1;
  /// Width of a target's radial slit as a fraction of its radius. Default 0.22, range (0, 1].
  double slit_width_fraction = 0.22;
  /// Slits run from the rim inward to this fraction of the radius. Default 0.3, range [0, 1).
  double slit_inner_fraction = 0.3;
};

class SurfaceRenderer {
 public:
  /// Draws the surface texture (~0.1-0.3 s for the u_path pool at 500 px/m). Throws
  /// std::invalid_argument for options out of range, a camera without positive focal
  /// lengths and size, or a tag family libapriltag does not provide.
  SurfaceRenderer(const scenario::Scenario& sc, const geometry::CameraModel& cam, const RenderOptions& opt);

  /// Renders the upward view from pose q (vehicle pose, frames.hpp) with the camera h_m
  /// below the surface into out (CV_8UC3 BGR, cam.height_px x cam.width_px; reallocated
  /// only if its size or type differ). seed makes the noise and the brightness variation
  /// reproducible: the same (q, h_m, seed) gives the same bytes. Throws
  /// std::invalid_argument if h_m is not a positive finite number or q is not finite.
  void render(const geometry::Pose2& q, double h_m, std::uint64_t seed, cv::Mat& out) const;

  const geometry::CameraModel& camera() const { return cam_; }
  const RenderOptions& options() const { return opt_; }
  /// The top-down surface texture (CV_8UC3 BGR; row 0 is the pool's far side y = pool_y_m,
  /// column 0 is x = 0; mirrored against the camera's view), e.g. for a map display.
  const cv::Mat& texture() const { return texture_; }
  /// World point -> texture coordinates (OpenCV convention: pixel centres at integers).
  cv::Point2d world_to_texture(geometry::Vec2 p) const;

 private:
  geometry::CameraModel cam_;
  RenderOptions opt_;
  cv::Mat texture_;
  cv::Scalar wall_;
  double x0_m_{0.0};  // world x of the texture's left edge
  double y1_m_{0.0};  // world y of the texture's top edge
  // Unit Gaussian noise, pre-drawn: drawing fresh normals per pixel would cost more than
  // the warp itself. Frames pick seeded offsets into it.
  std::vector<std::int16_t> noise_;
};

/// JPEG-encodes a CV_8UC3 (BGR) or CV_8UC1 image at quality 1..100 into out (cleared
/// first). Returns false, leaving out empty, for an empty image, another type, a quality
/// out of range or an encoder error.
bool encode_jpeg(const cv::Mat& bgr, int quality, std::vector<std::uint8_t>& out);

}  // namespace cohelm::vehicle_io
