#include "services/haptic_console/core/sim_operator.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "services/haptic_console/core/param_check.hpp"

namespace cohelm::haptic_console {
namespace {

using geometry::Pose2;
using geometry::Vec2;

// Spacing of the tape samples the operator checks for visibility: finer than the tape's
// width in the image, coarse enough to be cheap at 30 Hz.
constexpr double kTapeSampleM = 0.02;
// While the assistance steers, the operator's own steering integral is let go over this
// time constant, so it does not carry a stale correction into the next gap.
constexpr double kIntegralReleaseS = 2.0;

constexpr const char* kWhere = "operator";

void validate(const OperatorParams& p) {
  require_key(in_range(p.reaction_delay_s, 0.0, 1.5), kWhere, "reaction_delay_s", "must be in [0, 1.5]");
  require_key(in_range(p.perception_rate_hz, 5.0, 1000.0), kWhere, "perception_rate_hz",
              "must be in [5, 1000]");
  require_key(p.view_ahead_m > 0.0 && p.view_ahead_m <= 3.0, kWhere, "view_ahead_m", "must be in (0, 3]");
  require_key(p.view_behind_m > 0.0 && p.view_behind_m <= 3.0, kWhere, "view_behind_m", "must be in (0, 3]");
  require_key(p.view_half_width_m > 0.0 && p.view_half_width_m <= 3.0, kWhere, "view_half_width_m",
              "must be in (0, 3]");
  require_key(in_range(p.perception_noise_rad, 0.0, 0.3), kWhere, "perception_noise_rad",
              "must be in [0, 0.3]");
  require_key(p.perception_noise_tc_s > 0.0 && p.perception_noise_tc_s <= 10.0, kWhere,
              "perception_noise_tc_s", "must be in (0, 10]");
  require_key(in_range(p.preview_m, 0.1, p.view_ahead_m), kWhere, "preview_m",
              "must be in [0.1, view_ahead_m]");
  require_key(in_range(p.min_aim_m, 0.02, p.preview_m), kWhere, "min_aim_m", "must be in [0.02, preview_m]");
  require_key(in_range(p.crossover_rad_s, 0.1, 5.0), kWhere, "crossover_rad_s", "must be in [0.1, 5]");
  require_key(in_range(p.near_m, 0.02, p.preview_m), kWhere, "near_m", "must be in [0.02, preview_m]");
  require_key(in_range(p.near_gain_rad_s, 0.0, 5.0), kWhere, "near_gain_rad_s", "must be in [0, 5]");
  require_key(in_range(p.near_integral_gain_1_s2, 0.0, 5.0), kWhere, "near_integral_gain_1_s2",
              "must be in [0, 5]");
  require_key(in_range(p.curvature_ff, 0.0, 1.5), kWhere, "curvature_ff", "must be in [0, 1.5]");
  require_key(in_range(p.neuromuscular_tc_s, 0.01, 0.5), kWhere, "neuromuscular_tc_s",
              "must be in [0.01, 0.5]");
  require_key(p.disagree_rad > 0.0 && p.disagree_rad <= 1.0, kWhere, "disagree_rad", "must be in (0, 1]");
  require_key(in_range(p.disagree_dwell_s, 0.0, 10.0), kWhere, "disagree_dwell_s", "must be in [0, 10]");
  require_key(in_range(p.agree_rad, 0.0, p.disagree_rad), kWhere, "agree_rad",
              "must be in [0, disagree_rad]");
  require_key(in_range(p.agree_dwell_s, 0.0, 10.0), kWhere, "agree_dwell_s", "must be in [0, 10]");
  require_key(p.assist_off_after_s > 0.0, kWhere, "assist_off_after_s", "must be > 0");
  require_key(in_range(p.assist_off_hold_s, 0.0, 60.0), kWhere, "assist_off_hold_s", "must be in [0, 60]");
  require_key(p.concern_e2_m > 0.0 && p.concern_e2_m <= 1.0, kWhere, "concern_e2_m", "must be in (0, 1]");
  require_key(p.concern_e3_rad > 0.0 && p.concern_e3_rad <= 3.15, kWhere, "concern_e3_rad",
              "must be in (0, pi]");
  require_key(in_range(p.cruise_speed_m_s, 0.0, 1.0), kWhere, "cruise_speed_m_s", "must be in [0, 1]");
  require_key(in_range(p.curve_slowdown_m, 0.0, 5.0), kWhere, "curve_slowdown_m", "must be in [0, 5]");
  require_key(in_range(p.error_slowdown_1_m, 0.0, 20.0), kWhere, "error_slowdown_1_m", "must be in [0, 20]");
  require_key(in_range(p.heading_slowdown_1_rad, 0.0, 20.0), kWhere, "heading_slowdown_1_rad",
              "must be in [0, 20]");
  require_key(in_range(p.gap_speed_factor, 0.0, 1.0), kWhere, "gap_speed_factor", "must be in [0, 1]");
  require_key(in_range(p.glance_speed_factor, 0.0, 1.0), kWhere, "glance_speed_factor", "must be in [0, 1]");
  require_key(in_range(p.min_speed_frac, 0.0, 1.0), kWhere, "min_speed_frac", "must be in [0, 1]");
  require_key(in_range(p.speed_tc_s, 0.01, 5.0), kWhere, "speed_tc_s", "must be in [0.01, 5]");
  require_key(in_range(p.stop_before_end_m, 0.0, 1.0), kWhere, "stop_before_end_m", "must be in [0, 1]");
  require_key(in_range(p.glance_base_s, 0.0, 5.0), kWhere, "glance_base_s", "must be in [0, 5]");
  require_key(in_range(p.glance_per_slit_s, 0.0, 5.0), kWhere, "glance_per_slit_s", "must be in [0, 5]");
  require_key(in_range(p.glance_attention, 0.0, 1.0), kWhere, "glance_attention", "must be in [0, 1]");
  require_key(in_range(p.glance_extra_delay_s, 0.0, 2.0), kWhere, "glance_extra_delay_s",
              "must be in [0, 2]");
  require_key(p.delay_rate_max > 0.0 && p.delay_rate_max < 1.0, kWhere, "delay_rate_max",
              "must be in (0, 1)");
  require_key(in_range(p.attention_tc_s, 0.01, 1.0), kWhere, "attention_tc_s", "must be in [0.01, 1]");
  require_key(in_range(p.p_correct, 0.0, 1.0), kWhere, "p_correct", "must be in [0, 1]");
}

double lowpass_gain(double dt_s, double tc_s) { return dt_s / (tc_s + dt_s); }

}  // namespace

SimOperator::SimOperator(const OperatorParams& p, OperatorWorld world, const YawMap& yaw,
                         const SpeedMap& speed)
    : p_(p),
      world_(std::move(world)),
      yaw_(yaw),
      speed_(speed),
      noise_rng_(derive_seed(p.noise_seed, 0)),
      judge_rng_(derive_seed(p.noise_seed, 1)),
      arm_(p.arm),
      // The longest delay asked for is the reaction delay plus the glance's extra.
      line_(p.reaction_delay_s + p.glance_extra_delay_s + 0.5,
            static_cast<std::size_t>((p.reaction_delay_s + p.glance_extra_delay_s + 0.5) *
                                     p.perception_rate_hz) +
                4) {
  validate(p);
  require(!world_.path.empty(), kWhere, "the path is empty");
  for (const Gap& g : world_.gaps) {
    require(std::isfinite(g.s_start_m) && std::isfinite(g.s_end_m) && g.s_start_m < g.s_end_m, kWhere,
            "a gap needs finite s_start_m < s_end_m");
  }
  if (world_.reverse) {
    require_key(p.preview_m <= p.view_behind_m, kWhere, "preview_m",
                "must be at most view_behind_m when reversing");
  }
  target_done_.assign(world_.targets.size(), 0);
  // One recognition per target at most (target_done_): room for all, so step() never allocates.
  recognitions_.reserve(world_.targets.size());
  delay_s_ = p.reaction_delay_s;
}

bool SimOperator::in_gap(double s) const {
  return std::any_of(world_.gaps.begin(), world_.gaps.end(),
                     [s](const Gap& g) { return s >= g.s_start_m && s <= g.s_end_m; });
}

bool SimOperator::in_view(const Pose2& q, Vec2 p_world, double margin_m) const {
  const Vec2 b = geometry::world_to_body(q, p_world);
  return b.x <= p_.view_ahead_m - margin_m && b.x >= -p_.view_behind_m + margin_m &&
         std::abs(b.y) <= p_.view_half_width_m - margin_m;
}

SimOperator::Percept SimOperator::perceive(const OperatorInputs& in) {
  Percept pc;
  const geometry::Path& path = world_.path;
  const Pose2& q = in.pose;
  // The closest tape point, kept continuous along s by the hint (the operator knows which
  // leg of a U it is on); the lateral-axis crossing would jump legs past the path's end.
  const geometry::Projection near = path.project(q.position(), s_hint_);
  s_hint_ = near.s_m;
  pc.in_gap = in_gap(near.s_m);
  // Reversing (issue 15) mirrors what it looks at: the travel direction is the vehicle's
  // backward axis, the tape it follows lies toward lower s, the end it stops at is s = 0.
  // In travel coordinates (x_t = sign * xi, y_t = sign * eta) every bearing below is taken
  // from the travel direction, so "omega = K bearing" turns the travel direction toward
  // the point either way; the speed it perceives is signed like V.
  const double sign = world_.reverse ? -1.0 : 1.0;
  const double view_travel_m = world_.reverse ? p_.view_behind_m : p_.view_ahead_m;
  pc.at_end = (world_.reverse ? near.s_m : path.length() - near.s_m) <= p_.stop_before_end_m;
  pc.speed_m_s = sign * geometry::norm(in.velocity_body_m_s);

  // First-order Gauss-Markov noise on the bearings it reads off the image (one process per
  // point), stepped at the perception rate so its variance does not depend on the rate.
  const double dt = 1.0 / p_.perception_rate_hz;
  const double a = std::exp(-dt / p_.perception_noise_tc_s);
  const double b_noise = std::sqrt(1.0 - a * a) * p_.perception_noise_rad;
  noise_far_rad_ = a * noise_far_rad_ + b_noise * noise_rng_.normal();
  noise_near_rad_ = a * noise_near_rad_ + b_noise * noise_rng_.normal();

  if (!pc.in_gap && in_view(q, near.ref.position())) {
    const geometry::TrackingError err = geometry::tracking_error(q, near.ref);
    e2_held_ = err.e2 + p_.near_m * noise_near_rad_;
    e3_held_ = err.e3;
  }
  pc.e2_m = e2_held_;
  pc.e3_rad = e3_held_;

  // The far (aim) point: the first visible tape sample at least preview_m ahead, else
  // the farthest visible one ahead if it is not too close. The near point: the tape where
  // it first reaches near_m ahead, if that piece is visible (not in a gap, in view).
  std::optional<double> aim_s;
  Vec2 aim_body{};
  double best_xi = -std::numeric_limits<double>::infinity();
  bool near_done = false;
  const double reach = std::hypot(view_travel_m, p_.view_half_width_m);
  const double s_stop =
      world_.reverse ? std::max(0.0, near.s_m - reach) : std::min(path.length(), near.s_m + reach);
  for (double s = near.s_m; sign * (s_stop - s) >= 0.0; s += sign * kTapeSampleM) {
    const Vec2 b = sign * geometry::world_to_body(q, path.pose_at(s).position());
    const bool visible =
        !in_gap(s) && b.x > 0.0 && b.x <= view_travel_m && std::abs(b.y) <= p_.view_half_width_m;
    if (!near_done && b.x >= p_.near_m) {
      near_done = true;
      if (visible) {
        pc.sees_near = true;
        pc.near_angle_rad = std::atan2(b.y, b.x) + noise_near_rad_;
        pc.tape_heading_rad = geometry::wrap_pi(path.pose_at(s).theta - q.theta) + noise_near_rad_;
      }
    }
    if (!visible) continue;
    if (b.x > best_xi) {
      best_xi = b.x;
      aim_s = s;
      aim_body = b;
    }
    if (b.x >= p_.preview_m) break;
  }
  if (aim_s && best_xi >= p_.min_aim_m) {
    const Pose2 aim = path.pose_at(*aim_s);
    has_memory_ = true;
    memory_point_ = aim.position();
    memory_heading_ = aim.theta;
    pc.sees_path = true;
    pc.rho_1_m = path.curvature_at(*aim_s);
    pc.aim_angle_rad = std::atan2(aim_body.y, aim_body.x) + noise_far_rad_;
    if (!pc.sees_near) pc.tape_heading_rad = geometry::wrap_pi(aim.theta - q.theta) + noise_far_rad_;
  } else if (has_memory_) {
    // Nothing usable in view: steer along the line where the tape was last seen going,
    // placed by the motion of the surface in the image.
    const Vec2 dir{sign * std::cos(memory_heading_), sign * std::sin(memory_heading_)};
    const double t = geometry::dot(q.position() - memory_point_, dir);
    const Vec2 aim = memory_point_ + (t + p_.preview_m) * dir;
    const Vec2 b = sign * geometry::world_to_body(q, aim);
    pc.from_memory = true;
    pc.aim_angle_rad = std::atan2(b.y, b.x) + noise_far_rad_;
  }

  for (std::size_t i = 0; i < world_.targets.size(); ++i) {
    // Its slits can be counted only when the whole disc is in the image.
    const Target& tg = world_.targets[i];
    if (in_view(q, tg.center, std::max(0.0, tg.radius_m))) pc.targets_in_view.push_back(i);
  }
  return pc;
}

void SimOperator::finish_glance(double t_s) {
  const auto i = static_cast<std::size_t>(glance_target_);
  const Target& tg = world_.targets[i];
  Recognition r;
  r.target = i;
  r.true_slits = tg.slits;
  r.complete = glance_elapsed_s_ >= glance_needed_s_;
  r.t_start_s = glance_start_s_;
  r.t_end_s = t_s;
  // A cut-short glance is judged right in proportion to the time it got.
  const double share = glance_needed_s_ > 0.0 ? std::min(1.0, glance_elapsed_s_ / glance_needed_s_) : 1.0;
  r.correct = judge_rng_.bernoulli(p_.p_correct * share);
  if (r.correct) {
    r.judged_slits = tg.slits;
  } else {
    const int off = judge_rng_.bernoulli(0.5) ? 1 : -1;
    r.judged_slits = tg.slits + off < 0 ? tg.slits + 1 : tg.slits + off;
  }
  recognitions_.push_back(r);
  target_done_[i] = 2;
  glance_target_ = -1;
}

void SimOperator::update_glance(double t_s, double dt_s, const Percept& seen) {
  if (!p_.glances_enabled) return;
  if (glance_target_ >= 0) {
    glance_elapsed_s_ += dt_s;
    const auto i = static_cast<std::size_t>(glance_target_);
    const bool still_seen =
        std::find(seen.targets_in_view.begin(), seen.targets_in_view.end(), i) != seen.targets_in_view.end();
    if (glance_elapsed_s_ >= glance_needed_s_ || !still_seen) finish_glance(t_s);
    return;
  }
  for (std::size_t i : seen.targets_in_view) {
    if (target_done_[i] != 0) continue;
    glance_target_ = static_cast<long>(i);
    target_done_[i] = 1;
    glance_start_s_ = t_s;
    glance_elapsed_s_ = 0.0;
    glance_needed_s_ = p_.glance_base_s + p_.glance_per_slit_s * world_.targets[i].slits;
    break;
  }
}

void SimOperator::update_cooperation(double dt_s, const OperatorInputs& in, const Percept& seen) {
  const bool assisted = in.assist.mode == ControlMode::kCooperative && in.assist.active;
  if (!assisted) {
    intervening_ = false;
    disagree_timer_s_ = 0.0;
    agree_timer_s_ = 0.0;
  } else {
    // A practised operator trusts the guidance while the vehicle stays on the tape: it
    // takes over when it would steer differently AND what it sees looks wrong (the paper's
    // participants had 15-20 min of practice in CC). Without the outcome condition every
    // anticipation at a curve entrance, where a previewing human turns earlier than the
    // law, became a take-over and then an assist-off press.
    const double disagreement = std::abs(phi_cmd_ - in.assist.phi_d_rad);
    const bool concerned = std::abs(seen.e2_m) > p_.concern_e2_m || std::abs(seen.e3_rad) > p_.concern_e3_rad;
    disagree_timer_s_ = disagreement > p_.disagree_rad && concerned ? disagree_timer_s_ + dt_s : 0.0;
    agree_timer_s_ = disagreement < p_.agree_rad || !concerned ? agree_timer_s_ + dt_s : 0.0;
    if (!intervening_ && disagree_timer_s_ >= p_.disagree_dwell_s) intervening_ = true;
    if (intervening_ && agree_timer_s_ >= p_.agree_dwell_s) intervening_ = false;
  }
  if (button_timer_s_ > 0.0) {
    button_timer_s_ = std::max(0.0, button_timer_s_ - dt_s);
    intervene_time_s_ = 0.0;
  } else if (intervening_) {
    intervene_time_s_ += dt_s;
    if (intervene_time_s_ >= p_.assist_off_after_s) {
      button_timer_s_ = p_.assist_off_hold_s;
      intervene_time_s_ = 0.0;
    }
  } else {
    intervene_time_s_ = 0.0;
  }
}

double SimOperator::wanted_speed(const Percept& seen) const {
  if (seen.at_end) return 0.0;
  double v = p_.cruise_speed_m_s / (1.0 + p_.curve_slowdown_m * std::abs(seen.rho_1_m) +
                                    p_.error_slowdown_1_m * std::abs(seen.e2_m) +
                                    p_.heading_slowdown_1_rad * std::abs(seen.e3_rad));
  if (seen.in_gap || !seen.sees_path) v *= p_.gap_speed_factor;
  if (glance_target_ >= 0) v *= p_.glance_speed_factor;
  return std::max(v, p_.min_speed_frac * p_.cruise_speed_m_s);
}

OperatorOutputs SimOperator::step(double dt_s, const OperatorInputs& in) {
  if (!(dt_s > 0.0) || !std::isfinite(dt_s)) dt_s = 0.0;
  const double t = in.t_s;
  if (!started_) {
    started_ = true;
    next_sample_s_ = t;
  }
  if (t >= next_sample_s_) {
    line_.push(t, perceive(in));
    // Catch up after a long pause instead of sampling many times in one cycle.
    next_sample_s_ = std::max(next_sample_s_ + 1.0 / p_.perception_rate_hz, t);
  }

  const bool glancing_before = glance_target_ >= 0;
  const double delay_target = p_.reaction_delay_s + (glancing_before ? p_.glance_extra_delay_s : 0.0);
  const double max_dd = p_.delay_rate_max * dt_s;
  delay_s_ += std::clamp(delay_target - delay_s_, -max_dd, max_dd);

  static const Percept kNothingSeen{};
  const Percept* delayed = line_.at(t - delay_s_);
  const Percept& seen = delayed != nullptr ? *delayed : kNothingSeen;
  update_glance(t, dt_s, seen);
  const bool glancing = glance_target_ >= 0;
  attention_ += lowpass_gain(dt_s, p_.attention_tc_s) * ((glancing ? p_.glance_attention : 1.0) - attention_);

  OperatorOutputs out;
  const double omega_max = yaw_.params().omega_max_rad_s;
  const bool assisted = in.assist.mode == ControlMode::kCooperative && in.assist.active;
  double omega = 0.0;
  if (assisted) {
    // The system slides the vehicle onto the path by itself; what the operator still wants
    // is the camera aligned with the tape (its direction in the image), with anticipation.
    near_integral_ -= lowpass_gain(dt_s, kIntegralReleaseS) * near_integral_;
    if (seen.sees_path) {
      omega = p_.crossover_rad_s * seen.tape_heading_rad + p_.curvature_ff * seen.speed_m_s * seen.rho_1_m;
    }
  } else {
    // Two-point steering (far point + near point with integral, Salvucci & Gray 2004), in
    // yaw rate because the stick commands yaw rate. The integral removes the corner cutting
    // a far point alone leaves on arcs; it is frozen while the near tape is not in view.
    if (seen.sees_near && p_.near_integral_gain_1_s2 > 0.0) {
      const double z_max = omega_max / p_.near_integral_gain_1_s2;
      near_integral_ = std::clamp(near_integral_ + dt_s * attention_ * seen.near_angle_rad, -z_max, z_max);
    }
    if (seen.sees_path || seen.from_memory) {
      omega = p_.crossover_rad_s * seen.aim_angle_rad + p_.curvature_ff * seen.speed_m_s * seen.rho_1_m;
    }
    if (seen.sees_near) omega += p_.near_gain_rad_s * seen.near_angle_rad;
    omega += p_.near_integral_gain_1_s2 * near_integral_;
  }
  omega = std::clamp(attention_ * omega, -omega_max, omega_max);
  phi_cmd_ += lowpass_gain(dt_s, p_.neuromuscular_tc_s) * (yaw_.phi(omega) - phi_cmd_);

  update_cooperation(dt_s, in, seen);
  const double engagement = (!assisted || intervening_) ? 1.0 : 0.0;
  out.hand_force_n = arm_.step(dt_s, phi_cmd_, engagement, in.stick);
  out.hand_inertia_kg_m2 = p_.arm.inertia_kg_m2;

  // Reversing: the same speed choice, with the stick pulled back.
  const double wanted = (world_.reverse ? -1.0 : 1.0) * wanted_speed(seen);
  speed_cmd_ += lowpass_gain(dt_s, p_.speed_tc_s) * (wanted - speed_cmd_);
  out.stick_x = speed_.stick(speed_cmd_);
  out.speed_wanted_m_s = speed_cmd_;
  out.assist_off = button_timer_s_ > 0.0;
  out.phi_want_rad = phi_cmd_;
  out.omega_want_rad_s = omega;
  out.engagement = engagement;
  out.attention = attention_;
  out.delay_s = delay_s_;
  out.sees_path = seen.sees_path;
  out.glancing = glancing;
  out.intervening = intervening_;
  out.recognised = recognitions_.size();
  return out;
}

std::size_t SimOperator::count_judged(int slits) const {
  return static_cast<std::size_t>(
      std::count_if(recognitions_.begin(), recognitions_.end(),
                    [slits](const Recognition& r) { return r.judged_slits == slits; }));
}

}  // namespace cohelm::haptic_console
