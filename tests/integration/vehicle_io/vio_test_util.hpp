// Helpers shared by the vehicle_io integration tests: a background collector of samples
// with their receive times, a 50 Hz command stream whose values the test changes on the
// fly, and the start of a vehicle_io process. Header-only; each test binary is one process.
#pragma once

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <functional>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "common/dds/topics.hpp"
#include "common/dds/typed.hpp"
#include "tests/integration/harness.hpp"

namespace cohelm::vio_test {

using Clock = std::chrono::steady_clock;
using Command = cohelm_control_VelocityCommand;
using State = cohelm_vehicle_VehicleState;
using Truth = cohelm_sim_SimTruth;

inline double mono_now() { return std::chrono::duration<double>(Clock::now().time_since_epoch()).count(); }
inline void sleep_s(double s) { std::this_thread::sleep_for(std::chrono::duration<double>(s)); }

/// A received sample and when this process took it (steady clock, s).
template <class T>
struct Received {
  double recv_s;
  T v;
};

/// Takes every sample of a topic on its own thread. T must be a flat type (no sequences).
template <class T>
class Collector {
 public:
  Collector(const dds::Participant& pp, std::string_view topic)
      : reader_(pp, std::string(topic), dds::topics::find(topic)->profile, dds::QosConfig{}, true, 256),
        thread_([this] { loop(); }) {}
  ~Collector() {
    stop_.store(true);
    thread_.join();
  }
  Collector(const Collector&) = delete;
  Collector& operator=(const Collector&) = delete;

  std::vector<Received<T>> since(double t0_s) const {
    std::lock_guard<std::mutex> l(m_);
    std::vector<Received<T>> out;
    for (const auto& r : all_)
      if (r.recv_s >= t0_s) out.push_back(r);
    return out;
  }
  std::vector<Received<T>> all() const { return since(-1.0); }
  bool latest(T& out) const {
    std::lock_guard<std::mutex> l(m_);
    if (all_.empty()) return false;
    out = all_.back().v;
    return true;
  }
  /// Waits until a sample satisfying pred arrives after t0_s; returns it.
  bool wait_for(const std::function<bool(const T&)>& pred, double timeout_s, Received<T>* found = nullptr,
                double t0_s = -1.0) const {
    const double end = mono_now() + timeout_s;
    std::size_t from = 0;
    while (mono_now() < end) {
      {
        std::lock_guard<std::mutex> l(m_);
        for (; from < all_.size(); ++from) {
          if (all_[from].recv_s >= t0_s && pred(all_[from].v)) {
            if (found != nullptr) *found = all_[from];
            return true;
          }
        }
      }
      sleep_s(0.005);
    }
    return false;
  }

 private:
  void loop() {
    while (!stop_.load()) {
      if (!reader_.wait(std::chrono::milliseconds(20))) continue;
      const double t = mono_now();
      std::lock_guard<std::mutex> l(m_);
      reader_.take_each([&](const T& s, const dds_sample_info_t&) { all_.push_back({t, s}); });
    }
  }

  dds::Reader<T> reader_;
  mutable std::mutex m_;
  std::vector<Received<T>> all_;
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

/// Publishes control/command at 50 Hz from this process while running; the test sets
/// the values between samples.
class CommandStream {
 public:
  explicit CommandStream(const dds::Participant& pp)
      : w_(pp, std::string(dds::topics::kControlCommand), dds::Profile::Command, dds::QosConfig{}) {}
  ~CommandStream() { stop(); }

  bool wait_matched(double timeout_s) {
    const double end = mono_now() + timeout_s;
    while (w_.matched() == 0 && mono_now() < end) sleep_s(0.01);
    return w_.matched() > 0;
  }
  void set(double v_xi, double v_eta = 0.0, double omega = 0.0, double depth = -1.0) {
    std::lock_guard<std::mutex> l(m_);
    c_.v_xi_m_s = v_xi;
    c_.v_eta_m_s = v_eta;
    c_.omega_rad_s = omega;
    c_.depth_m = depth;
  }
  void start(double rate_hz = 50.0) {
    stop();
    run_.store(true);
    t_ = std::thread([this, rate_hz] {
      auto next = Clock::now();
      const auto period =
          std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(1.0 / rate_hz));
      while (run_.load()) {
        write_one();
        next += period;
        std::this_thread::sleep_until(next);
      }
    });
  }
  void stop() {
    run_.store(false);
    if (t_.joinable()) t_.join();
  }
  /// One sample with the current values (also usable while stopped).
  void write_one() {
    std::lock_guard<std::mutex> l(m_);
    c_.stamp_ns = dds::now_ns();
    ++c_.seq;
    w_.write(c_);
    ++sent_;
  }
  uint32_t sent() {
    std::lock_guard<std::mutex> l(m_);
    return sent_;
  }

 private:
  dds::Writer<Command> w_;
  std::mutex m_;
  Command c_{};
  uint32_t sent_{0};
  std::atomic<bool> run_{false};
  std::thread t_;
};

/// Starts vehicle_io with extra arguments and waits for its ready line.
inline std::unique_ptr<testing::Process> start_vehicle_io(const std::vector<std::string>& extra = {}) {
  std::vector<std::string> argv{testing::bin("vehicle_io"), "--set", "rates.stats_period_s=0"};
  argv.insert(argv.end(), extra.begin(), extra.end());
  auto p = std::make_unique<testing::Process>("vehicle_io", argv);
  EXPECT_TRUE(p->wait_ready(std::chrono::seconds(20))) << "vehicle_io did not get ready";
  return p;
}

/// Mean of f over samples.
template <class T, class F>
double mean_of(const std::vector<Received<T>>& v, F f) {
  double s = 0.0;
  for (const auto& r : v) s += f(r.v);
  return v.empty() ? 0.0 : s / static_cast<double>(v.size());
}

}  // namespace cohelm::vio_test
