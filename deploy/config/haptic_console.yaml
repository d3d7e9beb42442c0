# haptic_console configuration
# Every key with its default; each comment gives range, unit and meaning.
console:
  device: "sim"  # one of: sim sdl; input device (--device overrides)
  display: false  # true or false; open the operator display window (--display overrides)
  default_mode: "mc"  # one of: mc cc none; mode requested in operator/input until a TRIAL_START or the mode button changes it
  publish_rate_hz: 100  # [10, 500] Hz; operator/input publication rate
  fault_log_quiet_s: 1  # [0.05, 600] s; a rejected-input fault kind is logged once per burst; a burst ends after this long without it
  stats_period_s: 10  # [0, 3600] s; loop statistics log line every this long (0: only the summary at shutdown)
loop:
  rate_hz: 1000  # [100, 4000] Hz; haptic loop rate
  dt_max_s: 0.01  # [0.001, 0.1] s; longest time step one cycle advances the device by after a late wake-up
  rt_priority: 80  # [0, 99] 1; SCHED_FIFO priority of the loop thread; 0: normal scheduling (needs CAP_SYS_NICE when > 0)
  nice: -10  # [-20, 19] 1; nice value of the loop thread under normal scheduling; 0: unchanged (below 0 needs CAP_SYS_NICE)
  lock_memory: true  # true or false; mlockall(MCL_CURRENT | MCL_FUTURE | MCL_ONFAULT) before the loop starts: no page faults from reclaim
  slice_us: 100  # [0, 100000] us; scheduler slice the loop thread asks for under normal scheduling (Linux >= 6.12 EEVDF: a shorter slice preempts on wake-up); 0: the kernel's default
  cpu: -1  # [-1, 1023] 1; CPU the loop thread runs on alone, the process's other threads on the other CPUs; -1: no placement
  spin_us: 0  # [0, 500] us; hybrid sleep: wake this long before each deadline and spin to it (costs about this share of one CPU per period); 0: plain absolute sleep
  status_timeout_s: 0.5  # [0.05, 10] s; control/status older than this counts as no assistance for the simulated operator
  vehicle_state_timeout_s: 1  # [0.1, 10] s; vehicle/state older than this: the vehicle's arming is unknown and the arm chord asks to arm
stick:
  inertia_kg_m2: 0.001  # [1e-05, 0.1] kg m^2; simulated stick: grip + shaft + rotor inertia
  grip_lever_m: 0.1  # [0.02, 0.3] m; simulated stick: pivot to grip
  viscous_n_s_rad: 0.05  # [0, 2] N s/rad; simulated stick: viscous friction
  coulomb_n: 0.05  # [0, 1] N; simulated stick: Coulomb friction level
  coulomb_smoothing_rad_s: 0.05  # [0.0001, 1] rad/s; simulated stick: rate at which the Coulomb term reaches 76 % (tanh smoothing)
  spring_n_rad: 0.5  # [0, 20] N/rad; simulated stick: mechanical centring spring
haptic:
  force_max_n: 3.5  # [0.01, 10] N; motor force limit at the grip
  use_guidance_gains: true  # true or false; stiffness and damping from the guidance message (clamped) instead of haptic.kp/kd
  kp_n_rad: 15  # [0, 100] N/rad; own guidance stiffness; at most kp_max_n_rad
  kd_n_s_rad: 0.55  # [0, 5] N s/rad; own guidance damping; at most kd_max_n_s_rad
  kp_max_n_rad: 40  # [0.01, 100] N/rad; stiffest guidance rendered
  kd_max_n_s_rad: 1.5  # [0.01, 5] N s/rad; most guidance damping rendered
  kd_min_n_s_rad: 0.2  # [0, 5] N s/rad; guidance damping floor; at most kd_max_n_s_rad
  apply_blend: false  # true or false; weight the guidance by the message's blend as well
  centring_kp_n_rad: 5  # [0, 40] N/rad; centring stiffness
  centring_kd_n_s_rad: 0.3  # [0, 1.5] N s/rad; centring damping
  centring_force_max_n: 2  # [0, 10] N; centring force limit; at most force_max_n
  device_spring_comp_n_rad: 0.5  # [0, 20] N/rad; device spring cancelled at phi_d (= stick.spring_n_rad for the sim device)
  guidance_timeout_s: 0.1  # [0.02, 1] s; guidance received longer ago than this is stale: no guidance force, only centring
  fade_time_s: 0.25  # [0.01, 2] s; guidance weight 0 -> 1 (or back) at the rate limit
  guidance_filter_tc_s: 0.02  # [0, 0.2] s; low-pass time constant on phi_d and the gains (0: off)
speed:
  deadband: 0.05  # [0, 0.49] 1; |stick_x| below this gives V = 0
  v_forward_max_m_s: 0.3  # [0.001, 1] m/s; V at full forward stick
  v_reverse_max_m_s: 0.15  # [0, 1] m/s; |V| at full reverse stick (0: no reversing)
  expo: 0.3  # [0, 1] 1; cubic share of the speed curve
stick_map:
  omega_max_rad_s: 0.5  # (0, 3] rad/s; yaw rate at full stick travel, h's saturation (control: also the limit of |omega| and |u|)
  phi_max_rad: 0.35  # (0, 1] rad; full lateral stick travel, where h reaches omega_max (the simulated stick's stops)
  phi_deadband_rad: 0.02  # [0, 0.5] rad; |phi_y| below this gives h = 0; below phi_max_rad / 2
  rounding: 0.2  # [0.01, 0.5] 1; fraction of the live travel rounded quadratically at each end of h
sim:
  hand: "operator"  # one of: operator none; sim device: the simulated operator's hand on the stick, or none (--hand overrides)
  fixed_stick_x: 0  # [-1, 1] 1; sim device, hand none: longitudinal stick position
  truth_timeout_s: 0.2  # [0.01, 5] s; sim/truth older than this: the simulated operator lets go of the stick
  participant: 1  # [1, 100000] 1; participant until a TRIAL_START names one
  population_seed: 1  # [0, 9007199254740992] 1; population seed until a TRIAL_START gives one
  trial_seed: 1  # [0, 9007199254740992] 1; trial seed (-> the operator's noise seed) until a TRIAL_START gives one
  button_script: ""  # any text; sim device: scripted button presses 'T NAME[+NAME..] HOLD; ...' (s from the start; tests, demos); empty: none
operator:
  reaction_delay_s: 0.25  # [0, 1.5] s; perceptual + central delay (drawn per participant)
  perception_rate_hz: 30  # [5, 1000] Hz; rate at which it takes in the image
  view_ahead_m: 0.6  # [0.01, 3] m; view rectangle ahead of the vehicle origin
  view_behind_m: 0.6  # [0.01, 3] m; view rectangle behind
  view_half_width_m: 0.8  # [0.01, 3] m; view rectangle half width
  perception_noise_rad: 0.02  # [0, 0.3] rad; bearing reading noise (drawn)
  perception_noise_tc_s: 0.5  # [0.01, 10] s; correlation time of that noise
  preview_m: 0.45  # [0.1, 3] m; far aim point distance, at most view_ahead_m (drawn)
  min_aim_m: 0.15  # [0.02, 3] m; nearest usable aim point, at most preview_m
  crossover_rad_s: 1.6  # [0.1, 5] rad/s; crossover gain on the aim bearing (drawn)
  near_m: 0.15  # [0.02, 3] m; near point distance, at most preview_m
  near_gain_rad_s: 0.5  # [0, 5] rad/s; gain on the near point's bearing
  near_integral_gain_1_s2: 0.3  # [0, 5] 1/s^2; integral gain on the near point's bearing
  curvature_ff: 0.5  # [0, 1.5] 1; share of the curvature feed-forward (drawn)
  neuromuscular_tc_s: 0.1  # [0.01, 0.5] s; neuromuscular lag (drawn)
  arm:
    stiffness_n_rad: 30  # [1, 200] N/rad; arm stiffness while steering (drawn)
    compliant_stiffness_n_rad: 1.5  # [0, 200] N/rad; arm stiffness while letting the guidance work, at most stiffness_n_rad (drawn)
    damping_n_s_rad: 1  # [0, 5] N s/rad; arm damping (drawn)
    inertia_kg_m2: 0.003  # [0, 0.05] kg m^2; hand inertia on the grip (drawn)
    force_max_n: 15  # [1, 50] N; largest hand force (drawn)
    stiffness_tc_s: 0.15  # [0.01, 1] s; time constant of stiffness changes
    correction_ti_s: 0.4  # [0.05, 5] s; proprioceptive correction integral time
    correction_max_rad: 0.3  # [0, 1] rad; limit of that correction
  disagree_rad: 0.12  # [0.001, 1] rad; CC: disagreement with phi_d that makes it intervene
  disagree_dwell_s: 0.5  # [0, 10] s; CC: ... lasting this long
  agree_rad: 0.05  # [0, 1] rad; CC: disagreement below which it lets go, at most disagree_rad
  agree_dwell_s: 0.5  # [0, 10] s; CC: ... lasting this long
  concern_e2_m: 0.03  # [0.001, 1] m; CC: it takes over only while |e2| looks worse than this ...
  concern_e3_rad: 0.2  # [0.001, 3.14159] rad; CC: ... or |e3| worse than this
  assist_off_after_s: 5  # [0.001, 1000000] s; CC: intervening this long makes it hold the assist-off button
  assist_off_hold_s: 4  # [0, 60] s; CC: how long it holds the button
  cruise_speed_m_s: 0.2  # [0, 1] m/s; preferred speed (drawn)
  curve_slowdown_m: 0.3  # [0, 5] m; speed / (1 + this |rho| + ...)
  error_slowdown_1_m: 2  # [0, 20] 1/m; ... + this |e2| + ...
  heading_slowdown_1_rad: 1  # [0, 20] 1/rad; ... + this |e3|
  gap_speed_factor: 0.8  # [0, 1] 1; speed factor in gaps
  glance_speed_factor: 0.8  # [0, 1] 1; speed factor during glances
  min_speed_frac: 0.3  # [0, 1] 1; floor of the slow-downs, share of cruise
  speed_tc_s: 0.4  # [0.01, 5] s; lag of the speed hand
  stop_before_end_m: 0.05  # [0, 1] m; stops this far before the path's end
  glances_enabled: true  # true or false; glance at targets (the second task)
  glance_base_s: 0.8  # [0, 5] s; glance duration base (drawn)
  glance_per_slit_s: 0.1  # [0, 5] s; glance duration per slit
  glance_attention: 0.3  # [0, 1] 1; steering attention during a glance (drawn)
  glance_extra_delay_s: 0.35  # [0, 2] s; extra delay during a glance (drawn)
  delay_rate_max: 0.8  # [0.001, 0.999] s/s; rate limit of delay changes
  attention_tc_s: 0.1  # [0.01, 1] s; time constant of attention changes
  p_correct: 0.95  # [0, 1] 1; probability a full glance judges right (drawn)
sdl:
  device_index: -1  # [-1, 63] 1; SDL joystick index; -1: the first whose name matches
  name_contains: ""  # any text; accept only a joystick whose name contains this (empty: any)
  lateral_axis: 0  # [0, 15] 1; axis giving phi_y (full deflection = stick_map.phi_max_rad)
  lateral_invert: true  # true or false; negate the lateral axis (SDL: > 0 right; phi_y: > 0 left)
  longitudinal_axis: 1  # [0, 15] 1; axis giving stick_x
  longitudinal_invert: true  # true or false; negate the longitudinal axis (SDL: > 0 back; stick_x: > 0 forward)
  axis_deadband: 0.02  # [0, 0.49] 1; dead band of both axes, share of full deflection
  mapping_file: ""  # any text; SDL GameController mapping file (gamecontrollerdb.txt format) for pads SDL does not know; empty: SDL's built-in mappings
  require_arm: true  # true or false; zero input until the arm chord with the sticks centred (after start and re-plug)
  arm_centre_max: 0.1  # [0.001, 1] 1; both axes within this share of deflection to arm
  force_max_n: 3.5  # [0.01, 50] N; the device's force at the grip at full effect level
  force_invert: false  # true or false; negate the rendered force
  io_thread: true  # true or false; SDL calls on their own thread (else on the 1 kHz loop thread)
  io_rate_hz: 1000  # [100, 2000] Hz; polling rate of the SDL thread
  reading_timeout_s: 0.05  # [0.005, 1] s; an SDL-thread reading older than this is a device error (force released)
  rate_filter_tc_s: 0.005  # [0, 0.1] s; low-pass time constant of the stick rate estimate
buttons:
  arm_a: "start"  # any text; first button of the arm chord (an SDL GameController button name, README; empty: none)
  arm_b: "back"  # any text; second button of the arm chord (an SDL GameController button name, README; empty: none)
  disarm: "b"  # any text; one press disarms the vehicle (an SDL GameController button name, README; empty: none)
  assist_off: "leftshoulder"  # any text; held: assistance off (an SDL GameController button name, README; empty: none)
  mode_toggle: "y"  # any text; each press toggles the mode request MC <-> CC (an SDL GameController button name, README; empty: none)
  marker: "x"  # any text; each press sets a marker (operator/input marker_count) (an SDL GameController button name, README; empty: none)
  gain_up: "dpup"  # any text; each press: one speed gain step up (an SDL GameController button name, README; empty: none)
  gain_down: "dpdown"  # any text; each press: one speed gain step down (an SDL GameController button name, README; empty: none)
  debounce_s: 0.02  # [0, 0.2] s; a button change counts after holding this long
  chord_window_s: 0.3  # [0.001, 2] s; the arm chord's second button pressed within this of the first
  chord_hold_s: 0.5  # [0, 5] s; both chord buttons held this long to act
  gain_steps: 5  # [1, 10] 1; speed gain steps: gain = step / gain_steps
  gain_start: 5  # [1, 10] 1; gain step at start; at most buttons.gain_steps
display:
  rate_hz: 30  # [1, 30] Hz; window redraw rate
  scale: 1  # [0.25, 4] 1; scale of the camera image on screen
  top_down_view: false  # true or false; flip the image and its overlay left-right to read like the top-down map (else the raw upward view)
  camera_distance_m: 0.7  # [0.05, 10] m; camera to surface distance until vehicle/state reports one
  stale_s: 0.5  # [0.05, 10] s; inputs older than this are shown as stale
  path_half_length_m: 0.4  # [0.05, 5] m; half length of the drawn path line
  window_name: "cohelm haptic console"  # any text; window title
  hud: true  # true or false; draw the HUD (heading, depth, battery, armed, modes, failsafe banner, links, video, recording, assistance, guidance target on the yaw scale) over the video
  fullscreen: false  # true or false; ask the window manager for a full-screen window; HighGUI stretches the drawing to it, aspect kept
  nice: 0  # [0, 19] 1; nice value of the display thread and the OpenCV threads it starts (yields the CPU to the loop); 0: unchanged
hud:
  battery_warn_v: 14.8  # [0, 60] V; battery below this is shown as a warning
  battery_alarm_v: 14  # [0, 60] V; battery below this is an alarm and a banner; at most hud.battery_warn_v
  video_min_hz: 10  # [0, 60] Hz; video received slower than this is shown as a warning
  video_latency_warn_s: 0.3  # [0.01, 10] s; video latency (capture stamp to receipt) above this is shown as a warning
  path_min_hz: 8  # [0, 60] Hz; valid path observations slower than this: the HUD says the rate is degraded and why
dds:
  command_deadline_s: 0.1  # [0.005, 10] s; deadline of the command profile: a reader reports deadline missed when no sample came within it
  command_lease_s: 0.5  # [0.05, 30] s; liveliness lease of the command profile: a killed writer is declared not alive after it
  reliable_max_blocking_s: 0.05  # [0.001, 1] s; longest a reliable write may block on a full history
  ros2_names: false  # true or false; also publish every topic as rt/cohelm/<name> with type cohelm::msg::dds_::<Type>_ (ROS 2 names)
topics:
  camera_image: "camera/image"  # any text; DDS topic name
  camera_feedback: "camera/feedback"  # any text; DDS topic name
  camera_status: "camera/status"  # any text; DDS topic name
  vehicle_state: "vehicle/state"  # any text; DDS topic name
  vision_path: "vision/path"  # any text; DDS topic name
  operator_input: "operator/input"  # any text; DDS topic name
  control_command: "control/command"  # any text; DDS topic name
  control_guidance: "control/guidance"  # any text; DDS topic name
  control_status: "control/status"  # any text; DDS topic name
  sim_truth: "sim/truth"  # any text; DDS topic name
  mission_path: "mission/path"  # any text; DDS topic name
  trial_event: "trial/event"  # any text; DDS topic name
