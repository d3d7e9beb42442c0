// The 1 kHz loop thread's set-up (loop_thread.hpp) in the real haptic_console process, read
// back from the kernel (/proc/PID/task/TID): its CPU alone, the other threads off it, its
// nice value and scheduler slice, the hybrid sleep's spinning in the shutdown summary; a
// CPU that is not there is a warning, not a failure; an out-of-range key is refused; the
// display thread's display.nice (under Xvfb). And the
// bench's floor, bare_sleeper: it runs the same set-up and prints its statistics line.
#include <gtest/gtest.h>
#include <sched.h>

#include <dirent.h>
#include <csignal>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>

#include "tests/integration/haptic_console/console_bus.hpp"
#include "tests/integration/haptic_console/xvfb.hpp"

using namespace cohelm;
using namespace cohelm::testing;

namespace {

std::string slurp(const std::string& path) {
  std::ifstream f(path);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

// "0-3,5" -> {0, 1, 2, 3, 5}
std::set<int> cpu_list(const std::string& text) {
  std::set<int> out;
  std::stringstream ss(text);
  std::string part;
  while (std::getline(ss, part, ',')) {
    const auto dash = part.find('-');
    const int lo = std::stoi(part.substr(0, dash));
    const int hi = dash == std::string::npos ? lo : std::stoi(part.substr(dash + 1));
    for (int c = lo; c <= hi; ++c) out.insert(c);
  }
  return out;
}

struct ThreadInfo {
  std::string comm;
  std::set<int> cpus;
  long slice_ns{-1};
  int prio{-1};
};

std::vector<ThreadInfo> threads_of(pid_t pid) {
  std::vector<ThreadInfo> out;
  const std::string dir = "/proc/" + std::to_string(pid) + "/task";
  DIR* d = opendir(dir.c_str());
  if (d == nullptr) return out;
  while (const dirent* e = readdir(d)) {
    if (e->d_name[0] < '0' || e->d_name[0] > '9') continue;
    const std::string t = dir + "/" + e->d_name;
    ThreadInfo ti;
    ti.comm = slurp(t + "/comm");
    if (!ti.comm.empty() && ti.comm.back() == '\n') ti.comm.pop_back();
    std::smatch m;
    const std::string status = slurp(t + "/status");
    if (std::regex_search(status, m, std::regex(R"(Cpus_allowed_list:\s*([0-9,\-]+))")))
      ti.cpus = cpu_list(m[1]);
    const std::string sched = slurp(t + "/sched");
    if (std::regex_search(sched, m, std::regex(R"(se\.slice\s*:\s*([0-9]+))"))) ti.slice_ns = std::stol(m[1]);
    if (std::regex_search(sched, m, std::regex(R"(\nprio\s*:\s*([0-9]+))"))) ti.prio = std::stoi(m[1]);
    out.push_back(ti);
  }
  closedir(d);
  return out;
}

int usable_cpus() {
  cpu_set_t s;
  CPU_ZERO(&s);
  return sched_getaffinity(0, sizeof s, &s) == 0 ? CPU_COUNT(&s) : 0;
}

// The operator/input rate over `window_s` once the first sample came, Hz.
double input_rate(ConsoleBus& bus, double window_s) {
  if (!bus.wait_input([](const InputMsg&) { return true; }, 10.0)) return 0.0;
  const double t0 = now_s();
  std::this_thread::sleep_for(std::chrono::duration<double>(window_s));
  return static_cast<double>(bus.inputs_since(t0).size()) / (now_s() - t0);
}

}  // namespace

TEST(HapticLoopThread, RunsAloneOnItsCpuWithItsNiceAndSliceAndSpins) {
  ASSERT_GE(usable_cpus(), 2) << "the placement needs two CPUs (this project's machines have 2)";
  auto console =
      start_console({"--hand", "none", "--set", "loop.rt_priority=0", "--set", "loop.nice=-10", "--set",
                     "loop.slice_us=200", "--set", "loop.cpu=1", "--set", "loop.spin_us=100"});
  ASSERT_TRUE(console);
  ASSERT_TRUE(
      console->wait_for(R"(haptic loop thread: nice -10, slice 200 us, CPU 1 \([0-9]+ other threads moved )"
                        R"(off it\), spin 100 us, memory locked)",
                        std::chrono::seconds(5)))
      << console->output();
  EXPECT_EQ(console->count("denied"), 0) << "root may do all of it";
  dds::Participant pp(dds::resolve_domain(std::nullopt));
  ConsoleBus bus(pp);
  const double rate = input_rate(bus, 2.0);
  // 100 Hz; the bounds leave room for a loaded CI machine (ctest -j2): the point is that
  // the placed loop still publishes, not its exact rate.
  EXPECT_GT(rate, 60.0) << "operator/input at 100 Hz";
  EXPECT_LT(rate, 140.0);

  const std::vector<ThreadInfo> ts = threads_of(console->pid());
  int loops = 0;
  for (const ThreadInfo& t : ts) {
    if (t.comm == "haptic-loop") {
      ++loops;
      EXPECT_EQ(t.cpus, std::set<int>{1}) << "the loop on CPU 1 only";
      EXPECT_EQ(t.slice_ns, 200000) << "the slice asked for";
      EXPECT_EQ(t.prio, 110) << "nice -10";
    } else {
      EXPECT_EQ(t.cpus.count(1), 0U) << "thread '" << t.comm << "' must stay off the loop's CPU";
      EXPECT_FALSE(t.cpus.empty()) << t.comm;
    }
  }
  EXPECT_EQ(loops, 1) << ts.size() << " threads";
  EXPECT_GE(ts.size(), 3U) << "the DDS threads, main and the loop";

  console->signal(SIGINT);
  ASSERT_EQ(console->wait_exit(std::chrono::seconds(10)), 0) << console->output();
  std::smatch m;
  const std::string out = console->output();
  ASSERT_TRUE(std::regex_search(
      out, m, std::regex(R"(haptic loop thread CPU ([0-9.]+) % of one CPU \(spinning ([0-9.]+) %\))")))
      << out;
  // 100 us of every 1 ms period spun: about 10 % (less when a wake-up came late, as on a
  // loaded machine; the bound above leaves room for the accounting's rounding).
  EXPECT_GT(std::stod(m[2]), 0.2);
  EXPECT_LT(std::stod(m[2]), 15.0);
  EXPECT_GE(std::stod(m[1]), std::stod(m[2]));
}

TEST(HapticLoopThread, ACpuThatIsNotThereIsAWarningAndTheLoopRunsAnyway) {
  auto console = start_console({"--hand", "none", "--set", "loop.rt_priority=0", "--set", "loop.cpu=1023"});
  ASSERT_TRUE(console);
  ASSERT_TRUE(console->wait_for(R"(haptic loop thread: CPU 1023 denied \(Invalid argument\))",
                                std::chrono::seconds(5)))
      << console->output();
  EXPECT_TRUE(console->wait_for(R"(haptic loop thread: nice -10, slice 100 us, CPU any, spin 0 us)",
                                std::chrono::seconds(5)));
  dds::Participant pp(dds::resolve_domain(std::nullopt));
  ConsoleBus bus(pp);
  EXPECT_GT(input_rate(bus, 1.0), 80.0) << "the loop runs without the placement";
  for (const ThreadInfo& t : threads_of(console->pid())) {
    EXPECT_EQ(static_cast<int>(t.cpus.size()), usable_cpus()) << "nothing moved: '" << t.comm << "'";
  }
  console->signal(SIGINT);
  EXPECT_EQ(console->wait_exit(std::chrono::seconds(10)), 0) << console->output();
}

TEST(HapticLoopThread, AnOutOfRangeSpinIsRefusedNamingTheKey) {
  Process p("haptic_console", {bin("haptic_console"), "--hand", "none", "--set", "loop.spin_us=501"});
  const std::optional<int> rc = p.wait_exit(std::chrono::seconds(15));
  ASSERT_TRUE(rc);
  EXPECT_NE(*rc, 0);
  EXPECT_NE(p.output().find("loop.spin_us"), std::string::npos) << p.output();
}

TEST(HapticLoopThread, TheBenchsFloorRunsTheSameSetUpAndPrintsItsStatistics) {
  Process p("bare_sleeper",
            {bin("bare_sleeper"), "seconds=2", "nice=-10", "lock_memory=true", "slice_us=100", "spin_us=50"});
  ASSERT_EQ(p.wait_exit(std::chrono::seconds(20)), 0) << p.output();
  std::smatch m;
  const std::string out = p.output();
  ASSERT_TRUE(std::regex_search(
      out, m,
      std::regex(
          R"(bare sleeper statistics: ([0-9]+) cycles at 1\.000 ms: period p50 ([0-9.]+) ms p99 [0-9.]+ ms max )"
          R"([0-9.]+ ms.*spinning ([0-9.]+) %)")))
      << out;
  // 2 s at 1 kHz: 2000 cycles less the ones a loaded machine's stalls swallow (re-phased).
  EXPECT_GT(std::stoi(m[1]), 1000);
  EXPECT_LE(std::stoi(m[1]), 2001);
  EXPECT_NEAR(std::stod(m[2]), 1.0, 0.05) << "median period 1 ms";
  EXPECT_GT(std::stod(m[3]), 0.5) << "it spun";
  EXPECT_EQ(out.find("denied"), std::string::npos) << out;
  Process bad("bare_sleeper", {bin("bare_sleeper"), "spin_us=900"});
  EXPECT_EQ(bad.wait_exit(std::chrono::seconds(10)), 2);
  EXPECT_NE(bad.output().find("spin_us=900"), std::string::npos) << bad.output();
}

TEST(HapticLoopThread, TheDisplayThreadRunsAtItsNiceAndTheLoopAtItsOwn) {
  Xvfb x;
  ASSERT_TRUE(x.proc) << "could not start Xvfb";
  auto console = start_console({"--hand", "none", "--display", "--set", "display.rate_hz=15", "--set",
                                "display.nice=7", "--set", "loop.rt_priority=0", "--set", "loop.nice=-10"},
                               {"DISPLAY=" + x.display});
  ASSERT_TRUE(console);
  ASSERT_TRUE(console->wait_for("display window", std::chrono::seconds(10))) << console->output();
  // prio = 120 + nice: the display thread (and OpenCV's threads it started) 127, the loop 110,
  // the rest (main, DDS) 120.
  int at7 = 0, loops = 0;
  for (int i = 0; i < 50 && at7 == 0; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    at7 = loops = 0;
    for (const ThreadInfo& t : threads_of(console->pid())) {
      if (t.prio == 127) ++at7;
      if (t.comm == "haptic-loop") {
        ++loops;
        EXPECT_EQ(t.prio, 110);
      }
    }
  }
  EXPECT_GE(at7, 1) << "the display thread at nice 7";
  EXPECT_EQ(loops, 1);
  console->signal(SIGINT);
  EXPECT_EQ(console->wait_exit(std::chrono::seconds(10)), 0) << console->output();
}
