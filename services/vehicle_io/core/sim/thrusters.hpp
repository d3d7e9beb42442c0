// The four vectored horizontal thrusters of a BlueROV2 (heavy-like layout), the thrust
// allocation from a desired generalized force, and the thrusters' first-order lag.
//
// Allocation: the minimum-norm (pseudo-inverse) solution, then saturation handling that
// keeps the yaw moment first: the yaw part is allocated alone (scaled down only if the
// yaw demand alone exceeds the thrusters), then the translational part [X, Y] is scaled
// by one factor so that the sum fits the remaining authority. The direction of the
// translational force is kept, and yaw authority is not lost when surge saturates.
// Pure; ThrustAllocator is immutable after construction (const methods thread-safe),
// ThrusterBank is a value type (thread-compatible).
#pragma once

#include <array>

#include "common/geometry/frames.hpp"
#include "services/vehicle_io/core/sim/types.hpp"

namespace cohelm::vehicle_io::sim {

/// One thruster: where it sits and where it pushes, in the body frame (xi forward, eta left).
struct ThrusterSpec {
  double x_m{0.0};  ///< position forward of the origin, default per layout, [-1, 1], m
  double y_m{0.0};  ///< position left of the origin, default per layout, [-1, 1], m
  double angle_rad{
      0.0};  ///< direction of positive thrust, CCW from forward, default per layout, [-pi, pi], rad
  double max_forward_n{40.0};  ///< largest positive thrust, default 40, (0, 100], N
  double max_reverse_n{30.0};  ///< largest reverse thrust magnitude, default 30, (0, 100], N
};

/// BlueROV2-like: thrusters at (+-0.156, +-0.111) m, 45 deg, so the yaw arm of each is
/// (0.156 + 0.111) / sqrt(2) = 0.189 m. The front pair points forward and inward, the rear
/// pair forward and outward. Limits +40 / -30 N: a Blue Robotics T200 gives about
/// 36 N / 29 N at 12 V and 51 N / 40 N at 16 V, so these are a mid-charge battery.
inline std::array<ThrusterSpec, kThrusterCount> bluerov2_thruster_layout() {
  constexpr double q = 0.25 * geometry::kPi;
  return {{{0.156, -0.111, q, 40.0, 30.0},    // front-right
           {0.156, 0.111, -q, 40.0, 30.0},    // front-left
           {-0.156, -0.111, -q, 40.0, 30.0},  // rear-right
           {-0.156, 0.111, q, 40.0, 30.0}}};  // rear-left
}

struct ThrusterParams {
  std::array<ThrusterSpec, kThrusterCount> layout{
      bluerov2_thruster_layout()};  ///< default bluerov2_thruster_layout()
  double time_constant_s{0.08};     ///< first-order thrust lag, default 0.08, [0, 1], s
};

/// Result of one allocation.
struct Allocation {
  Thrusts thrust_n{};             ///< thruster commands, within the limits, N
  Tau achieved{};                 ///< the generalized force these commands make, [N, N, N m]
  double yaw_scale{1.0};          ///< fraction of the yaw demand kept, [0, 1]
  double translation_scale{1.0};  ///< fraction of the [X, Y] demand kept, [0, 1]
  bool saturated{false};          ///< some of the demand was not met
};

class ThrustAllocator {
 public:
  /// Throws std::invalid_argument when the layout cannot make every [X, Y, N] (rank < 3)
  /// or a limit is not positive and finite.
  explicit ThrustAllocator(const ThrusterParams& params = {});

  /// Thruster commands for the desired force. A non-finite component gives all-zero
  /// thrust (saturated = true): nothing undefined ever reaches a thruster.
  Allocation allocate(const Tau& desired) const;

  /// The generalized force of the thrusts t, [N, N, N m].
  Tau force(const Thrusts& t) const;

  const ThrusterParams& params() const { return params_; }

 private:
  Thrusts solve(const Tau& t) const;
  double max_scale(const Thrusts& base, const Thrusts& d) const;

  ThrusterParams params_;
  std::array<std::array<double, kThrusterCount>, 3> b_{};  ///< rows X, Y, N of the configuration matrix
  std::array<std::array<double, 3>, kThrusterCount> pinv_{};
};

/// The thrusters' first-order response to their commands.
class ThrusterBank {
 public:
  explicit ThrusterBank(const ThrusterParams& params = {});

  /// Advances by dt_s: each thrust moves toward its command (clamped to its limits; a
  /// non-finite command counts as zero) with the exact first-order step.
  void step(const Thrusts& command_n, double dt_s);
  const Thrusts& thrust() const { return thrust_; }
  void reset() { thrust_ = {}; }

 private:
  ThrusterParams params_;
  Thrusts thrust_{};
};

}  // namespace cohelm::vehicle_io::sim
