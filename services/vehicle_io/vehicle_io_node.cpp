#include "services/vehicle_io/vehicle_io_node.hpp"

#include "services/vehicle_io/core/sim/arm_requests.hpp"
#include "services/vehicle_io/truth_msg.hpp"

#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <memory>
#include <thread>
#include <vector>

#include "common/dds/json.hpp"
#include "common/dds/text.hpp"
#include "common/dds/typed.hpp"
#include "common/scenario/scenario.hpp"

namespace cohelm::vehicle_io {

namespace {

using Command = cohelm_control_VelocityCommand;
using State = cohelm_vehicle_VehicleState;
using Truth = cohelm_sim_SimTruth;
using Image = cohelm_camera_CameraImage;
using Feedback = cohelm_camera_CameraFeedback;
using PathMap = cohelm_mission_PathMap;
using TrialEvent = cohelm_mission_TrialEvent;
using Input = cohelm_input_OperatorInput;

static_assert(static_cast<int>(sim::ArmRequest::kNone) == cohelm_input_ARM_REQUEST_NONE);
static_assert(static_cast<int>(sim::ArmRequest::kArm) == cohelm_input_ARM_REQUEST_ARM);
static_assert(static_cast<int>(sim::ArmRequest::kDisarm) == cohelm_input_ARM_REQUEST_DISARM);

// Bounds of the sequences in idl/mission.idl (PathMap).
constexpr std::size_t kMaxSegments = 64;
constexpr std::size_t kMaxGaps = 16;
constexpr std::size_t kMaxTags = 64;
constexpr std::size_t kMaxTargets = 64;
// A stalled loop catches up by at most this many periods in one step, so that a pause
// (debugger, swap) does not become one huge integration step; the simulation then lags.
constexpr double kMaxCatchUpPeriods = 5.0;

using dds::set_text;  // false when the text was cut

template <class T>
void borrow(T& seq, auto& vec) {
  seq._buffer = vec.data();
  seq._length = seq._maximum = static_cast<uint32_t>(vec.size());
  seq._release = false;
}

using dds::topics::profile_of;

/// Publishes at `rate_hz` out of a loop stepping at `step_hz` (rate <= step): a phase
/// accumulator, so that e.g. 30 of 100 steps publish, evenly spread.
class Decimator {
 public:
  Decimator(double rate_hz, double step_hz) : inc_(rate_hz / step_hz) {}
  bool due() {
    acc_ += inc_;
    if (acc_ < 1.0 - 1e-9) return false;
    acc_ -= 1.0;
    return true;
  }

 private:
  double inc_;
  double acc_{1.0};  // the first step publishes
};

class Node {
 public:
  Node(runtime::Context& ctx, const Config& cfg, const scenario::Scenario& sc, Backend& be,
       double rate_factor)
      : ctx_(ctx),
        cfg_(cfg),
        sc_(sc),
        be_(be),
        rate_factor_(rate_factor),
        gate_(cfg.gate),
        cmd_(ctx.participant(), cfg.topics.control_command, profile_of(dds::topics::kControlCommand),
             cfg.qos),
        events_(ctx.participant(), cfg.topics.trial_event, profile_of(dds::topics::kTrialEvent), cfg.qos),
        // The pilot's arm / disarm requests; several samples may come between two steps.
        input_(ctx.participant(), cfg.topics.operator_input, profile_of(dds::topics::kOperatorInput), cfg.qos,
               true, 16),
        state_w_(ctx.participant(), cfg.topics.vehicle_state, profile_of(dds::topics::kVehicleState),
                 cfg.qos),
        mission_w_(ctx.participant(), cfg.topics.mission_path, profile_of(dds::topics::kMissionPath),
                   cfg.qos) {
    if (be_.has_truth())
      truth_w_ = std::make_unique<dds::Writer<Truth>>(ctx.participant(), cfg.topics.sim_truth,
                                                      profile_of(dds::topics::kSimTruth), cfg.qos);
    if (be_.camera() != nullptr) {
      image_w_ = std::make_unique<dds::Writer<Image>>(ctx.participant(), cfg.topics.camera_image,
                                                      profile_of(dds::topics::kCameraImage), cfg.qos);
      feedback_r_ =
          std::make_unique<dds::Reader<Feedback>>(ctx.participant(), cfg.topics.camera_feedback,
                                                  profile_of(dds::topics::kCameraFeedback), cfg.qos, true, 8);
    }
  }

  ~Node() {
    stop_camera_.store(true);
    if (camera_thread_.joinable()) camera_thread_.join();
  }

  int run() {
    publish_mission();
    // The backend is only touched on this thread; the camera thread gets its CameraSource.
    if (image_w_) camera_thread_ = std::thread([this, cam = be_.camera()] { camera_loop(*cam); });
    ctx_.log().info(
        "backend {}, scenario {}, rate factor {}, step {} Hz, truth {} Hz, state {} Hz, camera {} Hz",
        be_.name(), sc_.name, rate_factor_, cfg_.rates.step_hz, be_.has_truth() ? cfg_.rates.truth_hz : 0.0,
        cfg_.rates.state_hz, image_w_ ? cfg_.rates.camera_hz : 0.0);
    ctx_.ready();

    runtime::RateLoop loop(cfg_.rates.step_hz);
    Decimator truth_due(cfg_.rates.truth_hz, cfg_.rates.step_hz);
    Decimator state_due(cfg_.rates.state_hz, cfg_.rates.step_hz);
    const double max_dt_s = kMaxCatchUpPeriods * loop.period_s();
    double last_s = runtime::mono_s();
    double stats_at_s = last_s + cfg_.rates.stats_period_s;
    double sim_at_stats_s = be_.state().time_s;
    double wall_at_stats_s = last_s;
    while (loop.next(ctx_)) {
      const double now_s = runtime::mono_s();
      const double dt_s = std::clamp(now_s - last_s, 0.0, max_dt_s);
      last_s = now_s;

      take_trial_events();
      take_arm_requests();
      take_commands(now_s);
      update_writer_alive();
      const sim::GateOutput g = gate_.update(now_s);
      const bool changed = note_failsafe(g);
      be_.apply({g.setpoint.u_m_s, g.setpoint.v_m_s, g.setpoint.r_rad_s, g.failsafe ? -1.0 : depth_target_m_,
                 g.failsafe},
                gate_.armed());
      if (accepted_seq_ != applied_seq_ && !g.failsafe) {
        // The latency budget's last hop: when the newest accepted command reached the backend.
        applied_seq_ = accepted_seq_;
        applied_ns_ = dds::now_ns();
      }
      be_.advance(dt_s * rate_factor_, dds::now_ns());

      if (truth_w_ && truth_due.due()) publish_truth();
      if (state_due.due() || changed) publish_state(g);

      if (cfg_.rates.stats_period_s > 0.0 && now_s >= stats_at_s) {
        const double sim_s = be_.state().time_s;
        log_stats(loop.stats(), (sim_s - sim_at_stats_s) / (now_s - wall_at_stats_s));
        loop.stats().reset_window();
        stats_at_s = now_s + cfg_.rates.stats_period_s;
        sim_at_stats_s = sim_s;
        wall_at_stats_s = now_s;
      }
    }
    stop_camera_.store(true);
    if (camera_thread_.joinable()) camera_thread_.join();
    ctx_.log().info("commands applied {}, dropped {}; frames {}, camera errors {}", applied(), dropped(),
                    frames_.load(), camera_errors_.load());
    return 0;
  }

 private:
  uint32_t applied() const { return applied_base_ + gate_.commands_applied(); }
  uint32_t dropped() const { return dropped_base_ + gate_.commands_dropped() + depth_dropped_; }

  void publish_mission() {
    if (sc_.segments.size() > kMaxSegments || sc_.gaps.size() > kMaxGaps || sc_.tags.size() > kMaxTags ||
        sc_.targets.size() > kMaxTargets) {
      throw config::ConfigError("sim.scenario: " + sc_.name +
                                " has more segments, gaps, tags or targets than " +
                                "mission/path carries (64, 16, 64, 64)");
    }
    PathMap m{};
    m.stamp_ns = dds::now_ns();
    if (!set_text(m.name, sc_.name))
      ctx_.log().warn("scenario name '{}' cut to {} characters", sc_.name, sizeof m.name - 1);
    if (!set_text(m.tag_family, sc_.tag_family))
      throw config::ConfigError("sim.scenario: tag family name too long");
    m.pool_x_m = sc_.pool_x_m;
    m.pool_y_m = sc_.pool_y_m;
    m.start_x_m = sc_.path_start.x;
    m.start_y_m = sc_.path_start.y;
    m.start_theta_rad = sc_.path_start.theta;
    m.tape_width_m = sc_.tape_width_m;
    m.goal_s_m = sc_.goal_s_m;
    m.reverse = sc_.reverse;
    std::vector<cohelm_mission_Segment> segs;
    for (const geometry::SegmentSpec& s : sc_.segments) segs.push_back({s.length_m, s.curvature_1_m});
    std::vector<cohelm_mission_Gap> gaps;
    for (const scenario::Gap& gp : sc_.gaps) {
      cohelm_mission_Gap x{};
      if (!set_text(x.label, gp.label))
        ctx_.log().warn("gap label '{}' cut to {} characters", gp.label, sizeof x.label - 1);
      x.s_start_m = gp.s_start_m;
      x.s_end_m = gp.s_end_m;
      gaps.push_back(x);
    }
    std::vector<cohelm_mission_Tag> tags;
    for (const scenario::Tag& t : sc_.tags)
      tags.push_back({t.id, t.s_m, t.center.x, t.center.y, t.yaw_rad, t.size_m, sc_.travel_curvature(t)});
    std::vector<cohelm_mission_Target> targets;
    for (const scenario::Target& t : sc_.targets)
      targets.push_back({t.id, t.center.x, t.center.y, t.radius_m, t.slits});
    borrow(m.segments, segs);
    borrow(m.gaps, gaps);
    borrow(m.tags, tags);
    borrow(m.targets, targets);
    if (!mission_w_.write(m))
      throw std::runtime_error("mission/path: " + dds::describe_rc("dds_write", mission_w_.last_rc()));
    ctx_.log().info("mission/path latched: {} ({} segments, {} gaps, {} tags, {} targets)", sc_.name,
                    segs.size(), gaps.size(), tags.size(), targets.size());
  }

  void take_trial_events() {
    events_.take_each([&](const TrialEvent& e, const dds_sample_info_t&) {
      if (e.kind != cohelm_mission_EVENT_TRIAL_START) return;
      // The topic is latched: the same start may reach us again after a rediscovery.
      if (have_start_ && e.stamp_ns == last_start_stamp_ns_ && e.trial_index == last_start_index_) return;
      have_start_ = true;
      last_start_stamp_ns_ = e.stamp_ns;
      last_start_index_ = e.trial_index;
      const bool moved = be_.reset(sc_.vehicle_start);
      reset_gate();
      if (moved) {
        ctx_.log().info(
            "trial {} start: vehicle reset to ({:.3f}, {:.3f}, {:.3f} rad), at rest until fresh commands",
            e.trial_index, sc_.vehicle_start.x, sc_.vehicle_start.y, sc_.vehicle_start.theta);
      } else {
        ctx_.log().warn("trial {} start: backend {} cannot move the vehicle; at rest until fresh commands",
                        e.trial_index, be_.name());
      }
    });
  }

  // The pilot's requests arm or disarm the gate (the sim's thrusters follow it through
  // apply(); a real vehicle is also told through request_arm()).
  void take_arm_requests() {
    input_.take_each([&](const Input& m, const dds_sample_info_t& info) {
      const sim::ArmAction a = arm_requests_.on_sample(
          {info.publication_handle, static_cast<int>(m.arm_request), m.arm_request_count, m.device_ok});
      switch (a) {
        case sim::ArmAction::kNone:
          return;
        case sim::ArmAction::kRefused:
          ctx_.log().warn("operator/input: ARM request {} refused: the pilot's input device is not ok",
                          m.arm_request_count);
          return;
        case sim::ArmAction::kArm:
        case sim::ArmAction::kDisarm:
          break;
      }
      const bool arm = a == sim::ArmAction::kArm;
      ctx_.log().warn("operator/input: the pilot asks to {} (request {}); was {}", arm ? "ARM" : "DISARM",
                      m.arm_request_count, gate_.armed() ? "armed" : "disarmed");
      gate_.set_armed(arm);
      be_.request_arm(arm);
    });
  }

  void reset_gate() {
    applied_base_ += gate_.commands_applied();
    dropped_base_ += gate_.commands_dropped();
    const bool armed = gate_.armed();
    gate_ = sim::CommandGate(cfg_.gate);
    gate_.set_armed(armed);
    gate_.set_writer_alive(writer_alive_);
    depth_target_m_ = -1.0;
  }

  bool depth_valid(double d) const { return d < 0.0 || (d >= cfg_.depth.min_m && d <= cfg_.depth.max_m); }

  void take_commands(double now_s) {
    cmd_.take_each([&](const Command& c, const dds_sample_info_t&) {
      const char* why = nullptr;
      const bool depth_bad = !std::isfinite(c.depth_m) || !depth_valid(c.depth_m);
      if (depth_bad) {
        why = std::isfinite(c.depth_m) ? "depth out of range" : "non-finite depth";
      } else {
        switch (gate_.submit({c.v_xi_m_s, c.v_eta_m_s, c.omega_rad_s}, now_s)) {
          case sim::CommandVerdict::kAccepted:
            break;
          case sim::CommandVerdict::kNonFinite:
            why = "non-finite velocity";
            break;
          case sim::CommandVerdict::kOutOfRange:
            why = "velocity out of range";
            break;
          case sim::CommandVerdict::kStale:
            why = "out of order";
            break;
        }
      }
      if (why == nullptr) {
        depth_target_m_ = c.depth_m;
        accepted_seq_ = c.seq;
        if (burst_ > 0) ctx_.log().info("control/command valid again after {} dropped", burst_);
        burst_ = 0;
        return;
      }
      if (depth_bad) ++depth_dropped_;
      if (burst_++ == 0) {
        ctx_.log().warn(
            "control/command dropped ({}): v_xi {} v_eta {} omega {} depth {}; more are counted silently",
            why, c.v_xi_m_s, c.v_eta_m_s, c.omega_rad_s, c.depth_m);
      }
    });
  }

  void update_writer_alive() {
    const dds::ReaderEvents ev = cmd_.poll_events();
    const bool alive_now = ev.alive_count > 0 && ev.matched_current > 0;
    if (alive_now) seen_writer_ = true;
    // Before any writer was ever seen the reason is "no command", not "writer lost".
    const bool alive = alive_now || !seen_writer_;
    if (alive != writer_alive_) {
      if (alive)
        ctx_.log().info("command writer alive ({} alive, {} matched)", ev.alive_count, ev.matched_current);
      else
        ctx_.log().warn("command writer lost ({} alive, {} not alive, {} matched)", ev.alive_count,
                        ev.not_alive_count, ev.matched_current);
    }
    writer_alive_ = alive;
    gate_.set_writer_alive(alive);
  }

  // Logs failsafe transitions; true when the flag or the reason changed.
  bool note_failsafe(const sim::GateOutput& g) {
    if (have_gate_out_ && g.failsafe == last_failsafe_ && g.reason == last_reason_) return false;
    if (g.failsafe)
      ctx_.log().warn("failsafe: {} (setpoints zero, depth held)", sim::to_string(g.reason));
    else
      ctx_.log().info("failsafe cleared: commands fresh, ramping in over {} s", cfg_.gate.ramp_time_s);
    have_gate_out_ = true;
    last_failsafe_ = g.failsafe;
    last_reason_ = g.reason;
    return true;
  }

  void publish_state(const sim::GateOutput& g) {
    const Measurement m = be_.state();
    State s{};
    s.stamp_ns = m.stamp_ns;
    s.depth_m = m.depth_m;
    s.camera_distance_m = m.camera_distance_m;
    s.roll_rad = m.roll_rad;
    s.pitch_rad = m.pitch_rad;
    s.yaw_rad = m.yaw_rad;
    s.yaw_rate_rad_s = m.yaw_rate_rad_s;
    s.v_xi_m_s = m.v_xi_m_s;
    s.v_eta_m_s = m.v_eta_m_s;
    s.armed = m.armed;
    s.failsafe = g.failsafe;
    s.failsafe_reason = static_cast<cohelm_vehicle_FailsafeReason>(g.reason);
    s.battery_v = m.battery_v;
    s.commands_applied = applied();
    s.commands_dropped = dropped();
    s.command_seq = applied_seq_;
    s.command_applied_ns = applied_ns_;
    s.link_ok = m.link_ok;
    s.link_age_s = m.link_age_s;
    s.telemetry_stale = m.telemetry_stale;
    s.vehicle_mode = m.vehicle_mode;
    s.link_errors = m.link_errors;
    state_w_.write(s);
  }

  void publish_truth() {
    GroundTruth t;
    if (!be_.truth(t)) return;
    const Truth s = to_truth_msg(t, be_.state().stamp_ns);
    truth_w_->write(s);
  }

  void camera_loop(CameraSource& cam) {
    // Rendering is the heavy part of this process; on a busy machine the scheduler should
    // delay a frame rather than the control step, so this thread yields to it.
    if (cfg_.rates.camera_nice > 0 &&
        setpriority(PRIO_PROCESS, static_cast<id_t>(gettid()), cfg_.rates.camera_nice) != 0)
      ctx_.log().warn("camera thread: could not lower its priority: {}", std::strerror(errno));
    runtime::RateLoop loop(cfg_.rates.camera_hz);
    video::BudgetParams bp = cfg_.video;
    bp.ladder = video::default_ladder(cfg_.rates.camera_hz);
    // A quality-85 frame of the rendered pool is about 0.06 bytes a pixel (18 KB at 640x480).
    bp.initial_frame_bytes = 0.06 * cfg_.camera_width_px * cfg_.camera_height_px;
    for (auto& l : bp.ladder) l.quality = std::min(l.quality, cfg_.sim.jpeg_quality);
    video::VideoBudget budget(bp);
    const bool adaptive = cfg_.video.adaptive && cam.set_jpeg_quality(budget.current().quality);
    if (adaptive) cam.set_reduce(budget.current().reduce);
    if (cfg_.video.adaptive && !adaptive)
      ctx_.log().warn("video: this camera cannot change its encoding; only the frame rate adapts");
    double next_publish_s = 0.0;
    CameraFrame f;
    bool failing = false;
    while (loop.next(ctx_) && !stop_camera_.load()) {
      const double now_s = runtime::mono_s();
      if (cfg_.video.adaptive && fit_video(budget, cam, adaptive, now_s)) {
        const auto& l = budget.current();
        ctx_.log().info(
            "video: {:.0f} Hz, JPEG quality {}, size 1/{} (budget {:.0f} kbit/s, {:.0f} % of the frames "
            "delivered)",
            l.fps, l.quality, l.reduce, budget.budget_kbit_s(), 100.0 * budget.delivered_frac());
      }
      // Frames beyond the level's rate are not rendered at all (the seq stays contiguous
      // over the frames sent, so the receiver's gaps are losses on the link).
      if (now_s + 0.25 * loop.period_s() < next_publish_s) continue;
      next_publish_s = std::max(next_publish_s + 1.0 / budget.current().fps, now_s - loop.period_s());
      if (!cam.grab(f)) {
        // No frame yet is not a failure; a rising error count is, logged once per run of them.
        const uint64_t e = cam.errors();
        if (e != camera_errors_.load()) {
          if (!failing) ctx_.log().warn("camera: frame failed ({} so far)", e);
          failing = true;
          camera_errors_.store(e);
        }
        continue;
      }
      if (failing) ctx_.log().info("camera: frames again after {} errors", camera_errors_.load());
      failing = false;
      Image im{};
      im.stamp_ns = f.stamp_ns;
      im.seq = f.seq;
      im.intrinsics_id = geometry::intrinsics_id(f.model);
      im.encoding = static_cast<cohelm_camera_Encoding>(f.encoding);
      im.width = static_cast<uint16_t>(f.model.width_px);
      im.height = static_cast<uint16_t>(f.model.height_px);
      im.fx_px = f.model.fx_px;
      im.fy_px = f.model.fy_px;
      im.cx_px = f.model.cx_px;
      im.cy_px = f.model.cy_px;
      im.offset_xi_m = f.model.offset_body_m.x;
      im.offset_eta_m = f.model.offset_body_m.y;
      borrow(im.data, f.bytes);
      if (image_w_->write(im)) {
        frames_.fetch_add(1);
        budget.on_sent(now_s, f.seq, f.bytes.size(), budget.level());
      }
      camera_work_max_ms_.store(std::max(camera_work_max_ms_.load(), loop.stats().work_max_ms));
      loop.stats().reset_window();
    }
  }

  // Feeds the receiver's reports to the budget; true when the level changed (and the
  // camera was told its new quality).
  bool fit_video(video::VideoBudget& budget, CameraSource& cam, bool set_quality, double now_s) {
    bool changed = false;
    feedback_r_->take_each([&](const Feedback& fb, const dds_sample_info_t&) {
      if (!dds::all_finite(fb) || !(fb.window_s > 0.0) || fb.window_s > 60.0) return;
      changed |= budget.on_feedback(
          now_s, {fb.first_seq, fb.last_seq, fb.frames_received, fb.bytes_received, fb.window_s});
    });
    changed |= budget.tick(now_s);
    if (changed && set_quality) {
      cam.set_jpeg_quality(budget.current().quality);
      cam.set_reduce(budget.current().reduce);
    }
    return changed;
  }

  void log_stats(const runtime::CycleStats& st, double realtime) {
    ctx_.log().info(
        "loop {} cycles, {} overruns, work max {:.2f} ms mean {:.3f} ms, late max {:.2f} ms; sim/wall "
        "{:.3f}; "
        "frames {} (camera work max {:.1f} ms, errors {}); commands applied {}, dropped {}",
        st.cycles, st.overruns, st.work_max_ms, st.work_mean_ms, st.late_max_ms, realtime, frames_.load(),
        camera_work_max_ms_.exchange(0.0), camera_errors_.load(), applied(), dropped());
  }

  runtime::Context& ctx_;
  const Config& cfg_;
  const scenario::Scenario& sc_;
  Backend& be_;
  double rate_factor_;
  sim::CommandGate gate_;
  dds::Reader<Command> cmd_;
  dds::Reader<TrialEvent> events_;
  dds::Reader<Input> input_;
  sim::ArmRequests arm_requests_;
  dds::Writer<State> state_w_;
  dds::Writer<PathMap> mission_w_;
  std::unique_ptr<dds::Writer<Truth>> truth_w_;
  std::unique_ptr<dds::Writer<Image>> image_w_;
  std::unique_ptr<dds::Reader<Feedback>>
      feedback_r_;  // camera thread only  // written by the camera thread only

  double depth_target_m_{-1.0};
  uint32_t applied_base_{0};
  uint32_t dropped_base_{0};
  uint32_t depth_dropped_{0};
  uint64_t burst_{0};
  bool seen_writer_{false};
  bool writer_alive_{true};
  bool have_gate_out_{false};
  bool last_failsafe_{true};
  sim::FailsafeReason last_reason_{sim::FailsafeReason::kNoCommand};
  bool have_start_{false};
  int64_t last_start_stamp_ns_{0};
  uint32_t accepted_seq_{0};  // seq of the newest command the gate accepted
  uint32_t applied_seq_{0};   // ... and of the one last handed to the backend, at applied_ns_
  int64_t applied_ns_{0};
  uint32_t last_start_index_{0};

  std::thread camera_thread_;
  std::atomic<bool> stop_camera_{false};
  std::atomic<uint64_t> frames_{0};
  std::atomic<uint64_t> camera_errors_{0};
  std::atomic<double> camera_work_max_ms_{0.0};
};

}  // namespace

int run(runtime::Context& ctx, const Config& cfg, const Options& opt) {
  if (opt.backend != "sim" && opt.backend != "mavlink")
    throw config::ConfigError("--backend " + opt.backend + ": unknown (sim, mavlink)");
  const double rate_factor = opt.rate_factor.value_or(cfg.rate_factor);
  check_consistent(cfg, rate_factor);

  scenario::Scenario sc;
  try {
    sc = scenario::load_scenario(scenario::find_scenario(cfg.scenario));
  } catch (const scenario::ScenarioError& e) {
    throw config::ConfigError(std::string("sim.scenario: ") + e.what());
  }
  std::unique_ptr<Backend> be;
  if (opt.backend == "mavlink") {
    if (cfg.mavlink.link != "udpin" && cfg.mavlink.link != "udpout")
      throw config::ConfigError("mavlink.link: " + cfg.mavlink.link + ": must be udpin or udpout");
    if (cfg.mavlink_sysid == cfg.mavlink_target_system)
      throw config::ConfigError("mavlink.sysid: must differ from mavlink.target_system");
    try {
      be = std::make_unique<MavlinkBackend>(mavlink_params(cfg), ctx.logger());
    } catch (const std::runtime_error& e) {
      throw config::ConfigError(e.what());
    }
  } else {
    try {
      be = std::make_unique<SimBackend>(sc, sim_params(cfg));
    } catch (const std::invalid_argument& e) {
      throw config::ConfigError(std::string("sim backend rejected its parameters: ") + e.what());
    }
  }
  Node node(ctx, cfg, sc, *be, rate_factor);
  return node.run();
}

}  // namespace cohelm::vehicle_io
