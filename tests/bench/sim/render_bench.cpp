// Per-frame cost of the simulator's camera: render, and render + JPEG encode, at 640x480
// and 1280x720, on u_path at poses spread along the path. Prints median, p99 and mean.
// Usage: bench_render [scenario name or path] [frames per case]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "common/geometry/camera.hpp"
#include "common/scenario/scenario.hpp"
#include "services/vehicle_io/core/render/renderer.hpp"

using namespace cohelm;
using Clock = std::chrono::steady_clock;

namespace {

struct Stats {
  double median_ms, p99_ms, mean_ms;
};

Stats stats(std::vector<double> ms) {
  std::sort(ms.begin(), ms.end());
  double sum = 0.0;
  for (double v : ms) sum += v;
  const auto at = [&](double q) {
    return ms[static_cast<std::size_t>(q * static_cast<double>(ms.size() - 1))];
  };
  return {at(0.5), at(0.99), sum / static_cast<double>(ms.size())};
}

double ms_since(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

}  // namespace

int main(int argc, char** argv) {
  try {
    const std::string name = argc > 1 ? argv[1] : "u_path";
    const int frames = argc > 2 ? std::max(10, std::atoi(argv[2])) : 500;
    const scenario::Scenario sc = scenario::load_scenario(scenario::find_scenario(name));
    constexpr double kDepth_m = 0.7, kHfov_rad = 80.0 * geometry::kPi / 180.0;
    constexpr int kJpegQuality = 85;

    std::printf("bench_render: scenario %s, %d frames per case, camera %.1f m below the surface\n",
                sc.name.c_str(), frames, kDepth_m);
    std::printf("%-10s %-8s %-16s %9s %9s %9s %10s\n", "size", "threads", "case", "median_ms", "p99_ms",
                "mean_ms", "jpeg_kB");
    for (const int threads : {1, 0}) {
      // 1: the lockstep batch study (one frame at a time per process); 0: OpenCV's default pool.
      cv::setNumThreads(threads == 1 ? 1 : -1);
      for (const auto& [w, h] : {std::pair{640, 480}, std::pair{1280, 720}}) {
        const auto cam = geometry::CameraModel::from_fov(w, h, kHfov_rad);
        const auto t_ctor = Clock::now();
        const vehicle_io::SurfaceRenderer r(sc, cam, vehicle_io::RenderOptions{});
        const double ctor_ms = ms_since(t_ctor);
        cv::Mat frame;
        std::vector<std::uint8_t> jpg;
        std::vector<double> render_ms, both_ms;
        double jpeg_bytes = 0.0;
        r.render(sc.path.pose_at(0.0), kDepth_m, 0, frame);  // warm the caches and allocations
        for (int i = 0; i < frames; ++i) {
          geometry::Pose2 q = sc.path.pose_at(sc.path.length() * i / frames);
          q.y += 0.1 * std::sin(i * 0.37);  // off the path and turned, as in a trial
          q.theta += 0.3 * std::sin(i * 0.23);
          const auto seed = static_cast<std::uint64_t>(i);
          auto t0 = Clock::now();
          r.render(q, kDepth_m, seed, frame);
          render_ms.push_back(ms_since(t0));
          t0 = Clock::now();
          r.render(q, kDepth_m, seed, frame);
          if (!vehicle_io::encode_jpeg(frame, kJpegQuality, jpg)) {
            std::fprintf(stderr, "bench_render: JPEG encoding failed\n");
            return 1;
          }
          both_ms.push_back(ms_since(t0));
          jpeg_bytes += static_cast<double>(jpg.size());
        }
        const std::string size = std::to_string(w) + "x" + std::to_string(h);
        const char* th = threads == 1 ? "1" : "default";
        const Stats a = stats(render_ms), b = stats(both_ms);
        std::printf("%-10s %-8s %-16s %9.3f %9.3f %9.3f %10s\n", size.c_str(), th, "render", a.median_ms,
                    a.p99_ms, a.mean_ms, "");
        std::printf("%-10s %-8s %-16s %9.3f %9.3f %9.3f %10.1f\n", size.c_str(), th, "render+jpeg85",
                    b.median_ms, b.p99_ms, b.mean_ms, jpeg_bytes / frames / 1024.0);
        std::printf("%-10s %-8s %-16s %9.1f\n", size.c_str(), th, "construct (once)", ctor_ms);
      }
    }
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_render: %s\n", e.what());
    return 1;
  }
}
