// What the 1 kHz loop thread does to itself before its first cycle, so that under normal
// scheduling (SCHED_OTHER) on a busy machine its wake-ups are not delayed by page faults or by
// the other threads of the process and of the machine:
//   - a nice value of its own (setpriority on the thread id): CFS then gives the woken loop the
//     CPU before the display's drawing, DDS's threads and other processes' builds;
//   - mlockall(MCL_CURRENT | MCL_FUTURE | MCL_ONFAULT): no page of the process is paged out
//     or reclaimed once touched (ONFAULT: pages are locked as they are first used, so the
//     process's large libraries are not all read in and pinned at once);
//   - the first kStackPrefaultBytes of its stack written once, so its stack never faults later.
// Each step may be denied (no CAP_SYS_NICE, RLIMIT_MEMLOCK): the result says which, with
// the errno, for the node to warn; the loop then runs on without it.
//
// Thread-safety: prepare_loop_thread() acts on the calling thread (nice) and on the whole
// process (mlockall); call it once, on the loop thread.
#pragma once

#include <cstddef>

namespace cohelm::haptic_console {

inline constexpr std::size_t kStackPrefaultBytes = 256 * 1024;

struct LoopThreadResult {
  int nice_errno{0};   ///< 0: the nice value was set (or none was asked)
  int mlock_errno{0};  ///< 0: memory locked (or not asked)
  bool nice_asked{false};
  bool mlock_asked{false};
};

/// nice: the loop thread's nice value, -20..19 (0: leave it); lock_memory: mlockall as above.
LoopThreadResult prepare_loop_thread(int nice, bool lock_memory);

}  // namespace cohelm::haptic_console
