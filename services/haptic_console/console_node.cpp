#include "services/haptic_console/console_node.hpp"

#include "common/runtime/burst.hpp"

#include <pthread.h>
#include <sched.h>
#include <sys/prctl.h>

#include <algorithm>
#include <array>
#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <deque>
#include <memory>
#include <stdexcept>
#include <thread>
#include <utility>

#include "common/dds/json.hpp"
#include "common/dds/typed.hpp"
#include "common/dds/waitset.hpp"
#include "common/stickmap/guidance_range.hpp"
#include "services/haptic_console/core/population.hpp"
#include "services/haptic_console/core/rng.hpp"
#include "services/haptic_console/hud_feed.hpp"
#include "services/haptic_console/peer_watch.hpp"

namespace cohelm::haptic_console {

// ---------------------------------------------------------------- configuration

void describe(config::Binder& b, Config& c) {
  b.text("console.device", c.device, "input device (--device overrides)", {"sim", "sdl"});
  b.flag("console.display", c.display, "open the operator display window (--display overrides)");
  b.text("console.default_mode", c.default_mode,
         "mode requested in operator/input until a TRIAL_START or the mode button changes it",
         {"mc", "cc", "none"});
  b.num("console.publish_rate_hz", c.publish_rate_hz, 10.0, 500.0, "Hz", "operator/input publication rate");
  b.num("console.fault_log_quiet_s", c.fault_log_quiet_s, 0.05, 600.0, "s",
        "a rejected-input fault kind is logged once per burst; a burst ends after this long without it");
  b.num("console.stats_period_s", c.stats_period_s, 0.0, 3600.0, "s",
        "loop statistics log line every this long (0: only the summary at shutdown)");

  b.num("loop.rate_hz", c.loop.rate_hz, 100.0, 4000.0, "Hz", "haptic loop rate");
  b.num("loop.dt_max_s", c.loop.dt_max_s, 0.001, 0.1, "s",
        "longest time step one cycle advances the device by after a late wake-up");
  b.integer("loop.rt_priority", c.loop.rt_priority, 0, 99, "1",
            "SCHED_FIFO priority of the loop thread; 0: normal scheduling (needs CAP_SYS_NICE when > 0)");
  b.num("loop.status_timeout_s", c.loop.status_timeout_s, 0.05, 10.0, "s",
        "control/status older than this counts as no assistance for the simulated operator");

  StickParams& s = c.console.stick;
  b.num("stick.inertia_kg_m2", s.inertia_kg_m2, 1e-5, 0.1, "kg m^2",
        "simulated stick: grip + shaft + rotor inertia");
  b.num("stick.grip_lever_m", s.grip_lever_m, 0.02, 0.3, "m", "simulated stick: pivot to grip");
  b.num("stick.viscous_n_s_rad", s.viscous_n_s_rad, 0.0, 2.0, "N s/rad", "simulated stick: viscous friction");
  b.num("stick.coulomb_n", s.coulomb_n, 0.0, 1.0, "N", "simulated stick: Coulomb friction level");
  b.num("stick.coulomb_smoothing_rad_s", s.coulomb_smoothing_rad_s, 1e-4, 1.0, "rad/s",
        "simulated stick: rate at which the Coulomb term reaches 76 % (tanh smoothing)");
  b.num("stick.spring_n_rad", s.spring_n_rad, 0.0, 20.0, "N/rad",
        "simulated stick: mechanical centring spring");

  HapticParams& h = c.console.haptic;
  b.num("haptic.force_max_n", h.force_max_n, 0.01, 10.0, "N", "motor force limit at the grip");
  b.flag("haptic.use_guidance_gains", h.use_guidance_gains,
         "stiffness and damping from the guidance message (clamped) instead of haptic.kp/kd");
  b.num("haptic.kp_n_rad", h.kp_n_rad, 0.0, 100.0, "N/rad", "own guidance stiffness; at most kp_max_n_rad");
  b.num("haptic.kd_n_s_rad", h.kd_n_s_rad, 0.0, 5.0, "N s/rad",
        "own guidance damping; at most kd_max_n_s_rad");
  b.num("haptic.kp_max_n_rad", h.kp_max_n_rad, 0.01, 100.0, "N/rad", "stiffest guidance rendered");
  b.num("haptic.kd_max_n_s_rad", h.kd_max_n_s_rad, 0.01, 5.0, "N s/rad", "most guidance damping rendered");
  b.num("haptic.kd_min_n_s_rad", h.kd_min_n_s_rad, 0.0, 5.0, "N s/rad",
        "guidance damping floor; at most kd_max_n_s_rad");
  b.flag("haptic.apply_blend", h.apply_blend, "weight the guidance by the message's blend as well");
  b.num("haptic.centring_kp_n_rad", h.centring_kp_n_rad, 0.0, 40.0, "N/rad", "centring stiffness");
  b.num("haptic.centring_kd_n_s_rad", h.centring_kd_n_s_rad, 0.0, 1.5, "N s/rad", "centring damping");
  b.num("haptic.centring_force_max_n", h.centring_force_max_n, 0.0, 10.0, "N",
        "centring force limit; at most force_max_n");
  b.num("haptic.device_spring_comp_n_rad", h.device_spring_comp_n_rad, 0.0, 20.0, "N/rad",
        "device spring cancelled at phi_d (= stick.spring_n_rad for the sim device)");
  b.num("haptic.guidance_timeout_s", h.guidance_timeout_s, 0.02, 1.0, "s",
        "guidance received longer ago than this is stale: no guidance force, only centring");
  b.num("haptic.fade_time_s", h.fade_time_s, 0.01, 2.0, "s",
        "guidance weight 0 -> 1 (or back) at the rate limit");
  b.num("haptic.guidance_filter_tc_s", h.guidance_filter_tc_s, 0.0, 0.2, "s",
        "low-pass time constant on phi_d and the gains (0: off)");

  SpeedMapParams& sp = c.console.speed;
  b.num("speed.deadband", sp.deadband, 0.0, 0.49, "1", "|stick_x| below this gives V = 0");
  b.num("speed.v_forward_max_m_s", sp.v_forward_max_m_s, 0.001, 1.0, "m/s", "V at full forward stick");
  b.num("speed.v_reverse_max_m_s", sp.v_reverse_max_m_s, 0.0, 1.0, "m/s",
        "|V| at full reverse stick (0: no reversing)");
  b.num("speed.expo", sp.expo, 0.0, 1.0, "1", "cubic share of the speed curve");

  YawMapParams& y = c.console.yaw;
  b.num("yaw.omega_max_rad_s", y.omega_max_rad_s, 0.001, 3.0, "rad/s",
        "yaw rate at full travel; must equal control's limits.omega_max_rad_s");
  b.num("yaw.phi_max_rad", y.phi_max_rad, 0.001, 1.0, "rad",
        "full stick travel (also the simulated stick's stops); must equal control's stick.phi_max_rad");
  b.num("yaw.phi_deadband_rad", y.phi_deadband_rad, 0.0, 0.5, "rad",
        "dead band of h; below phi_max_rad / 2; must equal control's stick.phi_deadband_rad");
  b.num("yaw.rounding_frac", y.rounding_frac, 0.0, 0.5, "1",
        "share of the live travel rounded at each end of h; must equal control's stick.stick_rounding");

  b.text("sim.hand", c.hand,
         "sim device: the simulated operator's hand on the stick, or none (--hand overrides)",
         {"operator", "none"});
  b.num("sim.fixed_stick_x", c.sim.fixed_stick_x, -1.0, 1.0, "1",
        "sim device, hand none: longitudinal stick position");
  b.num("sim.truth_timeout_s", c.sim.truth_timeout_s, 0.01, 5.0, "s",
        "sim/truth older than this: the simulated operator lets go of the stick");
  b.integer("sim.participant", c.participant, 1, 100000, "1", "participant until a TRIAL_START names one");
  b.integer("sim.population_seed", c.population_seed, 0, std::int64_t{1} << 53, "1",
            "population seed until a TRIAL_START gives one");
  b.integer("sim.trial_seed", c.trial_seed, 0, std::int64_t{1} << 53, "1",
            "trial seed (-> the operator's noise seed) until a TRIAL_START gives one");

  OperatorParams& o = c.op;
  b.num("operator.reaction_delay_s", o.reaction_delay_s, 0.0, 1.5, "s",
        "perceptual + central delay (drawn per participant)");
  b.num("operator.perception_rate_hz", o.perception_rate_hz, 5.0, 1000.0, "Hz",
        "rate at which it takes in the image");
  b.num("operator.view_ahead_m", o.view_ahead_m, 0.01, 3.0, "m",
        "view rectangle ahead of the vehicle origin");
  b.num("operator.view_behind_m", o.view_behind_m, 0.01, 3.0, "m", "view rectangle behind");
  b.num("operator.view_half_width_m", o.view_half_width_m, 0.01, 3.0, "m", "view rectangle half width");
  b.num("operator.perception_noise_rad", o.perception_noise_rad, 0.0, 0.3, "rad",
        "bearing reading noise (drawn)");
  b.num("operator.perception_noise_tc_s", o.perception_noise_tc_s, 0.01, 10.0, "s",
        "correlation time of that noise");
  b.num("operator.preview_m", o.preview_m, 0.1, 3.0, "m",
        "far aim point distance, at most view_ahead_m (drawn)");
  b.num("operator.min_aim_m", o.min_aim_m, 0.02, 3.0, "m", "nearest usable aim point, at most preview_m");
  b.num("operator.crossover_rad_s", o.crossover_rad_s, 0.1, 5.0, "rad/s",
        "crossover gain on the aim bearing (drawn)");
  b.num("operator.near_m", o.near_m, 0.02, 3.0, "m", "near point distance, at most preview_m");
  b.num("operator.near_gain_rad_s", o.near_gain_rad_s, 0.0, 5.0, "rad/s", "gain on the near point's bearing");
  b.num("operator.near_integral_gain_1_s2", o.near_integral_gain_1_s2, 0.0, 5.0, "1/s^2",
        "integral gain on the near point's bearing");
  b.num("operator.curvature_ff", o.curvature_ff, 0.0, 1.5, "1",
        "share of the curvature feed-forward (drawn)");
  b.num("operator.neuromuscular_tc_s", o.neuromuscular_tc_s, 0.01, 0.5, "s", "neuromuscular lag (drawn)");
  ArmParams& a = o.arm;
  b.num("operator.arm.stiffness_n_rad", a.stiffness_n_rad, 1.0, 200.0, "N/rad",
        "arm stiffness while steering (drawn)");
  b.num("operator.arm.compliant_stiffness_n_rad", a.compliant_stiffness_n_rad, 0.0, 200.0, "N/rad",
        "arm stiffness while letting the guidance work, at most stiffness_n_rad (drawn)");
  b.num("operator.arm.damping_n_s_rad", a.damping_n_s_rad, 0.0, 5.0, "N s/rad", "arm damping (drawn)");
  b.num("operator.arm.inertia_kg_m2", a.inertia_kg_m2, 0.0, 0.05, "kg m^2",
        "hand inertia on the grip (drawn)");
  b.num("operator.arm.force_max_n", a.force_max_n, 1.0, 50.0, "N", "largest hand force (drawn)");
  b.num("operator.arm.stiffness_tc_s", a.stiffness_tc_s, 0.01, 1.0, "s",
        "time constant of stiffness changes");
  b.num("operator.arm.correction_ti_s", a.correction_ti_s, 0.05, 5.0, "s",
        "proprioceptive correction integral time");
  b.num("operator.arm.correction_max_rad", a.correction_max_rad, 0.0, 1.0, "rad", "limit of that correction");
  b.num("operator.disagree_rad", o.disagree_rad, 0.001, 1.0, "rad",
        "CC: disagreement with phi_d that makes it intervene");
  b.num("operator.disagree_dwell_s", o.disagree_dwell_s, 0.0, 10.0, "s", "CC: ... lasting this long");
  b.num("operator.agree_rad", o.agree_rad, 0.0, 1.0, "rad",
        "CC: disagreement below which it lets go, at most disagree_rad");
  b.num("operator.agree_dwell_s", o.agree_dwell_s, 0.0, 10.0, "s", "CC: ... lasting this long");
  b.num("operator.concern_e2_m", o.concern_e2_m, 0.001, 1.0, "m",
        "CC: it takes over only while |e2| looks worse than this ...");
  b.num("operator.concern_e3_rad", o.concern_e3_rad, 0.001, 3.14159, "rad",
        "CC: ... or |e3| worse than this");
  b.num("operator.assist_off_after_s", o.assist_off_after_s, 0.001, 1e6, "s",
        "CC: intervening this long makes it hold the assist-off button");
  b.num("operator.assist_off_hold_s", o.assist_off_hold_s, 0.0, 60.0, "s",
        "CC: how long it holds the button");
  b.num("operator.cruise_speed_m_s", o.cruise_speed_m_s, 0.0, 1.0, "m/s", "preferred speed (drawn)");
  b.num("operator.curve_slowdown_m", o.curve_slowdown_m, 0.0, 5.0, "m", "speed / (1 + this |rho| + ...)");
  b.num("operator.error_slowdown_1_m", o.error_slowdown_1_m, 0.0, 20.0, "1/m", "... + this |e2| + ...");
  b.num("operator.heading_slowdown_1_rad", o.heading_slowdown_1_rad, 0.0, 20.0, "1/rad", "... + this |e3|");
  b.num("operator.gap_speed_factor", o.gap_speed_factor, 0.0, 1.0, "1", "speed factor in gaps");
  b.num("operator.glance_speed_factor", o.glance_speed_factor, 0.0, 1.0, "1", "speed factor during glances");
  b.num("operator.min_speed_frac", o.min_speed_frac, 0.0, 1.0, "1",
        "floor of the slow-downs, share of cruise");
  b.num("operator.speed_tc_s", o.speed_tc_s, 0.01, 5.0, "s", "lag of the speed hand");
  b.num("operator.stop_before_end_m", o.stop_before_end_m, 0.0, 1.0, "m",
        "stops this far before the path's end");
  b.flag("operator.glances_enabled", o.glances_enabled, "glance at targets (the second task)");
  b.num("operator.glance_base_s", o.glance_base_s, 0.0, 5.0, "s", "glance duration base (drawn)");
  b.num("operator.glance_per_slit_s", o.glance_per_slit_s, 0.0, 5.0, "s", "glance duration per slit");
  b.num("operator.glance_attention", o.glance_attention, 0.0, 1.0, "1",
        "steering attention during a glance (drawn)");
  b.num("operator.glance_extra_delay_s", o.glance_extra_delay_s, 0.0, 2.0, "s",
        "extra delay during a glance (drawn)");
  b.num("operator.delay_rate_max", o.delay_rate_max, 0.001, 0.999, "s/s", "rate limit of delay changes");
  b.num("operator.attention_tc_s", o.attention_tc_s, 0.01, 1.0, "s", "time constant of attention changes");
  b.num("operator.p_correct", o.p_correct, 0.0, 1.0, "1", "probability a full glance judges right (drawn)");

  SdlParams& d = c.sdl;
  b.integer("sdl.device_index", d.device_index, -1, 63, "1",
            "SDL joystick index; -1: the first whose name matches");
  b.text("sdl.name_contains", d.name_contains,
         "accept only a joystick whose name contains this (empty: any)");
  b.integer("sdl.lateral_axis", d.lateral_axis, 0, 15, "1",
            "axis giving phi_y (full deflection = yaw.phi_max_rad)");
  b.flag("sdl.lateral_invert", d.lateral_invert, "negate the lateral axis (SDL: > 0 right; phi_y: > 0 left)");
  b.integer("sdl.longitudinal_axis", d.longitudinal_axis, 0, 15, "1", "axis giving stick_x");
  b.flag("sdl.longitudinal_invert", d.longitudinal_invert,
         "negate the longitudinal axis (SDL: > 0 back; stick_x: > 0 forward)");
  b.num("sdl.axis_deadband", d.axis_deadband, 0.0, 0.49, "1",
        "dead band of both axes, share of full deflection");
  b.integer("sdl.button_assist_off", d.button_assist_off, -1, 31, "1",
            "button held for assistance off; -1: none");
  b.integer("sdl.button_mode_toggle", d.button_mode_toggle, -1, 31, "1",
            "button toggling the mode request MC <-> CC; -1: none");
  b.integer("sdl.button_arm", d.button_arm, -1, 31, "1", "button arming / disarming the input; -1: none");
  b.flag("sdl.require_arm", d.require_arm,
         "zero input until armed with the stick centred (after start and re-plug)");
  b.num("sdl.arm_centre_max", d.arm_centre_max, 0.001, 1.0, "1",
        "both axes within this share of deflection to arm");
  b.num("sdl.force_max_n", d.force_max_n, 0.01, 50.0, "N",
        "the device's force at the grip at full effect level");
  b.flag("sdl.force_invert", d.force_invert, "negate the rendered force");
  b.flag("sdl.io_thread", d.io_thread, "SDL calls on their own thread (else on the 1 kHz loop thread)");
  b.num("sdl.io_rate_hz", d.io_rate_hz, 100.0, 2000.0, "Hz", "polling rate of the SDL thread");
  b.num("sdl.reading_timeout_s", d.reading_timeout_s, 0.005, 1.0, "s",
        "an SDL-thread reading older than this is a device error (force released)");
  b.num("sdl.rate_filter_tc_s", d.rate_filter_tc_s, 0.0, 0.1, "s",
        "low-pass time constant of the stick rate estimate");

  DisplayParams& w = c.disp;
  b.num("display.rate_hz", w.rate_hz, 1.0, 30.0, "Hz", "window redraw rate");
  b.num("display.scale", w.scale, 0.25, 4.0, "1", "scale of the camera image on screen");
  b.flag(
      "display.top_down_view", w.top_down_view,
      "flip the image and its overlay left-right to read like the top-down map (else the raw upward view)");
  b.num("display.camera_distance_m", w.camera_distance_m, 0.05, 10.0, "m",
        "camera to surface distance until vehicle/state reports one");
  b.num("display.stale_s", w.stale_s, 0.05, 10.0, "s", "inputs older than this are shown as stale");
  b.num("display.path_half_length_m", w.path_half_length_m, 0.05, 5.0, "m",
        "half length of the drawn path line");
  b.text("display.window_name", w.window_name, "window title");
  // The HUD over the video (core/hud.hpp).
  b.flag("display.hud", w.hud,
         "draw the HUD (heading, depth, battery, armed, modes, failsafe banner, links, video, "
         "recording, assistance, guidance target on the yaw scale) over the video");
  b.flag("display.fullscreen", w.fullscreen,
         "ask the window manager for a full-screen window; HighGUI stretches the drawing to it, aspect kept");
  HudParams& hp = w.hud_params;
  b.num("hud.battery_warn_v", hp.battery_warn_v, 0.0, 60.0, "V", "battery below this is shown as a warning");
  b.num("hud.battery_alarm_v", hp.battery_alarm_v, 0.0, 60.0, "V",
        "battery below this is an alarm and a banner; at most hud.battery_warn_v");
  b.num("hud.video_min_hz", hp.video_min_hz, 0.0, 60.0, "Hz",
        "video received slower than this is shown as a warning");
  b.num("hud.video_latency_warn_s", hp.video_latency_warn_s, 0.01, 10.0, "s",
        "video latency (capture stamp to receipt) above this is shown as a warning");

  dds::describe(b, c.qos);
  dds::topics::describe(b, c.topics);
}

namespace {

// A core constructor's "<component>: <field> must ..." as "<key>: must ...".
[[noreturn]] void rethrow_as_config(const std::invalid_argument& e) {
  static const std::array<std::pair<std::string_view, std::string_view>, 8> kPrefix{
      {{"arm", "operator.arm."},
       {"haptic", "haptic."},
       {"sim operator", "operator."},
       {"speed map", "speed."},
       {"stick", "stick."},
       {"yaw map", "yaw."},
       {"sdl", "sdl."},
       {"hud", "hud."}}};
  const std::string msg = e.what();
  const std::size_t colon = msg.find(": ");
  if (colon != std::string::npos) {
    const std::string_view where(msg.data(), colon);
    for (const auto& [component, prefix] : kPrefix) {
      if (where != component) continue;
      const std::string rule = msg.substr(colon + 2);
      const std::size_t sp = rule.find(' ');
      const std::string field = rule.substr(0, sp);
      if (field.find('_') != std::string::npos)
        throw config::ConfigError(std::string(prefix) + field + ": " + rule);
    }
  }
  throw config::ConfigError(msg);
}

ConsoleParams console_params(const Config& c) {
  ConsoleParams p = c.console;
  p.stick.phi_max_rad = p.yaw.phi_max_rad;  // one key for the travel
  return p;
}

ModeRequest mode_of(const std::string& s) {
  return s == "cc" ? ModeRequest::kCc : (s == "mc" ? ModeRequest::kMc : ModeRequest::kNone);
}

}  // namespace

void validate(const Config& c) {
  try {
    const ConsoleParams cp = console_params(c);
    SimConsole check(cp);
    OperatorWorld w;
    w.path = geometry::Path({}, {{1.0, 0.0}});
    SimOperator op(c.op, w, check.yaw_map(), check.speed_map());
    if (c.device == "sdl") {
      const SdlDevice sdl(c.sdl, cp.haptic, cp.speed, cp.yaw);
    }
    HudParams hud = c.disp.hud_params;  // the HUD's stale_s is display.stale_s
    hud.stale_s = c.disp.stale_s;
    validate(hud);
  } catch (const std::invalid_argument& e) {
    rethrow_as_config(e);
  }
  if (c.loop.rate_hz < 2.0 * c.publish_rate_hz) {
    throw config::ConfigError("loop.rate_hz: must be at least twice console.publish_rate_hz");
  }
}

// ---------------------------------------------------------------- pure pieces

std::optional<TrialSeeds> parse_trial_detail(std::string_view detail) {
  std::optional<std::uint64_t> pop, trial;
  std::size_t i = 0;
  while (i < detail.size()) {
    while (i < detail.size() && detail[i] == ' ') ++i;
    std::size_t j = i;
    while (j < detail.size() && detail[j] != ' ') ++j;
    const std::string_view word = detail.substr(i, j - i);
    const std::size_t eq = word.find('=');
    if (eq != std::string_view::npos) {
      const std::string_view key = word.substr(0, eq);
      const std::string_view val = word.substr(eq + 1);
      std::uint64_t v = 0;
      const auto [end, ec] = std::from_chars(val.data(), val.data() + val.size(), v);
      const bool ok = ec == std::errc() && end == val.data() + val.size() && !val.empty();
      if (key == "population_seed") pop = ok ? std::optional<std::uint64_t>(v) : std::nullopt;
      if (key == "trial_seed") trial = ok ? std::optional<std::uint64_t>(v) : std::nullopt;
    }
    i = j;
  }
  if (!pop || !trial) return std::nullopt;
  return TrialSeeds{*pop, *trial};
}

std::uint64_t operator_noise_seed(std::uint64_t trial_seed) {
  // SplitMix64 finaliser of T + golden * (11 + 1): exactly trial's mix_seed(T, 11). Rng's
  // first draw from state T + golden * 11 is that value (its step adds golden first).
  constexpr std::uint64_t kGolden = 0x9E3779B97F4A7C15ULL;
  constexpr std::uint64_t kOperatorStream = 11;  // trial/core/lockstep.cpp's stream for the operator
  return Rng(trial_seed + kGolden * kOperatorStream).next_u64();
}

OperatorParams trial_participant(const OperatorParams& base, std::uint64_t population_seed, int participant,
                                 std::uint64_t trial_seed) {
  OperatorParams p =
      draw_participant({}, population_seed, static_cast<std::size_t>(std::max(1, participant) - 1), base);
  p.noise_seed = operator_noise_seed(trial_seed);
  return p;
}

std::optional<OperatorWorld> operator_world(const cohelm_mission_PathMap& m, std::string* why) {
  auto fail = [&](const std::string& s) -> std::optional<OperatorWorld> {
    if (why != nullptr) *why = s;
    return std::nullopt;
  };
  if (m.segments._length == 0 || m.segments._buffer == nullptr) return fail("the path has no segments");
  if (!dds::all_finite(m)) return fail("a field is not finite");
  std::vector<geometry::SegmentSpec> specs;
  for (std::uint32_t i = 0; i < m.segments._length; ++i)
    specs.push_back({m.segments._buffer[i].length_m, m.segments._buffer[i].curvature_1_m});
  OperatorWorld w;
  try {
    w.path = geometry::Path({m.start_x_m, m.start_y_m, m.start_theta_rad}, specs);
  } catch (const std::invalid_argument& e) {
    return fail(e.what());
  }
  for (std::uint32_t i = 0; i < m.gaps._length; ++i) {
    const cohelm_mission_Gap& g = m.gaps._buffer[i];
    if (!(g.s_start_m < g.s_end_m))
      return fail("gap " + std::to_string(i) + " does not have s_start_m < s_end_m");
    w.gaps.push_back({g.s_start_m, g.s_end_m});
  }
  for (std::uint32_t i = 0; i < m.targets._length; ++i) {
    const cohelm_mission_Target& t = m.targets._buffer[i];
    if (!(t.radius_m > 0.0) || t.slits < 0)
      return fail("target " + std::to_string(i) + " has a bad radius or slit count");
    w.targets.push_back({{t.x_m, t.y_m}, t.radius_m, t.slits});
  }
  return w;
}

// ---------------------------------------------------------------- the loop

namespace {

constexpr double kBinS = 1e-6;
constexpr std::size_t kBins = 20000;  // 20 ms of 1 us bins, then one overflow bin

std::int64_t mono_ns() { return runtime::mono_ns(); }

void sleep_until_ns(std::int64_t t_ns) {
  const timespec ts{static_cast<time_t>(t_ns / 1000000000LL), static_cast<long>(t_ns % 1000000000LL)};
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
  }
}

}  // namespace

void LoopTiming::Hist::add(double s) {
  if (!(s >= 0.0)) s = 0.0;
  const auto i = std::min(kBins, static_cast<std::size_t>(s / kBinS));
  ++bins[i];
  ++n;
  max_s = std::max(max_s, s);
  min_s = std::min(min_s, s);
}

double LoopTiming::Hist::quantile_ms(double q) const {
  if (n == 0) return 0.0;
  const auto rank = static_cast<std::uint64_t>(std::ceil(q * static_cast<double>(n)));
  std::uint64_t seen = 0;
  for (std::size_t i = 0; i < bins.size(); ++i) {
    seen += bins[i];
    if (seen >= std::max<std::uint64_t>(rank, 1)) {
      return i == kBins ? max_s * 1e3 : (static_cast<double>(i) + 0.5) * kBinS * 1e3;
    }
  }
  return max_s * 1e3;
}

LoopTiming::LoopTiming(double nominal_period_s) : nominal_s_(nominal_period_s) {
  for (Hist* h : {&period_, &late_, &work_}) h->bins.assign(kBins + 1, 0);
}

void LoopTiming::add(double period_s, double late_s, double work_s) {
  if (period_s >= 0.0) {
    period_.add(period_s);
    if (period_s > 1.5 * nominal_s_) ++long_;
  }
  late_.add(late_s);
  work_.add(work_s);
  if (work_s > nominal_s_) ++overruns_;
}

LoopTiming::Summary LoopTiming::summary() const {
  Summary s;
  s.cycles = work_.n;
  s.nominal_ms = nominal_s_ * 1e3;
  s.period_p50_ms = period_.quantile_ms(0.5);
  s.period_p99_ms = period_.quantile_ms(0.99);
  s.period_max_ms = period_.max_s * 1e3;
  s.period_min_ms = period_.n > 0 ? period_.min_s * 1e3 : 0.0;
  s.late_p50_ms = late_.quantile_ms(0.5);
  s.late_p99_ms = late_.quantile_ms(0.99);
  s.late_max_ms = late_.max_s * 1e3;
  s.work_p50_ms = work_.quantile_ms(0.5);
  s.work_p99_ms = work_.quantile_ms(0.99);
  s.work_max_ms = work_.max_s * 1e3;
  s.overruns = overruns_;
  s.long_periods = long_;
  return s;
}

ConsoleLoop::ConsoleLoop(Device& dev, const LoopParams& p)
    : dev_(dev), p_(p), timing_(1.0 / p.rate_hz), mode_(p.default_mode) {}

LoopOutbox ConsoleLoop::cycle(double t_s, double dt_s, const LoopInbox& in) {
  if (in.trial_seq != trial_seen_) {
    trial_seen_ = in.trial_seq;
    if (in.trial_mode != ModeRequest::kNone) mode_ = in.trial_mode;
  }
  DeviceInputs di;
  di.t_s = t_s;
  di.dt_s = std::isfinite(dt_s) ? std::clamp(dt_s, 0.0, p_.dt_max_s) : 0.0;
  di.guidance = in.guidance;
  di.truth = in.truth;
  if (in.status && t_s - in.status->received_s <= p_.status_timeout_s) {
    di.assist.mode = in.status->mode;
    di.assist.active = in.status->active;
    di.assist.reason = in.status->reason;
  } else {
    di.assist.mode = mode_ == ModeRequest::kCc ? ControlMode::kCooperative : ControlMode::kManual;
    di.assist.active = false;
    di.assist.reason = AssistReason::kPathStale;
  }
  if (in.guidance) di.assist.phi_d_rad = in.guidance->phi_d_rad;

  LoopOutbox o;
  o.dev = dev_.step(di);
  // An odd number of presses since the last cycle flips the request.
  if (((o.dev.mode_toggles - toggles_seen_) & 1U) != 0U) {
    mode_ = mode_ == ModeRequest::kCc ? ModeRequest::kMc : ModeRequest::kCc;
  }
  toggles_seen_ = o.dev.mode_toggles;
  o.cycle = ++cycles_;
  o.t_s = t_s;
  o.mode_request = mode_;
  o.window_period_max_ms = last_period_max_ms_;
  o.window_work_max_ms = last_work_max_ms_;
  o.overruns = overruns_;
  return o;
}

void ConsoleLoop::run(const std::atomic<bool>& stop, Latest<LoopInbox>& in, Latest<LoopOutbox>& out) {
  dev_.start();
  started_.store(true, std::memory_order_release);
  const auto period_ns = static_cast<std::int64_t>(std::llround(1e9 / p_.rate_hz));
  const double nominal_s = 1e-9 * static_cast<double>(period_ns);
  const auto window = static_cast<std::uint64_t>(std::llround(p_.rate_hz));
  std::int64_t next = mono_ns() + period_ns;
  std::int64_t prev_wake = -1;
  while (!stop.load(std::memory_order_relaxed)) {
    sleep_until_ns(next);
    const std::int64_t wake = mono_ns();
    const double late_s = 1e-9 * static_cast<double>(wake - next);
    const double period_s = prev_wake < 0 ? -1.0 : 1e-9 * static_cast<double>(wake - prev_wake);
    prev_wake = wake;
    in.read();
    out.write(cycle(1e-9 * static_cast<double>(wake), period_s < 0.0 ? nominal_s : period_s, in.current()));
    const std::int64_t end = mono_ns();
    const double work_s = 1e-9 * static_cast<double>(end - wake);
    timing_.add(period_s, late_s, work_s);
    if (work_s > nominal_s) ++overruns_;
    win_period_max_ms_ = std::max(win_period_max_ms_, period_s * 1e3);
    win_work_max_ms_ = std::max(win_work_max_ms_, work_s * 1e3);
    if (++win_cycles_ >= window) {
      last_period_max_ms_ = win_period_max_ms_;
      last_work_max_ms_ = win_work_max_ms_;
      win_period_max_ms_ = win_work_max_ms_ = 0.0;
      win_cycles_ = 0;
    }
    next += period_ns;
    // After an overrun the next period starts now instead of running cycles back to back.
    if (end > next) next = end;
  }
  dev_.stop();
}

// ---------------------------------------------------------------- the node

namespace {

using GuidanceMsg = cohelm_control_HapticGuidance;
using StatusMsg = cohelm_control_ControlStatus;
using InputMsg = cohelm_input_OperatorInput;
using TruthMsg = cohelm_sim_SimTruth;
using MapMsg = cohelm_mission_PathMap;
using EventMsg = cohelm_mission_TrialEvent;
using ImageMsg = cohelm_camera_CameraImage;
using PathMsg = cohelm_perception_PathObservation;
using VehicleMsg = cohelm_vehicle_VehicleState;

static_assert(static_cast<int>(ModeRequest::kCc) == cohelm_input_MODE_REQUEST_CC);
static_assert(static_cast<int>(ModeRequest::kMc) == cohelm_input_MODE_REQUEST_MC);
static_assert(static_cast<int>(ControlMode::kCooperative) == cohelm_control_MODE_CC);
static_assert(static_cast<int>(AssistReason::kNoVehicle) == cohelm_control_ASSIST_NO_VEHICLE);

template <class E>
std::string_view enum_name(E v, std::size_t prefix) {
  const auto& names = msgs::EnumInfo<E>::names;
  const auto i = static_cast<std::size_t>(v);
  return i < names.size() ? names[i].substr(prefix) : std::string_view("?");
}

std::string_view mode_request_name(ModeRequest m) {
  return enum_name(static_cast<cohelm_input_ModeRequest>(m), 13);  // drop "MODE_REQUEST_"
}

template <std::size_t N>
void set_text(char (&dst)[N], std::string_view s) {
  std::snprintf(dst, N, "%.*s", static_cast<int>(s.size()), s.data());
}

template <std::size_t N>
std::string text_of(const char (&src)[N]) {
  return std::string(src, strnlen(src, N));
}

dds::Profile profile_of(std::string_view default_topic) {
  const dds::topics::Info* i = dds::topics::find(default_topic);
  return i != nullptr ? i->profile : dds::Profile::Command;
}

enum class Fault : std::uint8_t {
  kGuidance,
  kStatus,
  kTruth,
  kMap,
  kEvent,
  kImage,
  kPath,
  kVehicle,
  kWrite,
  kCount
};
constexpr std::array<std::string_view, static_cast<std::size_t>(Fault::kCount)> kFaultTopic{
    "control/guidance", "control/status", "sim/truth",     "mission/path", "trial/event",
    "camera/image",     "vision/path",    "vehicle/state", "publishing"};

struct TrialInfo {
  std::uint32_t trial_index{0};
  int participant{1};
  std::string mode;  // "MC", "CC" or "" before any trial
  std::uint64_t population_seed{1};
  std::uint64_t trial_seed{1};
};

class ConsoleNode {
 public:
  ConsoleNode(runtime::Context& ctx, const Config& cfg)
      : ctx_(ctx),
        cfg_(cfg),
        device_(make_device()),
        loop_(*device_, loop_params()),
        pp_(ctx.participant()),
        guidance_r_(pp_, cfg.topics.control_guidance, profile_of(dds::topics::kControlGuidance), cfg.qos),
        status_r_(pp_, cfg.topics.control_status, profile_of(dds::topics::kControlStatus), cfg.qos),
        // Keyless: every writer's events share one instance, so keep several between takes.
        trial_r_(pp_, cfg.topics.trial_event, profile_of(dds::topics::kTrialEvent), cfg.qos, true, 16),
        input_w_(pp_, cfg.topics.operator_input, profile_of(dds::topics::kOperatorInput), cfg.qos),
        ws_(pp_) {
    if (sim_ != nullptr && sim_->params().operator_enabled) {
      truth_r_.emplace(pp_, cfg.topics.sim_truth, profile_of(dds::topics::kSimTruth), cfg.qos);
      map_r_.emplace(pp_, cfg.topics.mission_path, profile_of(dds::topics::kMissionPath), cfg.qos);
      event_w_.emplace(pp_, cfg.topics.trial_event, profile_of(dds::topics::kTrialEvent), cfg.qos);
    }
    if (cfg.display) {
      image_r_.emplace(pp_, cfg.topics.camera_image, profile_of(dds::topics::kCameraImage), cfg.qos);
      path_r_.emplace(pp_, cfg.topics.vision_path, profile_of(dds::topics::kVisionPath), cfg.qos);
      vehicle_r_.emplace(pp_, cfg.topics.vehicle_state, profile_of(dds::topics::kVehicleState), cfg.qos);
      recorder_watch_.emplace(pp_, "cohelm/recorder");  // HUD: is a recorder on the bus?
    }
    ws_.attach(ctx.stop_condition(), 0);
    dds_attach_t cookie = 1;
    ws_.attach(guidance_r_.data_condition(), cookie++);
    ws_.attach(status_r_.data_condition(), cookie++);
    ws_.attach(trial_r_.data_condition(), cookie++);
    if (truth_r_) ws_.attach(truth_r_->data_condition(), cookie++);
    if (map_r_) ws_.attach(map_r_->data_condition(), cookie++);
    if (image_r_) ws_.attach(image_r_->data_condition(), cookie++);
    if (path_r_) ws_.attach(path_r_->data_condition(), cookie++);
    if (vehicle_r_) ws_.attach(vehicle_r_->data_condition(), cookie++);
    trial_.participant = cfg.participant;
    trial_.population_seed = static_cast<std::uint64_t>(cfg.population_seed);
    trial_.trial_seed = static_cast<std::uint64_t>(cfg.trial_seed);
    model_.device = cfg.device;
    model_.phi_max_rad = cfg.console.yaw.phi_max_rad;
  }

  int spin() {
    start_loop();
    // Ready once the device runs (an SDL set-up failure ends the node instead).
    while (loop_state_.load() == 0 && !loop_.started() && !ctx_.stopping())
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    if (loop_state_.load() < 0) {
      join_loop();
      ctx_.log().critical("device '{}' failed to start: {}", cfg_.device, loop_error_);
      return 1;
    }
    log_start();
    if (cfg_.display) start_display();
    ctx_.ready();

    const auto pub_ns = static_cast<std::int64_t>(std::llround(1e9 / cfg_.publish_rate_hz));
    std::int64_t next_pub = mono_ns() + pub_ns;
    double next_stats_s = runtime::mono_s() + cfg_.stats_period_s;
    int rc = 0;
    while (!ctx_.stopping()) {
      const std::int64_t wait_ns = std::max<std::int64_t>(0, next_pub - mono_ns());
      ws_.wait(std::chrono::nanoseconds(wait_ns));
      const double now_s = runtime::mono_s();
      drain(now_s);
      inbox_box_.write(inbox_);
      if (sim_ != nullptr) {
        sim_->collect();
        publish_recognitions();
      }
      if (sdl_ != nullptr) log_sdl_events();
      if (mono_ns() >= next_pub) {
        next_pub += pub_ns;
        if (mono_ns() > next_pub) next_pub = mono_ns() + pub_ns;  // fell behind: re-phase
        publish_input(now_s);
      }
      if (cfg_.stats_period_s > 0.0 && now_s >= next_stats_s) {
        next_stats_s += cfg_.stats_period_s;
        log_stats();
      }
      if (loop_state_.load() < 0) {
        ctx_.log().critical("haptic loop stopped: {}", loop_error_);
        rc = 1;
        break;
      }
    }
    if (display_) display_->stop();
    join_loop();
    log_summary();
    return rc;
  }

  ~ConsoleNode() { join_loop(); }

 private:
  std::unique_ptr<Device> make_device() {
    const ConsoleParams cp = console_params(cfg_);
    if (cfg_.device == "sdl") {
      auto d = std::make_unique<SdlDevice>(cfg_.sdl, cp.haptic, cp.speed, cp.yaw);
      sdl_ = d.get();
      return d;
    }
    SimDeviceParams sp = cfg_.sim;
    sp.operator_enabled = cfg_.hand == "operator";
    auto d = std::make_unique<SimDevice>(cp, sp);
    sim_ = d.get();
    return d;
  }

  LoopParams loop_params() const {
    LoopParams p = cfg_.loop;
    p.default_mode = mode_of(cfg_.default_mode);
    return p;
  }

  void start_loop() {
    loop_thread_ = std::thread([this] {
      // The default 50 us timer slack would make every wake-up that late; ask for none.
      prctl(PR_SET_TIMERSLACK, 1UL, 0UL, 0UL, 0UL);
      if (cfg_.loop.rt_priority > 0) {
        sched_param sp{};
        sp.sched_priority = cfg_.loop.rt_priority;
        rt_rc_.store(pthread_setschedparam(pthread_self(), SCHED_FIFO, &sp));
      }
      try {
        loop_.run(loop_stop_, inbox_box_, outbox_box_);
      } catch (const std::exception& e) {
        loop_error_ = e.what();
        loop_state_.store(-1);
        return;
      }
      loop_state_.store(2);
    });
  }

  void join_loop() {
    loop_stop_.store(true);
    if (loop_thread_.joinable()) loop_thread_.join();
  }

  void log_start() {
    auto& log = ctx_.log();
    log.info(
        "device {}{}, haptic loop {} Hz, operator/input {} Hz, mode request {} until a trial or the mode "
        "button",
        cfg_.device, sim_ != nullptr ? (" (hand " + cfg_.hand + ")") : std::string(), cfg_.loop.rate_hz,
        cfg_.publish_rate_hz, mode_request_name(mode_of(cfg_.default_mode)));
    const int rc = rt_rc_.load();
    if (cfg_.loop.rt_priority > 0 && rc != 0) {
      log.warn("SCHED_FIFO priority {} for the haptic loop denied ({}); it runs with normal scheduling",
               cfg_.loop.rt_priority, std::strerror(rc));
    } else if (cfg_.loop.rt_priority > 0) {
      log.info("haptic loop thread runs SCHED_FIFO priority {}", cfg_.loop.rt_priority);
    }
    if (sim_ != nullptr && sim_->params().operator_enabled) {
      log.info(
          "simulated operator: participant {} of population {} (trial seed {}) until a TRIAL_START; "
          "waiting for {}",
          trial_.participant, trial_.population_seed, trial_.trial_seed, cfg_.topics.mission_path);
    }
  }

  void start_display() {
    display_ = std::make_unique<DisplayWindow>(cfg_.disp, feed_);
    std::string why;
    if (!display_->start(&why)) {
      ctx_.log().warn("display off: {}", why);
      display_.reset();
      return;
    }
    ctx_.log().info("display window '{}' at {} Hz", cfg_.disp.window_name, cfg_.disp.rate_hz);
  }

  // ---- input

  void drop(Fault f, std::string_view what, double now_s) {
    ++dropped_;
    if (!faults_.first_of_burst(f, now_s)) return;
    ctx_.log().warn("{}: dropping samples: {} (logged once per burst; {} inputs dropped so far)",
                    kFaultTopic[static_cast<std::size_t>(f)], what, dropped_);
  }

  void drain(double now_s) {
    guidance_r_.take_each([&](const GuidanceMsg& m, const dds_sample_info_t&) {
      const double t = runtime::mono_s();  // receipt time: the loop judges staleness by it
      if (!dds::all_finite(m)) return drop(Fault::kGuidance, "non-finite field", now_s);
      // The ranges control publishes within (one definition, common/stickmap).
      const std::string_view bad =
          stickmap::guidance_out_of_range(m.phi_d_rad, m.kp_n_rad, m.kd_n_s_rad, m.blend);
      if (!bad.empty()) return drop(Fault::kGuidance, "out-of-range " + std::string(bad), now_s);
      inbox_.guidance = GuidanceSample{t, m.phi_d_rad, m.kp_n_rad, m.kd_n_s_rad, m.active, m.blend};
      hud_seen(model_.hud, HudTopic::kGuidance, t);
    });
    status_r_.take_each([&](const StatusMsg& m, const dds_sample_info_t&) {
      if (!dds::all_finite(m)) return drop(Fault::kStatus, "non-finite field", now_s);
      if (m.mode < 0 || m.mode > cohelm_control_MODE_CC || m.reason < 0 ||
          m.reason > cohelm_control_ASSIST_NO_VEHICLE)
        return drop(Fault::kStatus, "unknown mode or reason", now_s);
      inbox_.status = StatusSample{now_s, static_cast<ControlMode>(m.mode), m.assist_active,
                                   static_cast<AssistReason>(m.reason)};
      model_.has_status = true;
      model_.status_received_s = now_s;
      model_.mode = enum_name(m.mode, 5);
      model_.assist_active = m.assist_active;
      model_.reason = enum_name(m.reason, 7);
      model_.blend = m.blend;
      hud_status(model_.hud, m, now_s);
    });
    trial_r_.take_each([&](const EventMsg& m, const dds_sample_info_t&) {
      if (m.kind == cohelm_mission_EVENT_TRIAL_START) on_trial_start(m, now_s);
    });
    if (truth_r_) {
      truth_r_->take_each([&](const TruthMsg& m, const dds_sample_info_t&) {
        if (!dds::all_finite(m)) return drop(Fault::kTruth, "non-finite field", now_s);
        inbox_.truth = TruthSample{now_s, {m.x_m, m.y_m, m.theta_rad}, {m.u_m_s, m.v_m_s}, m.r_rad_s};
      });
    }
    if (map_r_) {
      map_r_->take_each([&](const MapMsg& m, const dds_sample_info_t&) { on_map(m, now_s); });
    }
    if (image_r_) {
      image_r_->take_each([&](const ImageMsg& m, const dds_sample_info_t&) { on_image(m, now_s); });
    }
    if (path_r_) {
      path_r_->take_each([&](const PathMsg& m, const dds_sample_info_t&) {
        if (!dds::all_finite(m)) return drop(Fault::kPath, "non-finite field", now_s);
        model_.has_path = true;
        model_.path_received_s = now_s;
        model_.path_valid = m.valid;
        model_.path_status = enum_name(m.status, 4);
        model_.e2_m = m.e2_m;
        model_.e3_rad = m.e3_rad;
        model_.rho_1_m = m.rho_1_m;
        hud_seen(model_.hud, HudTopic::kPath, now_s);
      });
    }
    if (vehicle_r_) {
      vehicle_r_->take_each([&](const VehicleMsg& m, const dds_sample_info_t&) {
        if (!dds::all_finite(m) || !(m.camera_distance_m > 0.0))
          return drop(Fault::kVehicle, "non-finite field or camera distance <= 0", now_s);
        model_.has_camera_distance = true;
        model_.camera_distance_m = m.camera_distance_m;
        hud_vehicle(model_.hud, m, now_s);
      });
    }
  }

  void on_image(const ImageMsg& m, double now_s) {
    const bool enc_ok =
        m.encoding >= cohelm_camera_ENCODING_JPEG && m.encoding <= cohelm_camera_ENCODING_BGR8;
    if (!enc_ok || m.width == 0 || m.height == 0 || m.data._length == 0 || !dds::all_finite(m) ||
        !(m.fx_px > 0.0) || !(m.fy_px > 0.0))
      return drop(Fault::kImage, "bad encoding, size or intrinsics", now_s);
    frame_.data.assign(m.data._buffer, m.data._buffer + m.data._length);
    frame_.encoding = static_cast<CameraFrame::Encoding>(m.encoding);
    frame_.width_px = m.width;
    frame_.height_px = m.height;
    frame_.camera.width_px = m.width;
    frame_.camera.height_px = m.height;
    frame_.camera.fx_px = m.fx_px;
    frame_.camera.fy_px = m.fy_px;
    frame_.camera.cx_px = m.cx_px;
    frame_.camera.cy_px = m.cy_px;
    frame_.camera.offset_body_m = {m.offset_xi_m, m.offset_eta_m};
    frame_.seq = m.seq;
    frame_.received_s = now_s;
    feed_.put_frame(frame_);
    // HUD: the video's rate and latency (capture stamp to receipt, both CLOCK_REALTIME).
    video_meter_.add(now_s, static_cast<double>(dds::now_ns() - m.stamp_ns) * 1e-9);
    hud_seen(model_.hud, HudTopic::kCamera, now_s);
  }

  void on_map(const MapMsg& m, double now_s) {
    std::string why;
    std::optional<OperatorWorld> w = operator_world(m, &why);
    if (!w) return drop(Fault::kMap, why, now_s);
    ctx_.log().info("{} '{}': {:.2f} m of path, {} gaps, {} targets", cfg_.topics.mission_path,
                    text_of(m.name), w->path.length(), w->gaps.size(), w->targets.size());
    world_ = std::move(w);
    build_participant();
  }

  void on_trial_start(const EventMsg& m, double now_s) {
    TrialInfo t = trial_;
    t.trial_index = m.trial_index;
    const std::string mode = text_of(m.mode);
    if (mode == "MC" || mode == "CC") {
      t.mode = mode;
      inbox_.trial_mode = mode == "CC" ? ModeRequest::kCc : ModeRequest::kMc;
    } else {
      drop(Fault::kEvent, "TRIAL_START mode '" + mode + "' is not MC or CC: mode request unchanged", now_s);
      inbox_.trial_mode = ModeRequest::kNone;
    }
    ++inbox_.trial_seq;
    if (m.participant >= 1) {
      t.participant = m.participant;
    } else {
      drop(Fault::kEvent, "TRIAL_START participant < 1: keeping participant " + std::to_string(t.participant),
           now_s);
    }
    const std::string detail = text_of(m.detail);
    if (const auto seeds = parse_trial_detail(detail)) {
      t.population_seed = seeds->population_seed;
      t.trial_seed = seeds->trial_seed;
    } else {
      drop(Fault::kEvent,
           "TRIAL_START detail '" + detail + "' lacks population_seed=S trial_seed=T: keeping the seeds",
           now_s);
    }
    trial_ = t;
    ctx_.log().info("trial {} ({}) started: participant {}, population seed {}, trial seed {}", t.trial_index,
                    t.mode.empty() ? "mode unchanged" : t.mode, t.participant, t.population_seed,
                    t.trial_seed);
    build_participant();
  }

  void build_participant() {
    if (sim_ == nullptr || !sim_->params().operator_enabled || !world_) return;
    const OperatorParams op =
        trial_participant(cfg_.op, trial_.population_seed, trial_.participant, trial_.trial_seed);
    const ConsoleParams cp = console_params(cfg_);
    std::unique_ptr<SimParticipant> p;
    try {
      p.reset(
          new SimParticipant{SimOperator(op, *world_, YawMap(cp.yaw), SpeedMap(cp.speed)), ++generation_});
    } catch (const std::invalid_argument& e) {
      ctx_.log().error("simulated participant rejected: {}", e.what());
      return;
    }
    generations_.emplace_back(generation_, trial_);
    while (generations_.size() > 8) generations_.pop_front();
    sim_->offer(std::move(p));
    ctx_.log().info(
        "participant {} of population {} (trial seed {}, noise seed {}): reaction delay {:.3f} s, crossover "
        "{:.3f} "
        "rad/s, preview {:.3f} m, arm stiffness {:.2f} N/rad, cruise {:.3f} m/s, p_correct {:.3f}",
        trial_.participant, trial_.population_seed, trial_.trial_seed, op.noise_seed, op.reaction_delay_s,
        op.crossover_rad_s, op.preview_m, op.arm.stiffness_n_rad, op.cruise_speed_m_s, op.p_correct);
  }

  // ---- output

  void publish_input(double now_s) {
    const bool fresh = outbox_box_.read();
    const LoopOutbox& o = outbox_box_.current();
    if (!fresh || o.cycle == last_cycle_) {
      // A loop that stopped making progress must not look alive: withhold operator/input so
      // that control's dead man sees it go stale.
      if (o.cycle > 0 && ++stalled_ == 3) ctx_.log().error("haptic loop stalled: operator/input withheld");
      return;
    }
    if (stalled_ >= 3) ctx_.log().info("haptic loop running again");
    stalled_ = 0;
    last_cycle_ = o.cycle;
    InputMsg msg{};
    msg.stamp_ns = dds::now_ns();
    msg.seq = ++seq_;
    msg.stick_x = o.dev.stick_x;
    msg.phi_y_rad = o.dev.phi_y_rad;
    msg.speed_m_s = o.dev.speed_m_s;
    msg.assist_off = o.dev.assist_off;
    msg.mode_request = static_cast<cohelm_input_ModeRequest>(o.mode_request);
    msg.device_ok = o.dev.device_ok;
    msg.hand_force_n = o.dev.hand_force_n;
    if (!input_w_.write(msg)) drop(Fault::kWrite, "operator/input write failed", now_s);
    log_changes(o);
    if (display_) {
      model_.t_s = now_s;
      model_.phi_y_rad = o.dev.phi_y_rad;
      model_.phi_d_rad = o.dev.haptic.phi_d_rad;
      model_.guidance_weight = o.dev.haptic.weight;
      model_.guidance_fresh = o.dev.haptic.guidance_fresh;
      model_.speed_m_s = o.dev.speed_m_s;
      model_.stick_x = o.dev.stick_x;
      model_.device_ok = o.dev.device_ok;
      model_.armed = o.dev.armed;
      model_.assist_off = o.dev.assist_off;
      model_.mode_request = mode_request_name(o.mode_request);
      // HUD: the console's own state and the video statistics.
      model_.hud.phi_y_rad = o.dev.phi_y_rad;
      model_.hud.phi_d_rad = o.dev.haptic.phi_d_rad;
      model_.hud.guidance_weight = o.dev.haptic.weight;
      model_.hud.guidance_fresh = o.dev.haptic.guidance_fresh;
      model_.hud.phi_max_rad = cfg_.console.yaw.phi_max_rad;
      model_.hud.device_ok = o.dev.device_ok;
      model_.hud.input_armed = o.dev.armed;
      model_.hud.assist_off_held = o.dev.assist_off;
      model_.hud.video = video_meter_.stats(now_s);
      if (recorder_watch_ && now_s >= next_recorder_check_s_) {
        next_recorder_check_s_ = now_s + 0.5;
        model_.hud.recording = recorder_watch_->present() ? HudRecording::kOn : HudRecording::kOff;
      }
      feed_.put_model(model_);
      if (display_->failed() && !display_failed_logged_) {
        display_failed_logged_ = true;
        ctx_.log().error("display window failed (HighGUI error); the console runs on without it");
      }
    }
    last_out_ = o;
  }

  void log_changes(const LoopOutbox& o) {
    auto& log = ctx_.log();
    const bool first = last_out_.cycle == 0;
    if (first || o.mode_request != last_out_.mode_request)
      log.info("mode request {}", mode_request_name(o.mode_request));
    if (first || o.dev.device_ok != last_out_.dev.device_ok)
      log.info(o.dev.device_ok ? "device ok" : "device missing: zero input, device_ok false");
    if (!first && o.dev.armed != last_out_.dev.armed)
      log.info(o.dev.armed ? "input armed" : "input disarmed: zero input");
    if (o.dev.haptic.guidance_fresh != last_out_.dev.haptic.guidance_fresh) {
      log.info(o.dev.haptic.guidance_fresh ? "guidance fresh" : "guidance stale or absent: centring only");
    }
    if (!first && o.dev.assist_off != last_out_.dev.assist_off)
      log.info(o.dev.assist_off ? "assist-off button held" : "assist-off button released");
  }

  void publish_recognitions() {
    RecognitionEvent e;
    while (sim_->pop_recognition(e)) {
      TrialInfo t = trial_;
      for (const auto& [gen, info] : generations_)
        if (gen == e.generation) t = info;
      EventMsg ev{};
      ev.stamp_ns = dds::now_ns();
      ev.kind = cohelm_mission_EVENT_TARGET_SEEN;
      ev.trial_index = t.trial_index;
      ev.participant = t.participant;
      set_text(ev.mode, t.mode);
      ev.value = static_cast<std::int32_t>(e.target);
      char detail[64];
      std::snprintf(detail, sizeof detail, "judged=%d correct=%d", e.judged_slits, e.correct ? 1 : 0);
      set_text(ev.detail, detail);
      if (event_w_ && !event_w_->write(ev))
        drop(Fault::kWrite, "trial/event write failed", runtime::mono_s());
      ctx_.log().info("target {} seen: {} slits judged ({} true, {}{})", e.target, e.judged_slits,
                      e.true_slits, e.correct ? "right" : "wrong", e.complete ? "" : ", glance cut short");
    }
    if (sim_->recognitions_dropped() != recognitions_dropped_) {
      recognitions_dropped_ = sim_->recognitions_dropped();
      ctx_.log().warn("{} judged targets lost (event ring full)", recognitions_dropped_);
    }
  }

  void log_sdl_events() {
    auto& log = ctx_.log();
    SdlEvent e;
    while (sdl_->pop_event(e)) {
      switch (e.kind) {
        case SdlEvent::Kind::kConnected:
          log.info("joystick connected: '{}'", e.text);
          break;
        case SdlEvent::Kind::kRemoved:
          log.warn("joystick {}: input zeroed, force released, waiting for it to come back", e.text);
          break;
        case SdlEvent::Kind::kForceFeedback:
          log.info("force feedback on '{}' (constant effect, {} N at full level)", e.text,
                   cfg_.sdl.force_max_n);
          break;
        case SdlEvent::Kind::kNoForceFeedback:
          if (!no_ff_warned_) {
            no_ff_warned_ = true;
            log.warn("no force feedback ({}): running as a plain joystick, no guidance force", e.text);
          }
          break;
        case SdlEvent::Kind::kError:
          log.error("SDL: {}", e.text);
          break;
      }
    }
    if (sdl_->arm_refused() != arm_refused_) {
      arm_refused_ = sdl_->arm_refused();
      log.warn("arm refused: centre both axes first");
    }
  }

  void log_stats() {
    const LoopOutbox& o = outbox_box_.current();
    ctx_.log().info(
        "haptic loop: {} cycles, last second period max {:.3f} ms, work max {:.3f} ms, {} overruns", o.cycle,
        o.window_period_max_ms, o.window_work_max_ms, o.overruns);
  }

  void log_summary() {
    const LoopTiming::Summary s = loop_.timing().summary();
    ctx_.log().info(
        "haptic loop statistics: {} cycles at {:.3f} ms: period p50 {:.4f} ms p99 {:.4f} ms max {:.4f} ms "
        "min {:.4f} "
        "ms; wake-up lateness p50 {:.4f} ms p99 {:.4f} ms max {:.4f} ms; work p50 {:.4f} ms p99 {:.4f} ms "
        "max {:.4f} "
        "ms; {} overruns, {} periods over 1.5x",
        s.cycles, s.nominal_ms, s.period_p50_ms, s.period_p99_ms, s.period_max_ms, s.period_min_ms,
        s.late_p50_ms, s.late_p99_ms, s.late_max_ms, s.work_p50_ms, s.work_p99_ms, s.work_max_ms, s.overruns,
        s.long_periods);
    if (sdl_ != nullptr) {
      const SdlTimings& t = sdl_->timings();
      const auto polls = t.polls.load();
      const auto updates = t.updates.load();
      ctx_.log().info(
          "SDL ({}): {} polls, mean {:.1f} us, max {:.1f} us; {} effect updates, mean {:.1f} us, max {:.1f} "
          "us",
          cfg_.sdl.io_thread ? "device thread" : "loop thread", polls,
          polls > 0 ? t.poll_sum_us.load() / static_cast<double>(polls) : 0.0, t.poll_max_us.load(), updates,
          updates > 0 ? t.update_sum_us.load() / static_cast<double>(updates) : 0.0, t.update_max_us.load());
    }
    if (display_) {
      ctx_.log().info("display: {} frames drawn, {} decode errors, longest draw {:.1f} ms",
                      display_->frames_drawn(), display_->decode_errors(), display_->draw_max_ms());
    }
  }

  runtime::Context& ctx_;
  const Config& cfg_;
  SimDevice* sim_{nullptr};
  SdlDevice* sdl_{nullptr};
  std::unique_ptr<Device> device_;
  ConsoleLoop loop_;  // runs on loop_thread_
  const dds::Participant& pp_;
  dds::Reader<GuidanceMsg> guidance_r_;
  dds::Reader<StatusMsg> status_r_;
  dds::Reader<EventMsg> trial_r_;
  std::optional<dds::Reader<TruthMsg>> truth_r_;
  std::optional<dds::Reader<MapMsg>> map_r_;
  std::optional<dds::Reader<ImageMsg>> image_r_;
  std::optional<dds::Reader<PathMsg>> path_r_;
  std::optional<dds::Reader<VehicleMsg>> vehicle_r_;
  dds::Writer<InputMsg> input_w_;
  std::optional<dds::Writer<EventMsg>> event_w_;
  dds::WaitSet ws_;

  Latest<LoopInbox> inbox_box_;
  Latest<LoopOutbox> outbox_box_;
  LoopInbox inbox_;
  std::thread loop_thread_;
  std::atomic<bool> loop_stop_{false};
  std::atomic<int> loop_state_{0};  // 0 starting, 1 running, 2 stopped, -1 failed
  std::atomic<int> rt_rc_{0};
  std::string loop_error_;  // set before loop_state_ = -1

  std::optional<OperatorWorld> world_;
  TrialInfo trial_;
  std::uint32_t generation_{0};
  std::deque<std::pair<std::uint32_t, TrialInfo>> generations_;

  DisplayFeed feed_;
  std::unique_ptr<DisplayWindow> display_;
  DisplayModel model_;
  CameraFrame frame_;
  VideoMeter video_meter_;
  std::optional<PeerWatch> recorder_watch_;
  double next_recorder_check_s_{0.0};
  bool display_failed_logged_{false};

  runtime::BurstLimiter<Fault> faults_{cfg_.fault_log_quiet_s};
  std::uint64_t dropped_{0};
  std::uint32_t seq_{0};
  std::uint64_t last_cycle_{0};
  int stalled_{0};
  LoopOutbox last_out_;
  std::uint64_t recognitions_dropped_{0};
  bool no_ff_warned_{false};
  std::uint32_t arm_refused_{0};
};

}  // namespace

int run(runtime::Context& ctx, const Config& cfg) {
  validate(cfg);
  ConsoleNode node(ctx, cfg);
  return node.spin();
}

}  // namespace cohelm::haptic_console
