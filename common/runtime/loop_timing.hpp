// Loop timing on CLOCK_MONOTONIC, one implementation for every service loop:
//   DeadlineLoop  a fixed-rate loop with absolute deadlines (no drift) that re-phases after
//                 an overrun instead of running cycles back to back, with cycle statistics
//                 (CycleStats, one-second WindowMax of period and work, and optionally the
//                 LoopTiming histograms). RateLoop (runtime.hpp) and haptic_console's 1 kHz
//                 loop run on it.
//   WindowMax     the maximum of a value over one-second windows (control's step work time,
//                 which is event-driven and so has no DeadlineLoop).
//   LoopTiming    histograms of period, wake-up lateness and work (p50 / p99 / max).
// No DDS, no logging. Not thread-safe: one owner thread each; nothing here allocates after
// construction.
#pragma once

#include <cstdint>
#include <vector>

namespace cohelm::runtime {

/// Seconds and nanoseconds of CLOCK_MONOTONIC.
double mono_s();
int64_t mono_ns();

/// Sleeps until CLOCK_MONOTONIC reaches t_ns (absolute; resumes after signals).
void sleep_until_ns(int64_t t_ns);

/// Cycle-time statistics of a loop: work time per cycle and lateness of wake-ups.
struct CycleStats {
  uint64_t cycles{0};
  uint64_t overruns{0};      ///< cycles whose work took longer than the period
  double work_max_ms{0.0};   ///< longest work time since the last reset_window()
  double work_mean_ms{0.0};  ///< mean work time since start
  double late_max_ms{0.0};   ///< largest wake-up lateness since the last reset_window()
  void reset_window() { work_max_ms = late_max_ms = 0.0; }
};

/// The largest value added in windows of window_ns (a window starts with the first value
/// added after the previous one ended).
class WindowMax {
 public:
  explicit WindowMax(int64_t window_ns = 1'000'000'000) : window_ns_(window_ns) {}
  void add(int64_t t_ns, double v);
  /// The maximum of the last complete window (0 before one completed).
  double last_full() const { return prev_; }
  /// The larger of the last complete and the current window.
  double recent() const { return cur_ > prev_ ? cur_ : prev_; }

 private:
  int64_t window_ns_;
  int64_t start_ns_{0};
  double cur_{0.0};
  double prev_{0.0};
};

/// Histograms of a loop's period, wake-up lateness and work time (1 us bins up to 20 ms,
/// preallocated), for the p50 / p99 / max at shutdown. add() never allocates.
class LoopTiming {
 public:
  explicit LoopTiming(double nominal_period_s);
  /// period_s < 0: the first cycle (no period yet).
  void add(double period_s, double late_s, double work_s);

  struct Summary {
    std::uint64_t cycles{0};
    double nominal_ms{0.0};
    double period_p50_ms{0.0}, period_p99_ms{0.0}, period_max_ms{0.0}, period_min_ms{0.0};
    double late_p50_ms{0.0}, late_p99_ms{0.0}, late_max_ms{0.0};
    double work_p50_ms{0.0}, work_p99_ms{0.0}, work_max_ms{0.0};
    std::uint64_t overruns{0};      ///< work longer than the period
    std::uint64_t long_periods{0};  ///< periods longer than 1.5 nominal
  };
  Summary summary() const;

 private:
  struct Hist {
    std::vector<std::uint32_t> bins;
    std::uint64_t n{0};
    double max_s{0.0};
    double min_s{1e9};
    void add(double s);
    double quantile_ms(double q) const;
  };
  double nominal_s_;
  Hist period_, late_, work_;
  std::uint64_t overruns_{0};
  std::uint64_t long_{0};
};

/// A fixed-rate loop with absolute deadlines: wait() sleeps to the next deadline, done()
/// ends the cycle's work. After an overrun the next period starts at its end.
class DeadlineLoop {
 public:
  /// `timing`, when given, also receives every cycle (owned by the caller, outlives this).
  explicit DeadlineLoop(double rate_hz, LoopTiming* timing = nullptr);
  /// Starts the first period now (the first deadline is one period ahead).
  void restart();
  /// Sleeps until the next deadline; returns the wake-up time, ns.
  int64_t wait();
  /// Ends the cycle that woke last (or that started at construction or restart()).
  void done();

  double period_s() const { return period_s_; }
  /// The deadline wait() sleeps to next, ns (for a caller's own sleep before it: wait()
  /// then returns at once when it has passed).
  int64_t next_deadline_ns() const { return next_ns_; }
  /// The period before the last wake-up, s; the nominal period at the first.
  double last_period_s() const { return last_period_s_ < 0.0 ? period_s_ : last_period_s_; }
  const CycleStats& stats() const { return stats_; }
  CycleStats& stats() { return stats_; }
  /// Longest period and work of the last full second, ms.
  double window_period_max_ms() const { return period_win_.last_full(); }
  double window_work_max_ms() const { return work_win_.last_full(); }

 private:
  int64_t period_ns_;
  double period_s_;
  LoopTiming* timing_;
  int64_t next_ns_{0};
  int64_t wake_ns_{0};
  int64_t prev_wake_ns_{-1};
  double last_late_s_{0.0};
  double last_period_s_{-1.0};
  CycleStats stats_;
  WindowMax period_win_, work_win_;
};

}  // namespace cohelm::runtime
