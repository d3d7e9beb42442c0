#include "tests/integration/control/control_bus.hpp"

#include <filesystem>
#include <fstream>
#include <stdexcept>

#include "common/dds/topics.hpp"

namespace cohelm::testing {

namespace {
constexpr auto kFeedPeriod = std::chrono::milliseconds(10);  // operator input at 100 Hz
constexpr int kVehicleEvery = 2;                             // 50 Hz
constexpr int kPathEvery = 3;                                // 33 Hz
// Deep enough that the watcher (draining every few ms) never loses a 50 Hz sample.
constexpr int32_t kReaderDepth = 64;

template <class T>
std::optional<Stamped<T>> last_of(const std::vector<Stamped<T>>& v) {
  if (v.empty()) return std::nullopt;
  return v.back();
}

template <class T>
std::vector<Stamped<T>> since(const std::vector<Stamped<T>>& v, double t_s) {
  std::vector<Stamped<T>> out;
  for (const auto& x : v)
    if (x.t_s >= t_s) out.push_back(x);
  return out;
}
}  // namespace

double now_s() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

OperatorMsg operator_input(double speed_m_s, double phi_y_rad, cohelm_input_ModeRequest req) {
  OperatorMsg m{};
  m.stick_x = speed_m_s > 0.0 ? 0.5 : (speed_m_s < 0.0 ? -0.5 : 0.0);
  m.speed_m_s = speed_m_s;
  m.phi_y_rad = phi_y_rad;
  m.mode_request = req;
  m.device_ok = true;
  return m;
}

PathMsg path_observation(bool valid, double e2_m, double e3_rad, double rho_1_m) {
  PathMsg m{};
  m.valid = valid;
  m.status = valid ? cohelm_perception_OBS_OK : cohelm_perception_OBS_NO_PATH;
  m.e2_m = e2_m;
  m.e3_rad = e3_rad;
  m.rho_1_m = rho_1_m;
  m.confidence = valid ? 1.0 : 0.0;
  m.last_tag_id = -1;
  return m;
}

std::unique_ptr<Process> start_control(const std::vector<std::string>& sets) {
  // An empty file: the process runs on the compiled defaults, the same ControlParams{}
  // the tests compute their expectations from (deploy/config/control.yaml may be tuned).
  const std::string empty =
      (std::filesystem::temp_directory_path() / "cohelm_it_control_empty.yaml").string();
  std::ofstream(empty) << "# defaults\n";
  std::vector<std::string> argv{bin("control"), "--config", empty};
  for (const std::string& s : sets) {
    argv.emplace_back("--set");
    argv.push_back(s);
  }
  auto p = std::make_unique<Process>("control", argv);
  if (!p->wait_ready()) throw std::runtime_error("control did not get ready:\n" + p->output());
  return p;
}

ControlBus::ControlBus()
    : pp_(dds::resolve_domain(std::nullopt)),
      op_w_(pp_, std::string(dds::topics::kOperatorInput), dds::Profile::Command, qos_),
      path_w_(pp_, std::string(dds::topics::kVisionPath), dds::Profile::Command, qos_),
      vehicle_w_(pp_, std::string(dds::topics::kVehicleState), dds::Profile::Sensor, qos_),
      cmd_r_(pp_, std::string(dds::topics::kControlCommand), dds::Profile::Command, qos_, true, kReaderDepth),
      guidance_r_(pp_, std::string(dds::topics::kControlGuidance), dds::Profile::Command, qos_, true,
                  kReaderDepth),
      status_r_(pp_, std::string(dds::topics::kControlStatus), dds::Profile::Sensor, qos_, true,
                kReaderDepth) {
  feeder_ = std::thread([this] { feeder_loop(); });
  watcher_ = std::thread([this] { watcher_loop(); });
}

ControlBus::~ControlBus() {
  stop_.store(true);
  feeder_.join();
  watcher_.join();
}

void ControlBus::feed_operator(std::optional<OperatorMsg> m) {
  std::lock_guard<std::mutex> lk(m_);
  op_ = m;
}
void ControlBus::feed_path(std::optional<PathMsg> m) {
  std::lock_guard<std::mutex> lk(m_);
  path_ = m;
}
void ControlBus::feed_vehicle(bool on) {
  std::lock_guard<std::mutex> lk(m_);
  vehicle_ = on;
}
double ControlBus::last_operator_write_s() {
  std::lock_guard<std::mutex> lk(m_);
  return last_op_write_s_;
}

double ControlBus::last_path_write_s() {
  std::lock_guard<std::mutex> lk(m_);
  return last_path_write_s_;
}

bool ControlBus::write_operator(OperatorMsg m) {
  std::lock_guard<std::mutex> lk(m_);
  m.stamp_ns = dds::now_ns();
  m.seq = ++op_seq_;
  const bool ok = op_w_.write(m);
  last_op_write_s_ = now_s();
  return ok;
}

bool ControlBus::write_path(PathMsg m) {
  std::lock_guard<std::mutex> lk(m_);
  m.stamp_ns = dds::now_ns();
  const bool ok = path_w_.write(m);
  last_path_write_s_ = now_s();
  return ok;
}

bool ControlBus::write_vehicle(cohelm_vehicle_VehicleState m) {
  m.stamp_ns = dds::now_ns();
  return vehicle_w_.write(m);
}

cohelm_vehicle_VehicleState ControlBus::vehicle_state() {
  cohelm_vehicle_VehicleState v{};
  v.depth_m = 0.5;
  v.camera_distance_m = 1.0;
  v.armed = true;
  v.battery_v = 15.5;
  return v;
}

void ControlBus::feeder_loop() {
  auto next = std::chrono::steady_clock::now();
  for (int tick = 0; !stop_.load(); ++tick) {
    next += kFeedPeriod;
    std::this_thread::sleep_until(next);
    std::optional<OperatorMsg> op;
    std::optional<PathMsg> path;
    bool vehicle = false;
    {
      std::lock_guard<std::mutex> lk(m_);
      op = op_;
      path = path_;
      vehicle = vehicle_;
    }
    if (op) write_operator(*op);
    if (path && tick % kPathEvery == 0) write_path(*path);
    if (vehicle && tick % kVehicleEvery == 0) write_vehicle(vehicle_state());
  }
}

void ControlBus::watcher_loop() {
  while (!stop_.load()) {
    cmd_r_.wait(std::chrono::milliseconds(20));
    const double t = now_s();
    std::lock_guard<std::mutex> lk(m_);
    cmd_r_.take_each([&](const CommandMsg& s, const dds_sample_info_t&) { cmds_.push_back({t, s}); });
    guidance_r_.take_each([&](const GuidanceMsg& s, const dds_sample_info_t&) {
      guidance_.push_back({t, s});
    });
    status_r_.take_each([&](const StatusMsg& s, const dds_sample_info_t&) { statuses_.push_back({t, s}); });
  }
}

std::vector<Stamped<CommandMsg>> ControlBus::commands_since(double t_s) {
  std::lock_guard<std::mutex> lk(m_);
  return since(cmds_, t_s);
}
std::vector<Stamped<StatusMsg>> ControlBus::statuses_since(double t_s) {
  std::lock_guard<std::mutex> lk(m_);
  return since(statuses_, t_s);
}
std::optional<Stamped<CommandMsg>> ControlBus::last_command() {
  std::lock_guard<std::mutex> lk(m_);
  return last_of(cmds_);
}
std::optional<Stamped<StatusMsg>> ControlBus::last_status() {
  std::lock_guard<std::mutex> lk(m_);
  return last_of(statuses_);
}
std::optional<Stamped<GuidanceMsg>> ControlBus::last_guidance() {
  std::lock_guard<std::mutex> lk(m_);
  return last_of(guidance_);
}

bool ControlBus::wait_until(
    const std::function<bool(const CommandMsg&, const StatusMsg&, const GuidanceMsg&)>& pred,
    double timeout_s, double after_s) {
  const double t_end = now_s() + timeout_s;
  while (now_s() < t_end) {
    const auto c = last_command();
    const auto s = last_status();
    const auto g = last_guidance();
    if (c && s && g && c->t_s >= after_s && s->t_s >= after_s && g->t_s >= after_s &&
        pred(c->msg, s->msg, g->msg))
      return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return false;
}

}  // namespace cohelm::testing
