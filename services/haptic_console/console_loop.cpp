// ConsoleLoop (the 1 kHz loop body around a Device) and the operator's world of a
// mission/path sample: the parts of console_node.hpp that are not the DDS node itself.
#include <algorithm>
#include <cmath>
#include <vector>

#include "common/dds/json.hpp"
#include "services/haptic_console/console_node.hpp"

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
  if (in.vehicle && t_s - in.vehicle->received_s <= p_.vehicle_state_timeout_s)
    di.vehicle_armed = in.vehicle->armed;

  LoopOutbox o;
  o.dev = dev_.step(di);
  // The speed gain is the console's: control and the recording get V already scaled.
  o.dev.speed_m_s *= o.dev.speed_gain;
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
  // After the device's start, so that a device thread it starts (SDL) is moved off the loop's
  // CPU with the rest of the process.
  thread_opts_ = LoopThreadOptions{p_.nice, p_.lock_memory, p_.rt_priority, p_.slice_us, p_.cpu};
  thread_res_ = prepare_loop_thread(thread_opts_);
  LoopSleeper sleeper(p_.spin_us);
  started_.store(true, std::memory_order_release);
  clock_.restart();
  const std::int64_t cpu0 = thread_cpu_ns();
  const std::int64_t t0 = runtime::mono_ns();
  while (!stop.load(std::memory_order_relaxed)) {
    sleeper.sleep_until(clock_.next_deadline_ns());  // wait() then returns at once
    const std::int64_t wake = clock_.wait();
    in.read();
    out.write(cycle(1e-9 * static_cast<double>(wake), clock_.last_period_s(), in.current()));
    clock_.done();
  }
  const auto wall = static_cast<double>(std::max<std::int64_t>(1, runtime::mono_ns() - t0));
  cpu_share_ = static_cast<double>(thread_cpu_ns() - cpu0) / wall;
  spin_share_ = static_cast<double>(sleeper.spun_ns()) / wall;
  dev_.stop();
}

}  // namespace cohelm::haptic_console
