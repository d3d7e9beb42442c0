// Value types shared by the simulator's dynamics core (frames.hpp conventions: body xi
// forward, eta LEFT, yaw CCW). Plain aggregates, thread-compatible.
#pragma once

#include <array>
#include <cstddef>

namespace cohelm::vehicle_io::sim {

/// Body-frame velocity nu = [u, v, r] (Fossen's names; the paper's v_xi, v_eta, omega).
/// Also used as the velocity setpoint of the onboard controller.
struct BodyVelocity {
  double u_m_s{0.0};    ///< forward (xi), m/s
  double v_m_s{0.0};    ///< leftward (eta), m/s
  double r_rad_s{0.0};  ///< yaw rate, CCW positive, rad/s
};

/// Generalized horizontal force tau = [X, Y, N] in the body frame.
struct Tau {
  double x_n{0.0};   ///< surge force, forward positive, N
  double y_n{0.0};   ///< sway force, leftward positive, N
  double n_nm{0.0};  ///< yaw moment, CCW positive, N m
};

inline constexpr std::size_t kThrusterCount = 4;

/// Horizontal thruster forces, N, in the order front-right, front-left, rear-right,
/// rear-left (the order of SimTruth.thrust_n_0..3). Positive along each thruster's axis.
using Thrusts = std::array<double, kThrusterCount>;

}  // namespace cohelm::vehicle_io::sim
