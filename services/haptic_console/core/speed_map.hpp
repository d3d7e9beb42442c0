// The longitudinal stick map stick_x in [-1, 1] -> V, the operator's speed, and its
// inverse (used by the simulated operator to set the speed it wants). Value type,
// immutable, thread-safe.
#pragma once

namespace cohelm::haptic_console {

struct SpeedMapParams {
  /// |stick_x| below this gives V = 0; default 0.05, range [0, 0.5), 1.
  double deadband{0.05};
  /// V at full forward stick; default 0.3, range (0, 1], m/s.
  double v_forward_max_m_s{0.3};
  /// |V| at full reverse stick; default 0.15, range [0, 1], m/s (0 disables reversing).
  double v_reverse_max_m_s{0.15};
  /// Cubic share: 0 linear, 1 pure cube (fine control near the centre); default 0.3,
  /// range [0, 1], 1.
  double expo{0.3};
};

/// With z = (|x| - deadband) / (1 - deadband) in [0, 1]:
///   V = sign(x) v_max(sign) ((1 - expo) z + expo z^3).
class SpeedMap {
 public:
  /// Throws std::invalid_argument when a parameter is out of its range.
  explicit SpeedMap(const SpeedMapParams& p = {});

  /// V for a stick position (clamped to [-1, 1]), m/s. Non-finite -> 0.
  double speed(double stick_x) const;
  /// The stick position that gives V (clamped to the reachable speeds); 0 for V = 0.
  /// For a V just above 0 the answer lies just outside the dead band. Non-finite -> 0.
  double stick(double speed_m_s) const;

  const SpeedMapParams& params() const { return p_; }

 private:
  SpeedMapParams p_;
};

}  // namespace cohelm::haptic_console
