// The test side of the haptic_console node: the console process started by the harness,
// and a recorder of operator/input and trial/event in the test process over real DDS (a
// watcher thread stamps every sample with the steady clock, the node's CLOCK_MONOTONIC).
// Thread-safe: tests call it from their own thread.
#pragma once

#include <atomic>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "common/dds/typed.hpp"
#include "tests/integration/harness.hpp"

namespace cohelm::testing {

using InputMsg = cohelm_input_OperatorInput;
using EventMsg = cohelm_mission_TrialEvent;

/// Seconds on the steady clock.
double now_s();

template <class T>
struct Stamped {
  double t_s{0.0};  ///< when the test took it, s
  T msg{};
};

/// Starts build/bin/haptic_console with the arguments and waits for its ready line.
std::unique_ptr<Process> start_console(const std::vector<std::string>& args,
                                       std::vector<std::string> env = {});

class ConsoleBus {
 public:
  explicit ConsoleBus(const dds::Participant& pp);
  ~ConsoleBus();
  ConsoleBus(const ConsoleBus&) = delete;
  ConsoleBus& operator=(const ConsoleBus&) = delete;

  std::vector<Stamped<InputMsg>> inputs_since(double t_s);
  std::optional<Stamped<InputMsg>> last_input();
  std::vector<Stamped<EventMsg>> events();
  /// Polls pred(last input) until true or timeout; the matching sample.
  std::optional<Stamped<InputMsg>> wait_input(const std::function<bool(const InputMsg&)>& pred,
                                              double timeout_s);

 private:
  void watch();

  dds::Reader<InputMsg> input_r_;
  dds::Reader<EventMsg> event_r_;
  std::mutex m_;
  std::vector<Stamped<InputMsg>> inputs_;
  std::vector<Stamped<EventMsg>> events_;
  std::atomic<bool> stop_{false};
  std::thread th_;
};

}  // namespace cohelm::testing
