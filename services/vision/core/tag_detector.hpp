// AprilTag (tag36h11) detection with libapriltag, behind a small RAII handle so that the
// C library's detector and family objects cannot leak or be shared by accident.
//
// Ownership / thread-safety: a TagDetector owns one apriltag_detector_t and one family;
// it is move-only and NOT thread-safe (the C detector keeps scratch state). Use one per
// thread. detect() never throws.
#pragma once

#include <array>
#include <memory>
#include <vector>

#include <opencv2/core.hpp>

#include "common/geometry/camera.hpp"

namespace cohelm::vision {

struct TagParams {
  double quad_decimate{2.0};  ///< quad search on an image decimated by this, default 2, range 1..4
  double quad_sigma{0.0};     ///< Gaussian blur before the quad search, default 0, range 0..2, px
  int min_white_black_diff{
      20};  ///< contrast needed for a quad edge, default 20 (library: 5), range 5..100, grey levels.
            ///< The tags are printed black on white; a higher value keeps sensor
            ///< noise from producing thousands of candidate segments (10x faster).
  int max_hamming{1};                ///< bit errors corrected, default 1, range 0..2
  double min_decision_margin{20.0};  ///< weaker decodes are dropped, default 20, range 0..255
  bool refine_edges{true};           ///< snap quad edges to the full-resolution gradient, default true
};

/// One detected tag.
struct TagDetection {
  int id{-1};
  int hamming{0};
  double decision_margin{0.0};
  geometry::Pixel center;
  std::array<geometry::Pixel, 4> corners;  ///< libapriltag order (counter-clockwise in the image)
};

class TagDetector {
 public:
  explicit TagDetector(const TagParams& params);
  ~TagDetector();
  TagDetector(TagDetector&&) noexcept;
  TagDetector& operator=(TagDetector&&) noexcept;
  TagDetector(const TagDetector&) = delete;
  TagDetector& operator=(const TagDetector&) = delete;

  /// gray: CV_8UC1. Returns the accepted detections, sorted by id, in gray's pixels.
  /// reduced_by: gray is the frame the parameters were tuned for, reduced by this factor
  /// (1 or 2): the quad search then decimates by quad_decimate / reduced_by (at least 1),
  /// so it searches the same grid.
  std::vector<TagDetection> detect(const cv::Mat& gray, int reduced_by = 1);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  TagParams params_;
};

}  // namespace cohelm::vision
