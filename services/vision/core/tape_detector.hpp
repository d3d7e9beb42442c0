// Finds the path tape in one upward camera frame and measures where it crosses the
// vehicle's lateral axis through the reference point (the surface point above the
// optical centre): the paper's reference robot, e1 = 0, e2 = d / cos(e3) for a tape at
// perpendicular distance d (frames.hpp, geometry::path_error), and the tape's direction
// there, in the body frame.
//
// Method: colour segmentation (HSV hue window around the tape colour, or an intensity
// window for grayscale frames), a small opening, external contours rejected by size and
// shape (area, 2*area/perimeter ~ tape width, elongation), the contour nearest the
// reference point; then cross-section profiles of that component taken perpendicular to
// the current tangent estimate at stations along it, whose mid-points are fitted with a
// LOCAL tricube-weighted quadratic centreline (in metres, body frame) around the
// crossing; the window is re-centred on the crossing until it settles. e2/e3 come from
// the crossing and the tangent there, so curves do not bias them the way a global line
// fit would. Where the lateral axis crosses the fitted curve twice, the crossing with
// the smaller |e2| is taken, like the ground truth does.
//
// Direction: the tape is not directed in the image. The tangent is oriented closest to
// the prior direction when one is given (the previous estimate), else to the vehicle's
// forward axis (|e3| <= 90 deg).
//
// Ownership / thread-safety: a TapeDetector owns scratch images reused between frames;
// one instance per thread. detect() never throws for any image content.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>

#include <opencv2/core.hpp>

#include "common/geometry/camera.hpp"
#include "services/vision/core/observation.hpp"

namespace cohelm::vision {

class ColourMask;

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
  /// Tape width (from the scenario). Default 0.05, range 0.005..0.5, m.
  double tape_width_m{0.05};
  /// Opening kernel against speckle. Default 3, 0 (off) or odd 3..9, px.
  int open_px{3};
  /// Shortest tape piece kept. Default 0.06, range 0.01..1, m.
  double min_length_m{0.06};
  /// A profile's width may differ from tape_width_m by this fraction. Default 0.25, range 0.1..0.9.
  double width_tol{0.25};
  /// Fit window, +- along the tape from the crossing. Default 0.15, range 0.03..0.5, m.
  double fit_half_length_m{0.15};
  /// Spacing of the profiles. Default 0.01, range 0.002..0.05, m.
  double station_step_m{0.01};
  /// The tape must continue this far on both sides of the crossing (else NO_PATH /
  /// OUT_OF_VIEW): the band at gap edges. Default 0.02, range 0..0.1, m.
  double end_margin_m{0.02};
  /// A tape closer than this to the lateral axis -> LOW_CONFIDENCE: e2 = d / cos(e3)
  /// becomes ill-conditioned. Default 1.309 (75 deg), range 0.5..1.5, rad.
  double max_abs_e3_rad{1.309};
  /// Tricube-weighted (local) fit instead of a plain one. Default true.
  bool weighted_fit{true};
  /// Re-centring passes. Default 6, range 1..20.
  int max_iterations{6};
  /// Fewer good profiles -> LOW_CONFIDENCE. Default 6, range 3..100.
  int min_samples{6};

  // The tunables below are no config keys: their defaults are the tuned values the vision
  // tests and figures rest on. w is the tape width in pixels, L min_length_m in pixels.
  /// A region smaller than this x w x L is no tape candidate. Default 0.5, 1.
  double min_area_frac{0.5};
  /// ... and is counted as a rejected tape-coloured region (reason "no tape-shaped region")
  /// when larger than this x w^2. Default 0.25, 1.
  double rejected_area_frac{0.25};
  /// A region's width estimate 2 area / perimeter must lie in [region_width_min,
  /// region_width_max] x w. Defaults 0.5 and 1.5, 1.
  double region_width_min{0.5};
  double region_width_max{1.5};
  /// Elongation P^2 / (4 area) below this is a blob (a disc has pi; a tape piece ~1.7
  /// widths long has 4). Default 4, 1.
  double min_elongation{4.0};
  /// A profile looks this many tape widths to each side of the expected centreline.
  /// Default 2, 1.
  double profile_half_span_widths{2.0};
  /// Sampling step along a profile. Default 0.5 (sub-pixel edges), px.
  double profile_step_px{0.5};
  /// Issue 13: refine each profile edge on the image's colour interpolated between pixels
  /// (where it leaves the tape window), not on the mask's whole pixels. Default true.
  bool refine_edges_on_image{true};
  /// Outlier gate of the fit: a profile further from the first fit than max(this x RMS,
  /// outlier_min_widths x tape width) is dropped once. Default 3, 1.
  double outlier_rms_factor{3.0};
  /// Floor of that gate, in tape widths. Default 0.15, 1.
  double outlier_min_widths{0.15};
  /// A crossing further than this along the fit is extrapolation, not tape (OUT_OF_VIEW).
  /// Default 1.5, m.
  double max_crossing_m{1.5};
  /// The re-centring stops when it moves the window less than this. Default 0.001, m.
  double settled_shift_m{1e-3};
  /// After max_iterations a window still moving more than this -> LOW_CONFIDENCE ("did not
  /// settle"). Default 0.01, m.
  double unsettled_shift_m{0.01};
  /// Fit residual at which the confidence's fit factor is exp(-1), in tape widths. Default 0.1, 1.
  double confidence_rms_widths{0.1};
  /// Width error (share of tape_width_m) taken as blur, not doubt, in the confidence; below
  /// width_tol. Default 0.1, 1.
  double width_slack{0.1};
};

/// Direction hint for orienting the tangent (the previous estimate).
struct TapePrior {
  bool has_direction{false};
  double e3_rad{0.0};  ///< previous theta_r - theta, rad
};

/// The tape relative to the reference point, body frame (frames.hpp).
struct TapeEstimate {
  /// kOk, kNoPath, kOutOfView, kLowConfidence (kBadFrame / kNoCameraDistance for unusable input).
  ObservationStatus status{ObservationStatus::kNoPath};
  std::string reason;       ///< why not kOk
  double e2_m{0.0};         ///< where the tape centre crosses the lateral axis, > 0 left, m
  double e3_rad{0.0};       ///< direction of the tape there relative to forward, CCW, rad
  double rho_fit_1_m{0.0};  ///< curvature of the fitted centreline there, chosen direction, 1/m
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
  // detect() in named steps; each returns the failed estimate that ends it, or nullopt.
  struct Fit;  // one frame's local fit (tape_detector.cpp)
  /// 1. Tape-coloured pixels into mask_ (colour or intensity window, then the opening).
  void segment(const cv::Mat& image);
  /// 2. The tape-shaped region the lateral axis crosses nearest the reference point
  ///    (else the one nearest it) into sel_, and its seed pixel.
  std::optional<TapeEstimate> select_component(const geometry::CameraModel& cam, double h_m, Fit& fit);
  /// 3. The initial frame from the region's moments, then profiles and the local quadratic
  ///    centreline, re-centred on the crossing with the lateral axis until it settles.
  std::optional<TapeEstimate> fit_centreline(const cv::Mat& image, const geometry::CameraModel& cam,
                                             double h_m, Fit& fit);
  /// 4. Tape present at the crossing (gaps, tape ends, image border) and the fit settled.
  std::optional<TapeEstimate> check_crossing(const Fit& fit) const;
  /// 5. e2, e3 and curvature at the crossing, oriented by the prior; width and confidence.
  TapeEstimate measure(const Fit& fit, const TapePrior& prior) const;

  TapeParams params_;
  std::shared_ptr<const ColourMask> colour_mask_;  ///< the colour window's table (shared)
  cv::Mat mask_, sel_, kernel_;
};

}  // namespace cohelm::vision
