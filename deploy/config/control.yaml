# control configuration
# Every key with its default; each comment gives range, unit and meaning.
control:
  rate_hz: 50  # [5, 500] Hz; floor rate of the control step: a step (and command, guidance, status) at least this often even without new input; the period must be at most half of timeouts.operator_timeout_s
  max_rate_hz: 1000  # [5, 2000] Hz; ceiling of the step and publication rate: a new path observation or operator input triggers a step at once unless the last one is less than 1/max_rate_hz ago; at least rate_hz (equal: purely periodic)
  default_mode: "mc"  # one of: mc cc; mode after start; OperatorInput.mode_request switches it at run time
  depth_setpoint_m: -1  # [-1, 300] m; depth setpoint sent with every command, positive down; < 0 sends -1: hold the current depth
  fault_log_quiet_s: 1  # [0.05, 600] s; a rejected-input fault (topic, kind, field) is logged once per burst; a burst ends after this long without that fault (every dropped sample is counted in status.inputs_dropped)
law:
  k2_1_m2: 1  # (0, 100] 1/m^2; K2, weight of e2^2 in V0 = K2 e2^2/2 + K3 e3^2/2
  k3_1_rad2: 1  # (0, 100] 1/rad^2; K3, weight of e3^2 in V0
  c0_1_s: 1  # (0, 100] 1/s; c0 of the Sontag-type gain p; heading gain near the path
  alpha_1_m: 6  # (0, 50] 1/m; alpha of beta = sgn(V) atan(alpha e2): how steeply the translation turns toward the path
  beta_max_rad: 0.8  # (0, 1.5] rad; limit of |beta|
  drift_gain_1_s2: 0.3  # [0, 5] 1/s^2; k_d of the body-fixed lateral drift estimate d' = -k_d e2, commanded as v_eta -= d (0: off)
  current_gain_1_s2: 0.3  # [0, 5] 1/s^2; k_w of the world-fixed water current estimate w' = (k_w/K2) R(theta) phi(e2, e3, rho), both components, commanded as v -= R(theta)^T w (0: off; both 0: the paper's law)
  drift_max_m_s: 0.2  # [0, 1] m/s; clamp of |d| and of |w|
  drift_min_speed_m_s: 0.05  # [0, 1] m/s; d and w adapt only while |V| is at least this (not observable when hovering)
  drift_along_gain: 0.25  # [0, 1] 1; kappa: weight of the e3 rho term in the along-track part of the current estimate (1: full gradient)
  drift_hold_s: 10  # [0, 120] s; CC: the current compensation stays applied this long while the path is invalid or stale (a gap), then fades out
  drift_resume_s: 3  # [0, 60] s; after the vehicle was lost (vehicle/state stale) and is back, d and w do not adapt for this long (the recovery is not the water's doing)
  curvature_feedforward: true  # true or false; add the yaw rate that keeps e3 constant on a curve (without it the law chatters on arcs)
  feedforward_fade_rad: 0.3  # [0.01, 0.7803981634] rad; the feedforward fades out over this last part of the e3 range of D; at most (pi/2 - e3_margin_rad)/2
  e3_margin_rad: 0.1  # [0.01, 1] rad; the law is evaluated with |e3| clamped to pi/2 - e3_margin_rad (domain D)
  curvature_margin: 0.2  # [0.01, 0.9] 1; the law is evaluated with e2 clamped so that 1 + rho e2 / cos e3 >= this (domain D)
limits:
  v_max_m_s: 0.35  # (0, 2] m/s; limit of |v_xi| and |v_eta|; the translation is scaled keeping its direction
stick_map:
  omega_max_rad_s: 0.5  # (0, 3] rad/s; yaw rate at full stick travel, h's saturation (control: also the limit of |omega| and |u|)
  phi_max_rad: 0.35  # (0, 1] rad; full lateral stick travel, where h reaches omega_max (the simulated stick's stops)
  phi_deadband_rad: 0.02  # [0, 0.5] rad; |phi_y| below this gives h = 0; below phi_max_rad / 2
  rounding: 0.2  # [0.01, 0.5] 1; fraction of the live travel rounded quadratically at each end of h
guidance:
  guidance_bridge_rad_s: 0.005  # [0, 0.3] rad/s; |u| below this maps to a straight ramp of stick targets (continuous phi_d at u = 0); at most omega_max_rad_s / 10; 0: exact inverse
  guidance_kp_n_rad: 4  # [0, 100] N/rad; guidance stiffness toward phi_d, scaled by the blend weight
  guidance_kd_n_s_rad: 0.1  # [0, 10] N s/rad; guidance damping of the stick rate, scaled by the blend weight
timeouts:
  operator_timeout_s: 0.2  # (0, 5] s; operator input received longer ago than this: dead man, zero command
  path_timeout_s: 0.3  # (0, 5] s; path observation received longer ago than this: assistance off, reason PATH_STALE
  vehicle_timeout_s: 0.5  # (0, 10] s; vehicle state received longer ago than this: assistance off, reason NO_VEHICLE
  future_tolerance_s: 0.05  # [0, 1] s; a sample stamped further ahead than this counts as stale (the node stamps by receive time)
blend:
  blend_time_s: 1  # [0, 10] s; assistance weight 0 -> 1 over this time after (re-)engaging; 0 switches at once
  fade_out_s: 0.3  # [0, 5] s; assistance weight 1 -> 0 over this time when it turns off; 0 switches at once
  dt_max_s: 0.1  # (0, 1] s; longest time step the blend advances by in one cycle
inputs:
  speed_input_max_m_s: 1  # (0, 5] m/s; |OperatorInput.speed_m_s| accepted; larger is dropped
  e2_input_max_m: 2  # (0, 20] m; |PathObservation.e2_m| accepted on a valid observation
  rho_input_max_1_m: 10  # (0, 100] 1/m; |PathObservation.rho_1_m| accepted on a valid observation
  phi_input_max_rad: 1.5  # [0, 3.2] rad; |OperatorInput.phi_y_rad| accepted; at least phi_max_rad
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
