// Smooth 0 -> 1 transition shared by the law (feedforward fade) and the hand-over blend.
#pragma once

#include <algorithm>

namespace cohelm::control {

/// 6x^5 - 15x^4 + 10x^3 on [0, 1], clamped outside: C2, first and second derivative
/// zero at both ends, largest slope 15/8 at x = 1/2.
inline double quintic_step(double x) {
  const double t = std::clamp(x, 0.0, 1.0);
  // Rounding takes the polynomial up to 2e-15 above 1 just below t = 1; the clamp keeps
  // the blend weight a weight (the console drops a guidance blend > 1).
  return std::min(1.0, t * t * t * (t * (6.0 * t - 15.0) + 10.0));
}

}  // namespace cohelm::control
