// The floor of the haptic bench (run.sh): a thread that does nothing but sleep to absolute
// 1 kHz deadlines, prepared and sleeping exactly as haptic_console's loop thread does
// (loop_thread.hpp: timer slack, nice, slice, CPU, mlockall, the hybrid sleep; the same
// runtime::DeadlineLoop and LoopTiming), with no DDS, no device and no work. Run beside the
// console under the same load it shows what this machine's scheduler and timers allow at
// all: the console's loop can be no better.
//   bare_sleeper [seconds=S] [rate_hz=R] [nice=N] [lock_memory=true|false] [rt_priority=P]
//                [slice_us=U] [cpu=C] [spin_us=U]        (the console's loop.* keys) [relative=true]
// Prints one line, "bare sleeper statistics: <as the console's loop statistics>; thread CPU
// x % of one CPU", and exits 0; 2 on a bad argument.
#include <pthread.h>

#include <atomic>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <string>
#include <thread>

#include "common/runtime/loop_timing.hpp"
#include "services/haptic_console/loop_thread.hpp"

namespace hc = cohelm::haptic_console;
namespace rt = cohelm::runtime;

namespace {

bool parse_int(const char* s, long lo, long hi, long& out) {
  char* end = nullptr;
  errno = 0;
  const long v = std::strtol(s, &end, 10);
  if (errno != 0 || end == s || *end != '\0' || v < lo || v > hi) return false;
  out = v;
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  long seconds = 10, rate = 1000, nice = 0, lock = 0, rt_prio = 0, slice = 0, cpu = -1, spin = 0,
       relative = 0;
  struct Opt {
    const char* name;
    long* v;
    long lo, hi;
  };
  // The console's loop.* keys and ranges (haptic_console_config.cpp), so run.sh hands both
  // the same set-up; lock_memory takes true / false. relative=true (the floor's only key of
  // its own): sleep with a relative clock_nanosleep of deadline - now instead, for comparison.
  const Opt opts[] = {
      {"seconds", &seconds, 1, 3600}, {"rate_hz", &rate, 100, 4000},    {"nice", &nice, -20, 19},
      {"lock_memory", &lock, 0, 1},   {"rt_priority", &rt_prio, 0, 99}, {"slice_us", &slice, 0, 100000},
      {"cpu", &cpu, -1, 1023},        {"spin_us", &spin, 0, 500},       {"relative", &relative, 0, 1}};
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    const auto eq = arg.find('=');
    const Opt* o = nullptr;
    for (const Opt& c : opts)
      if (eq != std::string::npos && arg.compare(0, eq, c.name) == 0 && std::strlen(c.name) == eq) o = &c;
    std::string val = eq == std::string::npos ? std::string() : arg.substr(eq + 1);
    if (val == "true") val = "1";
    if (val == "false") val = "0";
    if (o == nullptr || !parse_int(val.c_str(), o->lo, o->hi, *o->v)) {
      std::fprintf(stderr, "bare_sleeper: bad argument '%s' (KEY=VALUE, a key as loop.KEY, in range)\n",
                   argv[i]);
      return 2;
    }
  }
  hc::LoopThreadOptions lo;
  lo.nice = static_cast<int>(nice);
  lo.lock_memory = lock != 0;
  lo.rt_priority = static_cast<int>(rt_prio);
  lo.slice_us = static_cast<int>(slice);
  lo.cpu = static_cast<int>(cpu);

  rt::LoopTiming timing(1.0 / static_cast<double>(rate));
  std::string denied;
  double cpu_share = 0.0, spin_share = 0.0;
  std::thread th([&] {
    pthread_setname_np(pthread_self(), "bare-sleeper");
    denied = hc::loop_thread_denials(lo, hc::prepare_loop_thread(lo));
    hc::LoopSleeper sleeper(static_cast<int>(spin));
    rt::DeadlineLoop clock(static_cast<double>(rate), &timing);
    const std::int64_t end = rt::mono_ns() + seconds * 1'000'000'000LL;
    const std::int64_t cpu0 = hc::thread_cpu_ns();
    const std::int64_t t0 = rt::mono_ns();
    while (rt::mono_ns() < end) {
      if (relative != 0) {
        const std::int64_t left = clock.next_deadline_ns() - rt::mono_ns();
        if (left > 0) {
          const timespec ts{static_cast<time_t>(left / 1'000'000'000),
                            static_cast<long>(left % 1'000'000'000)};
          clock_nanosleep(CLOCK_MONOTONIC, 0, &ts, nullptr);
        }
      } else {
        sleeper.sleep_until(clock.next_deadline_ns());
      }
      clock.wait();
      clock.done();
    }
    const auto wall = static_cast<double>(rt::mono_ns() - t0);
    cpu_share = static_cast<double>(hc::thread_cpu_ns() - cpu0) / wall;
    spin_share = static_cast<double>(sleeper.spun_ns()) / wall;
  });
  th.join();
  std::printf("bare sleeper statistics: %s; thread CPU %.1f %% of one CPU (spinning %.1f %%)%s%s\n",
              hc::loop_summary_text(timing.summary()).c_str(), 100.0 * cpu_share, 100.0 * spin_share,
              denied.empty() ? "" : "; ", denied.c_str());
  return 0;
}
