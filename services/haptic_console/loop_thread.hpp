// What the 1 kHz loop thread does to itself before its first cycle, and how it sleeps, so
// that under normal scheduling (SCHED_OTHER) on a busy machine its wake-ups are not delayed
// by page faults, by the kernel's timer slack or by the other threads of the process and of
// the machine. The console's loop (console_loop.cpp) and the bench's bare sleeper
// (tests/bench/haptic/bare_sleeper.cpp, the floor the bench compares the loop with) share it.
//   - timer slack 1 ns (prctl PR_SET_TIMERSLACK; SCHED_OTHER's default of 50 us would let
//     the kernel fire every wake-up up to that late);
//   - a nice value of its own (setpriority on the thread id);
//   - a scheduler slice request (sched_setattr, SCHED_OTHER with sched_runtime = slice_us;
//     Linux >= 6.12, EEVDF: a task with a shorter slice gets an earlier virtual deadline and
//     preempts a running task with a longer one when it wakes; the kernel clamps it to
//     [100 us, 100 ms]; older kernels ignore sched_runtime for SCHED_OTHER);
//   - SCHED_FIFO at rt_priority instead, when > 0 (then nice and slice do not apply);
//   - CPU placement: the loop thread alone on `cpu`, every other thread of the process (the
//     DDS threads, the main thread, the display and SDL threads, and what they start later)
//     on the other CPUs;
//   - mlockall(MCL_CURRENT | MCL_FUTURE | MCL_ONFAULT): no page of the process is paged out
//     or reclaimed once touched (ONFAULT: pages are locked as they are first used);
//   - the first kStackPrefaultBytes of its stack written once, so its stack never faults later.
// Each step may be denied (no CAP_SYS_NICE, RLIMIT_MEMLOCK, a CPU that is not there): the
// result says which, with the errno, for the caller to warn; the loop then runs on without it.
//
// Thread-safety: prepare_loop_thread() acts on the calling thread and on the whole process
// (mlockall, the other threads' CPUs); call it once, on the loop thread. LoopSleeper: one
// owner thread.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

#include "common/runtime/loop_timing.hpp"

namespace cohelm::haptic_console {

inline constexpr std::size_t kStackPrefaultBytes = 256 * 1024;
/// The loop thread's name (pthread_setname_np; /proc/PID/task/TID/comm).
inline constexpr const char* kLoopThreadName = "haptic-loop";

struct LoopThreadOptions {
  int nice{0};              ///< -20..19; 0: leave it
  bool lock_memory{false};  ///< mlockall as above
  int rt_priority{0};       ///< SCHED_FIFO priority 1..99; 0: normal scheduling
  int slice_us{0};          ///< SCHED_OTHER slice request, us; 0: the kernel's default
  int cpu{-1};              ///< the loop's CPU; -1: wherever the scheduler puts it
};

struct LoopThreadResult {
  int slack_errno{0};    ///< 0: timer slack 1 ns
  int nice_errno{0};     ///< 0: the nice value was set (or none was asked)
  int slice_errno{0};    ///< 0: the slice was requested (or none was asked)
  int rt_errno{0};       ///< 0: SCHED_FIFO set (or not asked)
  int cpu_errno{0};      ///< 0: placed (or not asked); EINVAL also for a CPU not allowed here
  int others_moved{0};   ///< other threads of the process moved off the loop's CPU
  int others_failed{0};  ///< ... that could not be moved (e.g. ended meanwhile)
  int mlock_errno{0};    ///< 0: memory locked (or not asked)
};

/// Prepares the calling thread as above.
LoopThreadResult prepare_loop_thread(const LoopThreadOptions& o);

/// The hybrid sleep (core/hybrid_sleep.hpp): clock_nanosleep(TIMER_ABSTIME) until spin_us
/// before the deadline, then spinning on CLOCK_MONOTONIC to it. spin_us 0: the plain
/// absolute sleep. Spinning costs about spin_us per period of one CPU; spin_share() is
/// what it cost.
class LoopSleeper {
 public:
  explicit LoopSleeper(int spin_us);
  /// Returns at or after deadline_ns (CLOCK_MONOTONIC); at once when that has passed.
  void sleep_until(std::int64_t deadline_ns);
  std::int64_t spin_ns() const { return spin_ns_; }
  std::uint64_t spun_ns() const { return spun_ns_; }  ///< total time spent spinning

 private:
  std::int64_t spin_ns_;
  std::uint64_t spun_ns_{0};
};

/// CPU time of the calling thread, ns (CLOCK_THREAD_CPUTIME_ID).
std::int64_t thread_cpu_ns();

/// "N cycles at P ms: period p50 .. p99 .. max .. min ..; wake-up lateness ...; work ...;
/// N overruns, N periods over 1.5x" (the bench's run.sh parses it).
std::string loop_summary_text(const runtime::LoopTiming::Summary& s);

/// What prepare_loop_thread() was denied, one clause each ("" when nothing was).
std::string loop_thread_denials(const LoopThreadOptions& o, const LoopThreadResult& r);

}  // namespace cohelm::haptic_console
