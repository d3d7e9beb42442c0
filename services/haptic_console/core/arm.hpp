// The operator's arm as an impedance at the grip (a neuromuscular model reduced to the
// stick's one degree of freedom): it pulls the stick toward the angle it wants with a
// stiffness it modulates (co-contraction), damps it, adds its inertia, and slowly corrects
// its own set point by proprioception so that it ends where it wants against a steady
// opposing force (the motor's), within its force limit.
//
//   F = sat_Fmax( k (phi_ref + z - phi) - B phi' ),
//   k -> k_c + e (k_a - k_c) with time constant stiffness_tc_s   (e = engagement 0..1),
//   z' = e (phi_ref - phi) / Ti - (1 - e) z / Ti,  |z| <= correction_max_rad, no wind-up
//        while F is saturated.
// Units as in stick_model.hpp: forces at the grip, N; stiffness N/rad; damping N s/rad.
// Value type; not thread-safe.
#pragma once

#include "services/haptic_console/core/stick_model.hpp"

namespace cohelm::haptic_console {

struct ArmParams {
  /// Stiffness while steering actively; default 30, range [1, 200], N/rad (endpoint
  /// stiffness ~300 N/m at a 0.1 m grip).
  double stiffness_n_rad{30.0};
  /// Stiffness while letting the guidance work; default 1.5, range [0, stiffness], N/rad.
  double compliant_stiffness_n_rad{1.5};
  /// Damping; default 1.0, range [0, 5], N s/rad (~10 N s/m at a 0.1 m grip).
  double damping_n_s_rad{1.0};
  /// Inertia the hand adds about the pivot; default 3e-3, range [0, 0.05], kg m^2
  /// (~0.3 kg of hand and forearm at a 0.1 m grip).
  double inertia_kg_m2{3.0e-3};
  /// Largest force the hand applies; default 15, range [1, 50], N.
  double force_max_n{15.0};
  /// Time constant of stiffness changes; default 0.15, range [0.01, 1], s.
  double stiffness_tc_s{0.15};
  /// Integral time of the proprioceptive set-point correction; default 0.4, range [0.05, 5], s.
  double correction_ti_s{0.4};
  /// Limit of that correction; default 0.3, range [0, 1], rad.
  double correction_max_rad{0.3};
};

class ArmImpedance {
 public:
  /// Throws std::invalid_argument when a parameter is out of its range.
  explicit ArmImpedance(const ArmParams& p = {});

  /// Force on the grip for the next dt_s, given the wanted angle phi_ref_rad, the
  /// engagement (clamped to [0, 1]: 1 steer, 0 comply) and the stick as felt now, N.
  double step(double dt_s, double phi_ref_rad, double engagement, const StickState& stick);

  double stiffness_n_rad() const { return k_; }
  double correction_rad() const { return z_; }
  const ArmParams& params() const { return p_; }

 private:
  ArmParams p_;
  double k_;
  double z_{0.0};
  bool saturated_{false};
};

}  // namespace cohelm::haptic_console
