// The one-pass colour table gives the mask of cvtColor HSV_FULL + inRange bit for bit: on
// every colour of the cube for the deploy window (red, wrapping through hue 0) and on a
// window that does not wrap, and on a frame with odd width and a row stride (a ROI).
#include <gtest/gtest.h>

#include <cstdint>

#include <opencv2/imgproc.hpp>

#include "services/vision/core/colour_mask.hpp"
#include "services/vision/core/tape_detector.hpp"

namespace cohelm::vision {
namespace {

// All 2^24 colours as a 4096 x 4096 image.
cv::Mat colour_cube() {
  cv::Mat img(4096, 4096, CV_8UC3);
  for (int y = 0; y < img.rows; ++y) {
    auto* row = img.ptr<cv::Vec3b>(y);
    for (int x = 0; x < img.cols; ++x) {
      const std::uint32_t k = static_cast<std::uint32_t>(y) * 4096u + static_cast<std::uint32_t>(x);
      row[x] = cv::Vec3b(static_cast<uchar>(k >> 16), static_cast<uchar>(k >> 8), static_cast<uchar>(k));
    }
  }
  return img;
}

void expect_same_as_opencv(const TapeColour& c, const cv::Mat& img) {
  cv::Mat hsv, m2, want, got;
  hsv_window_mask(img, c, hsv, m2, want);
  ColourMask::for_colour(c)->apply(img, got);
  ASSERT_EQ(got.size(), want.size());
  ASSERT_EQ(got.type(), CV_8UC1);
  EXPECT_EQ(cv::countNonZero(got != want), 0);
  EXPECT_GT(cv::countNonZero(want), 0);
}

TEST(ColourMask, EqualsCvtColorAndInRangeOnEveryColour) {
  const cv::Mat cube = colour_cube();
  expect_same_as_opencv(TapeColour::from_bgr(40, 40, 210), cube);  // deploy tape: wraps through 0
  TapeColour green;
  green.hue_center_deg = 120.0;
  green.hue_halfwidth_deg = 15.0;
  green.sat_min = 60;
  green.val_min = 30;
  expect_same_as_opencv(green, cube);
}

TEST(ColourMask, HonoursRowStrideAndOddWidths) {
  const cv::Mat cube = colour_cube();
  const cv::Mat roi = cube(cv::Rect(3, 5, 637, 211));  // not continuous
  ASSERT_FALSE(roi.isContinuous());
  expect_same_as_opencv(TapeColour::from_bgr(40, 40, 210), roi);
}

TEST(ColourMask, IsSharedPerWindow) {
  const TapeColour c = TapeColour::from_bgr(40, 40, 210);
  EXPECT_EQ(ColourMask::for_colour(c).get(), ColourMask::for_colour(c).get());
  TapeColour d = c;
  d.sat_min += 1;
  EXPECT_NE(ColourMask::for_colour(c).get(), ColourMask::for_colour(d).get());
}

}  // namespace
}  // namespace cohelm::vision
