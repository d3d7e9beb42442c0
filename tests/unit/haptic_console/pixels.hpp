// Pixel counts the display tests assert on (unit tests on render(), integration tests on
// screenshots).
#pragma once

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

namespace cohelm::testing {

/// Share of r's pixels that are exactly colour c.
inline double share_of(const cv::Mat& img, const cv::Rect& r, const cv::Scalar& c) {
  cv::Mat mask;
  cv::inRange(img(r), c, c, mask);
  return static_cast<double>(cv::countNonZero(mask)) / r.area();
}

/// Pixels of r within tol of colour c in every channel (anti-aliased text).
inline int near_colour(const cv::Mat& img, const cv::Rect& r, const cv::Scalar& c, int tol) {
  cv::Mat mask;
  cv::inRange(img(r), c - cv::Scalar(tol, tol, tol), c + cv::Scalar(tol, tol, tol), mask);
  return cv::countNonZero(mask);
}

/// Pixels of r brighter (grey) than `level`: text over the HUD's shaded boxes.
inline int bright(const cv::Mat& img, const cv::Rect& r, int level = 120) {
  cv::Mat g, mask;
  cv::cvtColor(img(r), g, cv::COLOR_BGR2GRAY);
  cv::threshold(g, mask, level, 255, cv::THRESH_BINARY);
  return cv::countNonZero(mask);
}

}  // namespace cohelm::testing
