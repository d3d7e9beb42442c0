// Body-velocity setpoints -> MANUAL_CONTROL sticks for a stock BlueROV2 (no velocity
// control on board: GUIDED needs a DVL). Surge and sway are THRUST demands in ArduSub's
// MANUAL / STABILIZE / ALT_HOLD, so the feed-forward asks for the thrust that holds the
// commanded velocity against the hull's damping and, while turning, its Coriolis and
// centripetal forces (the inverse of the simulator's hull, same parameters, per vehicle in
// config; the sim's velocity controller feeds the same terms forward):
//   X = m_u a_u - (X_u u + X_u|u| u |u|) - m_v v r,  Y = m_v a_v - (Y_v v + Y_v|v| v |v|) + m_u u r
//   m_u = m - X_u' (surge_mass_kg), m_v = m - Y_v' (sway_mass_kg), r = the commanded omega
//   (default) or, with coriolis_from_gyro, the gyro's yaw rate (ATTITUDE.yawspeed) when fresh.
// Without the m_u u r term the hull slips outward in every turn (0.08 m/s at 0.2 m/s and
// 0.25 rad/s through the stand-in), which a path follower reads as a lateral current.
// (u, v, a_u, a_v) come from VelocityReference: the setpoint through a first-order model
// of time constant reference_time_s, so that the acceleration term makes the hull follow
// in about that time instead of its own M / D (3.7 s in sway, 1.5 s in surge: the path
// follower's lateral correction arrived seconds late and its adaptation rang).
//   x = stick(X / X_max),  y = stick(-Y / Y_max)   (MAVLink y is to the RIGHT, ours LEFT)
// Yaw is a RATE demand: r = stick_for_yaw_rate_cw(-omega) (MAVLink clockwise, ours CCW).
// z: 500 (neutral: ALT_HOLD holds depth) when the target is "hold" (< 0) or depth is
// unknown; else a climb demand proportional to the depth error, limited, with a band
// around the target in which it stays neutral.
// Pure, thread-safe.
#pragma once

#include <cstdint>

#include "services/vehicle_io/core/mavlink/ardusub.hpp"
#include "services/vehicle_io/core/mavlink/messages.hpp"

namespace cohelm::vehicle_io::mavlink {

struct FeedForwardParams {
  double x_u_n_s_m{-4.03};      ///< linear surge damping X_u (as sim.hydro), N s/m, <= 0
  double x_uu_n_s2_m2{-18.18};  ///< quadratic surge damping, N s^2/m^2, <= 0
  double y_v_n_s_m{-6.22};      ///< linear sway damping, N s/m, <= 0
  double y_vv_n_s2_m2{-21.66};  ///< quadratic sway damping, N s^2/m^2, <= 0
  double max_surge_n{113.14};   ///< surge force at thrust fraction 1, N (sim: 4 x 40 N x cos 45 deg)
  double max_sway_n{84.85};     ///< sway force at thrust fraction 1, N (sim: 4 x 30 N x cos 45 deg)
  /// m - X_u' (sim.hydro: 11.5 + 5.5), kg, >= 0: surge acceleration and the sway Coriolis term.
  double surge_mass_kg{17.0};
  /// m - Y_v' (sim.hydro: 11.5 + 12.7), kg, >= 0: sway acceleration and the surge Coriolis term.
  double sway_mass_kg{24.2};
  /// VelocityReference's T, s, >= 0; 0: no acceleration term (steady-state thrust only).
  double reference_time_s{0.3};
  /// The Coriolis terms at the gyro's yaw rate (when fresh); false: at the commanded one.
  bool coriolis_from_gyro{false};
  double depth_gain_per_m{1000.0};  ///< z stick offset per m of depth error, 1/m
  double depth_band_m{0.02};        ///< |depth error| below which z stays neutral, m
  double max_climb_stick{300.0};    ///< largest |z - 500|, [0, 500]
};

struct StickInput {
  double v_xi_m_s{0.0};
  double v_eta_m_s{0.0};
  double a_xi_m_s2{0.0};   ///< acceleration of the reference (VelocityReference), forward, m/s^2
  double a_eta_m_s2{0.0};  ///< left, m/s^2
  double omega_rad_s{0.0};
  double depth_target_m{-1.0};  ///< < 0: hold
  double depth_m{0.0};          ///< measured depth
  bool depth_known{false};
  double yaw_rate_rad_s{0.0};  ///< measured yaw rate (gyro), CCW, rad/s
  bool yaw_rate_known{false};  ///< false: the Coriolis terms use omega_rad_s
};

/// The sticks for one setpoint. target: the vehicle's system id. Non-finite inputs give
/// neutral sticks on that axis.
ManualControl sticks_for(const StickInput& in, const FeedForwardParams& ff, const ArduSubInputParams& ardusub,
                         std::uint8_t target);

/// The surge and sway setpoints through a first-order reference model,
///   x_ref' = (x_d - x_ref) / T,
/// stepped exactly over dt (x_d held). T = 0: the setpoint itself, acceleration 0 (the
/// steady-state feed-forward alone). Non-finite setpoints, dt <= 0 or non-finite leave the
/// state as it is. A value type; not thread-safe.
class VelocityReference {
 public:
  struct Out {
    double u_m_s, v_m_s, a_u_m_s2, a_v_m_s2;
  };
  explicit VelocityReference(double time_s = 0.0) : time_s_(time_s) {}
  Out update(double u_d_m_s, double v_d_m_s, double dt_s);
  /// Back to rest (disarmed, failsafe: the next setpoint starts from 0).
  void reset() { u_ = v_ = 0.0; }

 private:
  double time_s_;
  double u_{0.0}, v_{0.0};
};

/// Neutral sticks (x = y = r = 0, z = 500): what we send in failsafe, never silence.
ManualControl neutral_sticks(std::uint8_t target);

/// The damping force that holds speed u against X_u, X_uu (also used by the stand-in's tests).
double damping_force(double speed, double linear, double quadratic);

}  // namespace cohelm::vehicle_io::mavlink
