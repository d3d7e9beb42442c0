// Control reacts to data over real DDS: a path observation written by the test reaches a
// control/command carrying its frame_seq within a few milliseconds, against up to one
// 20 ms period when the node runs purely periodic (control.max_rate_hz = rate_hz); the
// steps are 1/max_rate_hz to 1/rate_hz apart, so the step length varies; and the guidance
// carries the same source frame.
//
// Latency = the watcher's receipt of the first command with the observation's frame_seq
// minus the moment just before the test wrote the observation (both steady clock). The
// figures of the benchmark (tests/bench/latency) are on a quiet machine; the bounds here
// hold on a loaded 2-core one.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <map>
#include <vector>

#include "tests/integration/control/control_bus.hpp"

using namespace cohelm::testing;

namespace {

constexpr int kObservations = 240;  // 8 s at 30 Hz
constexpr auto kObservationPeriod = std::chrono::microseconds(33'333);
constexpr std::uint32_t kFirstSeq = 1000;

struct Latencies {
  std::vector<double> ms;  // sorted
  int missing{0};
  double at(double q) const {
    if (ms.empty()) return 1e9;
    return ms[std::min(ms.size() - 1, static_cast<std::size_t>(q * static_cast<double>(ms.size())))];
  }
};

// Writes kObservations valid observations at 30 Hz (frame_seq counting from kFirstSeq)
// with the operator input and vehicle state running, and matches each with the first
// command and guidance that carry its frame_seq.
Latencies observation_to_command(ControlBus& bus) {
  bus.feed_vehicle(true);
  bus.feed_operator(operator_input(0.2, 0.0, cohelm_input_MODE_REQUEST_CC));
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  const double t0 = now_s();
  std::map<std::uint32_t, double> written;
  auto next = std::chrono::steady_clock::now();
  for (int i = 0; i < kObservations; ++i) {
    // After a stall of this thread, go on from now: a burst of observations would replace
    // each other in the node's keep-last-1 reader before it could step on each.
    next = std::max(next + kObservationPeriod, std::chrono::steady_clock::now());
    std::this_thread::sleep_until(next);
    PathMsg m = path_observation(true, 0.05, 0.02, 0.0);
    m.frame_seq = kFirstSeq + static_cast<std::uint32_t>(i);
    m.frame_stamp_ns = cohelm::dds::now_ns();
    written[m.frame_seq] = now_s();
    EXPECT_TRUE(bus.write_path(m));
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  std::map<std::uint32_t, double> first_cmd;
  for (const auto& c : bus.commands_since(t0)) first_cmd.emplace(c.msg.frame_seq, c.t_s);
  Latencies out;
  for (const auto& [seq, t_w] : written) {
    const auto it = first_cmd.find(seq);
    if (it == first_cmd.end()) {
      ++out.missing;
      continue;
    }
    out.ms.push_back((it->second - t_w) * 1e3);
  }
  std::sort(out.ms.begin(), out.ms.end());
  const auto g = bus.last_guidance();
  EXPECT_TRUE(g && g->msg.frame_seq == kFirstSeq + kObservations - 1) << "the guidance carries the frame too";
  return out;
}

void print(const char* what, const Latencies& l) {
  std::printf("%s: observation -> command p50 %.3f ms, p99 %.3f ms, max %.3f ms (%zu matched, %d missing)\n",
              what, l.at(0.5), l.at(0.99), l.ms.empty() ? 0.0 : l.ms.back(), l.ms.size(), l.missing);
}

}  // namespace

TEST(ControlLatency, AnObservationIsCommandedAtOnceNotAtTheNextTick) {
  Latencies event;
  {
    auto control = start_control({});
    ControlBus bus;
    event = observation_to_command(bus);
  }
  Latencies periodic;
  {
    auto control = start_control({"control.max_rate_hz=50"});
    ControlBus bus;
    periodic = observation_to_command(bus);
  }
  print("event-driven", event);
  print("periodic 50 Hz", periodic);
  // Every observation gets its own command when the node reacts to data, unless the node
  // was stalled for longer than one observation period (a loaded machine): allow 5 %.
  EXPECT_LE(event.missing, kObservations / 20);
  EXPECT_GE(event.ms.size(), static_cast<std::size_t>(kObservations - kObservations / 20));
  // Periodic: uniform over the 20 ms period (median about 10 ms) and a 30 Hz observation
  // is sometimes replaced before a tick. Event-driven: the wake-up and one step.
  EXPECT_LT(event.at(0.5), 4.0);
  EXPECT_LT(event.at(0.99), 15.0);
  EXPECT_GT(periodic.at(0.5), 4.0);
  EXPECT_GT(periodic.at(0.5), 3.0 * event.at(0.5));
}

TEST(ControlLatency, StepsComeOnInputsBetweenTheCeilingAndTheFloor) {
  // Operator input far faster than control.max_rate_hz = 200: no two commands closer than
  // 5 ms. Then no input at all: the 50 Hz floor still publishes (the dead man's zero).
  auto control = start_control({"control.max_rate_hz=200"});
  ControlBus bus;
  bus.feed_vehicle(true);
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  const double t0 = now_s();
  const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(2);
  int written = 0;
  while (std::chrono::steady_clock::now() < end) {
    bus.write_operator(operator_input(0.1, 0.05));
    ++written;
    std::this_thread::sleep_for(std::chrono::microseconds(500));
  }
  const double t1 = now_s();
  std::this_thread::sleep_for(std::chrono::milliseconds(600));  // past the dead man
  const double t2 = now_s();
  std::this_thread::sleep_for(std::chrono::seconds(1));
  const double t3 = now_s();

  std::vector<double> busy_gaps_ms;
  std::vector<double> idle_gaps_ms;
  std::int64_t prev = 0;
  for (const auto& c : bus.commands_since(t0)) {
    if (prev != 0 && c.t_s <= t1) busy_gaps_ms.push_back(static_cast<double>(c.msg.stamp_ns - prev) * 1e-6);
    if (prev != 0 && c.t_s >= t2 && c.t_s <= t3)
      idle_gaps_ms.push_back(static_cast<double>(c.msg.stamp_ns - prev) * 1e-6);
    prev = c.msg.stamp_ns;
  }
  ASSERT_GT(busy_gaps_ms.size(), 100u);
  ASSERT_GT(idle_gaps_ms.size(), 20u);
  std::sort(busy_gaps_ms.begin(), busy_gaps_ms.end());
  std::sort(idle_gaps_ms.begin(), idle_gaps_ms.end());
  const double busy_rate_hz = static_cast<double>(busy_gaps_ms.size()) / (t1 - t0);
  const double idle_rate_hz = static_cast<double>(idle_gaps_ms.size()) / (t3 - t2);
  std::printf(
      "%d operator samples in 2 s: %zu commands, %.0f Hz, gaps %.2f-%.2f ms; without input: %.1f Hz, gaps "
      "%.2f-%.2f ms\n",
      written, busy_gaps_ms.size(), busy_rate_hz, busy_gaps_ms.front(), busy_gaps_ms.back(), idle_rate_hz,
      idle_gaps_ms.front(), idle_gaps_ms.back());
  EXPECT_GT(written, 1000);
  // The ceiling: the stamps come from CLOCK_REALTIME at publication, a step's work apart
  // from the decision (allow 0.5 ms).
  EXPECT_GE(busy_gaps_ms.front(), 4.5);
  EXPECT_LE(busy_rate_hz, 201.0);
  EXPECT_GT(busy_rate_hz, 100.0);  // well above the floor: inputs trigger steps
  // The floor: 50 Hz without input, never a gap much beyond 20 ms (scheduling allowance).
  EXPECT_GE(idle_gaps_ms.front(), 19.0);
  // Never faster than 50 Hz; slower only by late wake-ups (measured 47.9 Hz at load 10).
  EXPECT_LE(idle_rate_hz, 52.0);
  EXPECT_GE(idle_rate_hz, 40.0);
  const auto c = bus.last_command();
  ASSERT_TRUE(c);
  EXPECT_EQ(c->msg.v_xi_m_s, 0.0) << "dead man after the input stopped";
}
