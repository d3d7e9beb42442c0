#include "common/stickmap/guidance_range.hpp"

#include <cmath>

namespace cohelm::stickmap {

std::string_view guidance_out_of_range(double phi_d_rad, double kp_n_rad, double kd_n_s_rad, double blend) {
  // Written so that a NaN fails each test.
  if (!(std::abs(phi_d_rad) <= kGuidancePhiMaxRad)) return "phi_d_rad";
  if (!(kp_n_rad >= 0.0)) return "kp_n_rad";
  if (!(kd_n_s_rad >= 0.0)) return "kd_n_s_rad";
  if (!(blend >= kGuidanceBlendMin && blend <= kGuidanceBlendMax)) return "blend";
  return {};
}

}  // namespace cohelm::stickmap
