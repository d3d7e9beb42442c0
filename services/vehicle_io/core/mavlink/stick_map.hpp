// Body-velocity setpoints -> MANUAL_CONTROL sticks for a stock BlueROV2 (no velocity
// control on board: GUIDED needs a DVL). Surge and sway are THRUST demands in ArduSub's
// MANUAL / STABILIZE / ALT_HOLD, so the feed-forward asks for the thrust that holds the
// commanded velocity against the hull's damping (the inverse of the simulator's damping,
// same parameters, per vehicle in config):
//   X = -(X_u u + X_u|u| u |u|),  Y = -(Y_v v + Y_v|v| v |v|)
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
  double x_u_n_s_m{-4.03};          ///< linear surge damping X_u (as sim.hydro), N s/m, <= 0
  double x_uu_n_s2_m2{-18.18};      ///< quadratic surge damping, N s^2/m^2, <= 0
  double y_v_n_s_m{-6.22};          ///< linear sway damping, N s/m, <= 0
  double y_vv_n_s2_m2{-21.66};      ///< quadratic sway damping, N s^2/m^2, <= 0
  double max_surge_n{113.14};       ///< surge force at thrust fraction 1, N (sim: 4 x 40 N x cos 45 deg)
  double max_sway_n{84.85};         ///< sway force at thrust fraction 1, N (sim: 4 x 30 N x cos 45 deg)
  double depth_gain_per_m{1000.0};  ///< z stick offset per m of depth error, 1/m
  double depth_band_m{0.02};        ///< |depth error| below which z stays neutral, m
  double max_climb_stick{300.0};    ///< largest |z - 500|, [0, 500]
};

struct StickInput {
  double v_xi_m_s{0.0};
  double v_eta_m_s{0.0};
  double omega_rad_s{0.0};
  double depth_target_m{-1.0};  ///< < 0: hold
  double depth_m{0.0};          ///< measured depth
  bool depth_known{false};
};

/// The sticks for one setpoint. target: the vehicle's system id. Non-finite inputs give
/// neutral sticks on that axis.
ManualControl sticks_for(const StickInput& in, const FeedForwardParams& ff, const ArduSubInputParams& ardusub,
                         std::uint8_t target);

/// Neutral sticks (x = y = r = 0, z = 500): what we send in failsafe, never silence.
ManualControl neutral_sticks(std::uint8_t target);

/// The damping force that holds speed u against X_u, X_uu (also used by the stand-in's tests).
double damping_force(double speed, double linear, double quadratic);

}  // namespace cohelm::vehicle_io::mavlink
