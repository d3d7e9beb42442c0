#include "services/control/control_node.hpp"

#include "common/runtime/burst.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <map>
#include <optional>
#include <string_view>
#include <thread>
#include <tuple>
#include <type_traits>
#include <vector>

#include "common/dds/json.hpp"
#include "common/dds/text.hpp"
#include "common/dds/typed.hpp"
#include "common/geometry/frames.hpp"
#include "services/control/core/control_core.hpp"

namespace cohelm::control {

namespace {

using OperatorMsg = cohelm_input_OperatorInput;
using PathMsg = cohelm_perception_PathObservation;
using VehicleMsg = cohelm_vehicle_VehicleState;
using MissionMsg = cohelm_mission_PathMap;

// The core mirrors the IDL enums in order, so the node converts with static_cast.
template <class E>
constexpr std::string_view idl_name(std::size_t i) {
  return msgs::EnumInfo<E>::names[i];
}
static_assert(msgs::EnumInfo<cohelm_control_Mode>::names.size() == static_cast<std::size_t>(Mode::kCc) + 1);
static_assert(idl_name<cohelm_control_Mode>(static_cast<std::size_t>(Mode::kCc)) == "MODE_CC");
static_assert(msgs::EnumInfo<cohelm_control_AssistReason>::names.size() ==
              static_cast<std::size_t>(AssistReason::kNoVehicle) + 1);
static_assert(idl_name<cohelm_control_AssistReason>(static_cast<std::size_t>(AssistReason::kPathInvalid)) ==
              "ASSIST_PATH_INVALID");
static_assert(idl_name<cohelm_control_AssistReason>(static_cast<std::size_t>(AssistReason::kPathStale)) ==
              "ASSIST_PATH_STALE");
static_assert(idl_name<cohelm_control_AssistReason>(static_cast<std::size_t>(AssistReason::kDeadman)) ==
              "ASSIST_DEADMAN");
static_assert(idl_name<cohelm_control_AssistReason>(static_cast<std::size_t>(AssistReason::kActive)) ==
              "ASSIST_ACTIVE");
static_assert(idl_name<cohelm_control_AssistReason>(static_cast<std::size_t>(AssistReason::kManualMode)) ==
              "ASSIST_MANUAL_MODE");
static_assert(idl_name<cohelm_control_AssistReason>(static_cast<std::size_t>(AssistReason::kOperatorOff)) ==
              "ASSIST_OPERATOR_OFF");
static_assert(idl_name<cohelm_control_AssistReason>(static_cast<std::size_t>(AssistReason::kNoVehicle)) ==
              "ASSIST_NO_VEHICLE");
static_assert(idl_name<cohelm_control_Mode>(static_cast<std::size_t>(Mode::kMc)) == "MODE_MC");
static_assert(idl_name<cohelm_input_ModeRequest>(static_cast<std::size_t>(ModeRequest::kNone)) ==
              "MODE_REQUEST_NONE");
static_assert(idl_name<cohelm_input_ModeRequest>(static_cast<std::size_t>(ModeRequest::kMc)) ==
              "MODE_REQUEST_MC");
static_assert(msgs::EnumInfo<cohelm_input_ModeRequest>::names.size() ==
              static_cast<std::size_t>(ModeRequest::kCc) + 1);
static_assert(idl_name<cohelm_input_ModeRequest>(static_cast<std::size_t>(ModeRequest::kCc)) ==
              "MODE_REQUEST_CC");

std::string_view reason_name(AssistReason r) {
  return idl_name<cohelm_control_AssistReason>(static_cast<std::size_t>(r)).substr(7);  // drop "ASSIST_"
}
std::string_view mode_name(Mode m) {
  return idl_name<cohelm_control_Mode>(static_cast<std::size_t>(m)).substr(5);  // drop "MODE_"
}
std::string_view fault_name(InputFault f) {
  return f == InputFault::kNonFinite ? "non-finite" : (f == InputFault::kOutOfRange ? "out-of-range" : "no");
}

// The first non-finite floating-point field or out-of-range enum of a sample's top level
// (the core's checks then test the ranges of the fields it uses).
template <class T>
InputCheck first_bad_field(const T& m) {
  InputCheck c;
  msgs::Reflect<T>::fields(m, [&](const char* name, const auto& f) {
    using F = std::decay_t<decltype(f)>;
    if (!c.ok()) return;
    if constexpr (std::is_floating_point_v<F>) {
      if (!std::isfinite(f)) c = {InputFault::kNonFinite, name};
    } else if constexpr (dds::ReflectedEnum<F>) {
      const auto i = static_cast<long long>(f);
      if (i < 0 || i >= static_cast<long long>(msgs::EnumInfo<F>::names.size()))
        c = {InputFault::kOutOfRange, name};
    }
  });
  return c;
}

OperatorSample to_sample(const OperatorMsg& m, std::int64_t recv_ns) {
  OperatorSample s;
  s.stamp_ns = recv_ns;
  s.stick_x = m.stick_x;
  s.phi_y_rad = m.phi_y_rad;
  s.speed_m_s = m.speed_m_s;
  s.assist_off = m.assist_off;
  // first_bad_field() has rejected unknown values before this cast.
  s.mode_request = static_cast<ModeRequest>(m.mode_request);
  s.device_ok = m.device_ok;
  return s;
}

PathSample to_sample(const PathMsg& m, std::int64_t recv_ns) {
  return {recv_ns, m.valid, m.e2_m, m.e3_rad, m.rho_1_m};
}

// Which input a fault came from; part of the burst key.
enum class Source : std::uint8_t { kOperator, kPath, kVehicle, kMission, kOutput, kLoop };

// The kinds of fault logged once per burst: topic x fault x field (static strings).
using BurstLimiter = runtime::BurstLimiter<std::tuple<Source, InputFault, std::string_view>>;

class ControlNode {
 public:
  ControlNode(runtime::Context& ctx, const Config& cfg, const ControlParams& params)
      : ctx_(ctx),
        cfg_(cfg),
        core_(params),
        prev_drain_ns_(runtime::mono_ns()),
        op_r_(ctx.participant(), cfg.topics.operator_input, dds::Profile::Command, cfg.qos),
        path_r_(ctx.participant(), cfg.topics.vision_path, dds::Profile::Command, cfg.qos),
        vehicle_r_(ctx.participant(), cfg.topics.vehicle_state, dds::Profile::Sensor, cfg.qos),
        mission_r_(ctx.participant(), cfg.topics.mission_path, dds::Profile::Latched, cfg.qos),
        cmd_w_(ctx.participant(), cfg.topics.control_command, dds::Profile::Command, cfg.qos),
        guidance_w_(ctx.participant(), cfg.topics.control_guidance, dds::Profile::Command, cfg.qos),
        status_w_(ctx.participant(), cfg.topics.control_status, dds::Profile::Sensor, cfg.qos),
        bursts_(cfg.fault_log_quiet_s) {}

  int spin() {
    const ControlParams& p = core_.params();
    ctx_.log().info(
        "mode {}, a step on every new input (at most {} Hz) and at least {} Hz; operator timeout {} s, path "
        "{} s, vehicle {} s; depth {}",
        mode_name(p.initial_mode), cfg_.max_rate_hz, cfg_.rate_hz, p.operator_timeout_s, p.path_timeout_s,
        p.vehicle_timeout_s,
        cfg_.depth_setpoint_m < 0.0 ? std::string("hold") : std::to_string(cfg_.depth_setpoint_m) + " m");
    dds::WaitSet ws(ctx_.participant());
    ws.attach(ctx_.stop_condition(), 0);
    ws.attach(op_r_.data_condition(), 1);
    ws.attach(path_r_.data_condition(), 2);
    const auto period_ns = static_cast<std::int64_t>(1e9 / cfg_.rate_hz);
    const auto min_gap_ns = static_cast<std::int64_t>(1e9 / cfg_.max_rate_hz);
    std::int64_t last_step_ns = runtime::mono_ns();
    bool pending = false;  // a new input is waiting for the rate ceiling
    while (!ctx_.stopping()) {
      const std::int64_t due_ns = last_step_ns + (pending ? min_gap_ns : period_ns);
      std::int64_t now_ns = runtime::mono_ns();
      if (now_ns < due_ns) {
        ws.wait(std::chrono::nanoseconds(due_ns - now_ns));
        if (ctx_.stopping()) break;
        now_ns = runtime::mono_ns();
      }
      const double now_s = static_cast<double>(now_ns) * 1e-9;
      pending = drain(prev_drain_ns_, now_s) || pending;
      prev_drain_ns_ = now_ns;
      const bool floor_due = now_ns - last_step_ns >= period_ns;
      if (!floor_due && !(pending && now_ns - last_step_ns >= min_gap_ns)) continue;
      pending = false;
      last_step_ns = now_ns;
      watch_endpoints();
      const ControlOutputs out = core_.step(in_, now_ns);
      publish(out, now_s);
      log_changes(out.status);
      account_cycle(now_ns, now_s, period_ns);
    }
    return 0;
  }

 private:
  // Work time of the step that started at start_ns; cycle_max_ms is the longest of the
  // current and the previous one-second window.
  void account_cycle(std::int64_t start_ns, double now_s, std::int64_t period_ns) {
    const std::int64_t end_ns = runtime::mono_ns();
    const double work_ms = static_cast<double>(end_ns - start_ns) * 1e-6;
    work_window_.add(start_ns, work_ms);
    if (end_ns - start_ns > period_ns) {
      ++overruns_;
      if (bursts_.first_of_burst({Source::kLoop, InputFault::kNone, "cycle"}, now_s)) {
        ctx_.log().warn("control step overran the {:.1f} ms floor period: {:.2f} ms ({} overruns so far)",
                        static_cast<double>(period_ns) * 1e-6, work_ms, overruns_);
      }
    }
  }

  // Takes everything that arrived since the previous drain. recv_ns: that drain's time,
  // a lower bound of every such sample's arrival (see the header). True when a new
  // operator input or path observation was accepted: that triggers a step.
  bool drain(std::int64_t recv_ns, double now_s) {
    const ControlParams& p = core_.params();
    bool fresh_input = false;
    op_r_.take_each([&](const OperatorMsg& m, const dds_sample_info_t& si) {
      InputCheck c = first_bad_field(m);
      const OperatorSample s = c.ok() ? to_sample(m, recv_ns) : OperatorSample{};
      if (c.ok()) c = check_operator(s, p);
      if (!c.ok()) return drop(Source::kOperator, c, now_s);
      in_.op = s;
      op_writer_ = si.publication_handle;
      fresh_input = true;
    });
    path_r_.take_each([&](const PathMsg& m, const dds_sample_info_t& si) {
      InputCheck c = first_bad_field(m);
      const PathSample s = to_sample(m, recv_ns);
      if (c.ok()) c = check_path(s, p);
      if (!c.ok()) return drop(Source::kPath, c, now_s);
      in_.path = s;
      path_writer_ = si.publication_handle;
      path_frame_stamp_ns_ = m.frame_stamp_ns;
      path_frame_seq_ = m.frame_seq;
      fresh_input = true;
    });
    vehicle_r_.take_each([&](const VehicleMsg& m, const dds_sample_info_t&) {
      const InputCheck c = first_bad_field(m);
      if (!c.ok()) return drop(Source::kVehicle, c, now_s);
      in_.vehicle = VehicleSample{recv_ns, m.yaw_rad};
    });
    mission_r_.take_each([&](const MissionMsg& m, const dds_sample_info_t&) {
      InputCheck c = first_bad_field(m);
      if (c.ok() && !dds::all_finite(m)) c = {InputFault::kNonFinite, "segments/gaps/tags/targets"};
      if (!c.ok()) return drop(Source::kMission, c, now_s);
      on_mission(m);
    });
    return fresh_input;
  }

  void drop(Source src, const InputCheck& c, double now_s) {
    if (dropped_ < UINT32_MAX) ++dropped_;
    if (!bursts_.first_of_burst({src, c.fault, c.field}, now_s)) return;
    ctx_.log().warn("{}: dropping samples with {} {} (logged once per burst; {} inputs dropped so far)",
                    topic_of(src), fault_name(c.fault), c.field, dropped_);
  }

  const std::string& topic_of(Source s) const {
    switch (s) {
      case Source::kOperator:
        return cfg_.topics.operator_input;
      case Source::kPath:
        return cfg_.topics.vision_path;
      case Source::kVehicle:
        return cfg_.topics.vehicle_state;
      case Source::kMission:
        return cfg_.topics.mission_path;
      case Source::kOutput:
      case Source::kLoop:
        break;
    }
    return cfg_.topics.control_command;
  }

  // The core needs nothing from the mission; the node checks that its limits suit the
  // path's tightest arc and says so once per new map.
  void on_mission(const MissionMsg& m) {
    const ControlParams& p = core_.params();
    double length_m = 0.0;
    double k_max = 0.0;
    for (std::uint32_t i = 0; i < m.segments._length; ++i) {
      length_m += m.segments._buffer[i].length_m;
      k_max = std::max(k_max, std::abs(m.segments._buffer[i].curvature_1_m));
    }
    for (std::uint32_t i = 0; i < m.tags._length; ++i)
      k_max = std::max(k_max, std::abs(m.tags._buffer[i].curvature_1_m));
    ctx_.log().info("{} '{}': {} segments, {:.2f} m, {} tags, largest |curvature| {:.3f} 1/m",
                    cfg_.topics.mission_path, dds::text_of(m.name), m.segments._length, length_m,
                    m.tags._length, k_max);
    if (k_max > p.rho_input_max_1_m) {
      ctx_.log().warn(
          "the path's curvature {:.3f} 1/m exceeds inputs.rho_input_max_1_m = {}: observations on its "
          "tightest arcs will be dropped",
          k_max, p.rho_input_max_1_m);
    }
    if (k_max * p.v_max_m_s > p.omega_max_rad_s) {
      ctx_.log().warn(
          "the tightest arc needs {:.3f} rad/s at limits.v_max_m_s = {} m/s, above stick_map.omega_max_rad_s "
          "= {}: the vehicle cannot follow it faster than V = {:.3f} m/s",
          k_max * p.v_max_m_s, p.v_max_m_s, p.omega_max_rad_s, p.omega_max_rad_s / k_max);
    }
  }

  // A writer that lost liveliness or left cannot send again: forget its last sample at
  // once instead of waiting for the timeout (the timeout stays the backstop, e.g. when two
  // writers are lost in one cycle and the status names only the last). Other writers of
  // the topic (a second console) do not keep a dead writer's sample alive.
  template <class R, class S>
  void forget_if_writer_lost(const R& reader, std::optional<S>& latest, dds_instance_handle_t writer) {
    dds_liveliness_changed_status_t lc{};
    dds_subscription_matched_status_t sm{};
    const bool got_lc = dds_get_liveliness_changed_status(reader.handle(), &lc) == DDS_RETCODE_OK;
    const bool got_sm = dds_get_subscription_matched_status(reader.handle(), &sm) == DDS_RETCODE_OK;
    if (!latest) return;
    const bool died = got_lc && lc.not_alive_count_change > 0 &&
                      (lc.last_publication_handle == writer || lc.alive_count == 0);
    const bool left = got_sm && sm.current_count_change < 0 &&
                      (sm.last_publication_handle == writer || sm.current_count == 0);
    if (!died && !left) return;
    latest.reset();
    if constexpr (std::is_same_v<S, PathSample>) path_frame_stamp_ns_ = path_frame_seq_ = 0;
    ctx_.log().info("{}: the writer of the last sample is {}; the sample is discarded", reader.topic_name(),
                    died ? "not alive" : "gone");
  }

  void watch_endpoints() {
    forget_if_writer_lost(op_r_, in_.op, op_writer_);
    forget_if_writer_lost(path_r_, in_.path, path_writer_);
    const dds::WriterEvents ev = cmd_w_.poll_events();
    if (ev.matched_change != 0) {
      ctx_.log().info("{}: {} reader(s) matched", cmd_w_.topic_name(), ev.matched_current);
    }
  }

  void publish(const ControlOutputs& o, double now_s) {
    const std::int64_t stamp = dds::now_ns();
    cohelm_control_VelocityCommand cmd{};
    cmd.stamp_ns = stamp;
    cmd.seq = ++seq_;
    cmd.v_xi_m_s = o.command.v_xi_m_s;
    cmd.v_eta_m_s = o.command.v_eta_m_s;
    cmd.omega_rad_s = o.command.omega_rad_s;
    cmd.depth_m = cfg_.depth_setpoint_m >= 0.0 ? cfg_.depth_setpoint_m : -1.0;
    cmd.mode = static_cast<cohelm_control_Mode>(o.command.mode);
    // The frame behind the observation the step used (0 when there is none).
    const bool have_path = in_.path.has_value();
    cmd.frame_stamp_ns = have_path ? path_frame_stamp_ns_ : 0;
    cmd.frame_seq = have_path ? path_frame_seq_ : 0;

    cohelm_control_HapticGuidance g{};
    g.stamp_ns = stamp;
    g.phi_d_rad = o.guidance.phi_d_rad;
    g.kp_n_rad = o.guidance.kp_n_rad;
    g.kd_n_s_rad = o.guidance.kd_n_s_rad;
    g.active = o.guidance.active;
    g.blend = o.guidance.blend;
    g.frame_stamp_ns = cmd.frame_stamp_ns;
    g.frame_seq = cmd.frame_seq;
    // The h behind phi_d, for the console's cross-check (common/stickmap/stick_map_check.hpp).
    g.stick_map_set = true;
    g.stick_omega_max_rad_s = cfg_.stick_map.omega_max_rad_s;
    g.stick_phi_max_rad = cfg_.stick_map.phi_max_rad;
    g.stick_phi_deadband_rad = cfg_.stick_map.phi_deadband_rad;
    g.stick_rounding = cfg_.stick_map.rounding;

    const StatusOut& s = o.status;
    cohelm_control_ControlStatus st{};
    st.stamp_ns = stamp;
    st.mode = static_cast<cohelm_control_Mode>(s.mode);
    st.assist_active = s.assist_active;
    st.reason = static_cast<cohelm_control_AssistReason>(s.reason);
    st.blend = s.blend;
    st.speed_m_s = s.speed_m_s;
    st.beta_rad = s.beta_rad;
    st.u_rad_s = s.u_rad_s;
    st.omega_rad_s = s.omega_rad_s;
    st.v_r_m_s = s.v_r_m_s;
    st.v0 = s.v0;
    st.e2_m = s.e2_m;
    st.e3_rad = s.e3_rad;
    st.rho_1_m = s.rho_1_m;
    st.inputs_dropped = dropped_;
    st.cycle_max_ms = work_window_.recent();
    st.current_x_m_s = s.current_m_s.x;
    st.current_y_m_s = s.current_m_s.y;
    st.drift_m_s = s.drift_m_s;
    st.compensation_weight = s.compensation_weight;

    // Write all three even when one fails.
    bool ok = cmd_w_.write(cmd);
    ok = guidance_w_.write(g) && ok;
    ok = status_w_.write(st) && ok;
    if (!ok && bursts_.first_of_burst({Source::kOutput, InputFault::kNone, "write"}, now_s)) {
      ctx_.log().warn("publishing failed (errors so far: command {}, guidance {}, status {})",
                      cmd_w_.errors(), guidance_w_.errors(), status_w_.errors());
    }
  }

  void log_changes(const StatusOut& s) {
    if (last_mode_ != s.mode) ctx_.log().info("mode {}", mode_name(s.mode));
    if (last_reason_ != s.reason) {
      if (s.reason == AssistReason::kActive) {
        ctx_.log().info("assistance on");
      } else if (s.reason == AssistReason::kDeadman) {
        ctx_.log().info("dead man: operator input missing, stale, rejected or device not ok: zero command");
      } else {
        ctx_.log().info("assistance off: {}", reason_name(s.reason));
      }
    }
    last_mode_ = s.mode;
    last_reason_ = s.reason;
  }

  runtime::Context& ctx_;
  const Config& cfg_;
  ControlCore core_;
  std::int64_t prev_drain_ns_;
  dds::Reader<OperatorMsg> op_r_;
  dds::Reader<PathMsg> path_r_;
  dds::Reader<VehicleMsg> vehicle_r_;
  dds::Reader<MissionMsg> mission_r_;
  dds::Writer<cohelm_control_VelocityCommand> cmd_w_;
  dds::Writer<cohelm_control_HapticGuidance> guidance_w_;
  dds::Writer<cohelm_control_ControlStatus> status_w_;
  ControlInputs in_;
  dds_instance_handle_t op_writer_{0};    // writer of in_.op
  dds_instance_handle_t path_writer_{0};  // writer of in_.path
  BurstLimiter bursts_;
  std::uint32_t dropped_{0};
  std::uint32_t seq_{0};
  std::int64_t path_frame_stamp_ns_{0};  // frame_stamp_ns / frame_seq of in_.path
  std::uint32_t path_frame_seq_{0};
  runtime::WindowMax work_window_;  // cycle_max_ms: one-second windows of step work time
  std::uint64_t overruns_{0};
  std::optional<Mode> last_mode_;
  std::optional<AssistReason> last_reason_;
};

}  // namespace

int run(runtime::Context& ctx, const Config& cfg) {
  const ControlParams params = core_params(cfg);
  ControlNode node(ctx, cfg, params);
  ctx.ready();
  return node.spin();
}

}  // namespace cohelm::control
