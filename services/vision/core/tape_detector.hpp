// Finds the path tape in one upward camera frame and measures where it passes the
// vehicle's reference point (the surface point above the optical centre) and in which
// direction, in the body frame of frames.hpp.
//
// Method: colour segmentation (HSV hue window around the tape colour, or an intensity
// window for grayscale frames), a small opening, external contours rejected by size and
// shape (area, 2*area/perimeter ~ tape width, elongation), the contour nearest the
// reference point; then cross-section profiles of that component taken perpendicular to
// the current tangent estimate at stations along it, whose mid-points are fitted with a
// LOCAL quadratic centreline (in metres, body frame) around the foot of the reference
// point on the tape; the window is re-centred on the foot until it settles. e2/e3 come
// from the foot and the tangent there, so curves do not bias them the way a global line
// fit would.
//
// Direction: the tape is not directed in the image. The tangent is oriented closest to
// the prior direction when one is given (the previous estimate), else to the vehicle's
// forward axis (|e3| <= 90 deg).
//
// Ownership / thread-safety: a TapeDetector owns scratch images reused between frames;
// one instance per thread. detect() never throws for any image content.
#pragma once

#include <cstdint>
#include <string>

#include <opencv2/core.hpp>

#include "common/geometry/camera.hpp"
#include "services/vision/core/observation.hpp"

namespace cohelm::vision {

/// Which pixels are tape.
struct TapeColour {
  double hue_center_deg{0.0};      ///< tape hue, default 0 (red), range [0, 360), deg
  double hue_halfwidth_deg{20.0};  ///< accepted hue +- this, default 20, range 2..90, deg
  int sat_min{100};                ///< minimum HSV saturation, default 100, range 0..255
  int val_min{60};                 ///< minimum HSV value, default 60, range 0..255
  int gray_min{40};                ///< GRAY8 frames only: tape intensity >= this, default 40, range 0..255
  int gray_max{130};               ///< GRAY8 frames only: tape intensity <= this, default 130, range 0..255

  /// The window for a tape of this colour (8-bit B, G, R, as the scenario gives it):
  /// its hue +- 20 deg, saturation >= half of its own, value >= 0.3 of its own, and for
  /// gray frames its luma +- 45.
  static TapeColour from_bgr(std::uint8_t b, std::uint8_t g, std::uint8_t r);
};

struct TapeParams {
  TapeColour colour;
  double tape_width_m{0.05};  ///< tape width (from the scenario), default 0.05, range 0.005..0.5, m
  int open_px{3};             ///< opening kernel against speckle, default 3, 0 (off) or odd 3..9, px
  double min_length_m{0.06};  ///< shortest tape piece kept, default 0.06, range 0.01..1, m
  double width_tol{0.25};  ///< a profile's width may differ from tape_width_m by this fraction, default 0.25,
                           ///< range 0.1..0.9
  double fit_half_length_m{
      0.15};  ///< fit window, +- along the tape from the foot, default 0.15, range 0.03..0.5, m
  double station_step_m{0.01};  ///< spacing of the profiles, default 0.01, range 0.002..0.05, m
  double end_margin_m{
      0.02};  ///< the tape must continue this far on both sides of the foot, default 0.02, range 0..0.1, m
  bool weighted_fit{true};  ///< tricube-weighted (local) fit instead of a plain one, default true
  int max_iterations{4};    ///< re-centring passes, default 4, range 1..10
  int min_samples{6};       ///< fewer good profiles -> LOW_CONFIDENCE, default 6, range 3..100
};

/// Direction hint for orienting the tangent (the previous estimate).
struct TapePrior {
  bool has_direction{false};
  double e3_rad{0.0};  ///< previous theta_r - theta, rad
};

/// The tape relative to the reference point, body frame (frames.hpp).
struct TapeEstimate {
  ObservationStatus status{ObservationStatus::kNoPath};  ///< kOk, kNoPath, kOutOfView or kLowConfidence
  std::string reason;                                    ///< why not kOk
  double e1_m{0.0};         ///< forward offset of the foot from the reference point, m
  double e2_m{0.0};         ///< lateral offset of the foot (closest tape point), > 0 left, m
  double e3_rad{0.0};       ///< direction of the tape at the foot relative to forward, CCW, rad
  double rho_fit_1_m{0.0};  ///< curvature of the fitted centreline at the foot, in the chosen direction, 1/m
  double confidence{0.0};   ///< 0..1: profile coverage x fit residual x width agreement
  double width_m{0.0};      ///< median profile width, m
  double rms_m{0.0};        ///< RMS residual of the centreline fit, m
  int samples{0};           ///< profiles used in the final fit
};

class TapeDetector {
 public:
  explicit TapeDetector(const TapeParams& params);

  /// image: CV_8UC3 BGR or CV_8UC1 gray of cam.width_px x cam.height_px (the caller
  /// checks); h_m: camera -> surface distance, > 0, m.
  TapeEstimate detect(const cv::Mat& image, const geometry::CameraModel& cam, double h_m,
                      const TapePrior& prior);

  const TapeParams& params() const { return params_; }

 private:
  TapeParams params_;
  cv::Mat hsv_, mask_, mask2_, sel_, kernel_;
};

}  // namespace cohelm::vision
