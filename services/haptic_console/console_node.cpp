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
#include "services/haptic_console/core/population.hpp"
#include "services/haptic_console/core/rng.hpp"
#include "services/haptic_console/hud_feed.hpp"
#include "services/haptic_console/peer_watch.hpp"

namespace cohelm::haptic_console {

// ---------------------------------------------------------------- messages

std::optional<OperatorWorld> operator_world(const cohelm_mission_PathMap& m, std::string* why) {
  if (!dds::all_finite(m)) {
    if (why != nullptr) *why = "a field is not finite";
    return std::nullopt;
  }
  std::vector<geometry::SegmentSpec> segments;
  if (m.segments._buffer != nullptr)
    for (std::uint32_t i = 0; i < m.segments._length; ++i)
      segments.push_back({m.segments._buffer[i].length_m, m.segments._buffer[i].curvature_1_m});
  std::vector<Gap> gaps;
  for (std::uint32_t i = 0; i < m.gaps._length; ++i)
    gaps.push_back({m.gaps._buffer[i].s_start_m, m.gaps._buffer[i].s_end_m});
  std::vector<Target> targets;
  for (std::uint32_t i = 0; i < m.targets._length; ++i) {
    const cohelm_mission_Target& t = m.targets._buffer[i];
    targets.push_back({{t.x_m, t.y_m}, t.radius_m, t.slits});
  }
  std::optional<OperatorWorld> w =
      operator_world({m.start_x_m, m.start_y_m, m.start_theta_rad}, segments, gaps, targets, why);
  if (w) w->reverse = m.reverse;
  return w;
}

// ---------------------------------------------------------------- the loop

ConsoleLoop::ConsoleLoop(Device& dev, const LoopParams& p)
    : dev_(dev), p_(p), timing_(1.0 / p.rate_hz), clock_(p.rate_hz, &timing_), mode_(p.default_mode) {}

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
  o.window_period_max_ms = clock_.window_period_max_ms();
  o.window_work_max_ms = clock_.window_work_max_ms();
  o.overruns = clock_.stats().overruns;
  return o;
}

void ConsoleLoop::run(const std::atomic<bool>& stop, Latest<LoopInbox>& in, Latest<LoopOutbox>& out) {
  dev_.start();
  started_.store(true, std::memory_order_release);
  clock_.restart();
  while (!stop.load(std::memory_order_relaxed)) {
    const std::int64_t wake = clock_.wait();
    in.read();
    out.write(cycle(1e-9 * static_cast<double>(wake), clock_.last_period_s(), in.current()));
    clock_.done();
  }
  dev_.stop();
}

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

// The console's mirrors of the IDL enums (devices/device.hpp, core/sim_operator.hpp) are
// cast to and from the wire: every enumerator is pinned here, and the counts match.
static_assert(static_cast<int>(ModeRequest::kNone) == cohelm_input_MODE_REQUEST_NONE);
static_assert(static_cast<int>(ModeRequest::kMc) == cohelm_input_MODE_REQUEST_MC);
static_assert(static_cast<int>(ModeRequest::kCc) == cohelm_input_MODE_REQUEST_CC);
static_assert(msgs::EnumInfo<cohelm_input_ModeRequest>::names.size() == 3);
static_assert(static_cast<int>(ControlMode::kManual) == cohelm_control_MODE_MC);
static_assert(static_cast<int>(ControlMode::kCooperative) == cohelm_control_MODE_CC);
static_assert(msgs::EnumInfo<cohelm_control_Mode>::names.size() == 2);
static_assert(static_cast<int>(AssistReason::kActive) == cohelm_control_ASSIST_ACTIVE);
static_assert(static_cast<int>(AssistReason::kManualMode) == cohelm_control_ASSIST_MANUAL_MODE);
static_assert(static_cast<int>(AssistReason::kPathInvalid) == cohelm_control_ASSIST_PATH_INVALID);
static_assert(static_cast<int>(AssistReason::kPathStale) == cohelm_control_ASSIST_PATH_STALE);
static_assert(static_cast<int>(AssistReason::kOperatorOff) == cohelm_control_ASSIST_OPERATOR_OFF);
static_assert(static_cast<int>(AssistReason::kDeadman) == cohelm_control_ASSIST_DEADMAN);
static_assert(static_cast<int>(AssistReason::kNoVehicle) == cohelm_control_ASSIST_NO_VEHICLE);
static_assert(msgs::EnumInfo<cohelm_control_AssistReason>::names.size() == 7);

template <class E>
std::string_view enum_name(E v, std::size_t prefix) {
  const auto& names = msgs::EnumInfo<E>::names;
  const auto i = static_cast<std::size_t>(v);
  return i < names.size() ? names[i].substr(prefix) : std::string_view("?");
}

std::string_view mode_request_name(ModeRequest m) {
  return enum_name(static_cast<cohelm_input_ModeRequest>(m), 13);  // drop "MODE_REQUEST_"
}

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
        // HUD: the valid observation rate, and why the newest invalid one was invalid
        if (m.valid) {
          path_meter_.add(now_s, std::numeric_limits<double>::quiet_NaN());
        } else {
          path_reject_ = model_.path_status;
          path_reject_s_ = now_s;
        }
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
    ctx_.log().info("{} '{}': {:.2f} m of path, {} gaps, {} targets{}", cfg_.topics.mission_path,
                    text_of(m.name), w->path.length(), w->gaps.size(), w->targets.size(),
                    w->reverse ? ", driven in reverse" : "");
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
      model_.hud.phi_max_rad = cfg_.stick_map.phi_max_rad;
      model_.hud.device_ok = o.dev.device_ok;
      model_.hud.input_armed = o.dev.armed;
      model_.hud.assist_off_held = o.dev.assist_off;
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
  VideoMeter path_meter_{2.0};  // valid vision/path observations over 2 s
  std::string path_reject_;     // status of the newest invalid observation ...
  double path_reject_s_{-1e9};  // ... and when it came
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
