#include "services/vehicle_io/core/mavlink/ardusub.hpp"

#include <algorithm>
#include <cmath>

namespace cohelm::vehicle_io::mavlink {
namespace {
constexpr double kCentre = 1500.0;
constexpr double kHalfRange = 400.0;  // RC min/max 1100/1900 around the trim
constexpr double kStickAngleMax = 4500.0;
constexpr double kPi = 3.14159265358979323846;
constexpr double kCdegToRad = kPi / 18000.0;
}  // namespace

int pwm_from_stick(std::int16_t v, double js_gain) {
  // ArduSub computes the float and stores it in an int16 (truncation toward zero).
  const double pwm = std::trunc(kCentre + 0.4 * js_gain * static_cast<double>(v));
  return static_cast<int>(std::clamp(pwm, kCentre - kHalfRange, kCentre + kHalfRange));
}

double thrust_fraction_from_stick(std::int16_t v, const ArduSubInputParams& p) {
  return (pwm_from_stick(v, p.js_gain) - kCentre) / kHalfRange;
}

double yaw_rate_cw_from_stick(std::int16_t r, const ArduSubInputParams& p) {
  const double delta = pwm_from_stick(r, p.js_gain) - kCentre;
  const double d = std::max(0.0, std::abs(delta) - p.yaw_dead_zone_us);
  const double stick_angle = std::copysign(kStickAngleMax * d / (kHalfRange - p.yaw_dead_zone_us), delta);
  return stick_angle * p.acro_yaw_p * kCdegToRad;
}

double max_yaw_rate(const ArduSubInputParams& p) { return yaw_rate_cw_from_stick(1000, p); }

namespace {
// The stick whose pulse (after ArduSub's truncation) is `pulse`: the nearest stick to the
// exact value, nudged by a step or two where the truncation lands one pulse off.
std::int16_t stick_for_pulse(int pulse, double js_gain) {
  const double step = 0.4 * js_gain;
  const double v0 = std::clamp(std::round((pulse - kCentre) / step), -1000.0, 1000.0);
  for (const int dv : {0, 1, -1, 2, -2, 3, -3}) {
    const double v = std::clamp(v0 + dv, -1000.0, 1000.0);
    if (pwm_from_stick(static_cast<std::int16_t>(v), js_gain) == pulse) return static_cast<std::int16_t>(v);
  }
  return static_cast<std::int16_t>(v0);
}
}  // namespace

std::int16_t stick_for_thrust_fraction(double f, const ArduSubInputParams& p) {
  if (!std::isfinite(f)) return 0;
  const double fc = std::clamp(f, -p.js_gain, p.js_gain);
  return stick_for_pulse(static_cast<int>(std::lround(kCentre + fc * kHalfRange)), p.js_gain);
}

std::int16_t stick_for_yaw_rate_cw(double rate_cw_rad_s, const ArduSubInputParams& p) {
  if (!std::isfinite(rate_cw_rad_s)) return 0;
  const double max_rate = max_yaw_rate(p);
  const double rate = std::clamp(rate_cw_rad_s, -max_rate, max_rate);
  const double per_us = kStickAngleMax / (kHalfRange - p.yaw_dead_zone_us) * p.acro_yaw_p * kCdegToRad;
  const double d = std::abs(rate) / per_us;  // us beyond the dead zone
  if (d < 0.5) return 0;
  const double offset = std::min(std::round(p.yaw_dead_zone_us + d), 0.4 * p.js_gain * 1000.0);
  return stick_for_pulse(static_cast<int>(kCentre + std::copysign(offset, rate)), p.js_gain);
}

}  // namespace cohelm::vehicle_io::mavlink
