// The simulated vehicle: rigid-body model + thrust allocation + thruster lag + onboard
// velocity controller + water current, advanced together at a fixed internal step.
// The command gate (command_gate.hpp) sits in front of it in the node.
//
// Each internal step of h = dt / ceil(dt * integration_rate_hz) <= 1/integration_rate_hz:
//   tau_d = controller(setpoint, nu); allocation = allocate(tau_d); thrusters lag toward
//   the allocation; the model integrates (RK4) under the thrusters' force and the current;
//   the current advances.
// Disarmed: thrust commands are zero and the controller is reset (a passive hull).
// Failsafe (set_failsafe, the command gate's flag): the vehicle stops the safest way its
// sensor allows. With a velocity measurement (ideal, dvl) the controller brakes to zero
// velocity and holds it; without one (none) the thrust commands are zero, as disarmed,
// while it stays armed: braking on a hull-model estimate with accelerometer bias would
// push the vehicle at ~1 cm/s instead (issue 15's failsafe creep).
//
// Pure and deterministic for a given CurrentParams::seed; a value type, thread-compatible.
#pragma once

#include "common/geometry/se2.hpp"
#include "services/vehicle_io/core/sim/current.hpp"
#include "services/vehicle_io/core/sim/hydrodynamics.hpp"
#include "services/vehicle_io/core/sim/thrusters.hpp"
#include "services/vehicle_io/core/sim/types.hpp"
#include "services/vehicle_io/core/sim/velocity_controller.hpp"
#include "services/vehicle_io/core/sim/velocity_sensor.hpp"

namespace cohelm::vehicle_io::sim {

struct SimVehicleParams {
  HydroParams hydro{};                    ///< the simulated hull; the controller's model too
  ThrusterParams thrusters{};             ///< layout, limits, lag
  VelocityControllerParams controller{};  ///< gains
  CurrentParams current{};                ///< water current (default none)
  double integration_rate_hz{500.0};      ///< largest internal step 1/rate, default 500, [200, 10000], Hz
  // issue 15: what the controller measures of the velocity (velocity_sensor.hpp); default
  // ideal here (the true velocity, as before), none in vehicle_io's config.
  VelocitySensorParams velocity_sensor{};
};

class SimVehicle {
 public:
  /// Throws std::invalid_argument when integration_rate_hz is outside [200, 10000] or the
  /// thruster layout is invalid (see ThrustAllocator).
  explicit SimVehicle(const SimVehicleParams& params = {}, const geometry::Pose2& start = {});

  /// The body-velocity setpoint held until the next call (u forward, v left, r CCW).
  void set_setpoint(const BodyVelocity& setpoint) { setpoint_ = setpoint; }
  /// Disarming zeroes the thrust commands (the thrusters spin down with their lag).
  void set_armed(bool armed);
  /// The failsafe: a zero setpoint held by the controller when the sensor measures the
  /// velocity (ideal, dvl); zero thrust commands and the controller reset with none.
  void set_failsafe(bool failsafe);
  bool failsafe() const { return failsafe_; }
  /// True when the controller drives the thrusters (armed, and not cut by the failsafe).
  bool thrust_enabled() const { return armed_ && !(failsafe_ && cuts_thrust_in_failsafe()); }

  /// Advances by dt_s in equal internal steps of at most 1/integration_rate_hz. A dt_s that
  /// is not positive and finite does nothing.
  void step(double dt_s);

  geometry::Pose2 pose() const { return model_.state().pose; }
  BodyVelocity body_velocity() const { return model_.state().nu; }
  /// The onboard estimate of the body velocity the controller feeds back (issue 15:
  /// equal to body_velocity() only with the ideal sensor). What vehicle/state reports.
  BodyVelocity velocity_estimate() const { return estimator_.estimate(); }
  const VelocityEstimator& estimator() const { return estimator_; }
  /// Present thruster forces, N (front-right, front-left, rear-right, rear-left).
  const Thrusts& thrusts() const { return bank_.thrust(); }
  /// The last allocation (commands to the thrusters before their lag, achieved force).
  const Allocation& allocation() const { return allocation_; }
  /// The force the thrusters exert now, [N, N, N m].
  Tau thruster_force() const { return allocator_.force(bank_.thrust()); }
  /// The water current now, world frame, m/s.
  geometry::Vec2 current() const { return current_.velocity(); }
  /// Simulated time since construction, s.
  double time_s() const { return time_s_; }
  bool armed() const { return armed_; }
  const SimVehicleParams& params() const { return params_; }

 private:
  void substep(double h);
  bool cuts_thrust_in_failsafe() const { return params_.velocity_sensor.kind == VelocitySensorKind::kNone; }

  SimVehicleParams params_;
  RigidBodyModel model_;
  ThrustAllocator allocator_;
  ThrusterBank bank_;
  VelocityController controller_;
  WaterCurrent current_;
  VelocityEstimator estimator_;
  BodyVelocity setpoint_{};
  Allocation allocation_{};
  bool armed_{true};
  bool failsafe_{false};
  double time_s_{0.0};
};

}  // namespace cohelm::vehicle_io::sim
