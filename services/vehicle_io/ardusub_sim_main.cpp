// ardusub_sim: the ArduSub stand-in (core/ardusub_sim/stand_in.hpp) on UDP, so that
// `vehicle_io --backend mavlink` flies the simulator as it would fly a BlueROV2. Like
// BlueOS, it sends to the topside at --gcs HOST:PORT (udpout) from --port (0: any free
// port) and also answers whoever sends to it (a mavlink-router udpin endpoint).
// It needs no DDS: it is the vehicle. Stops on SIGINT / SIGTERM (exit 0); bad options
// exit 2.
//   ardusub_sim --gcs 127.0.0.1:14550 [--port 0] [--rate-hz 100] [--start-depth 0.8]
// With --scenario NAME it starts at the scenario's start pose and can also
//   --video-port P   stream its rendered camera as H.264 RTP to --video-host:P, as BlueOS does
//                    (ardusub_sim_video.hpp; --video-* options)
//   --bus            publish sim/truth and take trial/event resets on DDS (ardusub_sim_bus.hpp),
//                    the simulator's privileges a real vehicle lacks, for the demo
#include <arpa/inet.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <array>
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "common/dds/typed.hpp"
#include "common/scenario/scenario.hpp"
#include "services/vehicle_io/ardusub_sim_bus.hpp"
#include "services/vehicle_io/ardusub_sim_video.hpp"
#include "services/vehicle_io/core/ardusub_sim/stand_in.hpp"

namespace {

namespace mav = cohelm::vehicle_io::mavlink;
namespace as = cohelm::vehicle_io::ardusub_sim;

std::atomic<bool> g_stop{false};
void on_signal(int) { g_stop.store(true); }

double mono_s() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

void log(const std::string& msg) {
  std::printf("[ardusub_sim] %.3f %s\n", mono_s(), msg.c_str());
  std::fflush(stdout);
}

std::string addr_str(const sockaddr_in& a) {
  char b[INET_ADDRSTRLEN] = {};
  inet_ntop(AF_INET, &a.sin_addr, b, sizeof b);
  return std::string(b) + ":" + std::to_string(ntohs(a.sin_port));
}

struct Sink : mav::FrameSink {
  std::vector<mav::Frame> frames;
  std::uint64_t errors{0};
  void on_frame(const mav::Frame& f) override { frames.push_back(f); }
  void on_error(const mav::ParseFault&) override { ++errors; }
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app(
      "ardusub_sim: the simulator behind ArduSub's MAVLink (sysid 1), for vehicle_io --backend mavlink");
  std::string gcs = "127.0.0.1:14550";
  int port = 0;
  double rate_hz = 100.0;
  as::StandInParams p;
  app.add_option("--gcs", gcs, "topside address the vehicle sends to (BlueOS: 192.168.2.1:14550)");
  app.add_option("--port", port, "local UDP port (0: any free port)")->check(CLI::Range(0, 65535));
  app.add_option("--rate-hz", rate_hz, "simulation and telemetry loop, Hz")->check(CLI::Range(20.0, 1000.0));
  app.add_option("--start-depth", p.start_depth_m, "start depth, m")->check(CLI::Range(0.0, 10.0));
  app.add_option("--pilot-timeout", p.pilot_timeout_s, "FS_PILOT_TIMEOUT, s")->check(CLI::Range(0.1, 60.0));
  std::string scenario_name;
  cohelm::vehicle_io::StandInVideoParams vp;
  int video_port = 0;
  bool bus = false;
  std::optional<int> domain;
  app.add_option("--scenario", scenario_name,
                 "scenario (deploy/scenarios/<name>.yaml or a path): start pose, camera scene");
  app.add_option("--video-port", video_port, "stream the camera as H.264 RTP to this UDP port (0: no camera)")
      ->check(CLI::Range(0, 65535));
  app.add_option("--video-host", vp.host, "where the camera stream goes (BlueOS: the topside)");
  app.add_option("--video-width", vp.width_px, "camera width, px")->check(CLI::Range(16, 4096));
  app.add_option("--video-height", vp.height_px, "camera height, px")->check(CLI::Range(16, 4096));
  app.add_option("--video-hfov", vp.hfov_deg, "horizontal field of view, deg")
      ->check(CLI::Range(10.0, 170.0));
  app.add_option("--video-hz", vp.rate_hz, "frame rate, Hz")->check(CLI::Range(1.0, 60.0));
  app.add_option("--video-kbit", vp.bitrate_kbit_s, "H.264 bit rate, kbit/s")->check(CLI::Range(100, 50000));
  app.add_option("--video-keyframe-s", vp.keyframe_interval_s, "keyframe (and SPS/PPS) interval, s")
      ->check(CLI::Range(0.1, 30.0));
  app.add_flag("--bus", bus,
               "publish sim/truth and reset on trial/event TRIAL_START over DDS (needs --scenario)");
  app.add_option("--domain", domain, "DDS domain for --bus (default $COHELM_DOMAIN)");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? 0 : 2;
  }
  std::optional<cohelm::scenario::Scenario> sc;
  if (!scenario_name.empty()) {
    try {
      sc = cohelm::scenario::load_scenario(cohelm::scenario::find_scenario(scenario_name));
    } catch (const cohelm::scenario::ScenarioError& e) {
      std::fprintf(stderr, "ardusub_sim: --scenario: %s\n", e.what());
      return 2;
    }
    p.start = sc->vehicle_start;
  } else if (video_port != 0 || bus) {
    std::fprintf(stderr, "ardusub_sim: --video-port and --bus need --scenario\n");
    return 2;
  }
  sockaddr_in gcs_addr{};
  {
    const auto colon = gcs.rfind(':');
    gcs_addr.sin_family = AF_INET;
    int gport = colon == std::string::npos ? -1 : std::atoi(gcs.c_str() + colon + 1);
    if (colon == std::string::npos || gport < 1 || gport > 65535 ||
        inet_pton(AF_INET, gcs.substr(0, colon).c_str(), &gcs_addr.sin_addr) != 1) {
      std::fprintf(stderr, "ardusub_sim: --gcs %s: want IPv4:PORT\n", gcs.c_str());
      return 2;
    }
    gcs_addr.sin_port = htons(static_cast<std::uint16_t>(gport));
  }
  const int fd = ::socket(AF_INET, SOCK_DGRAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
  sockaddr_in local{};
  local.sin_family = AF_INET;
  local.sin_addr.s_addr = htonl(INADDR_ANY);
  local.sin_port = htons(static_cast<std::uint16_t>(port));
  if (fd < 0 || ::bind(fd, reinterpret_cast<sockaddr*>(&local), sizeof local) != 0) {
    std::fprintf(stderr, "ardusub_sim: cannot bind UDP port %d: %s\n", port, std::strerror(errno));
    return 2;
  }
  socklen_t ll = sizeof local;
  ::getsockname(fd, reinterpret_cast<sockaddr*>(&local), &ll);
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);

  as::StandIn vehicle(p);
  std::unique_ptr<cohelm::vehicle_io::StandInVideo> video;
  std::unique_ptr<cohelm::vehicle_io::StandInBus> sim_bus;
  try {
    if (video_port != 0) {
      vp.port = video_port;
      vp.mount_height_m = 0.1;
      video = std::make_unique<cohelm::vehicle_io::StandInVideo>(*sc, vp);
      video->update(vehicle.body().pose, vehicle.depth_m());
      log("camera: " + std::to_string(vp.width_px) + "x" + std::to_string(vp.height_px) + " at " +
          std::to_string(vp.rate_hz) + " Hz, H.264 RTP to " + vp.host + ":" + std::to_string(vp.port));
    }
    if (bus) sim_bus = std::make_unique<cohelm::vehicle_io::StandInBus>(domain, *sc);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "ardusub_sim: %s\n", e.what());
    return 2;
  }
  mav::Encoder enc({p.sysid, p.compid});
  mav::Parser parser;
  sockaddr_in last_sender{};
  bool have_sender = false;
  std::vector<as::StandInOut> out;
  const auto send_all = [&] {
    for (const auto& m : out) {
      std::array<std::uint8_t, mav::kMaxFrame> buf{};
      const std::size_t n = std::visit([&](const auto& msg) { return enc.encode(msg, buf); }, m);
      ::sendto(fd, buf.data(), n, 0, reinterpret_cast<const sockaddr*>(&gcs_addr), sizeof gcs_addr);
      if (have_sender && (last_sender.sin_port != gcs_addr.sin_port ||
                          last_sender.sin_addr.s_addr != gcs_addr.sin_addr.s_addr))
        ::sendto(fd, buf.data(), n, 0, reinterpret_cast<const sockaddr*>(&last_sender), sizeof last_sender);
      if (const auto* t = std::get_if<mav::Statustext>(&m)) log(std::string("STATUSTEXT ") + t->text.data());
    }
    out.clear();
  };
  log("ready: sysid 1 on " + addr_str(local) + ", sending to " + gcs);
  const double period = 1.0 / rate_hz;
  double next = mono_s();
  double last = next;
  bool was_armed = false;
  std::uint32_t was_mode = vehicle.mode();
  std::uint64_t parse_errors = 0;
  while (!g_stop.load()) {
    next += period;
    // Wait for datagrams until the next step (poll with a timeout, not a sleep).
    for (;;) {
      const double wait = next - mono_s();
      if (wait <= 0.0) break;
      pollfd pfd{fd, POLLIN, 0};
      if (::poll(&pfd, 1, static_cast<int>(wait * 1000.0) + 1) <= 0) break;
      std::array<std::uint8_t, 2048> buf{};
      sockaddr_in from{};
      socklen_t fl = sizeof from;
      const ssize_t n = ::recvfrom(fd, buf.data(), buf.size(), 0, reinterpret_cast<sockaddr*>(&from), &fl);
      if (n <= 0) continue;
      last_sender = from;
      have_sender = true;
      Sink sink;
      parser.feed(std::span<const std::uint8_t>(buf.data(), static_cast<std::size_t>(n)), sink);
      parser.end_of_datagram(sink);
      parse_errors += sink.errors;
      const double now = mono_s();
      for (const auto& f : sink.frames) vehicle.on_frame(f, now, out);
      send_all();
    }
    const double now = mono_s();
    if (now - next > 5 * period) next = now;  // stalled: do not try to catch up
    vehicle.step(std::min(now - last, 5 * period), now, out);
    last = now;
    send_all();
    if (sim_bus) {
      if (sim_bus->trial_started()) {
        vehicle.reset(p.start);
        sim_bus->reset();
        log("trial start: back at the scenario's start");
      }
      sim_bus->publish_truth(vehicle, cohelm::dds::now_ns());
    }
    if (video) video->update(vehicle.body().pose, vehicle.depth_m());
    if (vehicle.armed() != was_armed) {
      log(vehicle.armed() ? "armed" : "disarmed");
      was_armed = vehicle.armed();
    }
    if (vehicle.mode() != was_mode) {
      log("mode " + std::to_string(vehicle.mode()));
      was_mode = vehicle.mode();
    }
  }
  if (video) log("camera: " + std::to_string(video->frames()) + " frames streamed");
  video.reset();
  sim_bus.reset();
  log("stopping: MANUAL_CONTROL accepted " + std::to_string(vehicle.manual_accepted()) + ", dropped " +
      std::to_string(vehicle.manual_dropped()) + ", parse errors " + std::to_string(parse_errors) +
      ", pilot failsafes " + std::to_string(vehicle.pilot_failsafes()));
  ::close(fd);
  return 0;
}
