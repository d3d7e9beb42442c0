# vehicle_io configuration
# Every key with its default; each comment gives range, unit and meaning.
sim:
  scenario: "u_path"  # any text; scenario name (deploy/scenarios/<name>.yaml) or path to a scenario file
  rate_factor: 1  # [0.05, 20] 1; simulated seconds per wall-clock second (--rate-factor overrides); the rates stay wall-clock
  integration_rate_hz: 500  # [200, 10000] Hz; the largest internal integration step is 1/this
  start_depth_m: 0.8  # [0.05, 10] m; depth of the vehicle origin at start and after a trial reset
  depth_time_constant_s: 1.5  # [0.05, 30] s; first-order response of the held depth to a commanded depth
  battery_v: 15.5  # [0, 30] V; battery voltage reported in vehicle/state (constant)
  hydro:
    mass_kg: 11.5  # [0.1, 100] kg; rigid-body mass (Wu 2018: 11.5)
    iz_kg_m2: 0.16  # [0.001, 10] kg m^2; yaw inertia about the body origin
    x_udot_kg: -5.5  # [-100, 0] kg; surge added mass X_u'
    y_vdot_kg: -12.7  # [-100, 0] kg; sway added mass Y_v'
    n_rdot_kg_m2: -0.12  # [-10, 0] kg m^2; yaw added inertia N_r'
    x_u_n_s_m: -4.03  # [-100, 0] N s/m; linear surge damping X_u
    y_v_n_s_m: -6.22  # [-100, 0] N s/m; linear sway damping Y_v
    n_r_nm_s_rad: -0.07  # [-10, 0] N m s/rad; linear yaw damping N_r
    x_uu_n_s2_m2: -18.18  # [-200, 0] N s^2/m^2; quadratic surge damping X_u|u|
    y_vv_n_s2_m2: -21.66  # [-200, 0] N s^2/m^2; quadratic sway damping Y_v|v|
    n_rr_nm_s2_rad2: -1.55  # [-20, 0] N m s^2/rad^2; quadratic yaw damping N_r|r|
  thrusters:
    max_forward_n: 40  # [0.1, 100] N; largest forward thrust of each thruster (T200: ~36 N at 12 V, ~51 N at 16 V)
    max_reverse_n: 30  # [0.1, 100] N; largest reverse thrust of each thruster (T200: ~29 N at 12 V, ~40 N at 16 V)
    time_constant_s: 0.08  # [0, 1] s; first-order thrust lag
  controller:
    reference_time_s: 0.1  # [0, 2] s; reference-model time constant that shapes setpoint steps (0: unfiltered)
    actuator_time_s: 0.08  # [0, 1] s; thruster lag the feedback expects (match sim.thrusters.time_constant_s)
    kp_u_1_s: 8  # [0, 50] 1/s; surge proportional gain (a bandwidth)
    ki_u_1_s2: 16  # [0, 200] 1/s^2; surge integral gain
    kp_v_1_s: 8  # [0, 50] 1/s; sway proportional gain
    ki_v_1_s2: 16  # [0, 200] 1/s^2; sway integral gain
    kp_r_1_s: 8  # [0, 50] 1/s; yaw-rate proportional gain
    ki_r_1_s2: 30  # [0, 200] 1/s^2; yaw-rate integral gain
    integral_max_x_n: 40  # [0, 200] N; clamp of the surge integral force
    integral_max_y_n: 40  # [0, 200] N; clamp of the sway integral force
    integral_max_n_nm: 4  # [0, 50] N m; clamp of the yaw integral moment
    coriolis_feedforward: true  # true or false; add the Coriolis force of the reference so that turning at speed does not slip sideways
  current:
    mean_x_m_s: 0  # [-1, 1] m/s; mean water current along world x
    mean_y_m_s: 0  # [-1, 1] m/s; mean water current along world y
    sigma_m_s: 0  # [0, 0.5] m/s; stationary std dev of the Gauss-Markov variation per axis (0: constant current)
    correlation_time_s: 30  # [0.1, 3600] s; Gauss-Markov time constant
    seed: 1  # [0, 9007199254740992] 1; seed of the current's generator
  # issue 15: the velocity sensor of the onboard controller
  velocity_sensor:
    kind: "none"  # one of: none dvl ideal; what the onboard velocity controller measures: none (a stock BlueROV2: hull-model feed-forward, gyro, accelerometers; a current pushes it), dvl (ground velocity at the DVL's rate), ideal (the true velocity, for tests)
    dvl_rate_hz: 8  # [1, 100] Hz; DVL fixes per second
    dvl_noise_m_s: 0.005  # [0, 0.5] m/s; std dev of a DVL fix per axis
    dvl_bias_m_s: 0.002  # [-0.2, 0.2] m/s; bias of every DVL fix, both axes
    dvl_dropout_prob: 0.05  # [0, 1] 1; probability that a DVL fix is lost
    dvl_gain: 0.3  # [0.001, 1] 1; the estimate moves this fraction of the way to each DVL fix
    accel_noise_m_s2_rthz: 0.002  # [0, 0.1] m/s^2/sqrt(Hz); accelerometer white-noise density
    accel_bias_m_s2: 0.005  # [-0.5, 0.5] m/s^2; accelerometer bias, both axes
    gyro_noise_rad_s: 0.002  # [0, 0.1] rad/s; std dev of a gyro sample
    gyro_bias_rad_s: 0.0005  # [-0.05, 0.05] rad/s; gyro bias
    model_time_s: 2  # [0.1, 60] s; none: crossover between the hull model (slower) and the accelerometers (faster)
    seed: 1  # [0, 9007199254740992] 1; seed of the sensor noise and dropouts
command:
  timeout_s: 0.25  # [0.02, 10] s; no fresh valid command for longer than this: zero setpoints, failsafe set
  ramp_time_s: 1  # [0, 10] s; after a failsafe the command is ramped in from 0 to 1 over this time
  max_abs_v_xi_m_s: 1.5  # [0.01, 3] m/s; a larger |v_xi| drops the command
  max_abs_v_eta_m_s: 1  # [0.01, 3] m/s; a larger |v_eta| drops the command
  max_abs_omega_rad_s: 1.5  # [0.01, 5] rad/s; a larger |omega| drops the command
  depth_min_m: 0.3  # [0, 10] m; shallowest accepted depth target (a negative target means hold, always accepted)
  depth_max_m: 1.5  # [0, 10] m; deepest accepted depth target
  armed_at_start: true  # true or false; the thrusters may run from start (the pilot arms and disarms on operator/input afterwards)
camera:
  width_px: 640  # [16, 4096] px; image width
  height_px: 480  # [16, 4096] px; image height
  hfov_deg: 80  # [10, 170] deg; horizontal field of view (square pixels)
  offset_xi_m: 0  # [-1, 1] m; optical centre ahead of the vehicle origin; the reference point of sim/truth is above it
  offset_eta_m: 0  # [-1, 1] m; optical centre left of the vehicle origin
  mount_height_m: 0.1  # [0, 1] m; optical centre above the depth reference: camera distance to the surface = depth - this
  jpeg_quality: 85  # [1, 100] 1; JPEG quality of camera/image
render:
  texture_px_per_m: 500  # [100, 2000] px/m; resolution of the pre-drawn surface (memory grows with its square)
  noise_sigma: 2  # [0, 50] grey levels; std dev of the additive sensor noise
  blur_sigma_px: 0.6  # [0, 5] px; std dev of the optics' Gaussian blur (0: off)
  brightness_variation: 0.1  # [0, 0.5] 1; per-frame global gain in [1-v, 1+v] plus a gradient of up to v/2 across the image
  background_texture_amplitude: 0.08  # [0, 0.5] 1; static low-frequency brightness texture of the surface, fraction of its brightness
  background_texture_scale_m: 0.35  # [0.05, 5] m; feature size of that texture
  slit_width_fraction: 0.22  # [0.01, 1] 1; width of a target's slit / its radius
  slit_inner_fraction: 0.3  # [0, 0.99] 1; slits run from the rim inward to this fraction of the radius
  texture_seed: 1  # [0, 9007199254740992] 1; seed of the surface texture
  noise_seed: 1  # [0, 9007199254740992] 1; base of the per-frame noise seeds (seed of frame n derives from it and n)
rates:
  step_hz: 100  # [20, 1000] Hz; control and simulation loop
  truth_hz: 100  # [1, 1000] Hz; sim/truth publication (at most rates.step_hz)
  state_hz: 50  # [1, 1000] Hz; vehicle/state publication (at most rates.step_hz), plus one sample on each failsafe change
  camera_hz: 30  # [1, 120] Hz; camera/image publication, on its own thread
  camera_nice: 5  # [0, 19] 1; nice increment of the camera thread, so that the control step wins the CPU on a busy machine
  stats_period_s: 30  # [0, 3600] s; loop statistics log line (0: never)
video:
  adaptive: true  # true or false; fit camera/image to the link: frame rate, then JPEG quality, follow the budget and camera/feedback
  max_kbit_s: 20000  # [50, 1e+06] kbit/s; budget ceiling: the link's share for video
  min_kbit_s: 150  # [10, 1e+06] kbit/s; budget floor
  start_kbit_s: 20000  # [10, 1e+06] kbit/s; budget at start, grown while delivery is clean (on a narrow tether start lower: flooding the link at once starves discovery)
  loss_threshold_frac: 0.8  # [0.05, 0.99] 1; delivered fraction of the frames below this: back off
  recover_threshold_frac: 0.95  # [0.1, 1] 1; delivered fraction at or above this: the budget grows
  decrease_factor: 0.7  # [0.1, 0.95] 1; multiplicative back-off of the budget
  increase_kbit_s_per_s: 300  # [0, 100000] kbit/s per s; growth of the budget while delivery is clean
  feedback_timeout_s: 2  # [0.1, 60] s; no camera/feedback for this long: the budget holds (no growth)
  resync_s: 1  # [0, 30] s; after such a silence, the reports of this long after the first are no verdict either (those written during a cut arrive queued when the link returns)
  probe_interval_s: 20  # [0, 600] s; after a back-off the budget grows only to 95 % of the rate that failed, for this long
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
mavlink:
  link: "udpin"  # any text; udpin (bind host:port, answer the vehicle: BlueOS topside) or udpout (send to host:port)
  host: "0.0.0.0"  # any text; udpin: IPv4 address to bind; udpout: the vehicle's or mavlink-router's IPv4 address
  port: 14550  # [1, 65535] 1; udpin: port to bind (BlueOS: 14550); udpout: destination port
  sysid: 255  # [1, 255] 1; our system id; ArduSub takes MANUAL_CONTROL only from SYSID_MYGCS (255)
  compid: 190  # [0, 255] 1; our component id (190: MAV_COMP_ID_MISSIONPLANNER)
  target_system: 1  # [1, 255] 1; the vehicle's system id
  target_component: 1  # [0, 255] 1; the autopilot's component id (armed and mode come only from it)
  heartbeat_hz: 1  # [0.2, 10] Hz; our GCS HEARTBEAT (ArduSub's GCS failsafe fires after 5 s without)
  manual_control_hz: 50  # [25, 100] Hz; MANUAL_CONTROL rate, sent always (neutral in failsafe, never silence)
  mode: 2  # [0, 255] 1; mode set on connection (ArduSub: 2 ALT_HOLD, 0 STABILIZE, 19 MANUAL)
  set_mode: true  # true or false; set mavlink.mode when the vehicle is first heard (and after a link loss)
  ack_timeout_s: 0.5  # [0.05, 5] s; a COMMAND_LONG without COMMAND_ACK is resent after this
  max_retries: 4  # [0, 20] 1; resends of a COMMAND_LONG before it is given up
  link_timeout_s: 3  # [0.5, 30] s; no vehicle HEARTBEAT for this long: link_ok false, vehicle shown disarmed
  telemetry_timeout_s: 0.5  # [0.05, 10] s; ATTITUDE or SCALED_PRESSURE2 older than this: telemetry_stale
  attitude_hz: 50  # [0, 200] Hz; ATTITUDE rate requested with SET_MESSAGE_INTERVAL (0: not requested)
  pressure_hz: 25  # [0, 200] Hz; SCALED_PRESSURE2 (depth) rate requested (0: not requested)
  sys_status_hz: 2  # [0, 50] Hz; SYS_STATUS (battery) rate requested (0: not requested)
  surface_pressure_hpa: 1013.25  # [800, 1200] hPa; absolute pressure at the surface: depth = (p - this) * 100 / (rho g)
  water_density_kg_m3: 997  # [990, 1050] kg/m^3; 997 fresh water, 1025 sea water
  heading_offset_rad: 1.570796327  # [-7, 7] rad; map heading = this - ATTITUDE.yaw (1.5708: map y points north)
  log_quiet_s: 2  # [0.1, 60] s; bad frames are logged once per burst; a burst ends after this quiet time
  ardusub:
    js_gain: 0.5  # [0.1, 1] 1; the vehicle's JS_GAIN_DEFAULT (pulse = 1500 + 0.4 * gain * stick)
    acro_yaw_p: 4.5  # [0.5, 10] 1/s; the vehicle's ACRO_YAW_P (yaw rate cdeg/s per cdeg of stick angle)
    yaw_dead_zone_us: 40  # [0, 200] us; the vehicle's RC4_DZ (yaw dead zone)
  vehicle:
    x_u_n_s_m: -4.03  # [-100, 0] N s/m; linear surge damping X_u of the vehicle (feed-forward; as sim.hydro)
    x_uu_n_s2_m2: -18.18  # [-200, 0] N s^2/m^2; quadratic surge damping X_u|u|
    y_v_n_s_m: -6.22  # [-100, 0] N s/m; linear sway damping Y_v
    y_vv_n_s2_m2: -21.66  # [-200, 0] N s^2/m^2; quadratic sway damping Y_v|v|
    max_surge_n: 113.14  # [1, 1000] N; surge force at full forward thrust (the sim's largest pure surge: 4 x 40 N x cos 45 deg)
    max_sway_n: 84.85  # [1, 1000] N; sway force at full lateral thrust (the sim's largest pure sway: 4 x 30 N x cos 45 deg)
    surge_mass_kg: 17  # [0, 200] kg; m_u = m - X_u' (mass plus surge added mass): the surge acceleration m_u a_u and the turn's sway term m_u u r that holds the hull against the centripetal force (0: neither)
    sway_mass_kg: 24.2  # [0, 200] kg; m_v = m - Y_v' (mass plus sway added mass): the sway acceleration m_v a_v and the turn's surge term -m_v v r (0: neither)
    reference_time_s: 0.3  # [0, 10] s; time constant of the velocity reference the feed-forward makes the hull follow (its acceleration m a is asked too; 0: steady-state thrust only, the hull's own M/D lag)
    coriolis_from_gyro: false  # true or false; the turn's Coriolis feed-forward at the gyro's yaw rate (false: at the commanded one)
  depth:
    gain_per_m: 1000  # [0, 5000] 1/m; z stick offset from 500 per m of depth error (ALT_HOLD climb demand)
    band_m: 0.02  # [0, 1] m; depth error below which z stays neutral (500)
    max_climb_stick: 300  # [0, 500] 1; largest |z - 500| of the depth demand
