#include "services/trial/core/lockstep.hpp"

#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <optional>

#include "services/control/core/control_core.hpp"

namespace cohelm::trial {
namespace {

namespace hc = cohelm::haptic_console;
namespace vs = cohelm::vehicle_io::sim;

constexpr std::int64_t kTickNs = 1'000'000;  // 1 kHz base clock
constexpr double kTickS = 1e-3;
constexpr int kOperatorSampleTicks = 10;  // operator/input at 100 Hz
constexpr int kTruthTicks = 10;           // sim/truth at 100 Hz

hc::AssistReason to_hc(control::AssistReason r) {
  // Same order in both (both mirror control.idl).
  return static_cast<hc::AssistReason>(static_cast<int>(r));
}

}  // namespace

hc::OperatorWorld operator_world(const scenario::Scenario& sc) {
  hc::OperatorWorld w;
  w.path = sc.path;
  for (const auto& g : sc.gaps) w.gaps.push_back({g.s_start_m, g.s_end_m});
  for (const auto& t : sc.targets) w.targets.push_back({t.center, t.radius_m, t.slits});
  w.reverse = sc.reverse;
  return w;
}

vision::TagTable tag_table(const scenario::Scenario& sc) {
  vision::TagTable t;
  for (const auto& tag : sc.tags) t.tags.push_back({tag.id, sc.travel_curvature(tag)});
  t.reverse = sc.reverse;
  return t;
}

TrialOutcome run_lockstep_trial(const LockstepConfig& cfg, const scenario::Scenario& sc,
                                const ScheduledTrial& trial, const hc::OperatorParams& op_params,
                                const vehicle_io::SurfaceRenderer* shared) {
  const auto wall0 = std::chrono::steady_clock::now();
  TrialOutcome out;
  out.trial = trial;
  out.targets_total = static_cast<int>(sc.targets.size());

  const geometry::CameraModel& cam = cfg.camera.model;
  std::unique_ptr<vehicle_io::SurfaceRenderer> own;
  if (cfg.vision_in_loop && shared == nullptr) {
    own = std::make_unique<vehicle_io::SurfaceRenderer>(sc, cam, cfg.render);
    shared = own.get();
  }
  vision::VisionPipeline vision(cfg.vision);
  const vision::TagTable tags = tag_table(sc);
  control::ControlParams cp = cfg.control;
  cp.initial_mode = trial.mode == TrialMode::kCc ? control::Mode::kCc : control::Mode::kMc;
  control::ControlCore ctl(cp);
  hc::SimConsole console(cfg.console);
  hc::OperatorParams opp = op_params;
  opp.noise_seed = mix_seed(trial.seed, seeds::kOperatorNoiseStream);
  hc::SimOperator op(opp, operator_world(sc), console.yaw_map(), console.speed_map());
  vs::SimVehicleParams vp = cfg.vehicle;
  vp.current.seed = mix_seed(trial.seed, seeds::kCurrentStream);
  vs::SimVehicle vehicle(vp, sc.vehicle_start);
  vs::CommandGate gate(cfg.gate);

  const control::ModeRequest mode_req =
      trial.mode == TrialMode::kCc ? control::ModeRequest::kCc : control::ModeRequest::kMc;
  const std::int64_t control_ticks = std::max<std::int64_t>(1, std::llround(1000.0 / cfg.control_rate_hz));
  const std::int64_t series_ticks = std::max<std::int64_t>(1, std::llround(1000.0 / cfg.series_rate_hz));
  const double frame_period_s = 1.0 / cfg.camera.rate_hz;

  MetricsAccumulator metrics(cfg.metrics);
  metrics.start(0.0);
  control::ControlInputs cin;
  std::optional<control::PathSample> pending_obs;  // from a frame, for the next control tick
  std::optional<hc::GuidanceSample> guidance;
  control::ControlOutputs cout{};
  hc::ConsoleOutputs con{};
  hc::OperatorOutputs opo{};
  // The truth follows the reference along the path (issue 15); none while the vehicle is
  // too far from the path: then no metric sample and no goal.
  scenario::TruthTracker tracker;
  std::optional<scenario::Truth> truth = tracker.update(sc, vehicle.pose());
  bool last_vis_valid = false;
  double last_vis_e2 = 0.0, last_vis_e3 = 0.0;
  std::uint64_t frame_index = 0;
  double next_frame_s = 0.0;
  cv::Mat img;
  std::vector<std::uint8_t> jpeg;

  const std::int64_t max_ticks = static_cast<std::int64_t>(std::ceil(cfg.time_limit_s * 1000.0));
  bool goal = false;
  std::int64_t k = 0;
  for (; k <= max_ticks && !goal; ++k) {
    const double t = static_cast<double>(k) * kTickS;
    const std::int64_t t_ns = k * kTickNs;

    // 1. camera and vision
    if (t + 1e-9 >= next_frame_s) {
      next_frame_s += frame_period_s;
      // The truth at the pose this frame shows (the 100 Hz truth below may be up to 9 ms
      // old): what vision is judged against.
      const std::optional<scenario::Truth> at_frame = tracker.evaluate(sc, vehicle.pose());
      // What the sensor reported, logged as it left the sensor.
      FrameRecord fr{t,
                     at_frame ? at_frame->e2_m : 0.0,
                     at_frame ? at_frame->e3_rad : 0.0,
                     at_frame ? at_frame->in_gap : false,
                     false,
                     0.0,
                     0.0,
                     0.0};
      fr.truth_valid = at_frame.has_value();
      fr.truth_s_m = at_frame ? at_frame->s_m : 0.0;
      if (cfg.vision_in_loop) {
        shared->render(vehicle.pose(), cfg.camera.distance_m,
                       mix_seed(mix_seed(trial.seed, cfg.camera.noise_seed), frame_index), img);
        vision::Observation ob;
        if (cfg.camera.jpeg) {
          vehicle_io::encode_jpeg(img, cfg.camera.jpeg_quality, jpeg);
          ob = vision.process({jpeg, vision::Encoding::kJpeg, 0, 0}, cam, cfg.camera.distance_m, tags, t_ns);
        } else {
          const std::span<const std::uint8_t> raw(img.data, img.total() * img.elemSize());
          ob = vision.process({raw, vision::Encoding::kBgr8, img.cols, img.rows}, cam, cfg.camera.distance_m,
                              tags, t_ns);
        }
        fr.valid = ob.valid;
        fr.e2_m = ob.e2_m;
        fr.e3_rad = ob.e3_rad;
        fr.rho_1_m = ob.rho_1_m;
      } else {
        // An ideal sensor: the truth at the reference point, invalid in gaps and without
        // a reference.
        fr.valid = truth && !truth->in_gap;
        fr.e2_m = truth ? truth->e2_m : 0.0;
        fr.e3_rad = truth ? truth->e3_rad : 0.0;
        fr.rho_1_m = truth ? truth->rho_1_m : 0.0;
      }
      out.frame_log.push_back(fr);
      control::PathSample ps;
      ps.stamp_ns = t_ns;
      ps.valid = fr.valid;
      ps.e2_m = fr.e2_m;
      ps.e3_rad = fr.e3_rad;
      ps.rho_1_m = fr.rho_1_m;
      last_vis_valid = ps.valid;
      last_vis_e2 = ps.e2_m;
      last_vis_e3 = ps.e3_rad;
      metrics.add_vision(t, fr.valid, fr.e2_m, fr.e3_rad);
      if (fr.valid && fr.truth_valid && !fr.truth_in_gap)
        metrics.add_vision_error(t, fr.e2_m - fr.truth_e2_m, geometry::wrap_pi(fr.e3_rad - fr.truth_e3_rad));
      pending_obs = ps;
      ++frame_index;
    }

    // 2. control
    if (k % control_ticks == 0) {
      if (pending_obs) {
        cin.path = *pending_obs;
        pending_obs.reset();
        out.control_log.push_back(
            {t, cin.path->stamp_ns, cin.path->valid, cin.path->e2_m, cin.path->e3_rad, cin.path->rho_1_m});
      }
      cin.vehicle = control::VehicleSample{t_ns, vehicle.pose().theta};  // as vehicle/state's yaw_rad
      cout = ctl.step(cin, t_ns);
      const vs::BodyVelocity cmd{cout.command.v_xi_m_s, cout.command.v_eta_m_s, cout.command.omega_rad_s};
      gate.submit(cmd, t);
      guidance = hc::GuidanceSample{t,
                                    cout.guidance.phi_d_rad,
                                    cout.guidance.kp_n_rad,
                                    cout.guidance.kd_n_s_rad,
                                    cout.guidance.active,
                                    cout.guidance.blend};
      metrics.add_status(t, cout.status.assist_active);
    }

    // 3. operator and console
    hc::OperatorInputs oin;
    oin.t_s = t;
    oin.pose = vehicle.pose();
    const vs::BodyVelocity nu = vehicle.body_velocity();
    oin.velocity_body_m_s = {nu.u_m_s, nu.v_m_s};
    oin.yaw_rate_rad_s = nu.r_rad_s;
    oin.stick = console.stick();
    oin.assist.mode =
        cout.status.mode == control::Mode::kCc ? hc::ControlMode::kCooperative : hc::ControlMode::kManual;
    oin.assist.active = cout.guidance.active;
    oin.assist.reason = to_hc(cout.status.reason);
    oin.assist.phi_d_rad = cout.guidance.phi_d_rad;
    opo = op.step(kTickS, oin);
    hc::ConsoleInputs cin_con;
    cin_con.t_s = t;
    cin_con.guidance = guidance;
    cin_con.hand_force_n = opo.hand_force_n;
    cin_con.hand_inertia_kg_m2 = opo.hand_inertia_kg_m2;
    cin_con.stick_x = opo.stick_x;
    cin_con.assist_off = opo.assist_off;
    con = console.step(kTickS, cin_con);
    if (k % kOperatorSampleTicks == 0) {
      control::OperatorSample os;
      os.stamp_ns = t_ns;
      os.stick_x = con.stick_x;
      os.phi_y_rad = con.stick.phi_rad;
      os.speed_m_s = con.speed_m_s;
      os.assist_off = con.assist_off;
      os.mode_request = mode_req;
      os.device_ok = con.device_ok;
      cin.op = os;
    }

    // 4. vehicle
    const vs::GateOutput g = gate.update(t);
    vehicle.set_setpoint(g.setpoint);
    vehicle.step(kTickS);

    // 5. truth, metrics, series
    if (k % kTruthTicks == 0) {
      truth = tracker.update(sc, vehicle.pose());
      if (truth) {
        metrics.add_truth(t, truth->e2_m, truth->e3_rad, truth->in_gap);
        goal = tracker.at_goal(sc, *truth, vehicle.pose());
      } else {
        metrics.add_no_reference(t);
      }
    }
    if (k % series_ticks == 0) {
      const geometry::Pose2 q = vehicle.pose();
      const double nan = std::numeric_limits<double>::quiet_NaN();
      out.series.push_back({t, q.x, q.y, q.theta, truth ? truth->s_m : nan, truth ? truth->e2_m : nan,
                            truth ? truth->e3_rad : nan, truth && truth->in_gap, last_vis_valid, last_vis_e2,
                            last_vis_e3, cout.status.assist_active, con.speed_m_s, con.stick.phi_rad,
                            cout.guidance.phi_d_rad, cout.command.omega_rad_s});
    }
  }
  metrics.finish(static_cast<double>(k - 1) * kTickS, goal);
  out.metrics = metrics.result();
  out.frames = frame_index;
  for (const auto& r : op.recognitions()) {
    if (!r.complete) continue;
    ++out.targets_recognised;
    if (r.correct) ++out.targets_correct;
  }
  out.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  return out;
}

}  // namespace cohelm::trial
