// What the vision core reports for one camera frame: the C++ mirror of
// cohelm::perception::PathObservation (idl/perception.idl) without any DDS type, so
// that the core stays free of middleware. The node copies these fields into the IDL
// struct and adds the stamps, the frame seq and the latency. Value types.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace cohelm::vision {

/// Mirrors perception::ObservationStatus value for value (same order, same meaning).
enum class ObservationStatus : std::uint8_t {
  kOk = 0,                ///< the path passes the reference point; e2, e3, rho are valid
  kNoPath = 1,            ///< no tape at the reference point (a gap, or off the path)
  kOutOfView = 2,         ///< tape visible, but its part beside the reference point is outside the image
  kBadFrame = 3,          ///< the frame could not be decoded or was rejected
  kLowConfidence = 4,     ///< tape found but the fit is not trustworthy
  kNoCameraDistance = 5,  ///< the distance camera -> surface is unknown or not usable
};

/// Short stable name of a status ("OK", "NO_PATH", ...), for logs and reports.
std::string_view to_string(ObservationStatus s);

/// One frame's observation. All angles in the frames.hpp convention.
struct Observation {
  bool valid{false};                                       ///< e2, e3, rho may be used
  ObservationStatus status{ObservationStatus::kBadFrame};  ///< kOk exactly when valid
  std::string reason;        ///< human-readable cause when not valid, empty when valid
  double e2_m{0.0};          ///< lateral error where the path crosses the eta axis, > 0: path to the left, m
  double e3_rad{0.0};        ///< theta_r - theta in [-pi, pi), > 0: path heads CCW of the vehicle, rad
  double rho_1_m{0.0};       ///< curvature at the reference point, > 0 turns left, 1/m
  bool rho_from_tag{false};  ///< rho comes from an AprilTag passed earlier (else the fallback)
  double confidence{0.0};    ///< 0 (none) .. 1 (clean fit)
  int last_tag_id{-1};       ///< last AprilTag whose curvature was applied, -1 when none yet
  std::vector<int> tag_ids;  ///< tag36h11 ids detected in this frame (empty on frames without detection)
  bool tags_run{false};      ///< the tag detector ran on this frame (it may run every Nth frame)

  // Diagnostics, not in the IDL: useful for tests, tuning and the recorder.
  double rho_fit_1_m{0.0};   ///< curvature of the local quadratic fit, 1/m (0 when no fit)
  double tape_width_m{0.0};  ///< median measured tape width, m (0 when no fit)
  double fit_rms_m{0.0};     ///< RMS residual of the centreline fit, m
};

}  // namespace cohelm::vision
