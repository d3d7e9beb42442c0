#include "services/vehicle_io/ardusub_sim_video.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <opencv2/videoio.hpp>
#include <stdexcept>

namespace cohelm::vehicle_io {

struct StandInVideo::Impl {
  cv::VideoWriter writer;
};

namespace {
geometry::CameraModel camera_of(const StandInVideoParams& p) {
  return geometry::CameraModel::from_fov(p.width_px, p.height_px, p.hfov_deg * geometry::kPi / 180.0);
}
}  // namespace

StandInVideo::StandInVideo(const scenario::Scenario& sc, const StandInVideoParams& p)
    : p_(p), renderer_(sc, camera_of(p), RenderOptions{}), impl_(std::make_unique<Impl>()) {
  const int gop = std::max(1, static_cast<int>(std::lround(p.keyframe_interval_s * p.rate_hz)));
  pipeline_ =
      "appsrc ! videoconvert ! video/x-raw,format=I420 ! x264enc tune=zerolatency speed-preset=ultrafast"
      " bitrate=" +
      std::to_string(p.bitrate_kbit_s) + " key-int-max=" + std::to_string(gop) +
      " ! video/x-h264,profile=baseline ! rtph264pay config-interval=-1 pt=96 mtu=1400 ! udpsink host=" +
      p.host + " port=" + std::to_string(p.port) + " sync=false async=false";
  if (!impl_->writer.open(pipeline_, cv::CAP_GSTREAMER, 0, p.rate_hz, cv::Size(p.width_px, p.height_px),
                          true))
    throw std::runtime_error("OpenCV could not open the GStreamer pipeline " + pipeline_ +
                             " (GStreamer plugins missing? deploy/debian-packages.txt)");
  thread_ = std::thread([this] { loop(); });
}

StandInVideo::~StandInVideo() {
  stop_.store(true);
  if (thread_.joinable()) thread_.join();
  impl_->writer.release();
}

void StandInVideo::update(const geometry::Pose2& pose, double depth_m) {
  std::lock_guard<std::mutex> lock(m_);
  pose_ = pose;
  depth_m_ = depth_m;
  have_pose_ = true;
}

void StandInVideo::loop() {
  using clock = std::chrono::steady_clock;
  const auto period =
      std::chrono::duration_cast<clock::duration>(std::chrono::duration<double>(1.0 / p_.rate_hz));
  auto next = clock::now();
  cv::Mat img;
  std::uint64_t seq = 0;
  while (!stop_.load()) {
    next += period;
    std::this_thread::sleep_until(next);
    if (clock::now() - next > 5 * period) next = clock::now();  // stalled: do not catch up
    geometry::Pose2 q;
    double h = 0.0;
    {
      std::lock_guard<std::mutex> lock(m_);
      if (!have_pose_) continue;
      q = pose_;
      h = std::max(0.05, depth_m_ - p_.mount_height_m);
    }
    try {
      renderer_.render(q, h, 0x9E3779B97F4A7C15ULL + seq, img);
    } catch (const std::exception&) {
      continue;
    }
    impl_->writer.write(img);
    ++seq;
    frames_.fetch_add(1);
  }
}

}  // namespace cohelm::vehicle_io
