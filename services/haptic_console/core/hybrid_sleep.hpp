// The deadline arithmetic of the 1 kHz loop's hybrid sleep (loop_thread.hpp's LoopSleeper
// does the sleeping): sleep until `spin_ns` before the deadline, then spin on the clock to
// the deadline. The kernel's wake-up is late by tens of microseconds even when nothing else
// runs (timer expiry, the vCPU's wake-up, the scheduler); a thread that is already running
// when the deadline comes is not. The spin is bounded: it never starts before
// deadline - spin_ns and never lasts longer than spin_ns, whatever the clock does; a wake-up
// that is already at or past the deadline does not spin at all. spin_ns 0: a plain sleep.
// Pure: times in ns of one clock, as arguments; no clock, no allocation.
#pragma once

#include <cstdint>

namespace cohelm::haptic_console {

/// Longest spin a loop may ask for, ns (a fifth of a 1 kHz period; loop.spin_us's range).
inline constexpr std::int64_t kSpinMaxNs = 500'000;

struct SleepPlan {
  std::int64_t sleep_until_ns{0};  ///< sleep (absolute) until this, then spin
  bool sleep{false};               ///< false: already within the spin window (or late): no sleep
};

/// Where to sleep to for `deadline_ns` seen at `now_ns` with a spin of `spin_ns`
/// (clamped to [0, kSpinMaxNs]).
inline SleepPlan plan_sleep(std::int64_t now_ns, std::int64_t deadline_ns, std::int64_t spin_ns) {
  if (spin_ns < 0) spin_ns = 0;
  if (spin_ns > kSpinMaxNs) spin_ns = kSpinMaxNs;
  const std::int64_t until = deadline_ns - spin_ns;
  return {until, until > now_ns};
}

/// Whether a spin that started at `spin_start_ns` goes on at `now_ns`: before the deadline
/// and for at most spin_ns (clamped as above) since it started.
inline bool spin_on(std::int64_t now_ns, std::int64_t deadline_ns, std::int64_t spin_start_ns,
                    std::int64_t spin_ns) {
  if (spin_ns < 0) spin_ns = 0;
  if (spin_ns > kSpinMaxNs) spin_ns = kSpinMaxNs;
  return now_ns < deadline_ns && now_ns - spin_start_ns < spin_ns;
}

}  // namespace cohelm::haptic_console
