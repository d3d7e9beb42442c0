#include "common/runtime/loop_timing.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <ctime>

namespace cohelm::runtime {
namespace {

constexpr double kBinS = 1e-6;
constexpr std::size_t kBins = 20000;  // 20 ms of 1 us bins, then one overflow bin

}  // namespace

int64_t mono_ns() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<int64_t>(ts.tv_sec) * 1000000000LL + ts.tv_nsec;
}

double mono_s() { return static_cast<double>(mono_ns()) * 1e-9; }

void sleep_until_ns(int64_t t_ns) {
  const timespec ts{static_cast<time_t>(t_ns / 1000000000LL), static_cast<long>(t_ns % 1000000000LL)};
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
  }
}

void WindowMax::add(int64_t t_ns, double v) {
  if (t_ns - start_ns_ >= window_ns_) {
    prev_ = cur_;
    cur_ = 0.0;
    start_ns_ = t_ns;
  }
  cur_ = std::max(cur_, v);
}

void LoopTiming::Hist::add(double s) {
  if (!(s >= 0.0)) s = 0.0;
  const auto i = std::min(kBins, static_cast<std::size_t>(s / kBinS));
  ++bins[i];
  ++n;
  max_s = std::max(max_s, s);
  min_s = std::min(min_s, s);
}

double LoopTiming::Hist::quantile_ms(double q) const {
  if (n == 0) return 0.0;
  const auto rank = static_cast<std::uint64_t>(std::ceil(q * static_cast<double>(n)));
  std::uint64_t seen = 0;
  for (std::size_t i = 0; i < bins.size(); ++i) {
    seen += bins[i];
    if (seen >= std::max<std::uint64_t>(rank, 1)) {
      return i == kBins ? max_s * 1e3 : (static_cast<double>(i) + 0.5) * kBinS * 1e3;
    }
  }
  return max_s * 1e3;
}

LoopTiming::LoopTiming(double nominal_period_s) : nominal_s_(nominal_period_s) {
  for (Hist* h : {&period_, &late_, &work_}) h->bins.assign(kBins + 1, 0);
}

void LoopTiming::add(double period_s, double late_s, double work_s) {
  if (period_s >= 0.0) {
    period_.add(period_s);
    if (period_s > 1.5 * nominal_s_) ++long_;
  }
  late_.add(late_s);
  work_.add(work_s);
  if (work_s > nominal_s_) ++overruns_;
}

LoopTiming::Summary LoopTiming::summary() const {
  Summary s;
  s.cycles = work_.n;
  s.nominal_ms = nominal_s_ * 1e3;
  s.period_p50_ms = period_.quantile_ms(0.5);
  s.period_p99_ms = period_.quantile_ms(0.99);
  s.period_max_ms = period_.max_s * 1e3;
  s.period_min_ms = period_.n > 0 ? period_.min_s * 1e3 : 0.0;
  s.late_p50_ms = late_.quantile_ms(0.5);
  s.late_p99_ms = late_.quantile_ms(0.99);
  s.late_max_ms = late_.max_s * 1e3;
  s.work_p50_ms = work_.quantile_ms(0.5);
  s.work_p99_ms = work_.quantile_ms(0.99);
  s.work_max_ms = work_.max_s * 1e3;
  s.overruns = overruns_;
  s.long_periods = long_;
  return s;
}

DeadlineLoop::DeadlineLoop(double rate_hz, LoopTiming* timing)
    : period_ns_(static_cast<int64_t>(std::llround(1e9 / rate_hz))),
      period_s_(1e-9 * static_cast<double>(period_ns_)),
      timing_(timing) {
  restart();
}

void DeadlineLoop::restart() {
  wake_ns_ = mono_ns();
  next_ns_ = wake_ns_ + period_ns_;
  prev_wake_ns_ = -1;
  last_period_s_ = -1.0;
  last_late_s_ = 0.0;
}

int64_t DeadlineLoop::wait() {
  sleep_until_ns(next_ns_);
  const int64_t wake = mono_ns();
  last_late_s_ = 1e-9 * static_cast<double>(wake - next_ns_);
  last_period_s_ = prev_wake_ns_ < 0 ? -1.0 : 1e-9 * static_cast<double>(wake - prev_wake_ns_);
  stats_.late_max_ms = std::max(stats_.late_max_ms, last_late_s_ * 1e3);
  if (last_period_s_ >= 0.0) period_win_.add(wake, last_period_s_ * 1e3);
  prev_wake_ns_ = wake;
  wake_ns_ = wake;
  next_ns_ += period_ns_;
  return wake;
}

void DeadlineLoop::done() {
  const int64_t end = mono_ns();
  const double work_s = 1e-9 * static_cast<double>(end - wake_ns_);
  const double work_ms = work_s * 1e3;
  ++stats_.cycles;
  stats_.work_max_ms = std::max(stats_.work_max_ms, work_ms);
  stats_.work_mean_ms += (work_ms - stats_.work_mean_ms) / static_cast<double>(stats_.cycles);
  if (work_s > period_s_) ++stats_.overruns;
  work_win_.add(wake_ns_, work_ms);
  if (timing_ != nullptr) timing_->add(last_period_s_, last_late_s_, work_s);
  // Overran: the next period starts now instead of running cycles back to back.
  if (end > next_ns_) next_ns_ = end;
}

}  // namespace cohelm::runtime
