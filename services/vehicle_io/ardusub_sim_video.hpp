// ardusub_sim's camera: the simulator's renderer (core/render) looking up from the stand-in's
// pose, streamed as BlueOS streams a BlueROV2's camera: H.264 (x264enc, zerolatency) in RTP
// payload 96 over UDP, SPS/PPS with every keyframe (rtph264pay config-interval=-1), through
// an OpenCV VideoWriter on a GStreamer pipeline. Its own thread: update() hands it the latest
// pose; the thread renders and encodes at `rate_hz` and never blocks the MAVLink loop.
#pragma once

#include <atomic>
#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <thread>

#include "common/geometry/se2.hpp"
#include "common/scenario/scenario.hpp"
#include "services/vehicle_io/core/render/renderer.hpp"

namespace cohelm::vehicle_io {

struct StandInVideoParams {
  std::string host{"127.0.0.1"};  ///< where the stream goes (BlueOS: the topside, 192.168.2.1)
  int port{5600};                 ///< UDP port (BlueOS: 5600 + camera index)
  int width_px{640};
  int height_px{480};
  double hfov_deg{80.0};
  double rate_hz{30.0};
  int bitrate_kbit_s{2000};
  double keyframe_interval_s{1.0};  ///< IDR (with SPS/PPS) every this long; BlueOS cameras: up to 10 s
  double mount_height_m{0.1};       ///< camera above the depth reference (vehicle_io's camera.mount_height_m)
};

class StandInVideo {
 public:
  /// Opens the pipeline and starts the thread; throws std::runtime_error when OpenCV cannot
  /// open it (GStreamer or a plugin missing: deploy/debian-packages.txt).
  StandInVideo(const scenario::Scenario& sc, const StandInVideoParams& p);
  ~StandInVideo();
  /// The pose and depth the next frame shows.
  void update(const geometry::Pose2& pose, double depth_m);
  std::uint64_t frames() const { return frames_.load(); }
  std::string pipeline() const { return pipeline_; }

 private:
  void loop();

  StandInVideoParams p_;
  SurfaceRenderer renderer_;
  std::string pipeline_;
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::mutex m_;
  geometry::Pose2 pose_{};
  double depth_m_{0.8};
  bool have_pose_{false};
  std::atomic<bool> stop_{false};
  std::atomic<std::uint64_t> frames_{0};
  std::thread thread_;
};

}  // namespace cohelm::vehicle_io
