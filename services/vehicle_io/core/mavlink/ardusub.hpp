// What ArduSub makes of the pilot's MANUAL_CONTROL sticks, in MANUAL / STABILIZE / ALT_HOLD,
// and the inverse: the sticks that ask for a given thrust fraction or yaw rate. Shared by
// the mavlink backend (inverse) and the ArduSub stand-in (forward), so the two cannot
// drift apart. Derived from ArduSub's joystick.cpp, RC channel scaling and
// get_pilot_desired_yaw_rate (services/vehicle_io/README.md, "MANUAL_CONTROL"):
//
//   pwm(v)       = trunc(1500 + 0.4 * gain * v),  clamped to [1100, 1900]        (v = x, y, r)
//   forward, lateral thrust fraction  f = (pwm - 1500) / 400          in [-gain, gain]
//   yaw:  d = |pwm - 1500| - dz (0 inside the dead zone dz, RC4_DZ = 40 us)
//         stick_angle = sign * 4500 * d / (400 - dz)                  (centi-degrees)
//         yaw rate    = stick_angle * ACRO_YAW_P                      (centi-degrees/s, CLOCKWISE)
//
// Pure, thread-safe.
#pragma once

#include <cstdint>

namespace cohelm::vehicle_io::mavlink {

struct ArduSubInputParams {
  double js_gain{0.5};            ///< JS_GAIN_DEFAULT, default 0.5, [0.1, 1], 1
  double acro_yaw_p{4.5};         ///< ACRO_YAW_P, default 4.5, [0.5, 10], (cdeg/s) per cdeg of stick
  double yaw_dead_zone_us{40.0};  ///< RC4_DZ, default 40, [0, 200], us
};

/// The RC pulse ArduSub derives from one stick axis (x, y or r), us.
int pwm_from_stick(std::int16_t v, double js_gain);
/// Forward / lateral thrust fraction ArduSub applies for stick x or y, [-gain, gain].
double thrust_fraction_from_stick(std::int16_t v, const ArduSubInputParams& p);
/// Yaw-rate demand for stick r, rad/s, CLOCKWISE positive (NED, as ArduSub).
double yaw_rate_cw_from_stick(std::int16_t r, const ArduSubInputParams& p);
/// Largest yaw rate the sticks can ask for, rad/s.
double max_yaw_rate(const ArduSubInputParams& p);

/// The stick (-1000..1000) whose pulse, after ArduSub's truncation, is the pulse nearest to
/// thrust fraction f (clamped to +-gain).
std::int16_t stick_for_thrust_fraction(double f, const ArduSubInputParams& p);
/// The stick r whose pulse gives the yaw rate nearest to rate_cw_rad_s (clamped to
/// max_yaw_rate); 0 for a rate below half a pulse beyond the dead zone.
std::int16_t stick_for_yaw_rate_cw(double rate_cw_rad_s, const ArduSubInputParams& p);

}  // namespace cohelm::vehicle_io::mavlink
