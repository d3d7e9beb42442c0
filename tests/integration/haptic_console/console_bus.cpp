#include "tests/integration/haptic_console/console_bus.hpp"

#include <chrono>

namespace cohelm::testing {

double now_s() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

std::unique_ptr<Process> start_console(const std::vector<std::string>& args, std::vector<std::string> env) {
  std::vector<std::string> argv{bin("haptic_console")};
  argv.insert(argv.end(), args.begin(), args.end());
  auto p = std::make_unique<Process>("haptic_console", argv, std::move(env));
  if (!p->wait_ready(std::chrono::seconds(20))) return nullptr;
  return p;
}

ConsoleBus::ConsoleBus(const dds::Participant& pp)
    : input_r_(pp, "operator/input", dds::Profile::Command, dds::QosConfig{}, true, 64),
      event_r_(pp, "trial/event", dds::Profile::Latched, dds::QosConfig{}, true, 64),
      th_([this] { watch(); }) {}

ConsoleBus::~ConsoleBus() {
  stop_ = true;
  th_.join();
}

void ConsoleBus::watch() {
  while (!stop_) {
    input_r_.wait(std::chrono::milliseconds(5));
    const double t = now_s();
    std::lock_guard<std::mutex> lk(m_);
    input_r_.take_each([&](const InputMsg& m, const dds_sample_info_t&) { inputs_.push_back({t, m}); });
    event_r_.take_each([&](const EventMsg& m, const dds_sample_info_t&) { events_.push_back({t, m}); });
  }
}

std::vector<Stamped<InputMsg>> ConsoleBus::inputs_since(double t_s) {
  std::lock_guard<std::mutex> lk(m_);
  std::vector<Stamped<InputMsg>> out;
  for (const auto& s : inputs_)
    if (s.t_s >= t_s) out.push_back(s);
  return out;
}

std::optional<Stamped<InputMsg>> ConsoleBus::last_input() {
  std::lock_guard<std::mutex> lk(m_);
  if (inputs_.empty()) return std::nullopt;
  return inputs_.back();
}

std::vector<Stamped<EventMsg>> ConsoleBus::events() {
  std::lock_guard<std::mutex> lk(m_);
  return events_;
}

std::optional<Stamped<InputMsg>> ConsoleBus::wait_input(const std::function<bool(const InputMsg&)>& pred,
                                                        double timeout_s) {
  const double end = now_s() + timeout_s;
  while (now_s() < end) {
    if (auto s = last_input(); s && pred(s->msg)) return s;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return std::nullopt;
}

}  // namespace cohelm::testing
