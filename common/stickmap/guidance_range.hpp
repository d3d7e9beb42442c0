// The ranges of a control/guidance sample (idl/control.idl HapticGuidance): one definition
// for control, which must only publish samples inside them, and the haptic console, which
// drops samples outside them. Pure functions; thread-safe.
#pragma once

#include <string_view>

namespace cohelm::stickmap {

/// |phi_d_rad| accepted, rad: the largest stick angle any configuration can ask for
/// (control's inputs.phi_input_max_rad is at most this).
inline constexpr double kGuidancePhiMaxRad = 3.2;
/// blend is a weight in [kGuidanceBlendMin, kGuidanceBlendMax], 1.
inline constexpr double kGuidanceBlendMin = 0.0;
inline constexpr double kGuidanceBlendMax = 1.0;

/// The name of the first guidance field outside its range ("phi_d_rad", "kp_n_rad",
/// "kd_n_s_rad", "blend"; gains must be >= 0), empty when all are inside. A NaN is
/// outside every range.
std::string_view guidance_out_of_range(double phi_d_rad, double kp_n_rad, double kd_n_s_rad, double blend);

}  // namespace cohelm::stickmap
