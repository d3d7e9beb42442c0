// Round-trip latency of a VelocityCommand through common/dds between two processes.
//   bench_dds_roundtrip pong            echoes bench/ping -> bench/pong until killed
//   bench_dds_roundtrip ping [N]        N round trips (default 10000), prints median and p99
// Both sides wait on a waitset (like `ddsperf ... waitset`), with the command profile.
#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <thread>
#include <vector>

#include "common/dds/participant.hpp"
#include "common/dds/typed.hpp"

using namespace cohelm;
using Cmd = cohelm_control_VelocityCommand;

namespace {
volatile std::sig_atomic_t g_stop = 0;
void on_signal(int) { g_stop = 1; }
}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s ping [N] | pong\n", argv[0]);
    return 2;
  }
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  const std::string mode = argv[1];
  // Secured when $COHELM_SECURITY_DIR is set (tests/bench/security), as role cohelm-topic.
  dds::Participant pp(dds::resolve_domain(std::nullopt), dds::resolve_security(std::nullopt, "cohelm-topic"));
  dds::QosConfig q;
  q.command_deadline_s = 0;  // no deadline: the benchmark measures the data path only
  q.command_lease_s = 0;
  const bool is_ping = mode == "ping";
  const char* prof_env = std::getenv("BENCH_PROFILE");
  const dds::Profile prof =
      prof_env != nullptr && std::string(prof_env) == "sensor" ? dds::Profile::Sensor : dds::Profile::Command;
  dds::Writer<Cmd> w(pp, is_ping ? "bench/ping" : "bench/pong", prof, q);
  dds::Reader<Cmd> r(pp, is_ping ? "bench/pong" : "bench/ping", prof, q);
  dds::Owned<Cmd> in;
  if (!is_ping) {
    while (!g_stop) {
      if (!r.wait(std::chrono::milliseconds(200))) continue;
      while (r.take_latest(in)) w.write(in.get());
    }
    return 0;
  }
  const int n = argc > 2 ? std::atoi(argv[2]) : 10000;
  // Wait for the pong side.
  for (int i = 0; i < 1000 && (w.matched() == 0 || r.poll_events().matched_current == 0); ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  Cmd c{};
  c.v_xi_m_s = 0.2;
  std::vector<double> rtt_us;
  rtt_us.reserve(static_cast<std::size_t>(n));
  const int warmup = 500;
  int lost = 0;
  for (int i = 0; i < n + warmup && !g_stop; ++i) {
    c.seq = static_cast<uint32_t>(i);
    const auto t0 = std::chrono::steady_clock::now();
    w.write(c);
    bool back = false;
    while (!back && r.wait(std::chrono::milliseconds(500))) {
      while (r.take_latest(in)) back = back || in->seq == c.seq;
    }
    const auto t1 = std::chrono::steady_clock::now();
    if (!back) {
      ++lost;
      continue;
    }
    if (i >= warmup) rtt_us.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count());
  }
  if (rtt_us.empty()) {
    std::fprintf(stderr, "no round trips completed\n");
    return 1;
  }
  std::sort(rtt_us.begin(), rtt_us.end());
  const double med = rtt_us[rtt_us.size() / 2];
  const double p99 = rtt_us[std::min(rtt_us.size() - 1, rtt_us.size() * 99 / 100)];
  std::printf("cohelm_dds roundtrip: n %zu  median %.1f us  p99 %.1f us  max %.1f us  lost %d\n",
              rtt_us.size(), med, p99, rtt_us.back(), lost);
  return 0;
}
