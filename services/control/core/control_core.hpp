// The control core: one step() per control cycle (20 ms) turns the latest operator
// input, path observation and vehicle state into the velocity command, the haptic
// guidance and the status. It owns the mode, the assistance hand-over (blend weight)
// and the dead man. Deterministic: time comes in as an argument, no clocks, no I/O.
//
// A node only has to: check each received sample with check_*() (drop and count the
// rejected ones), keep the latest accepted sample of each topic, call step() once per
// cycle with them and the current time, and publish the three outputs.
//
// Thread-compatible: one instance per thread, no shared state.
#pragma once

#include <cstdint>
#include <optional>

#include "services/control/core/control_params.hpp"
#include "services/control/core/control_types.hpp"
#include "services/control/core/path_following_law.hpp"
#include "services/control/core/smooth_step.hpp"

namespace cohelm::control {

/// Rejects non-finite and out-of-range fields (ranges from ControlParams). step() also
/// ignores samples that fail these checks, so its outputs are finite whatever it gets.
InputCheck check_operator(const OperatorSample& s, const ControlParams& p);
InputCheck check_path(const PathSample& s, const ControlParams& p);

/// The blend weight as a function of its linear phase sigma: quintic_step (C2, largest
/// slope 15/8).
double blend_profile(double sigma);

class ControlCore {
 public:
  /// Throws config::KeyError (a std::invalid_argument) when check_params(params) does.
  explicit ControlCore(const ControlParams& params);

  /// One control cycle at time now_ns (the clock of the inputs' stamps). Time going
  /// backwards counts as a zero step. All outputs are finite.
  ControlOutputs step(const ControlInputs& in, std::int64_t now_ns);

  Mode mode() const { return mode_; }
  const ControlParams& params() const { return params_; }

 private:
  bool fresh(std::int64_t stamp_ns, std::int64_t now_ns, double timeout_s) const;

  ControlParams params_;
  Mode mode_;
  std::optional<std::int64_t> last_now_ns_;
  double sigma_{0.0};                   // linear blend phase, 0..1
  LawSource source_{LawSource::kNone};  // where beta and u come from while sigma > 0
  LawOutput held_;                      // last live law output, used while kHeld
  LawInput held_in_;                    // the errors it was evaluated on
  double drift_m_s_{0.0};               // issue 15: body-fixed lateral drift estimate d, m/s
  geometry::Vec2 current_m_s_{};        // issue 15: water current estimate w, vehicle/state's frame, m/s
  double sigma_current_{0.0};           // linear phase of the compensation's weight, 0..1
  double current_hold_s_{0.0};          // time the compensation has been held without a live path, s
  bool vehicle_seen_{false};            // vehicle/state was fresh at least once
  double since_vehicle_back_s_{1e9};    // since vehicle/state came back after being lost, s
  double yaw_rad_{0.0};                 // latest heading from vehicle/state, rad

 public:
  /// The body-fixed lateral drift estimate d (issue 15), m/s.
  double drift_m_s() const { return drift_m_s_; }
  /// The water current estimate w (issue 15), in the frame of vehicle/state's yaw, m/s.
  geometry::Vec2 current_m_s() const { return current_m_s_; }
  /// The weight the compensation R(theta)^T w was applied with in the last step, 0..1.
  double current_weight() const { return quintic_step(sigma_current_); }
};

}  // namespace cohelm::control
