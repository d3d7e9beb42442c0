#include "services/vision/core/colour_mask.hpp"

#include <cmath>
#include <map>
#include <mutex>
#include <tuple>

#include <opencv2/imgproc.hpp>

#include "services/vision/core/tape_detector.hpp"

namespace cohelm::vision {

void hsv_window_mask(const cv::Mat& bgr, const TapeColour& c, cv::Mat& hsv, cv::Mat& mask2, cv::Mat& mask) {
  // The _FULL variant maps hue to 0..255, finer than 0..180 and without wrap surprises.
  cv::cvtColor(bgr, hsv, cv::COLOR_BGR2HSV_FULL);
  const auto to_h = [](double deg) {
    double d = std::fmod(deg, 360.0);
    if (d < 0.0) d += 360.0;
    return d * 256.0 / 360.0;
  };
  const double lo = to_h(c.hue_center_deg - c.hue_halfwidth_deg);
  const double hi = to_h(c.hue_center_deg + c.hue_halfwidth_deg);
  if (lo <= hi) {
    cv::inRange(hsv, cv::Scalar(std::ceil(lo), c.sat_min, c.val_min), cv::Scalar(std::floor(hi), 255, 255),
                mask);
  } else {  // the window wraps through hue 0 (red)
    cv::inRange(hsv, cv::Scalar(std::ceil(lo), c.sat_min, c.val_min), cv::Scalar(255, 255, 255), mask);
    cv::inRange(hsv, cv::Scalar(0, c.sat_min, c.val_min), cv::Scalar(std::floor(hi), 255, 255), mask2);
    cv::bitwise_or(mask, mask2, mask);
  }
}

ColourMask::ColourMask(const TapeColour& c) : bits_((1u << 24) / 64, 0) {
  // One 256 x 256 image per blue value: row g, column r.
  cv::Mat bgr(256, 256, CV_8UC3);
  cv::Mat hsv;
  cv::Mat mask;
  cv::Mat mask2;
  for (int b = 0; b < 256; ++b) {
    for (int g = 0; g < 256; ++g) {
      auto* row = bgr.ptr<cv::Vec3b>(g);
      for (int r = 0; r < 256; ++r)
        row[r] = cv::Vec3b(static_cast<uchar>(b), static_cast<uchar>(g), static_cast<uchar>(r));
    }
    hsv_window_mask(bgr, c, hsv, mask2, mask);
    for (int g = 0; g < 256; ++g) {
      const std::uint8_t* m = mask.ptr<std::uint8_t>(g);
      for (int r = 0; r < 256; ++r) {
        if (m[r] == 0) continue;
        const std::uint32_t k = (static_cast<std::uint32_t>(b) << 16) | (static_cast<std::uint32_t>(g) << 8) |
                                static_cast<std::uint32_t>(r);
        bits_[k >> 6] |= std::uint64_t{1} << (k & 63u);
      }
    }
  }
}

std::shared_ptr<const ColourMask> ColourMask::for_colour(const TapeColour& c) {
  using Key = std::tuple<double, double, int, int>;
  static std::mutex mu;
  static std::map<Key, std::shared_ptr<const ColourMask>> cache;
  const Key key{c.hue_center_deg, c.hue_halfwidth_deg, c.sat_min, c.val_min};
  const std::lock_guard<std::mutex> lock(mu);
  auto& slot = cache[key];
  if (!slot) slot = std::make_shared<const ColourMask>(c);
  return slot;
}

void ColourMask::apply(const cv::Mat& bgr, cv::Mat& mask) const {
  CV_Assert(bgr.type() == CV_8UC3);
  mask.create(bgr.size(), CV_8UC1);
  const std::uint64_t* bits = bits_.data();
  for (int y = 0; y < bgr.rows; ++y) {
    const std::uint8_t* p = bgr.ptr<std::uint8_t>(y);
    std::uint8_t* m = mask.ptr<std::uint8_t>(y);
    for (int x = 0; x < bgr.cols; ++x, p += 3) {
      const std::uint32_t k = (static_cast<std::uint32_t>(p[0]) << 16) |
                              (static_cast<std::uint32_t>(p[1]) << 8) | static_cast<std::uint32_t>(p[2]);
      m[x] = static_cast<std::uint8_t>(0u - static_cast<std::uint8_t>((bits[k >> 6] >> (k & 63u)) & 1u));
    }
  }
}

}  // namespace cohelm::vision
