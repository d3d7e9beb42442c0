# Small mutations of the cores and of the lockstep loop that carry the study's claims.
# Each: the file, the exact original text (must occur once), its replacement, the build
# targets the tests need, and the ctest regex whose tests must fail. tests/mutation/run.sh
# applies them one at a time to a scratch copy; every one must be caught.

# --- the lockstep loop (services/trial/core/lockstep.cpp): tests/unit/trial/lockstep_test.cpp
- id: lockstep-lateral-dropped
  what: control's lateral command v_eta dropped before the vehicle
  file: services/trial/core/lockstep.cpp
  original: "const vs::BodyVelocity cmd{cout.command.v_xi_m_s, cout.command.v_eta_m_s, cout.command.omega_rad_s};"
  replacement: "const vs::BodyVelocity cmd{cout.command.v_xi_m_s, 0.0, cout.command.omega_rad_s};"
  targets: unit_trial
  tests: "^unit_trial$"
- id: lockstep-axes-swapped
  what: forward and lateral velocity swapped on the way to the vehicle
  file: services/trial/core/lockstep.cpp
  original: "const vs::BodyVelocity cmd{cout.command.v_xi_m_s, cout.command.v_eta_m_s, cout.command.omega_rad_s};"
  replacement: "const vs::BodyVelocity cmd{cout.command.v_eta_m_s, cout.command.v_xi_m_s, cout.command.omega_rad_s};"
  targets: unit_trial
  tests: "^unit_trial$"
- id: lockstep-vision-e2-halved
  what: vision's e2 halved before control
  file: services/trial/core/lockstep.cpp
  original: "ps.e2_m = fr.e2_m;"
  replacement: "ps.e2_m = 0.5 * fr.e2_m;"
  targets: unit_trial
  tests: "^unit_trial$"
- id: lockstep-truth-not-vision
  what: control fed the truth at the frame instead of vision
  file: services/trial/core/lockstep.cpp
  original: "ps.e2_m = fr.e2_m;\n      ps.e3_rad = fr.e3_rad;"
  replacement: "ps.e2_m = fr.truth_e2_m;\n      ps.e3_rad = fr.truth_e3_rad;"
  targets: unit_trial
  tests: "^unit_trial$"
- id: lockstep-stale-observation
  what: control keeps the first observation (a stale sample accepted for ever)
  file: services/trial/core/lockstep.cpp
  original: "      if (pending_obs) {\n        cin.path = *pending_obs;"
  replacement: "      if (pending_obs && !cin.path) {\n        cin.path = *pending_obs;"
  targets: unit_trial
  tests: "^unit_trial$"
- id: haptic-guidance-sign
  what: the console pulls the stick away from the guidance (phi_d sign flipped)
  file: services/haptic_console/core/haptic_controller.cpp
  original: "phi_d = guidance->phi_d_rad;"
  replacement: "phi_d = -guidance->phi_d_rad;"
  targets: unit_trial
  tests: "^unit_trial$"
- id: metrics-vision-error-max
  what: the vision error metric keeps the first value instead of the largest
  file: services/trial/core/metrics.cpp
  original: "max_de2_ = std::max(max_de2_, std::abs(de2_m));"
  replacement: "if (n_verr_ == 0) max_de2_ = std::abs(de2_m);"
  targets: unit_trial
  tests: "^unit_trial$"

# --- the control law and its core (services/control/core): tests/unit/control
- id: law-sontag-sign
  what: Sontag feedback sign flipped
  file: services/control/core/path_following_law.cpp
  original: "return -(c0 + q) * b;"
  replacement: "return (c0 + q) * b;"
  targets: unit_control
  tests: "^unit_control$"
- id: law-beta-sign
  what: translation direction beta points away from the path
  file: services/control/core/path_following_law.cpp
  original: "return std::clamp(sgn * std::atan(p.alpha_1_m * e2_m), -p.beta_max_rad, p.beta_max_rad);"
  replacement: "return std::clamp(-sgn * std::atan(p.alpha_1_m * e2_m), -p.beta_max_rad, p.beta_max_rad);"
  targets: unit_control
  tests: "^unit_control$"
- id: law-feedforward-dropped
  what: the curvature feed-forward term dropped
  file: services/control/core/path_following_law.cpp
  original: "out.u_ff_rad_s = lambda * rho * V * cb / denom;"
  replacement: "out.u_ff_rad_s = 0.0;"
  targets: unit_control
  tests: "^unit_control$"
- id: law-g1-dropped
  what: the e2 tan(e3) term of the error dynamics dropped
  file: services/control/core/path_following_law.cpp
  original: "d.g1_m_rad = -e2_m * t3;"
  replacement: "d.g1_m_rad = 0.0;"
  targets: unit_control
  tests: "^unit_control$"
- id: control-lateral-axis
  what: v_eta from cos(beta) and v_xi from sin(beta) (axes swapped)
  file: services/control/core/control_core.cpp
  original: "double v_xi = V * std::cos(beta) - wc * c_body.x;\n  double v_eta = V * std::sin(beta) - wc * c_body.y;"
  replacement: "double v_xi = V * std::sin(beta) - wc * c_body.x;\n  double v_eta = V * std::cos(beta) - wc * c_body.y;"
  targets: unit_control
  tests: "^unit_control$"
- id: control-current-regressor-sign
  what: issue 15, the lateral part of the current estimate's regressor with the wrong sign
  file: services/control/core/path_following_law.cpp
  original: "-p.k2_1_m2 * e2_m};"
  replacement: "p.k2_1_m2 * e2_m};"
  targets: unit_control
  tests: "^unit_control$"
- id: control-current-not-held-in-gaps
  what: issue 15, the current compensation fades in a gap instead of being held
  file: services/control/core/control_core.cpp
  original: "current_hold_s_ + dt_s <= p.drift_hold_s) {"
  replacement: "current_hold_s_ + dt_s < 0.0) {"
  targets: unit_control
  tests: "^unit_control$"
- id: control-stale-path-accepted
  what: a stale path sample accepted (no upper age bound)
  file: services/control/core/control_core.cpp
  original: "return age_s >= -params_.future_tolerance_s && age_s <= timeout_s;"
  replacement: "return age_s >= -params_.future_tolerance_s;"
  targets: unit_control
  tests: "^unit_control$"
- id: control-deadman-doubled
  what: the dead-man timeout doubled
  file: services/control/core/control_core.cpp
  original: "fresh(in.op->stamp_ns, now_ns, p.operator_timeout_s);"
  replacement: "fresh(in.op->stamp_ns, now_ns, 2.0 * p.operator_timeout_s);"
  targets: unit_control
  tests: "^unit_control$"

# --- the onboard failsafe (services/vehicle_io/core/sim/command_gate.cpp)
- id: failsafe-timeout-doubled
  what: the onboard command timeout doubled
  file: services/vehicle_io/core/sim/command_gate.cpp
  original: "now_s - command_time_s_ > params_.timeout_s"
  replacement: "now_s - command_time_s_ > 2.0 * params_.timeout_s"
  targets: unit_vehicle_io_sim
  tests: "^unit_vehicle_io_sim$"

# --- geometry and vision
- id: camera-fov-scale
  what: fx from the half angle 5 % too wide (cancels between renderer and vision)
  file: common/geometry/camera.cpp
  original: "c.fx_px = 0.5 * width_px / std::tan(0.5 * hfov_rad);"
  replacement: "c.fx_px = 0.5 * width_px / std::tan(0.525 * hfov_rad);"
  targets: unit_geometry
  tests: "^unit_geometry$"
- id: vision-e3-sign
  what: vision reports e3 with the wrong sign
  file: services/vision/core/vision_pipeline.cpp
  original: "obs.e3_rad = tape.e3_rad;"
  replacement: "obs.e3_rad = -tape.e3_rad;"
  targets: unit_trial
  tests: "^unit_trial$"

# --- the trial runner's refusal of mismatched stick maps (services/trial/trial_node.cpp)
- id: trial-stickmap-check-dropped
  what: the study no longer compares the console's yaw map with control's h
  file: services/trial/trial_node.cpp
  original: "if (hc_cfg.stick_map != cc.stick_map)"
  replacement: "if (hc_cfg.stick_map.phi_max_rad != cc.stick_map.phi_max_rad)"
  targets: it_service_config trial recorder control vehicle_io vision haptic_console camera_source
  tests: "^it_service_config$"

# --- the same mutations against one test alone (gtest_filter), to show that the headline
# test by itself fails when the loop is broken, not only the ideal-sensor test that runs first.
- id: headline-lateral-dropped
  what: v_eta dropped, judged by the headline test alone
  file: services/trial/core/lockstep.cpp
  original: "const vs::BodyVelocity cmd{cout.command.v_xi_m_s, cout.command.v_eta_m_s, cout.command.omega_rad_s};"
  replacement: "const vs::BodyVelocity cmd{cout.command.v_xi_m_s, 0.0, cout.command.omega_rad_s};"
  targets: unit_trial
  tests: "^unit_trial$"
  gtest_filter: "Lockstep.CooperativeControlFollowsThePathBetterThanManual"
- id: headline-guidance-sign
  what: haptic guidance sign flipped, judged by the headline test alone
  file: services/haptic_console/core/haptic_controller.cpp
  original: "phi_d = guidance->phi_d_rad;"
  replacement: "phi_d = -guidance->phi_d_rad;"
  targets: unit_trial
  tests: "^unit_trial$"
  gtest_filter: "Lockstep.CooperativeControlFollowsThePathBetterThanManual"
- id: vision-check-truth-not-vision
  what: control fed the truth, judged by the per-frame vision test alone
  file: services/trial/core/lockstep.cpp
  original: "ps.e2_m = fr.e2_m;\n      ps.e3_rad = fr.e3_rad;"
  replacement: "ps.e2_m = fr.truth_e2_m;\n      ps.e3_rad = fr.truth_e3_rad;"
  targets: unit_trial
  tests: "^unit_trial$"
  gtest_filter: "Lockstep.VisionIsRightPerFrameAndIsWhatControlGets"
- id: render-fov-scale
  what: fx 5 % off, judged by the rendered image against hand-computed pixels
  file: common/geometry/camera.cpp
  original: "c.fx_px = 0.5 * width_px / std::tan(0.5 * hfov_rad);"
  replacement: "c.fx_px = 0.5 * width_px / std::tan(0.525 * hfov_rad);"
  targets: unit_render
  tests: "^unit_render$"
  gtest_filter: "Render.TapeEdgesAtHandComputedPixels"

# --- reversing (issue 15): the direction of travel dropped in the tracker and in vision
- id: tracker-reverse-ignored
  what: the reference tracker re-acquires ahead of a reversing vehicle (forward rule always)
  file: common/geometry/path.cpp
  original: "const bool up = travel == Travel::kIncreasing;"
  replacement: "const bool up = static_cast<int>(travel) >= 0;"
  targets: unit_geometry
  tests: "^unit_geometry$"
- id: vision-reverse-passing-forward
  what: vision passes tags along the forward axis in a reversing trial
  file: services/vision/core/vision_pipeline.cpp
  original: "const double travel = table.reverse ? -1.0 : 1.0;"
  replacement: "const double travel = 1.0;"
  targets: unit_trial
  tests: "^unit_trial$"
  gtest_filter: "Lockstep.ReversingTrialCompletesAndCooperativeControlBeatsManual"
