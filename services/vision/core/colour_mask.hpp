// The tape-colour mask of a BGR frame in one pass over its pixels: a bit per 24-bit colour,
// computed once by OpenCV itself (cvtColor BGR -> HSV_FULL, then the hue / saturation /
// value window) for all 2^24 colours, so the mask is the one cvtColor + inRange gives, bit
// for bit, without the HSV image and the two inRange passes of a window that wraps through
// red (0.74 ms of 640x480 against 0.3 ms).
//
// Ownership / thread-safety: a ColourMask is immutable after construction and shared
// (for_colour() keeps one per distinct window for the whole process, 2 MiB each, so the
// lockstep study's many pipelines build it once); apply() is thread-safe.
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include <opencv2/core.hpp>

namespace cohelm::vision {

struct TapeColour;

/// The reference: cvtColor BGR -> HSV_FULL and the window of `c` (two inRange when it wraps
/// through hue 0). hsv and mask2 are scratch images.
void hsv_window_mask(const cv::Mat& bgr, const TapeColour& c, cv::Mat& hsv, cv::Mat& mask2, cv::Mat& mask);

class ColourMask {
 public:
  /// The shared table of this window (built on first use: about 30-60 ms).
  static std::shared_ptr<const ColourMask> for_colour(const TapeColour& c);

  explicit ColourMask(const TapeColour& c);

  /// mask := 255 where the CV_8UC3 BGR pixel is inside the window, else 0 (CV_8UC1, same size).
  void apply(const cv::Mat& bgr, cv::Mat& mask) const;

  /// Whether the colour (8-bit B, G, R) is inside the window (what apply() writes as 255).
  bool contains(std::uint8_t b, std::uint8_t g, std::uint8_t r) const {
    const std::uint32_t k = (std::uint32_t{b} << 16) | (std::uint32_t{g} << 8) | std::uint32_t{r};
    return ((bits_[k >> 6] >> (k & 63u)) & 1u) != 0;
  }

 private:
  std::vector<std::uint64_t> bits_;  ///< bit (b << 16 | g << 8 | r)
};

}  // namespace cohelm::vision
