#include "services/haptic_console/console_node.hpp"

#include <pthread.h>

#include "common/runtime/burst.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstring>
#include <ctime>
#include <limits>
#include <memory>
#include <stdexcept>
#include <thread>
#include <utility>

#include "common/dds/json.hpp"
#include "common/dds/text.hpp"
#include "common/dds/typed.hpp"
#include "common/dds/waitset.hpp"
#include "common/stickmap/guidance_range.hpp"
#include "services/haptic_console/console_log.hpp"
#include "services/haptic_console/guidance_gate.hpp"
#include "services/haptic_console/hud_feed.hpp"
#include "services/haptic_console/loop_thread.hpp"
#include "services/haptic_console/peer_watch.hpp"
#include "services/haptic_console/trial_follower.hpp"
#include "services/haptic_console/wire_enums.hpp"

namespace cohelm::haptic_console {

// ---------------------------------------------------------------- the node

namespace {

using runtime::mono_ns;
using GuidanceMsg = cohelm_control_HapticGuidance;
using StatusMsg = cohelm_control_ControlStatus;
using InputMsg = cohelm_input_OperatorInput;
using TruthMsg = cohelm_sim_SimTruth;
using MapMsg = cohelm_mission_PathMap;
using EventMsg = cohelm_mission_TrialEvent;
using ImageMsg = cohelm_camera_CameraImage;
using PathMsg = cohelm_perception_PathObservation;
using VehicleMsg = cohelm_vehicle_VehicleState;

// The wire enums and their names: wire_enums.hpp.

using dds::set_text;
using dds::text_of;

using dds::topics::profile_of;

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
        // The arm chord's meaning (arm or disarm) follows the vehicle's state; the HUD shows it.
        vehicle_r_(pp_, cfg.topics.vehicle_state, profile_of(dds::topics::kVehicleState), cfg.qos),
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
    ws_.attach(vehicle_r_.data_condition(), cookie++);
    model_.device = cfg.device;
    model_.phi_max_rad = cfg.stick_map.phi_max_rad;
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
      auto d = std::make_unique<SdlDevice>(cfg_.sdl, cp.haptic, cp.speed, cp.yaw, cfg_.buttons);
      sdl_ = d.get();
      return d;
    }
    SimDeviceParams sp = cfg_.sim;
    sp.operator_enabled = cfg_.hand == "operator";
    sp.button_script = button_script_of(cfg_);
    auto d = std::make_unique<SimDevice>(cp, sp, cfg_.buttons);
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
      pthread_setname_np(pthread_self(), kLoopThreadName);  // for top -H, perf and the tests
      try {
        loop_.run(loop_stop_, inbox_box_, outbox_box_);  // prepares its thread (loop_thread.hpp)
      } catch (const std::exception& e) {
        loop_error_ = e.what();
        loop_state_.store(-1);
        return;
      }
      loop_state_.store(2);
    });
  }

  // How the loop thread was prepared, and what it was denied: the loop runs on without it.
  template <class Log>
  void log_loop_thread(Log& log) {
    const LoopThreadOptions& o = loop_.thread_options();
    const LoopThreadResult& r = loop_.thread_result();
    if (o.rt_priority > 0 && r.rt_errno != 0) {
      log.warn("SCHED_FIFO priority {} for the haptic loop denied ({}); it runs with normal scheduling",
               o.rt_priority, std::strerror(r.rt_errno));
    } else if (o.rt_priority > 0) {
      log.info("haptic loop thread runs SCHED_FIFO priority {}", o.rt_priority);
    }
    if (r.nice_errno != 0) {
      log.warn(
          "nice {} for the haptic loop thread denied ({}): it competes with every other thread as they do",
          o.nice, std::strerror(r.nice_errno));
    }
    if (r.mlock_errno != 0) {
      log.warn("mlockall for the haptic loop denied ({}): pages may be reclaimed and fault in the loop",
               std::strerror(r.mlock_errno));
    }
    if (r.slice_errno != 0 || r.cpu_errno != 0 || r.slack_errno != 0 || r.others_failed > 0) {
      LoopThreadResult rest = r;
      rest.rt_errno = rest.nice_errno = rest.mlock_errno = 0;
      log.warn("haptic loop thread: {}", loop_thread_denials(o, rest));
    }
    const bool placed = o.cpu >= 0 && r.cpu_errno == 0;
    log.info("haptic loop thread: nice {}, slice {}, CPU {}{}, spin {} us, memory {}",
             o.rt_priority > 0 && r.rt_errno == 0 ? 0 : o.nice,
             o.slice_us > 0 ? std::to_string(o.slice_us) + " us" : std::string("default"),
             placed ? std::to_string(o.cpu) : std::string("any"),
             placed ? " (" + std::to_string(r.others_moved) + " other threads moved off it)" : std::string(),
             cfg_.loop.spin_us, o.lock_memory && r.mlock_errno == 0 ? "locked" : "not locked");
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
    log_loop_thread(log);
    if (sim_ != nullptr && sim_->params().operator_enabled) {
      log.info(
          "simulated operator: participant {} of population {} (trial seed {}) until a TRIAL_START; "
          "waiting for {}",
          cfg_.participant, cfg_.population_seed, cfg_.trial_seed, cfg_.topics.mission_path);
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
      // No pull from a stick map other than the console's (guidance_gate.hpp).
      const bool accepted = guidance_gate_.admit(m, t, ctx_.log());
      model_.hud.guidance_refused = guidance_gate_.refused();
      if (accepted) {
        inbox_.guidance = GuidanceSample{t, m.phi_d_rad, m.kp_n_rad, m.kd_n_s_rad, m.active, m.blend};
      } else {
        inbox_.guidance.reset();
      }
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
        // HUD: the valid observation rate, and why the newest invalid one was invalid
        if (m.valid) {
          path_meter_.add(now_s, std::numeric_limits<double>::quiet_NaN());
        } else {
          path_reject_ = model_.path_status;
          path_reject_s_ = now_s;
        }
      });
    }
    vehicle_r_.take_each([&](const VehicleMsg& m, const dds_sample_info_t&) {
      if (!dds::all_finite(m) || !(m.camera_distance_m > 0.0))
        return drop(Fault::kVehicle, "non-finite field or camera distance <= 0", now_s);
      inbox_.vehicle = VehicleArmSample{now_s, m.armed};
      model_.has_camera_distance = true;
      model_.camera_distance_m = m.camera_distance_m;
      hud_vehicle(model_.hud, m, now_s);
    });
  }

  void on_image(const ImageMsg& m, double now_s) {
    if (!camera_frame_of(m, now_s, frame_))
      return drop(Fault::kImage, "bad encoding, size or intrinsics", now_s);
    feed_.put_frame(frame_);
    // HUD: the video's rate and latency (capture stamp to receipt, both CLOCK_REALTIME).
    video_meter_.add(now_s, static_cast<double>(dds::now_ns() - m.stamp_ns) * 1e-9);
    hud_seen(model_.hud, HudTopic::kCamera, now_s);
  }

  void on_map(const MapMsg& m, double now_s) {
    std::string why;
    if (!trials_.on_map(m, &why)) drop(Fault::kMap, why, now_s);
  }

  void on_trial_start(const EventMsg& m, double now_s) {
    std::vector<std::string> problems;
    inbox_.trial_mode = trials_.on_trial_start(m, &problems);
    ++inbox_.trial_seq;
    for (const std::string& p : problems) drop(Fault::kEvent, p, now_s);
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
    msg.arm_request = static_cast<cohelm_input_ArmRequest>(o.dev.arm_request);
    msg.arm_request_count = o.dev.arm_requests;
    msg.marker_count = o.dev.markers;
    msg.speed_gain = o.dev.speed_gain;
    if (!input_w_.write(msg)) drop(Fault::kWrite, "operator/input write failed", now_s);
    log_changes(o);
    if (display_) {
      put_loop_output(model_, o, now_s, cfg_.stick_map.phi_max_rad);
      model_.hud.video = video_meter_.stats(now_s);
      model_.hud.path_valid = path_meter_.stats(now_s);
      model_.hud.path_reject = now_s - path_reject_s_ <= 2.0 ? path_reject_ : std::string();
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

  void log_changes(const LoopOutbox& o) { log_output_changes(ctx_.log(), o, last_out_); }

  void publish_recognitions() {
    for (const EventMsg& ev : trials_.take_recognitions())
      if (event_w_ && !event_w_->write(ev))
        drop(Fault::kWrite, "trial/event write failed", runtime::mono_s());
  }

  void log_sdl_events() { log_device_events(ctx_.log(), *sdl_, cfg_.sdl, no_ff_warned_); }

  void log_stats() {
    const LoopOutbox& o = outbox_box_.current();
    ctx_.log().info(
        "haptic loop: {} cycles, last second period max {:.3f} ms, work max {:.3f} ms, {} overruns", o.cycle,
        o.window_period_max_ms, o.window_work_max_ms, o.overruns);
  }

  void log_summary() {
    log_loop_summary(ctx_.log(), loop_.timing(), sdl_, cfg_.sdl, display_.get());
    ctx_.log().info("haptic loop thread CPU {:.1f} % of one CPU (spinning {:.1f} %)",
                    100.0 * loop_.cpu_share(), 100.0 * loop_.spin_share());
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
  dds::Reader<VehicleMsg> vehicle_r_;
  std::optional<dds::Reader<TruthMsg>> truth_r_;
  std::optional<dds::Reader<MapMsg>> map_r_;
  std::optional<dds::Reader<ImageMsg>> image_r_;
  std::optional<dds::Reader<PathMsg>> path_r_;
  dds::Writer<InputMsg> input_w_;
  std::optional<dds::Writer<EventMsg>> event_w_;
  dds::WaitSet ws_;

  Latest<LoopInbox> inbox_box_;
  Latest<LoopOutbox> outbox_box_;
  LoopInbox inbox_;
  std::thread loop_thread_;
  std::atomic<bool> loop_stop_{false};
  std::atomic<int> loop_state_{0};  // 0 starting, 1 running, 2 stopped, -1 failed
  std::string loop_error_;          // set before loop_state_ = -1

  TrialFollower trials_{cfg_, sim_, ctx_.log()};  // after device_: make_device() sets sim_

  DisplayFeed feed_;
  std::unique_ptr<DisplayWindow> display_;
  DisplayModel model_;
  CameraFrame frame_;
  VideoMeter video_meter_;
  VideoMeter path_meter_{2.0};  // valid vision/path observations over 2 s
  std::string path_reject_;     // status of the newest invalid observation ...
  double path_reject_s_{-1e9};  // ... and when it came
  std::optional<PeerWatch> recorder_watch_;
  double next_recorder_check_s_{0.0};
  bool display_failed_logged_{false};

  runtime::BurstLimiter<Fault> faults_{cfg_.fault_log_quiet_s};
  GuidanceGate guidance_gate_{cfg_.stick_map, cfg_.fault_log_quiet_s};
  std::uint64_t dropped_{0};
  std::uint32_t seq_{0};
  std::uint64_t last_cycle_{0};
  int stalled_{0};
  LoopOutbox last_out_;
  bool no_ff_warned_{false};
};

}  // namespace

int run(runtime::Context& ctx, const Config& cfg) {
  validate(cfg);
  ConsoleNode node(ctx, cfg);
  return node.spin();
}

}  // namespace cohelm::haptic_console
