// Plain input and output types of the control core, mirroring idl/control.idl and the
// fields of idl/input.idl and idl/perception.idl that the core uses. No DDS here:
// the node copies between these and the generated types. The enumerators are in the
// IDL's order so that the node can static_cast (and should static_assert the count).
// Value types, thread-compatible.
#pragma once

#include <cstdint>
#include <optional>

#include "common/geometry/se2.hpp"

namespace cohelm::control {

/// cohelm::control::Mode.
enum class Mode : std::uint8_t { kMc, kCc };

/// cohelm::control::AssistReason.
enum class AssistReason : std::uint8_t {
  kActive,       ///< the assistance acts
  kManualMode,   ///< off: mode is MC
  kPathInvalid,  ///< off: vision reports no valid path
  kPathStale,    ///< off: no fresh path observation
  kOperatorOff,  ///< off: the operator holds it off
  kDeadman,      ///< off, command zero: operator input stale or device not ok
  kNoVehicle     ///< off: no fresh vehicle state
};

/// cohelm::operator_::ModeRequest.
enum class ModeRequest : std::uint8_t { kNone, kMc, kCc };

/// Operator input (from OperatorInput). stamp_ns is on the clock of step()'s now_ns;
/// the node may pass its reception time instead of the sender's stamp to be immune to
/// clock skew between machines.
struct OperatorSample {
  std::int64_t stamp_ns{0};
  double stick_x{0.0};     ///< longitudinal axis, -1 .. 1, 1 (checked, not used)
  double phi_y_rad{0.0};   ///< lateral stick angle, > 0 left, rad
  double speed_m_s{0.0};   ///< V, signed (< 0 reversing), m/s
  bool assist_off{false};  ///< the operator holds the assistance off
  ModeRequest mode_request{ModeRequest::kNone};
  bool device_ok{true};  ///< false is treated as a dead man
};

/// Path observation (from PathObservation). When valid is false, e2/e3/rho are ignored
/// (and not checked).
struct PathSample {
  std::int64_t stamp_ns{0};
  bool valid{false};
  double e2_m{0.0};     ///< lateral error, > 0 path to the left, m
  double e3_rad{0.0};   ///< heading error theta_r - theta, rad
  double rho_1_m{0.0};  ///< curvature at the reference point, > 0 turns left, 1/m
};

/// Vehicle state presence (from VehicleState); the law itself does not need it.
struct VehicleSample {
  std::int64_t stamp_ns{0};
  /// Heading theta (vehicle/state yaw_rad: CCW, any fixed frame), rad. The current
  /// estimate (issue 15) is kept in that frame and turned into the body frame with it.
  double yaw_rad{0.0};
};

/// The latest sample of each input; empty until the first one arrives. The core keeps
/// no copy between cycles: pass the latest every cycle.
struct ControlInputs {
  std::optional<OperatorSample> op;
  std::optional<PathSample> path;
  std::optional<VehicleSample> vehicle;
};

/// VelocityCommand without stamp, seq and depth (the node adds those).
struct CommandOut {
  double v_xi_m_s{0.0};     ///< forward, m/s
  double v_eta_m_s{0.0};    ///< left, m/s
  double omega_rad_s{0.0};  ///< yaw rate, CCW, rad/s
  Mode mode{Mode::kMc};
};

/// HapticGuidance without stamp. Every field is already blended: the console renders
/// F = kp (phi_d - phi_y) - kd phi_y' with the values as sent.
struct GuidanceOut {
  double phi_d_rad{0.0};   ///< target stick angle, rad
  double kp_n_rad{0.0};    ///< N/rad
  double kd_n_s_rad{0.0};  ///< N s/rad
  bool active{false};
  double blend{0.0};  ///< 0..1, 1
};

/// Where the law outputs of this cycle come from.
enum class LawSource : std::uint8_t {
  kNone,  ///< no assistance: beta = u = 0
  kLive,  ///< evaluated on this cycle's path observation
  kHeld   ///< held from the last live cycle while fading out
};

/// ControlStatus without stamp and node counters, plus core diagnostics.
struct StatusOut {
  Mode mode{Mode::kMc};
  bool assist_active{false};  ///< assistance wanted and acting (maybe still blending in)
  AssistReason reason{AssistReason::kManualMode};
  double blend{0.0};          ///< weight w_b, 1
  double speed_m_s{0.0};      ///< V, m/s
  double beta_rad{0.0};       ///< commanded direction w_b beta, rad
  double u_rad_s{0.0};        ///< blended law yaw rate w_b u, rad/s
  double omega_rad_s{0.0};    ///< commanded yaw rate, rad/s
  double v_r_m_s{0.0};        ///< V_r (eq. 9) with the commanded omega, m/s
  double omega_r_rad_s{0.0};  ///< rho V_r, rad/s
  double v0{0.0};             ///< K2 e2^2/2 + K3 e3^2/2 of the errors used, 1
  double e2_m{0.0};           ///< lateral error used (0 when none), m
  double e3_rad{0.0};         ///< heading error used (0 when none), rad
  double rho_1_m{0.0};        ///< curvature used (0 when none), 1/m
  double u_law_rad_s{0.0};    ///< law yaw rate before blending, rad/s
  bool law_fallback{false};   ///< errors were outside D and clamped into it
  bool law_saturated{false};  ///< |u| hit omega_max
  LawSource source{LawSource::kNone};
  geometry::Vec2 current_m_s{};     ///< world-frame current estimate w_hat, m/s
  double drift_m_s{0.0};            ///< body-fixed lateral drift estimate d_hat, m/s
  double compensation_weight{0.0};  ///< weight w_c of the commanded compensation, 1
};

struct ControlOutputs {
  CommandOut command;
  GuidanceOut guidance;
  StatusOut status;
};

/// Why an input sample is rejected.
enum class InputFault : std::uint8_t { kNone, kNonFinite, kOutOfRange };

struct InputCheck {
  InputFault fault{InputFault::kNone};
  const char* field{""};  ///< static string naming the offending field
  bool ok() const { return fault == InputFault::kNone; }
};

}  // namespace cohelm::control
