#include "services/haptic_console/loop_thread.hpp"

#include <sys/mman.h>
#include <sys/resource.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace cohelm::haptic_console {
namespace {

// Touches kStackPrefaultBytes of stack below the caller's frame; noinline so that the array
// really lives on the stack below the caller and is not optimised away.
[[gnu::noinline]] void prefault_stack() {
  volatile unsigned char buf[kStackPrefaultBytes];
  for (std::size_t i = 0; i < sizeof buf; i += 4096) buf[i] = 0;
  buf[sizeof buf - 1] = 0;
}

}  // namespace

LoopThreadResult prepare_loop_thread(int nice, bool lock_memory) {
  LoopThreadResult r;
  if (nice != 0) {
    r.nice_asked = true;
    // On Linux, PRIO_PROCESS with a thread id sets that thread's nice value only.
    const auto tid = static_cast<id_t>(syscall(SYS_gettid));
    if (setpriority(PRIO_PROCESS, tid, nice) != 0) r.nice_errno = errno;
  }
  if (lock_memory) {
    r.mlock_asked = true;
#ifdef MCL_ONFAULT
    if (mlockall(MCL_CURRENT | MCL_FUTURE | MCL_ONFAULT) != 0) r.mlock_errno = errno;
#else
    if (mlockall(MCL_CURRENT | MCL_FUTURE) != 0) r.mlock_errno = errno;
#endif
  }
  prefault_stack();
  return r;
}

}  // namespace cohelm::haptic_console
