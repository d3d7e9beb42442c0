// Camera stream cost: CameraImage samples of a given payload size on camera/image (sensor
// profile, as vehicle_io publishes them) between two processes, plain or secured (the
// roles vehicle_io and vision of $COHELM_SECURITY_DIR).
//   bench_security_stream sub SECONDS            counts frames for SECONDS after the first
//   bench_security_stream pub BYTES HZ SECONDS   publishes at HZ (0: as fast as it can)
// Each prints one line: frames, frames/s, MB/s, latency (sub), CPU seconds of the process.
#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <thread>
#include <vector>

#include "common/dds/participant.hpp"
#include "common/dds/topics.hpp"
#include "common/dds/typed.hpp"

using namespace cohelm;
using Image = cohelm_camera_CameraImage;
using Clock = std::chrono::steady_clock;

namespace {

double cpu_s() {
  rusage ru{};
  getrusage(RUSAGE_SELF, &ru);
  return static_cast<double>(ru.ru_utime.tv_sec + ru.ru_stime.tv_sec) +
         1e-6 * static_cast<double>(ru.ru_utime.tv_usec + ru.ru_stime.tv_usec);
}

int sub(dds::Participant& pp, double seconds) {
  dds::Reader<Image> r(pp, std::string(dds::topics::kCameraImage), dds::Profile::Sensor, dds::QosConfig{},
                       true, 1);
  // Wait for the first frame (up to 30 s), then count for `seconds`.
  const auto give_up = Clock::now() + std::chrono::seconds(30);
  uint64_t frames = 0, bytes = 0;
  std::vector<double> lat_ms;
  Clock::time_point t0{};
  double cpu0 = 0.0;
  bool started = false;
  while (true) {
    const auto now = Clock::now();
    if (!started && now > give_up) break;
    if (started && std::chrono::duration<double>(now - t0).count() >= seconds) break;
    if (!r.wait(std::chrono::milliseconds(100))) continue;
    r.take_each([&](const Image& im, const dds_sample_info_t&) {
      if (!started) {
        started = true;
        t0 = Clock::now();
        cpu0 = cpu_s();
        return;
      }
      ++frames;
      bytes += im.data._length;
      lat_ms.push_back(static_cast<double>(dds::now_ns() - im.stamp_ns) * 1e-6);
    });
  }
  if (frames == 0) {
    std::printf("sub: no frames\n");
    return 1;
  }
  const double dt = std::chrono::duration<double>(Clock::now() - t0).count();
  std::sort(lat_ms.begin(), lat_ms.end());
  std::printf(
      "sub: frames %llu  %.1f frames/s  %.1f MB/s  latency median %.2f ms p99 %.2f ms  cpu %.2f s (%.0f "
      "%%)\n",
      static_cast<unsigned long long>(frames), static_cast<double>(frames) / dt,
      static_cast<double>(bytes) / dt / 1e6, lat_ms[lat_ms.size() / 2], lat_ms[lat_ms.size() * 99 / 100],
      cpu_s() - cpu0, 100.0 * (cpu_s() - cpu0) / dt);
  return 0;
}

volatile std::sig_atomic_t g_stop = 0;
void on_signal(int) { g_stop = 1; }

int pub(dds::Participant& pp, std::size_t size, double hz, double seconds) {
  dds::Writer<Image> w(pp, std::string(dds::topics::kCameraImage), dds::Profile::Sensor, dds::QosConfig{});
  std::vector<uint8_t> data(size);
  for (std::size_t i = 0; i < size; ++i) data[i] = static_cast<uint8_t>((i * 2654435761u) >> 13);
  Image im{};
  im.width = 640;
  im.height = 480;
  im.data._buffer = data.data();
  im.data._length = im.data._maximum = static_cast<uint32_t>(size);
  for (int i = 0; i < 3000 && w.matched() == 0; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  std::this_thread::sleep_for(std::chrono::milliseconds(500));  // the reader's side of discovery
  const auto t0 = Clock::now();
  const double cpu0 = cpu_s();
  uint64_t sent = 0;
  auto next = t0;
  while (!g_stop && std::chrono::duration<double>(Clock::now() - t0).count() < seconds) {
    im.stamp_ns = dds::now_ns();
    im.seq = static_cast<uint32_t>(sent);
    if (w.write(im)) ++sent;
    if (hz > 0) {
      next += std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(1.0 / hz));
      std::this_thread::sleep_until(next);
    }
  }
  const double dt = std::chrono::duration<double>(Clock::now() - t0).count();
  std::printf("pub: frames %llu  %.1f frames/s  %.1f MB/s  cpu %.2f s (%.0f %%)\n",
              static_cast<unsigned long long>(sent), static_cast<double>(sent) / dt,
              static_cast<double>(sent * size) / dt / 1e6, cpu_s() - cpu0, 100.0 * (cpu_s() - cpu0) / dt);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  const std::string mode = argc > 1 ? argv[1] : "";
  try {
    if (mode == "sub" && argc == 3) {
      dds::Participant pp(dds::resolve_domain(std::nullopt), dds::resolve_security(std::nullopt, "vision"));
      return sub(pp, std::atof(argv[2]));
    }
    if (mode == "pub" && argc == 5) {
      dds::Participant pp(dds::resolve_domain(std::nullopt),
                          dds::resolve_security(std::nullopt, "vehicle_io"));
      return pub(pp, static_cast<std::size_t>(std::atol(argv[2])), std::atof(argv[3]), std::atof(argv[4]));
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_security_stream: %s\n", e.what());
    return 1;
  }
  std::fprintf(stderr, "usage: %s sub SECONDS | pub BYTES HZ SECONDS\n", argv[0]);
  return 2;
}
