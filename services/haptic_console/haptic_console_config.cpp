#include "services/haptic_console/haptic_console_config.hpp"

#include <fstream>

#include "common/stickmap/stick_map_config.hpp"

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
  b.integer(
      "loop.nice", c.loop.nice, -20, 19, "1",
      "nice value of the loop thread under normal scheduling; 0: unchanged (below 0 needs CAP_SYS_NICE)");
  b.flag(
      "loop.lock_memory", c.loop.lock_memory,
      "mlockall(MCL_CURRENT | MCL_FUTURE | MCL_ONFAULT) before the loop starts: no page faults from reclaim");
  b.integer("loop.slice_us", c.loop.slice_us, 0, 100000, "us",
            "scheduler slice the loop thread asks for under normal scheduling (Linux >= 6.12 EEVDF: a "
            "shorter slice preempts on wake-up); 0: the kernel's default");
  b.integer("loop.cpu", c.loop.cpu, -1, 1023, "1",
            "CPU the loop thread runs on alone, the process's other threads on the other CPUs; -1: no "
            "placement");
  b.integer("loop.spin_us", c.loop.spin_us, 0, 500, "us",
            "hybrid sleep: wake this long before each deadline and spin to it (costs about this share of "
            "one CPU per period); 0: plain absolute sleep");
  b.num("loop.status_timeout_s", c.loop.status_timeout_s, 0.05, 10.0, "s",
        "control/status older than this counts as no assistance for the simulated operator");
  b.num("loop.vehicle_state_timeout_s", c.loop.vehicle_state_timeout_s, 0.1, 10.0, "s",
        "vehicle/state older than this: the vehicle's arming is unknown and the arm chord asks to arm");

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

  stickmap::describe(b, c.stick_map);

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
  b.text("sim.button_script", c.button_script,
         "sim device: scripted button presses 'T NAME[+NAME..] HOLD; ...' (s from the start; tests, demos); "
         "empty: none");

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
            "axis giving phi_y (full deflection = stick_map.phi_max_rad)");
  b.flag("sdl.lateral_invert", d.lateral_invert, "negate the lateral axis (SDL: > 0 right; phi_y: > 0 left)");
  b.integer("sdl.longitudinal_axis", d.longitudinal_axis, 0, 15, "1", "axis giving stick_x");
  b.flag("sdl.longitudinal_invert", d.longitudinal_invert,
         "negate the longitudinal axis (SDL: > 0 back; stick_x: > 0 forward)");
  b.num("sdl.axis_deadband", d.axis_deadband, 0.0, 0.49, "1",
        "dead band of both axes, share of full deflection");
  b.text("sdl.mapping_file", d.mapping_file,
         "SDL GameController mapping file (gamecontrollerdb.txt format) for pads SDL does not know; "
         "empty: SDL's built-in mappings");
  b.flag("sdl.require_arm", d.require_arm,
         "zero input until the arm chord with the sticks centred (after start and re-plug)");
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

  ButtonParams& k = c.buttons;
  const char* names = " (an SDL GameController button name, README; empty: none)";
  b.text("buttons.arm_a", k.arm_a, std::string("first button of the arm chord") + names);
  b.text("buttons.arm_b", k.arm_b, std::string("second button of the arm chord") + names);
  b.text("buttons.disarm", k.disarm, std::string("one press disarms the vehicle") + names);
  b.text("buttons.assist_off", k.assist_off, std::string("held: assistance off") + names);
  b.text("buttons.mode_toggle", k.mode_toggle,
         std::string("each press toggles the mode request MC <-> CC") + names);
  b.text("buttons.marker", k.marker,
         std::string("each press sets a marker (operator/input marker_count)") + names);
  b.text("buttons.gain_up", k.gain_up, std::string("each press: one speed gain step up") + names);
  b.text("buttons.gain_down", k.gain_down, std::string("each press: one speed gain step down") + names);
  b.num("buttons.debounce_s", k.debounce_s, 0.0, 0.2, "s", "a button change counts after holding this long");
  b.num("buttons.chord_window_s", k.chord_window_s, 0.001, 2.0, "s",
        "the arm chord's second button pressed within this of the first");
  b.num("buttons.chord_hold_s", k.chord_hold_s, 0.0, 5.0, "s", "both chord buttons held this long to act");
  b.integer("buttons.gain_steps", k.gain_steps, 1, 10, "1", "speed gain steps: gain = step / gain_steps");
  b.integer("buttons.gain_start", k.gain_start, 1, 10, "1", "gain step at start; at most buttons.gain_steps");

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
  b.integer(
      "display.nice", w.nice, 0, 19, "1",
      "nice value of the display thread and the OpenCV threads it starts (yields the CPU to the loop); 0: "
      "unchanged");
  HudParams& hp = w.hud_params;
  b.num("hud.battery_warn_v", hp.battery_warn_v, 0.0, 60.0, "V", "battery below this is shown as a warning");
  b.num("hud.battery_alarm_v", hp.battery_alarm_v, 0.0, 60.0, "V",
        "battery below this is an alarm and a banner; at most hud.battery_warn_v");
  b.num("hud.video_min_hz", hp.video_min_hz, 0.0, 60.0, "Hz",
        "video received slower than this is shown as a warning");
  b.num("hud.video_latency_warn_s", hp.video_latency_warn_s, 0.01, 10.0, "s",
        "video latency (capture stamp to receipt) above this is shown as a warning");
  b.num("hud.path_min_hz", hp.path_min_hz, 0.0, 60.0, "Hz",
        "valid path observations slower than this: the HUD says the rate is degraded and why");

  dds::describe(b, c.qos);
  dds::topics::describe(b, c.topics);
}

ConsoleParams console_params(const Config& c) {
  ConsoleParams p = c.console;
  p.yaw = {c.stick_map.omega_max_rad_s, c.stick_map.phi_max_rad, c.stick_map.phi_deadband_rad,
           c.stick_map.rounding};
  p.stick.phi_max_rad = c.stick_map.phi_max_rad;  // one key for the travel
  return p;
}

std::vector<ScriptedPress> button_script_of(const Config& c) {
  std::string why;
  std::optional<std::vector<ScriptedPress>> s = parse_button_script(c.button_script, &why);
  if (!s) throw config::ConfigError("sim.button_script: " + why);
  return *s;
}

ModeRequest mode_of(const std::string& s) {
  return s == "cc" ? ModeRequest::kCc : (s == "mc" ? ModeRequest::kMc : ModeRequest::kNone);
}

void validate(const Config& c) {
  // Each key's own range is enforced by describe(); the cores' constructors check the rules
  // between keys and throw config::KeyError carrying the key. The SDL device is not built
  // here (that would need SDL): its only rule between keys is checked below.
  try {
    const ConsoleParams cp = console_params(c);
    const SimConsole check(cp);
    OperatorWorld w;
    w.path = geometry::Path({}, {{1.0, 0.0}});
    const SimOperator op(c.op, w, check.yaw_map(), check.speed_map());
    validate(c.disp.hud_params);
  } catch (const config::KeyError& e) {
    throw config::ConfigError(e.key() + ": " + e.rule());
  }
  try {
    const ButtonLogic check(c.buttons);
  } catch (const std::invalid_argument& e) {
    throw config::ConfigError(e.what());  // "buttons.<key>: ..."
  }
  (void)button_script_of(c);
  // SDL reads the mapping file at start; that it is there and readable is known now.
  if (!c.sdl.mapping_file.empty() && !std::ifstream(c.sdl.mapping_file).good()) {
    throw config::ConfigError("sdl.mapping_file: cannot read '" + c.sdl.mapping_file + "'");
  }
  if (c.sdl.lateral_axis == c.sdl.longitudinal_axis) {
    throw config::ConfigError("sdl.longitudinal_axis: must differ from sdl.lateral_axis");
  }
  if (c.loop.rate_hz < 2.0 * c.publish_rate_hz) {
    throw config::ConfigError("loop.rate_hz: must be at least twice console.publish_rate_hz");
  }
}

}  // namespace cohelm::haptic_console
