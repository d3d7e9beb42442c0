#include "services/vehicle_io/vehicle_io_config.hpp"

#include <stdexcept>

#include "common/geometry/frames.hpp"

namespace cohelm::vehicle_io {

namespace {

void describe_mavlink(config::Binder& b, Config& c) {
  MavlinkBackendParams& m = c.mavlink;
  mavlink::GcsParams& g = m.gcs;
  b.text("mavlink.link", m.link,
         "udpin (bind host:port, answer the vehicle: BlueOS topside) or udpout (send to host:port)");
  b.text("mavlink.host", m.host,
         "udpin: IPv4 address to bind; udpout: the vehicle's or mavlink-router's IPv4 address");
  b.integer("mavlink.port", m.port, 1, 65535, "1",
            "udpin: port to bind (BlueOS: 14550); udpout: destination port");
  b.integer("mavlink.sysid", c.mavlink_sysid, 1, 255, "1",
            "our system id; ArduSub takes MANUAL_CONTROL only from SYSID_MYGCS (255)");
  b.integer("mavlink.compid", c.mavlink_compid, 0, 255, "1",
            "our component id (190: MAV_COMP_ID_MISSIONPLANNER)");
  b.integer("mavlink.target_system", c.mavlink_target_system, 1, 255, "1", "the vehicle's system id");
  b.integer("mavlink.target_component", c.mavlink_target_component, 0, 255, "1",
            "the autopilot's component id (armed and mode come only from it)");
  b.num("mavlink.heartbeat_hz", g.heartbeat_hz, 0.2, 10.0, "Hz",
        "our GCS HEARTBEAT (ArduSub's GCS failsafe fires after 5 s without)");
  b.num("mavlink.manual_control_hz", g.manual_hz, 25.0, 100.0, "Hz",
        "MANUAL_CONTROL rate, sent always (neutral in failsafe, never silence)");
  b.integer("mavlink.mode", c.mavlink_mode, 0, 255, "1",
            "mode set on connection (ArduSub: 2 ALT_HOLD, 0 STABILIZE, 19 MANUAL)");
  b.flag("mavlink.set_mode", g.set_mode,
         "set mavlink.mode when the vehicle is first heard (and after a link loss)");
  b.num("mavlink.ack_timeout_s", g.ack_timeout_s, 0.05, 5.0, "s",
        "a COMMAND_LONG without COMMAND_ACK is resent after this");
  b.integer("mavlink.max_retries", g.max_retries, 0, 20, "1",
            "resends of a COMMAND_LONG before it is given up");
  b.num("mavlink.link_timeout_s", g.link_timeout_s, 0.5, 30.0, "s",
        "no vehicle HEARTBEAT for this long: link_ok false, vehicle shown disarmed");
  b.num("mavlink.telemetry_timeout_s", m.telemetry_timeout_s, 0.05, 10.0, "s",
        "ATTITUDE or SCALED_PRESSURE2 older than this: telemetry_stale");
  b.num("mavlink.attitude_hz", g.attitude_hz, 0.0, 200.0, "Hz",
        "ATTITUDE rate requested with SET_MESSAGE_INTERVAL (0: not requested)");
  b.num("mavlink.pressure_hz", g.pressure_hz, 0.0, 200.0, "Hz",
        "SCALED_PRESSURE2 (depth) rate requested (0: not requested)");
  b.num("mavlink.sys_status_hz", g.sys_status_hz, 0.0, 50.0, "Hz",
        "SYS_STATUS (battery) rate requested (0: not requested)");
  b.num("mavlink.surface_pressure_hpa", m.surface_pressure_hpa, 800.0, 1200.0, "hPa",
        "absolute pressure at the surface: depth = (p - this) * 100 / (rho g)");
  b.num("mavlink.water_density_kg_m3", m.water_density_kg_m3, 990.0, 1050.0, "kg/m^3",
        "997 fresh water, 1025 sea water");
  b.num("mavlink.heading_offset_rad", m.heading_offset_rad, -7.0, 7.0, "rad",
        "map heading = this - ATTITUDE.yaw (1.5708: map y points north)");
  b.num("mavlink.log_quiet_s", m.log_quiet_s, 0.1, 60.0, "s",
        "bad frames are logged once per burst; a burst ends after this quiet time");
  b.num("mavlink.ardusub.js_gain", m.ardusub.js_gain, 0.1, 1.0, "1",
        "the vehicle's JS_GAIN_DEFAULT (pulse = 1500 + 0.4 * gain * stick)");
  b.num("mavlink.ardusub.acro_yaw_p", m.ardusub.acro_yaw_p, 0.5, 10.0, "1/s",
        "the vehicle's ACRO_YAW_P (yaw rate cdeg/s per cdeg of stick angle)");
  b.num("mavlink.ardusub.yaw_dead_zone_us", m.ardusub.yaw_dead_zone_us, 0.0, 200.0, "us",
        "the vehicle's RC4_DZ (yaw dead zone)");
  mavlink::FeedForwardParams& f = m.feed_forward;
  b.num("mavlink.vehicle.x_u_n_s_m", f.x_u_n_s_m, -100.0, 0.0, "N s/m",
        "linear surge damping X_u of the vehicle (feed-forward; as sim.hydro)");
  b.num("mavlink.vehicle.x_uu_n_s2_m2", f.x_uu_n_s2_m2, -200.0, 0.0, "N s^2/m^2",
        "quadratic surge damping X_u|u|");
  b.num("mavlink.vehicle.y_v_n_s_m", f.y_v_n_s_m, -100.0, 0.0, "N s/m", "linear sway damping Y_v");
  b.num("mavlink.vehicle.y_vv_n_s2_m2", f.y_vv_n_s2_m2, -200.0, 0.0, "N s^2/m^2",
        "quadratic sway damping Y_v|v|");
  b.num("mavlink.vehicle.max_surge_n", f.max_surge_n, 1.0, 1000.0, "N",
        "surge force at full forward thrust (the sim's largest pure surge: 4 x 40 N x cos 45 deg)");
  b.num("mavlink.vehicle.max_sway_n", f.max_sway_n, 1.0, 1000.0, "N",
        "sway force at full lateral thrust (the sim's largest pure sway: 4 x 30 N x cos 45 deg)");
  b.num("mavlink.vehicle.surge_mass_kg", f.surge_mass_kg, 0.0, 200.0, "kg",
        "m_u = m - X_u' (mass plus surge added mass): the surge acceleration m_u a_u and the turn's "
        "sway term m_u u r that holds the hull against the centripetal force (0: neither)");
  b.num("mavlink.vehicle.sway_mass_kg", f.sway_mass_kg, 0.0, 200.0, "kg",
        "m_v = m - Y_v' (mass plus sway added mass): the sway acceleration m_v a_v and the turn's "
        "surge term -m_v v r (0: neither)");
  b.num("mavlink.vehicle.reference_time_s", f.reference_time_s, 0.0, 10.0, "s",
        "time constant of the velocity reference the feed-forward makes the hull follow (its "
        "acceleration m a is asked too; 0: steady-state thrust only, the hull's own M/D lag)");
  b.flag("mavlink.vehicle.coriolis_from_gyro", f.coriolis_from_gyro,
         "the turn's Coriolis feed-forward at the gyro's yaw rate (false: at the commanded one)");
  b.num("mavlink.depth.gain_per_m", f.depth_gain_per_m, 0.0, 5000.0, "1/m",
        "z stick offset from 500 per m of depth error (ALT_HOLD climb demand)");
  b.num("mavlink.depth.band_m", f.depth_band_m, 0.0, 1.0, "m",
        "depth error below which z stays neutral (500)");
  b.num("mavlink.depth.max_climb_stick", f.max_climb_stick, 0.0, 500.0, "1",
        "largest |z - 500| of the depth demand");
}

}  // namespace

MavlinkBackendParams mavlink_params(const Config& c) {
  MavlinkBackendParams p = c.mavlink;
  p.gcs.self.sysid = static_cast<std::uint8_t>(c.mavlink_sysid);
  p.gcs.self.compid = static_cast<std::uint8_t>(c.mavlink_compid);
  p.gcs.target_system = static_cast<std::uint8_t>(c.mavlink_target_system);
  p.gcs.target_component = static_cast<std::uint8_t>(c.mavlink_target_component);
  p.gcs.mode = static_cast<std::uint32_t>(c.mavlink_mode);
  p.camera_mount_height_m = c.sim.mount_height_m;
  return p;
}

void describe(config::Binder& b, Config& c) {
  sim::SimVehicleParams& v = c.sim.vehicle;
  b.text("sim.scenario", c.scenario,
         "scenario name (deploy/scenarios/<name>.yaml) or path to a scenario file");
  b.num("sim.rate_factor", c.rate_factor, 0.05, 20.0, "1",
        "simulated seconds per wall-clock second (--rate-factor overrides); the rates stay wall-clock");
  b.num("sim.integration_rate_hz", v.integration_rate_hz, 200.0, 10000.0, "Hz",
        "the largest internal integration step is 1/this");
  b.num("sim.start_depth_m", c.sim.start_depth_m, 0.05, 10.0, "m",
        "depth of the vehicle origin at start and after a trial reset");
  b.num("sim.depth_time_constant_s", c.sim.depth_time_constant_s, 0.05, 30.0, "s",
        "first-order response of the held depth to a commanded depth");
  b.num("sim.battery_v", c.sim.battery_v, 0.0, 30.0, "V",
        "battery voltage reported in vehicle/state (constant)");

  b.num("sim.hydro.mass_kg", v.hydro.mass_kg, 0.1, 100.0, "kg", "rigid-body mass (Wu 2018: 11.5)");
  b.num("sim.hydro.iz_kg_m2", v.hydro.iz_kg_m2, 0.001, 10.0, "kg m^2", "yaw inertia about the body origin");
  b.num("sim.hydro.x_udot_kg", v.hydro.x_udot_kg, -100.0, 0.0, "kg", "surge added mass X_u'");
  b.num("sim.hydro.y_vdot_kg", v.hydro.y_vdot_kg, -100.0, 0.0, "kg", "sway added mass Y_v'");
  b.num("sim.hydro.n_rdot_kg_m2", v.hydro.n_rdot_kg_m2, -10.0, 0.0, "kg m^2", "yaw added inertia N_r'");
  b.num("sim.hydro.x_u_n_s_m", v.hydro.x_u_n_s_m, -100.0, 0.0, "N s/m", "linear surge damping X_u");
  b.num("sim.hydro.y_v_n_s_m", v.hydro.y_v_n_s_m, -100.0, 0.0, "N s/m", "linear sway damping Y_v");
  b.num("sim.hydro.n_r_nm_s_rad", v.hydro.n_r_nm_s_rad, -10.0, 0.0, "N m s/rad", "linear yaw damping N_r");
  b.num("sim.hydro.x_uu_n_s2_m2", v.hydro.x_uu_n_s2_m2, -200.0, 0.0, "N s^2/m^2",
        "quadratic surge damping X_u|u|");
  b.num("sim.hydro.y_vv_n_s2_m2", v.hydro.y_vv_n_s2_m2, -200.0, 0.0, "N s^2/m^2",
        "quadratic sway damping Y_v|v|");
  b.num("sim.hydro.n_rr_nm_s2_rad2", v.hydro.n_rr_nm_s2_rad2, -20.0, 0.0, "N m s^2/rad^2",
        "quadratic yaw damping N_r|r|");

  b.num("sim.thrusters.max_forward_n", c.thruster_max_forward_n, 0.1, 100.0, "N",
        "largest forward thrust of each thruster (T200: ~36 N at 12 V, ~51 N at 16 V)");
  b.num("sim.thrusters.max_reverse_n", c.thruster_max_reverse_n, 0.1, 100.0, "N",
        "largest reverse thrust of each thruster (T200: ~29 N at 12 V, ~40 N at 16 V)");
  b.num("sim.thrusters.time_constant_s", v.thrusters.time_constant_s, 0.0, 1.0, "s",
        "first-order thrust lag");

  sim::VelocityControllerParams& k = v.controller;
  b.num("sim.controller.reference_time_s", k.reference_time_s, 0.0, 2.0, "s",
        "reference-model time constant that shapes setpoint steps (0: unfiltered)");
  b.num("sim.controller.actuator_time_s", k.actuator_time_s, 0.0, 1.0, "s",
        "thruster lag the feedback expects (match sim.thrusters.time_constant_s)");
  b.num("sim.controller.kp_u_1_s", k.kp_u_1_s, 0.0, 50.0, "1/s", "surge proportional gain (a bandwidth)");
  b.num("sim.controller.ki_u_1_s2", k.ki_u_1_s2, 0.0, 200.0, "1/s^2", "surge integral gain");
  b.num("sim.controller.kp_v_1_s", k.kp_v_1_s, 0.0, 50.0, "1/s", "sway proportional gain");
  b.num("sim.controller.ki_v_1_s2", k.ki_v_1_s2, 0.0, 200.0, "1/s^2", "sway integral gain");
  b.num("sim.controller.kp_r_1_s", k.kp_r_1_s, 0.0, 50.0, "1/s", "yaw-rate proportional gain");
  b.num("sim.controller.ki_r_1_s2", k.ki_r_1_s2, 0.0, 200.0, "1/s^2", "yaw-rate integral gain");
  b.num("sim.controller.integral_max_x_n", k.integral_max_x_n, 0.0, 200.0, "N",
        "clamp of the surge integral force");
  b.num("sim.controller.integral_max_y_n", k.integral_max_y_n, 0.0, 200.0, "N",
        "clamp of the sway integral force");
  b.num("sim.controller.integral_max_n_nm", k.integral_max_n_nm, 0.0, 50.0, "N m",
        "clamp of the yaw integral moment");
  b.flag("sim.controller.coriolis_feedforward", k.coriolis_feedforward,
         "add the Coriolis force of the reference so that turning at speed does not slip sideways");

  sim::CurrentParams& w = v.current;
  b.num("sim.current.mean_x_m_s", w.mean_x_m_s, -1.0, 1.0, "m/s", "mean water current along world x");
  b.num("sim.current.mean_y_m_s", w.mean_y_m_s, -1.0, 1.0, "m/s", "mean water current along world y");
  b.num("sim.current.sigma_m_s", w.sigma_m_s, 0.0, 0.5, "m/s",
        "stationary std dev of the Gauss-Markov variation per axis (0: constant current)");
  b.num("sim.current.correlation_time_s", w.correlation_time_s, 0.1, 3600.0, "s",
        "Gauss-Markov time constant");
  b.integer("sim.current.seed", c.current_seed, 0, int64_t{1} << 53, "1", "seed of the current's generator");

  // --- issue 15: the velocity sensor of the onboard controller ---
  sim::VelocitySensorParams& vs = v.velocity_sensor;
  b.text(
      "sim.velocity_sensor.kind", c.velocity_sensor,
      "what the onboard velocity controller measures: none (a stock BlueROV2: hull-model feed-forward, gyro, "
      "accelerometers; a current pushes it), dvl (ground velocity at the DVL's rate), ideal (the true "
      "velocity, for tests)",
      {"none", "dvl", "ideal"});
  b.num("sim.velocity_sensor.dvl_rate_hz", vs.dvl_rate_hz, 1.0, 100.0, "Hz", "DVL fixes per second");
  b.num("sim.velocity_sensor.dvl_noise_m_s", vs.dvl_noise_m_s, 0.0, 0.5, "m/s",
        "std dev of a DVL fix per axis");
  b.num("sim.velocity_sensor.dvl_bias_m_s", vs.dvl_bias_m_s, -0.2, 0.2, "m/s",
        "bias of every DVL fix, both axes");
  b.num("sim.velocity_sensor.dvl_dropout_prob", vs.dvl_dropout_prob, 0.0, 1.0, "1",
        "probability that a DVL fix is lost");
  b.num("sim.velocity_sensor.dvl_gain", vs.dvl_gain, 0.001, 1.0, "1",
        "the estimate moves this fraction of the way to each DVL fix");
  b.num("sim.velocity_sensor.accel_noise_m_s2_rthz", vs.accel_noise_m_s2_rthz, 0.0, 0.1, "m/s^2/sqrt(Hz)",
        "accelerometer white-noise density");
  b.num("sim.velocity_sensor.accel_bias_m_s2", vs.accel_bias_m_s2, -0.5, 0.5, "m/s^2",
        "accelerometer bias, both axes");
  b.num("sim.velocity_sensor.gyro_noise_rad_s", vs.gyro_noise_rad_s, 0.0, 0.1, "rad/s",
        "std dev of a gyro sample");
  b.num("sim.velocity_sensor.gyro_bias_rad_s", vs.gyro_bias_rad_s, -0.05, 0.05, "rad/s", "gyro bias");
  b.num("sim.velocity_sensor.model_time_s", vs.model_time_s, 0.1, 60.0, "s",
        "none: crossover between the hull model (slower) and the accelerometers (faster)");
  b.integer("sim.velocity_sensor.seed", c.velocity_sensor_seed, 0, int64_t{1} << 53, "1",
            "seed of the sensor noise and dropouts");

  sim::CommandGateParams& g = c.gate;
  b.num("command.timeout_s", g.timeout_s, 0.02, 10.0, "s",
        "no fresh valid command for longer than this: zero setpoints, failsafe set");
  b.num("command.ramp_time_s", g.ramp_time_s, 0.0, 10.0, "s",
        "after a failsafe the command is ramped in from 0 to 1 over this time");
  b.num("command.max_abs_v_xi_m_s", g.max_abs_u_m_s, 0.01, 3.0, "m/s", "a larger |v_xi| drops the command");
  b.num("command.max_abs_v_eta_m_s", g.max_abs_v_m_s, 0.01, 3.0, "m/s", "a larger |v_eta| drops the command");
  b.num("command.max_abs_omega_rad_s", g.max_abs_r_rad_s, 0.01, 5.0, "rad/s",
        "a larger |omega| drops the command");
  b.num("command.depth_min_m", c.depth.min_m, 0.0, 10.0, "m",
        "shallowest accepted depth target (a negative target means hold, always accepted)");
  b.num("command.depth_max_m", c.depth.max_m, 0.0, 10.0, "m", "deepest accepted depth target");
  b.flag("command.armed_at_start", g.armed_at_start,
         "the thrusters may run from start (the pilot arms and disarms on operator/input afterwards)");

  b.integer("camera.width_px", c.camera_width_px, 16, 4096, "px", "image width");
  b.integer("camera.height_px", c.camera_height_px, 16, 4096, "px", "image height");
  b.num("camera.hfov_deg", c.camera_hfov_deg, 10.0, 170.0, "deg", "horizontal field of view (square pixels)");
  b.num("camera.offset_xi_m", c.camera_offset_xi_m, -1.0, 1.0, "m",
        "optical centre ahead of the vehicle origin; the reference point of sim/truth is above it");
  b.num("camera.offset_eta_m", c.camera_offset_eta_m, -1.0, 1.0, "m",
        "optical centre left of the vehicle origin");
  b.num("camera.mount_height_m", c.sim.mount_height_m, 0.0, 1.0, "m",
        "optical centre above the depth reference: camera distance to the surface = depth - this");
  b.integer("camera.jpeg_quality", c.sim.jpeg_quality, 1, 100, "1", "JPEG quality of camera/image");

  RenderOptions& r = c.sim.render;
  b.num("render.texture_px_per_m", r.texture_px_per_m, 100.0, 2000.0, "px/m",
        "resolution of the pre-drawn surface (memory grows with its square)");
  b.num("render.noise_sigma", r.noise_sigma, 0.0, 50.0, "grey levels",
        "std dev of the additive sensor noise");
  b.num("render.blur_sigma_px", r.blur_sigma_px, 0.0, 5.0, "px",
        "std dev of the optics' Gaussian blur (0: off)");
  b.num("render.brightness_variation", r.brightness_variation, 0.0, 0.5, "1",
        "per-frame global gain in [1-v, 1+v] plus a gradient of up to v/2 across the image");
  b.num("render.background_texture_amplitude", r.background_texture_amplitude, 0.0, 0.5, "1",
        "static low-frequency brightness texture of the surface, fraction of its brightness");
  b.num("render.background_texture_scale_m", r.background_texture_scale_m, 0.05, 5.0, "m",
        "feature size of that texture");
  b.num("render.slit_width_fraction", r.slit_width_fraction, 0.01, 1.0, "1",
        "width of a target's slit / its radius");
  b.num("render.slit_inner_fraction", r.slit_inner_fraction, 0.0, 0.99, "1",
        "slits run from the rim inward to this fraction of the radius");
  b.integer("render.texture_seed", c.texture_seed, 0, int64_t{1} << 53, "1", "seed of the surface texture");
  b.integer("render.noise_seed", c.noise_seed, 0, int64_t{1} << 53, "1",
            "base of the per-frame noise seeds (seed of frame n derives from it and n)");

  b.num("rates.step_hz", c.rates.step_hz, 20.0, 1000.0, "Hz", "control and simulation loop");
  b.num("rates.truth_hz", c.rates.truth_hz, 1.0, 1000.0, "Hz",
        "sim/truth publication (at most rates.step_hz)");
  b.num("rates.state_hz", c.rates.state_hz, 1.0, 1000.0, "Hz",
        "vehicle/state publication (at most rates.step_hz), plus one sample on each failsafe change");
  b.num("rates.camera_hz", c.rates.camera_hz, 1.0, 120.0, "Hz",
        "camera/image publication, on its own thread");
  b.integer("rates.camera_nice", c.rates.camera_nice, 0, 19, "1",
            "nice increment of the camera thread, so that the control step wins the CPU on a busy machine");
  b.num("rates.stats_period_s", c.rates.stats_period_s, 0.0, 3600.0, "s",
        "loop statistics log line (0: never)");

  video::BudgetParams& vb = c.video;
  b.flag(
      "video.adaptive", vb.adaptive,
      "fit camera/image to the link: frame rate, then JPEG quality, follow the budget and camera/feedback");
  b.num("video.max_kbit_s", vb.max_kbit_s, 50.0, 1.0e6, "kbit/s",
        "budget ceiling: the link's share for video");
  b.num("video.min_kbit_s", vb.min_kbit_s, 10.0, 1.0e6, "kbit/s", "budget floor");
  b.num(
      "video.start_kbit_s", vb.start_kbit_s, 10.0, 1.0e6, "kbit/s",
      "budget at start, grown while delivery is clean (on a narrow tether start lower: flooding the link at "
      "once starves discovery)");
  b.num("video.loss_threshold_frac", vb.loss_threshold_frac, 0.05, 0.99, "1",
        "delivered fraction of the frames below this: back off");
  b.num("video.recover_threshold_frac", vb.recover_threshold_frac, 0.1, 1.0, "1",
        "delivered fraction at or above this: the budget grows");
  b.num("video.decrease_factor", vb.decrease_factor, 0.1, 0.95, "1", "multiplicative back-off of the budget");
  b.num("video.increase_kbit_s_per_s", vb.increase_kbit_s_per_s, 0.0, 1.0e5, "kbit/s per s",
        "growth of the budget while delivery is clean");
  b.num("video.feedback_timeout_s", vb.feedback_timeout_s, 0.1, 60.0, "s",
        "no camera/feedback for this long: the budget holds (no growth)");
  b.num("video.resync_s", vb.resync_s, 0.0, 30.0, "s",
        "after such a silence, the reports of this long after the first are no verdict either (those "
        "written during a cut arrive queued when the link returns)");
  b.num("video.probe_interval_s", vb.probe_interval_s, 0.0, 600.0, "s",
        "after a back-off the budget grows only to 95 % of the rate that failed, for this long");

  dds::describe(b, c.qos);
  dds::topics::describe(b, c.topics);
  describe_mavlink(b, c);
}

SimBackendParams sim_params(const Config& c) {
  SimBackendParams p = c.sim;
  for (sim::ThrusterSpec& t : p.vehicle.thrusters.layout) {
    t.max_forward_n = c.thruster_max_forward_n;
    t.max_reverse_n = c.thruster_max_reverse_n;
  }
  p.vehicle.current.seed = static_cast<std::uint64_t>(c.current_seed);
  // issue 15: the velocity sensor (the text was checked against the allowed names).
  sim::parse_velocity_sensor(c.velocity_sensor, p.vehicle.velocity_sensor.kind);
  p.vehicle.velocity_sensor.seed = static_cast<std::uint64_t>(c.velocity_sensor_seed);
  p.render.texture_seed = static_cast<std::uint64_t>(c.texture_seed);
  p.noise_seed = static_cast<std::uint64_t>(c.noise_seed);
  p.camera = geometry::CameraModel::from_fov(c.camera_width_px, c.camera_height_px,
                                             c.camera_hfov_deg * geometry::kPi / 180.0,
                                             {c.camera_offset_xi_m, c.camera_offset_eta_m});
  return p;
}

void check_consistent(const Config& c, double rate_factor) {
  auto fail = [](const std::string& m) { throw config::ConfigError(m); };
  if (!(rate_factor >= 0.05 && rate_factor <= 20.0))
    fail("--rate-factor " + std::to_string(rate_factor) + ": out of range [0.05, 20]");
  if (c.rates.truth_hz > c.rates.step_hz) fail("rates.truth_hz: must not exceed rates.step_hz");
  if (c.rates.state_hz > c.rates.step_hz) fail("rates.state_hz: must not exceed rates.step_hz");
  if (c.depth.min_m > c.depth.max_m) fail("command.depth_min_m: must not exceed command.depth_max_m");
  const double shallowest = c.sim.mount_height_m + 0.05;
  if (c.depth.min_m < shallowest)
    fail("command.depth_min_m: must be >= camera.mount_height_m + 0.05 (" + std::to_string(shallowest) +
         " m) so the camera stays under water");
  if (c.sim.start_depth_m < shallowest)
    fail("sim.start_depth_m: must be >= camera.mount_height_m + 0.05 (" + std::to_string(shallowest) + " m)");
  try {
    video::validate(c.video);
  } catch (const std::invalid_argument& e) {
    fail(std::string("video.") + e.what());
  }
}

}  // namespace cohelm::vehicle_io
