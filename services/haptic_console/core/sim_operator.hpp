// A simulated operator, so the system can be demonstrated and studied without a person.
//
// It sees what the camera image shows (the tape within a body-frame view rectangle, not in
// gaps; the targets), with perception noise, sampled at the video rate and delayed by its
// reaction time. It steers by preview with a two-point model: it asks the yaw rate
//   omega = a (K lambda_f + k_ff V rho + K_n lambda_n + K_i Int lambda_n dt)
// (lambda_f / lambda_n the bearings of a far aim point and a near point of the visible
// tape, K the crossover gain, rho the curvature it sees, a its attention), then wants the
// stick angle h^-1(omega) through a neuromuscular lag, and pushes the stick there through
// its arm impedance (arm.hpp). In MC (and in CC while the assistance is off, e.g. in gaps)
// it steers alone with that law, arm engaged. While the assistance acts it wants only the
// camera aligned with the tape (omega = a (K psi + k_ff V rho), psi the tape's direction
// in the image: the system slides it onto the path) and lets the guidance work (compliant
// arm); it engages when it disagrees strongly for a while, and after a long disagreement
// it holds the assistance-off button.
// When a target comes into view it glances at it: attention drops (lower gain) and its
// percept goes stale (the delay grows at a bounded rate), then it judges the target's slit
// count, right with probability p_correct. It sets its speed from a cruise speed, slower in
// curves, at large errors, in gaps and during glances. Model and sources: README.md.
//
// Pure and deterministic for params (incl. noise_seed) and inputs. Value type; not
// thread-safe (one owner, the 1 kHz loop).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <vector>

#include "common/geometry/path.hpp"
#include "services/haptic_console/core/arm.hpp"
#include "services/haptic_console/core/delay_line.hpp"
#include "services/haptic_console/core/rng.hpp"
#include "services/haptic_console/core/speed_map.hpp"
#include "services/haptic_console/core/stick_model.hpp"
#include "services/haptic_console/core/yaw_map.hpp"

namespace cohelm::haptic_console {

/// A stretch of the path with no tape, by arc length, m (s_start_m < s_end_m).
struct Gap {
  double s_start_m{0.0};
  double s_end_m{0.0};
};

/// A circular visual target on the surface.
struct Target {
  geometry::Vec2 center;  ///< world position, m
  double radius_m{0.1};   ///< m
  int slits{0};           ///< number of slits, 1
};

/// What the operator's world holds (from the scenario; the node converts it).
struct OperatorWorld {
  geometry::Path path;
  std::vector<Gap> gaps;
  std::vector<Target> targets;
  /// Issue 15: the trial is driven backwards toward decreasing s (mission/path's reverse):
  /// the operator pulls the stick back, looks behind the vehicle for its aim points (view
  /// extent view_behind_m, which must then hold preview_m) and stops near the path's start.
  bool reverse{false};
};

/// Mirrors control.idl's Mode / AssistReason without depending on DDS or on control's core.
enum class ControlMode { kManual, kCooperative };
enum class AssistReason {
  kActive,
  kManualMode,
  kPathInvalid,
  kPathStale,
  kOperatorOff,
  kDeadman,
  kNoVehicle
};

/// The assistance as control reports it (ControlStatus + HapticGuidance).
struct AssistState {
  ControlMode mode{ControlMode::kManual};
  bool active{false};  ///< guidance acts (maybe blending in)
  AssistReason reason{AssistReason::kManualMode};
  double phi_d_rad{0.0};  ///< guidance target h^-1(u), rad
};

struct OperatorInputs {
  double t_s{0.0};                   ///< monotonic time, s
  geometry::Pose2 pose;              ///< true pose in the world (sim/truth)
  geometry::Vec2 velocity_body_m_s;  ///< true body velocity (xi forward, eta left), m/s
  double yaw_rate_rad_s{0.0};        ///< true yaw rate, rad/s
  StickState stick;                  ///< the stick as the hand feels it
  AssistState assist;
};

/// One target the operator looked at.
struct Recognition {
  std::size_t target{0};  ///< index into OperatorWorld::targets
  int true_slits{0};
  int judged_slits{0};
  bool correct{false};
  bool complete{false};  ///< false: it left the view before the glance was over
  double t_start_s{0.0};
  double t_end_s{0.0};
};

struct OperatorOutputs {
  double hand_force_n{0.0};        ///< force on the lateral axis, > 0 left, N
  double hand_inertia_kg_m2{0.0};  ///< the hand's inertia on the grip, kg m^2
  double stick_x{0.0};             ///< longitudinal axis, -1..1
  double speed_wanted_m_s{0.0};    ///< V it is aiming for (after its lag), m/s
  bool assist_off{false};          ///< holds the assistance-off button
  double phi_want_rad{0.0};        ///< stick angle it wants (after the neuromuscular lag), rad
  double omega_want_rad_s{0.0};    ///< yaw rate it asks for, rad/s
  double engagement{1.0};          ///< 1 steering, 0 complying
  double attention{1.0};           ///< steering attention 0..1 (drops during glances)
  double delay_s{0.0};             ///< current perceptual delay, s
  bool sees_path{false};           ///< the delayed percept has tape ahead in view
  bool glancing{false};
  bool intervening{false};    ///< CC: overriding the guidance it disagrees with
  std::size_t recognised{0};  ///< targets judged so far
};

struct OperatorParams {
  // --- perception ---
  /// Reaction (perceptual + central) delay; default 0.25, range [0, 1.5], s.
  double reaction_delay_s{0.25};
  /// Rate at which it takes in the image; default 30, range [5, 1000], Hz.
  double perception_rate_hz{30.0};
  /// The view rectangle in the body frame (camera footprint on the surface): ahead,
  /// behind, half width; defaults 0.6 / 0.6 / 0.8, ranges (0, 3], m.
  double view_ahead_m{0.6};
  double view_behind_m{0.6};
  double view_half_width_m{0.8};
  /// Standard deviation of the bearings it reads off the image (near and far point, each
  /// its own process); default 0.02, range [0, 0.3], rad.
  double perception_noise_rad{0.02};
  /// Correlation time of that noise (first-order Gauss-Markov); default 0.5, range (0, 10], s.
  double perception_noise_tc_s{0.5};
  // --- steering ---
  /// Distance ahead of its aim point; default 0.45, range [0.1, view_ahead_m], m.
  double preview_m{0.45};
  /// Nearest aim point it accepts from the image (else it steers from memory); default
  /// 0.15, range [0.02, preview_m], m.
  double min_aim_m{0.15};
  /// Crossover gain K on the aim bearing; default 1.6, range [0.1, 5], rad/s per rad.
  double crossover_rad_s{1.6};
  /// Distance ahead of the near point; default 0.15, range [0.02, preview_m], m.
  double near_m{0.15};
  /// Gain on the near point's bearing; default 0.5, range [0, 5], rad/s per rad.
  double near_gain_rad_s{0.5};
  /// Integral gain on the near point's bearing; default 0.3, range [0, 5], 1/s^2.
  double near_integral_gain_1_s2{0.3};
  /// Share of the curvature feed-forward V rho it adds; default 0.5, range [0, 1.5], 1.
  double curvature_ff{0.5};
  /// Neuromuscular lag between intent and hand set point; default 0.1, range [0.01, 0.5], s.
  double neuromuscular_tc_s{0.1};
  ArmParams arm{};
  // --- cooperation (CC) ---
  /// Disagreement |phi_want - phi_d| that makes it intervene; default 0.12, range (0, 1], rad.
  double disagree_rad{0.12};
  /// ... after lasting this long; default 0.5, range [0, 10], s.
  double disagree_dwell_s{0.5};
  /// Disagreement below which it lets go again; default 0.05, range [0, disagree_rad], rad.
  double agree_rad{0.05};
  /// ... after lasting this long; default 0.5, range [0, 10], s.
  double agree_dwell_s{0.5};
  /// Trust: a stick disagreement alone does not make it take over; it does so only while
  /// what it sees also looks wrong: |e2| above this (the vehicle leaving the tape) ...
  /// default 0.03, range (0, 1], m.
  double concern_e2_m{0.03};
  /// ... or |e3| above this; default 0.2, range (0, pi], rad.
  double concern_e3_rad{0.2};
  /// Intervening this long makes it hold the assist-off button; default 5, range (0, inf], s
  /// (infinity: never).
  double assist_off_after_s{5.0};
  /// How long it then holds the button; default 4, range [0, 60], s.
  double assist_off_hold_s{4.0};
  // --- speed ---
  /// Preferred cruise speed; default 0.2, range [0, 1], m/s.
  double cruise_speed_m_s{0.2};
  /// V = cruise / (1 + c_rho |rho| + c_e2 |e2| + c_e3 |e3|): curve slow-down c_rho, default
  /// 0.3, range [0, 5], m; error slow-down c_e2, default 2, range [0, 20], 1/m; c_e3,
  /// default 1, range [0, 20], 1/rad.
  double curve_slowdown_m{0.3};
  double error_slowdown_1_m{2.0};
  double heading_slowdown_1_rad{1.0};
  /// Speed factors in gaps / during glances; defaults 0.8 / 0.8, range [0, 1], 1.
  double gap_speed_factor{0.8};
  double glance_speed_factor{0.8};
  /// Floor of the slow-downs as a share of cruise; default 0.3, range [0, 1], 1.
  double min_speed_frac{0.3};
  /// Lag of the speed hand; default 0.4, range [0.01, 5], s.
  double speed_tc_s{0.4};
  /// Remaining arc length at which it stops at the path's end; default 0.05, range [0, 1], m.
  double stop_before_end_m{0.05};
  // --- visual targets (the second task) ---
  bool glances_enabled{true};
  /// Glance duration = base + per_slit * slits; defaults 0.8 s / 0.1 s, ranges [0, 5] s.
  double glance_base_s{0.8};
  double glance_per_slit_s{0.1};
  /// Steering attention during a glance; default 0.3, range [0, 1], 1.
  double glance_attention{0.3};
  /// Extra perceptual delay during a glance; default 0.35, range [0, 2], s.
  double glance_extra_delay_s{0.35};
  /// Rate limit of delay changes (< 1 keeps perceived time moving forward); default 0.8,
  /// range (0, 1), s/s.
  double delay_rate_max{0.8};
  /// Time constant of attention changes; default 0.1, range [0.01, 1], s.
  double attention_tc_s{0.1};
  /// Probability a full glance judges the slit count right; default 0.95, range [0, 1], 1.
  double p_correct{0.95};
  /// Seed of this participant's noise and judgements (two streams derived from it).
  std::uint64_t noise_seed{1};
};

class SimOperator {
 public:
  /// The maps must be the console's (yaw map also control's). Throws std::invalid_argument
  /// when a parameter is out of range, the path is empty or a gap is malformed.
  SimOperator(const OperatorParams& p, OperatorWorld world, const YawMap& yaw, const SpeedMap& speed);

  /// One cycle of dt_s (> 0; 1 ms in the console loop) at in.t_s.
  OperatorOutputs step(double dt_s, const OperatorInputs& in);

  const std::vector<Recognition>& recognitions() const { return recognitions_; }
  /// Targets it judged to have `slits` slits (the paper's counting task).
  std::size_t count_judged(int slits) const;
  const OperatorParams& params() const { return p_; }
  const OperatorWorld& world() const { return world_; }

 private:
  struct Percept {
    bool sees_path{false};
    bool from_memory{false};
    double aim_angle_rad{0.0};
    bool sees_near{false};
    double near_angle_rad{0.0};
    double tape_heading_rad{0.0};
    double rho_1_m{0.0};
    double e2_m{0.0};
    double e3_rad{0.0};
    bool in_gap{false};
    bool at_end{false};
    double speed_m_s{0.0};
    /// Targets whose whole disc is in view (the first kMaxInView of them): a fixed list,
    /// so that percepts are copied into the delay line without allocating.
    static constexpr std::size_t kMaxInView = 16;
    struct InView {
      std::array<std::size_t, kMaxInView> ids{};
      std::size_t n{0};
      void push_back(std::size_t i) {
        if (n < kMaxInView) ids[n++] = i;
      }
      const std::size_t* begin() const { return ids.data(); }
      const std::size_t* end() const { return ids.data() + n; }
    } targets_in_view;
  };

  Percept perceive(const OperatorInputs& in);
  bool in_gap(double s) const;
  /// p_world lies in the view rectangle shrunk by margin_m on every side.
  bool in_view(const geometry::Pose2& q, geometry::Vec2 p_world, double margin_m = 0.0) const;
  void update_glance(double t_s, double dt_s, const Percept& seen);
  void finish_glance(double t_s);
  void update_cooperation(double dt_s, const OperatorInputs& in, const Percept& seen);
  double wanted_speed(const Percept& seen) const;

  OperatorParams p_;
  OperatorWorld world_;
  YawMap yaw_;
  SpeedMap speed_;
  Rng noise_rng_;  ///< perception noise only
  Rng judge_rng_;  ///< recognition judgements only, so glances do not shift the noise
  ArmImpedance arm_;
  DelayLine<Percept> line_;

  double next_sample_s_{-1.0};
  bool started_{false};
  std::optional<double> s_hint_;
  double noise_far_rad_{0.0};
  double noise_near_rad_{0.0};
  double e2_held_{0.0};
  double e3_held_{0.0};
  bool has_memory_{false};
  geometry::Vec2 memory_point_;
  double memory_heading_{0.0};

  double delay_s_{0.0};
  double attention_{1.0};
  double phi_cmd_{0.0};
  double near_integral_{0.0};
  double speed_cmd_{0.0};

  // Glance state: the target looked at, -1 for none.
  long glance_target_{-1};
  double glance_start_s_{0.0};
  double glance_elapsed_s_{0.0};
  double glance_needed_s_{0.0};
  std::vector<unsigned char> target_done_;
  std::vector<Recognition> recognitions_;

  bool intervening_{false};
  double disagree_timer_s_{0.0};
  double agree_timer_s_{0.0};
  double intervene_time_s_{0.0};
  double button_timer_s_{0.0};
};

}  // namespace cohelm::haptic_console
