// vehicle_io --backend mavlink seen from the vehicle's side of the UDP link: a minimal
// vehicle (heartbeat 1 Hz, ATTITUDE 50 Hz, SCALED_PRESSURE2 25 Hz, every COMMAND_LONG
// acknowledged) plus a control/command writer at 50 Hz whose v_xi flips between +0.2 and
// -0.2 m/s every 0.5 s. Prints the MANUAL_CONTROL rate and period spread, and the latency
// from the first write of a new command value to the first MANUAL_CONTROL whose x has the
// new sign (DDS + the 100 Hz node step + the MANUAL_CONTROL slot + UDP).
//   bench_mavlink PORT SECONDS        (vehicle_io --backend mavlink must bind 127.0.0.1:PORT)
#include <arpa/inet.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include "common/dds/participant.hpp"
#include "common/dds/typed.hpp"
#include "services/vehicle_io/core/mavlink/codec.hpp"

using namespace cohelm;
namespace mav = vehicle_io::mavlink;
using Cmd = cohelm_control_VelocityCommand;

namespace {
double mono_s() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}
double quantile(std::vector<double> v, double q) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<std::size_t>(q * static_cast<double>(v.size())))];
}
struct Sink : mav::FrameSink {
  std::vector<mav::Frame> frames;
  void on_frame(const mav::Frame& f) override { frames.push_back(f); }
  void on_error(const mav::ParseFault&) override {}
};
}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: %s PORT SECONDS\n", argv[0]);
    return 2;
  }
  const int port = std::atoi(argv[1]);
  const double seconds = std::atof(argv[2]);
  const int fd = ::socket(AF_INET, SOCK_DGRAM | SOCK_NONBLOCK, 0);
  sockaddr_in to{};
  to.sin_family = AF_INET;
  to.sin_port = htons(static_cast<std::uint16_t>(port));
  inet_pton(AF_INET, "127.0.0.1", &to.sin_addr);
  mav::Encoder enc({1, 1});
  const auto send = [&](const auto& m) {
    std::array<std::uint8_t, mav::kMaxFrame> b{};
    const std::size_t n = enc.encode(m, b);
    ::sendto(fd, b.data(), n, 0, reinterpret_cast<const sockaddr*>(&to), sizeof to);
  };

  dds::Participant pp(dds::resolve_domain(std::nullopt));
  dds::QosConfig q;
  dds::Writer<Cmd> w(pp, "control/command", dds::Profile::Command, q);

  bool armed = false;
  std::uint32_t mode = 19;
  mav::Parser parser;
  std::vector<double> mc_t;
  std::vector<double> latency;
  double value = 0.2;
  double changed_at = -1.0;  // first write of the current value; < 0: its MANUAL_CONTROL was seen
  const double t0 = mono_s();
  double next_hb = t0, next_att = t0, next_pr = t0, next_cmd = t0, next_flip = t0 + 3.0;
  bool measuring = false;
  double measure_from = t0 + 3.0;
  while (mono_s() - t0 < seconds + 3.0) {
    const double now = mono_s();
    if (now >= next_hb) {
      mav::Heartbeat hb;
      hb.type = mav::kMavTypeSubmarine;
      hb.autopilot = mav::kMavAutopilotArdupilotmega;
      hb.custom_mode = mode;
      hb.base_mode = static_cast<std::uint8_t>(1 | (armed ? 128 : 0));
      send(hb);
      next_hb += 1.0;
    }
    if (now >= next_att) {
      send(mav::Attitude{});
      next_att += 0.02;
    }
    if (now >= next_pr) {
      mav::ScaledPressure2 p;
      p.press_abs = 1021.0f;
      send(p);
      next_pr += 0.04;
    }
    if (now >= next_flip) {
      value = -value;
      changed_at = -2.0;  // set at the first write below
      next_flip += 0.5;
      measuring = now >= measure_from;
    }
    if (now >= next_cmd) {
      Cmd c{};
      c.stamp_ns = dds::now_ns();
      c.v_xi_m_s = value;
      c.depth_m = -1.0;
      w.write(c);
      if (changed_at == -2.0) changed_at = mono_s();
      next_cmd += 0.02;
    }
    pollfd pfd{fd, POLLIN, 0};
    ::poll(&pfd, 1, 1);
    std::array<std::uint8_t, 2048> buf{};
    ssize_t n;
    while ((n = ::recv(fd, buf.data(), buf.size(), 0)) > 0) {
      const double t = mono_s();
      Sink sink;
      parser.feed(std::span<const std::uint8_t>(buf.data(), static_cast<std::size_t>(n)), sink);
      parser.end_of_datagram(sink);
      for (const auto& f : sink.frames) {
        if (f.msgid == mav::ManualControl::kId) {
          const auto m = f.as<mav::ManualControl>();
          if (t >= measure_from && t - t0 < seconds + 3.0) mc_t.push_back(t);
          if (changed_at > 0.0 && m.x != 0 && (m.x > 0) == (value > 0)) {
            if (measuring) latency.push_back(t - changed_at);
            changed_at = -1.0;
          }
        } else if (f.msgid == mav::CommandLong::kId) {
          const auto c = f.as<mav::CommandLong>();
          if (c.command == mav::kCmdComponentArmDisarm) armed = c.param[0] > 0.5f;
          if (c.command == mav::kCmdDoSetMode) mode = static_cast<std::uint32_t>(c.param[1]);
          mav::CommandAck a;
          a.command = c.command;
          send(a);
        }
      }
    }
  }
  std::vector<double> periods;
  for (std::size_t i = 1; i < mc_t.size(); ++i) periods.push_back((mc_t[i] - mc_t[i - 1]) * 1e3);
  double mean = 0, sd = 0;
  for (double p : periods) mean += p / static_cast<double>(periods.size());
  for (double p : periods) sd += (p - mean) * (p - mean) / static_cast<double>(periods.size());
  sd = std::sqrt(sd);
  const double span = mc_t.size() > 1 ? mc_t.back() - mc_t.front() : 0.0;
  std::printf(
      "MANUAL_CONTROL: %zu in %.1f s = %.2f Hz; period mean %.2f ms, sd %.2f ms, p1 %.2f, p50 %.2f, p99 "
      "%.2f, max %.2f ms\n",
      mc_t.size(), span, span > 0 ? static_cast<double>(mc_t.size() - 1) / span : 0.0, mean, sd,
      quantile(periods, 0.01), quantile(periods, 0.5), quantile(periods, 0.99), quantile(periods, 1.0));
  std::vector<double> ms;
  for (double l : latency) ms.push_back(l * 1e3);
  std::printf(
      "command -> MANUAL_CONTROL: %zu changes; latency p50 %.1f ms, p90 %.1f ms, max %.1f ms, min %.1f ms\n",
      ms.size(), quantile(ms, 0.5), quantile(ms, 0.9), quantile(ms, 1.0), quantile(ms, 0.0));
  ::close(fd);
  return mc_t.size() > 10 && !ms.empty() ? 0 : 1;
}
