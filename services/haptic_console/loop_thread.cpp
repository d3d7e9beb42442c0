#include "services/haptic_console/loop_thread.hpp"

#include <dirent.h>
#include <pthread.h>
#include <sched.h>
#include <sys/mman.h>
#include <sys/prctl.h>
#include <sys/resource.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <fmt/format.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <ctime>

#include "services/haptic_console/core/hybrid_sleep.hpp"

namespace cohelm::haptic_console {
namespace {

// Touches kStackPrefaultBytes of stack below the caller's frame; noinline so that the array
// really lives on the stack below the caller and is not optimised away.
[[gnu::noinline]] void prefault_stack() {
  volatile unsigned char buf[kStackPrefaultBytes];
  for (std::size_t i = 0; i < sizeof buf; i += 4096) buf[i] = 0;
  buf[sizeof buf - 1] = 0;
}

// The kernel's struct sched_attr as first published (SCHED_ATTR_SIZE_VER0, 48 bytes); glibc
// 2.36 has no sched_setattr() and <linux/sched/types.h> clashes with <sched.h>.
struct SchedAttr {
  std::uint32_t size;
  std::uint32_t sched_policy;
  std::uint64_t sched_flags;
  std::int32_t sched_nice;
  std::uint32_t sched_priority;
  std::uint64_t sched_runtime;
  std::uint64_t sched_deadline;
  std::uint64_t sched_period;
};
static_assert(sizeof(SchedAttr) == 48);

pid_t gettid_() { return static_cast<pid_t>(syscall(SYS_gettid)); }

// Every other thread of the process to the CPUs of `allowed` without `cpu`.
void move_others_off(int cpu, LoopThreadResult& r) {
  cpu_set_t others;
  CPU_ZERO(&others);
  if (sched_getaffinity(0, sizeof others, &others) != 0) return;  // the process's CPUs (before pinning)
  CPU_CLR(static_cast<std::size_t>(cpu), &others);
  if (CPU_COUNT(&others) == 0) return;  // one CPU: nowhere to move them
  const pid_t self = gettid_();
  DIR* d = opendir("/proc/self/task");
  if (d == nullptr) return;
  while (const dirent* e = readdir(d)) {
    if (e->d_name[0] < '0' || e->d_name[0] > '9') continue;
    const auto tid = static_cast<pid_t>(std::strtol(e->d_name, nullptr, 10));
    if (tid == self) continue;
    if (sched_setaffinity(tid, sizeof others, &others) == 0) {
      ++r.others_moved;
    } else {
      ++r.others_failed;
    }
  }
  closedir(d);
}

}  // namespace

LoopThreadResult prepare_loop_thread(const LoopThreadOptions& o) {
  LoopThreadResult r;
  if (prctl(PR_SET_TIMERSLACK, 1UL, 0UL, 0UL, 0UL) != 0) r.slack_errno = errno;
  if (o.cpu >= 0) {
    cpu_set_t allowed;
    CPU_ZERO(&allowed);
    const auto cpu = static_cast<std::size_t>(o.cpu);
    if (sched_getaffinity(0, sizeof allowed, &allowed) != 0) {
      r.cpu_errno = errno;
    } else if (o.cpu >= CPU_SETSIZE || !CPU_ISSET(cpu, &allowed)) {
      r.cpu_errno = EINVAL;  // not a CPU this process may use: no placement at all
    } else {
      move_others_off(o.cpu, r);
      cpu_set_t mine;
      CPU_ZERO(&mine);
      CPU_SET(cpu, &mine);
      if (sched_setaffinity(0, sizeof mine, &mine) != 0) r.cpu_errno = errno;
    }
  }
  if (o.rt_priority > 0) {
    sched_param sp{};
    sp.sched_priority = o.rt_priority;
    r.rt_errno = pthread_setschedparam(pthread_self(), SCHED_FIFO, &sp);
  }
  if (o.rt_priority <= 0 || r.rt_errno != 0) {
    if (o.nice != 0) {
      // On Linux, PRIO_PROCESS with a thread id sets that thread's nice value only.
      if (setpriority(PRIO_PROCESS, static_cast<id_t>(gettid_()), o.nice) != 0) r.nice_errno = errno;
    }
    if (o.slice_us > 0) {
      SchedAttr a{};
      a.size = sizeof a;
      a.sched_policy = SCHED_OTHER;
      errno = 0;
      a.sched_nice = getpriority(PRIO_PROCESS, static_cast<id_t>(gettid_()));  // keep the nice value
      a.sched_runtime = static_cast<std::uint64_t>(o.slice_us) * 1000U;
      if (syscall(SYS_sched_setattr, 0, &a, 0U) != 0) r.slice_errno = errno;
    }
  }
  if (o.lock_memory) {
#ifdef MCL_ONFAULT
    if (mlockall(MCL_CURRENT | MCL_FUTURE | MCL_ONFAULT) != 0) r.mlock_errno = errno;
#else
    if (mlockall(MCL_CURRENT | MCL_FUTURE) != 0) r.mlock_errno = errno;
#endif
  }
  prefault_stack();
  return r;
}

LoopSleeper::LoopSleeper(int spin_us) : spin_ns_(static_cast<std::int64_t>(spin_us) * 1000) {
  if (spin_ns_ < 0) spin_ns_ = 0;
  if (spin_ns_ > kSpinMaxNs) spin_ns_ = kSpinMaxNs;
}

void LoopSleeper::sleep_until(std::int64_t deadline_ns) {
  const SleepPlan plan = plan_sleep(runtime::mono_ns(), deadline_ns, spin_ns_);
  if (plan.sleep) runtime::sleep_until_ns(plan.sleep_until_ns);
  if (spin_ns_ == 0) return;
  const std::int64_t start = runtime::mono_ns();
  std::int64_t now = start;
  while (spin_on(now, deadline_ns, start, spin_ns_)) {
#if defined(__x86_64__) || defined(__i386__)
    __builtin_ia32_pause();
#endif
    now = runtime::mono_ns();
  }
  spun_ns_ += static_cast<std::uint64_t>(now - start);
}

std::int64_t thread_cpu_ns() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1000000000LL + ts.tv_nsec;
}

std::string loop_summary_text(const runtime::LoopTiming::Summary& s) {
  return fmt::format(
      "{} cycles at {:.3f} ms: period p50 {:.4f} ms p99 {:.4f} ms max {:.4f} ms min {:.4f} ms; wake-up "
      "lateness p50 {:.4f} ms p99 {:.4f} ms max {:.4f} ms; work p50 {:.4f} ms p99 {:.4f} ms max {:.4f} ms; "
      "{} overruns, {} periods over 1.5x",
      s.cycles, s.nominal_ms, s.period_p50_ms, s.period_p99_ms, s.period_max_ms, s.period_min_ms,
      s.late_p50_ms, s.late_p99_ms, s.late_max_ms, s.work_p50_ms, s.work_p99_ms, s.work_max_ms, s.overruns,
      s.long_periods);
}

std::string loop_thread_denials(const LoopThreadOptions& o, const LoopThreadResult& r) {
  std::string out;
  auto add = [&](std::string_view what, int e) {
    if (e == 0) return;
    if (!out.empty()) out += "; ";
    out += fmt::format("{} denied ({})", what, std::strerror(e));
  };
  add("timer slack 1 ns", r.slack_errno);
  add(fmt::format("SCHED_FIFO priority {}", o.rt_priority), r.rt_errno);
  add(fmt::format("nice {}", o.nice), r.nice_errno);
  add(fmt::format("slice {} us", o.slice_us), r.slice_errno);
  add(fmt::format("CPU {}", o.cpu), r.cpu_errno);
  add("mlockall", r.mlock_errno);
  if (r.others_failed > 0) {
    if (!out.empty()) out += "; ";
    out += fmt::format("{} other threads not moved off CPU {}", r.others_failed, o.cpu);
  }
  return out;
}

}  // namespace cohelm::haptic_console
