// The haptic controller of the lateral axis (paper section II-C), run at 1 kHz.
//
// Guidance force, restoring toward the target phi_d (sign derived in README.md; the
// paper's F = Kp (phi_y - phi_d) + Kd phi_y' pushes AWAY from phi_d for positive gains):
//   F_g = sat_Fmax( Kp (phi_d - phi) - Kd phi' + k_comp phi_d )
// where k_comp phi_d cancels the device's mechanical spring at the target, so the stick
// settles exactly at phi_d. Centring (the only force when guidance is inactive):
//   F_c = sat_Fc( -Kc phi - Kdc phi' ).
// Mixing:  F = sat_Fmax( w F_g + (1 - w) F_c ),  w in [0, 1] follows the target
//   w* = blend  if the device is ok, guidance is fresh (received within guidance_timeout_s)
//               and active,   else 0   (w* = 1 instead of blend when apply_blend is off),
// at no more than 1 / fade_time_s per second, so the force never steps when guidance comes
// or goes (stale, inactive, a blend that jumps). phi_d, Kp and Kd are low-passed with
// guidance_filter_tc_s so the 50 Hz staircase of samples does not step the force either.
// Kd is clamped to [kd_min, kd_max], Kp to [0, kp_max] (the device's stable range).
// A device error releases all force at once (safety over smoothness) and resets w to 0.
//
// Pure: time comes in as an argument. Value type; not thread-safe (one owner).
#pragma once

#include <optional>

#include "services/haptic_console/core/stick_model.hpp"

namespace cohelm::haptic_console {

struct HapticParams {
  /// The motor's force limit at the grip; default 3.5, range (0, 10], N. Keep well below
  /// a hand's 10-20 N so a person always overpowers it.
  double force_max_n{3.5};
  /// true: use the gains in the guidance message (clamped to the maxima below); false:
  /// use kp_n_rad / kd_n_s_rad. Default true.
  bool use_guidance_gains{true};
  /// Guidance stiffness when not taken from the message; default 15, range [0, kp_max], N/rad.
  double kp_n_rad{15.0};
  /// Guidance damping when not taken from the message; default 0.55, range [0, kd_max], N s/rad.
  double kd_n_s_rad{0.55};
  /// Largest stiffness the device renders stably; default 40, range (0, 100], N/rad.
  double kp_max_n_rad{40.0};
  /// Largest damping the device renders stably at 1 kHz; default 1.5, range (0, 5], N s/rad.
  double kd_max_n_s_rad{1.5};
  /// Least damping rendered with the guidance, whatever the message asks: the floor that
  /// keeps this device's loop well damped at low stiffness (control's default 4 N/rad with
  /// 0.1 N s/rad alone rings at zeta ~ 0.37 on the default stick); default 0.2, range
  /// [0, kd_max], N s/rad.
  double kd_min_n_s_rad{0.2};
  /// true: the guidance weight follows the message's blend (below); false: it follows only
  /// active/fresh. Default false: cohelm's control already fades by scaling the kp/kd it
  /// sends with its blend, so weighting by blend again would fade in as blend^2.
  bool apply_blend{false};
  /// Centring stiffness; default 5, range [0, 40], N/rad.
  double centring_kp_n_rad{5.0};
  /// Centring damping; default 0.3, range [0, 1.5], N s/rad.
  double centring_kd_n_s_rad{0.3};
  /// Centring force limit; default 2.0, range [0, force_max_n], N.
  double centring_force_max_n{2.0};
  /// The device's mechanical spring to cancel at phi_d (= StickParams::spring_n_rad for the
  /// simulated device); default 0.5, range [0, 20], N/rad.
  double device_spring_comp_n_rad{0.5};
  /// Guidance older than this is stale -> no guidance force; default 0.1, range [0.02, 1], s
  /// (control publishes at 50 Hz).
  double guidance_timeout_s{0.1};
  /// Time for the guidance weight to go from 0 to 1 (or back) at the rate limit; default
  /// 0.25, range [0.01, 2], s.
  double fade_time_s{0.25};
  /// Low-pass time constant on phi_d and the gains; default 0.02, range [0, 0.2], s (0 = off).
  double guidance_filter_tc_s{0.02};
};

/// The latest guidance sample as the node received it (HapticGuidance + receipt time).
struct GuidanceSample {
  double received_s{0.0};  ///< receipt time on the node's monotonic clock, s
  double phi_d_rad{0.0};   ///< target stick angle, > 0 left, rad
  double kp_n_rad{0.0};    ///< stiffness asked by control, N/rad
  double kd_n_s_rad{0.0};  ///< damping asked by control, N s/rad
  bool active{false};      ///< false: centring only
  double blend{0.0};       ///< 0..1 fade-in weight from control
};

struct HapticOutput {
  double motor_force_n{0.0};     ///< force to apply at the grip, > 0 pushes left, N
  double guidance_force_n{0.0};  ///< F_g after its saturation, N
  double centring_force_n{0.0};  ///< F_c after its saturation, N
  double weight{0.0};            ///< w, 0..1
  double phi_d_rad{0.0};         ///< filtered target, rad
  double kp_n_rad{0.0};          ///< filtered stiffness used, N/rad
  double kd_n_s_rad{0.0};        ///< filtered damping used, N s/rad
  bool guidance_fresh{false};    ///< a valid sample within guidance_timeout_s
  bool saturated{false};         ///< |F| reached force_max_n
  bool sample_rejected{false};   ///< the latest sample had a non-finite field and was ignored
};

class HapticController {
 public:
  /// Throws std::invalid_argument when a parameter is out of its range.
  explicit HapticController(const HapticParams& p = {});

  /// One loop cycle at time t_s (monotonic, s) lasting dt_s (> 0): the force to command
  /// for the measured (or simulated) stick state.
  HapticOutput step(double t_s, double dt_s, const std::optional<GuidanceSample>& guidance,
                    const StickState& stick, bool device_ok);

  const HapticParams& params() const { return p_; }

 private:
  HapticParams p_;
  double w_{0.0};
  double phi_d_f_{0.0};
  double kp_f_{0.0};
  double kd_f_{0.0};
};

}  // namespace cohelm::haptic_console
