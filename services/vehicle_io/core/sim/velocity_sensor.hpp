// What the onboard velocity controller measures of the vehicle's velocity (issue 15).
// A stock BlueROV2 has no velocity sensor: its autopilot takes thrust demands, so a water
// current pushes it unnoticed. The simulated vehicle's controller feeds back the output of
// a VelocityEstimator, which is also what vehicle/state reports (never the truth):
//
// - kIdeal: the true body velocity over ground (a perfect sensor; what the simulator did
//   before issue 15, kept for tests of the law itself).
// - kDvl: a Doppler velocity log. Between its fixes the estimate integrates the IMU's
//   accelerometers (the specific force in the body frame, with the rotation term):
//     u' = a_x + r v,   v' = a_y - r u;
//   at each fix (dvl_rate_hz; a fix is lost with dvl_dropout_prob) it moves toward the
//   DVL's reading (true ground velocity + dvl_bias_m_s + N(0, dvl_noise_m_s)) by dvl_gain.
// - kNone: no velocity measurement. The estimate integrates the hull model under the
//   thrust applied (M nu' = tau - D(nu) nu - C(nu) nu: the velocity through the water the
//   model predicts, blind to any current), complemented by the accelerometers above the
//   crossover 1 / model_time_s:  nu_hat' = imu(nu_hat) + (nu_model - nu_hat) / model_time_s.
//   A steady current produces no acceleration, so the estimate never sees it: the
//   controller then acts as feed-forward from the hull model, as ArduSub's does.
// The yaw rate is the gyro's (true + gyro_bias_rad_s + noise) for kDvl and kNone.
// Accelerometer: true specific force + accel_bias_m_s2 + white noise of density
// accel_noise_m_s2_rthz (per sample std dev density / sqrt(step)).
//
// Pure and deterministic for a seed; a value type.
#pragma once

#include <cstdint>
#include <string>

#include "services/vehicle_io/core/sim/hydrodynamics.hpp"
#include "services/vehicle_io/core/sim/normal_rng.hpp"
#include "services/vehicle_io/core/sim/types.hpp"

namespace cohelm::vehicle_io::sim {

enum class VelocitySensorKind { kIdeal, kDvl, kNone };

/// "ideal", "dvl", "none" -> true and out set; false for anything else.
bool parse_velocity_sensor(const std::string& name, VelocitySensorKind& out);
const char* to_string(VelocitySensorKind k);

struct VelocitySensorParams {
  VelocitySensorKind kind{
      VelocitySensorKind::kIdeal};  ///< the core's default; vehicle_io's config defaults to none
  double dvl_rate_hz{8.0};          ///< DVL fixes per second, default 8, [1, 100], Hz
  double dvl_noise_m_s{0.005};      ///< std dev of a fix per axis, default 0.005, [0, 0.5], m/s
  double dvl_bias_m_s{0.002};       ///< bias of every fix, both axes, default 0.002, [-0.2, 0.2], m/s
  double dvl_dropout_prob{0.05};    ///< probability a fix is lost, default 0.05, [0, 1]
  double dvl_gain{0.3};             ///< correction toward a fix, default 0.3, (0, 1]
  double accel_noise_m_s2_rthz{
      0.002};                      ///< accelerometer noise density, default 0.002, [0, 0.1], m/s^2/sqrt(Hz)
  double accel_bias_m_s2{0.005};   ///< accelerometer bias, both axes, default 0.005, [-0.5, 0.5], m/s^2
  double gyro_noise_rad_s{0.002};  ///< std dev of a gyro sample, default 0.002, [0, 0.1], rad/s
  double gyro_bias_rad_s{0.0005};  ///< gyro bias, default 0.0005, [-0.05, 0.05], rad/s
  double model_time_s{2.0};        ///< kNone: crossover model <-> accelerometers, default 2, [0.1, 60], s
  std::uint64_t seed{1};           ///< noise and dropout generator seed
};

/// Throws std::invalid_argument naming the field when a value is out of range.
void validate(const VelocitySensorParams& p);

class VelocityEstimator {
 public:
  /// model: the onboard hull model (kNone); start: the true velocity at start.
  VelocityEstimator(const VelocitySensorParams& p, const HydroParams& model, const BodyVelocity& start = {});

  /// After one step of h: the true velocity over ground before and after it and the
  /// thrusters' force during it.
  void step(double h, const BodyVelocity& true_before, const BodyVelocity& true_after, const Tau& thrust);

  /// The estimate the controller feeds back and vehicle/state reports.
  BodyVelocity estimate() const { return est_; }
  /// Fixes taken and lost so far (kDvl).
  std::uint64_t dvl_fixes() const { return fixes_; }
  std::uint64_t dvl_dropouts() const { return dropouts_; }
  const VelocitySensorParams& params() const { return p_; }

 private:
  VelocitySensorParams p_;
  HydroParams model_;
  Tau inertia_;
  NormalRng rng_;
  BodyVelocity est_{};
  BodyVelocity model_nu_{};  ///< kNone: the hull model's velocity through the water
  double since_fix_s_{0.0};
  std::uint64_t fixes_{0};
  std::uint64_t dropouts_{0};
};

}  // namespace cohelm::vehicle_io::sim
