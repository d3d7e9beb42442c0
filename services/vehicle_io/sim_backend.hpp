// The `sim` backend: the simulated BlueROV2 (core/sim SimVehicle), a held depth with a
// first-order response to depth targets, and the upward camera rendered from the
// scenario's surface (core/render SurfaceRenderer) and JPEG-encoded. Deterministic for
// given parameters and a given sequence of calls; the only wall-clock input is the
// now_ns the node passes to advance(), which only stamps.
//
// Thread-safety (backend.hpp): the Backend methods run on the node's control thread; the
// camera's grab() runs on the camera thread and reads the pose through a mutex-guarded
// snapshot that advance() and reset() refresh. The renderer itself is immutable.
#pragma once

#include <condition_variable>
#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>

#include <opencv2/core.hpp>

#include "common/scenario/scenario.hpp"
#include "services/vehicle_io/backend.hpp"
#include "services/vehicle_io/core/render/renderer.hpp"
#include "services/vehicle_io/core/sim/sim_vehicle.hpp"

namespace cohelm::vehicle_io {

struct SimBackendParams {
  sim::SimVehicleParams vehicle{};  ///< dynamics: hull, thrusters, controller, current, integration rate
  double start_depth_m{
      0.8};  ///< depth of the vehicle origin at start and after reset, default 0.8, [0.05, 10], m
  double depth_time_constant_s{1.5};  ///< first-order response to a depth target, default 1.5, [0.05, 30], s
  double battery_v{15.5};             ///< reported battery voltage (constant), default 15.5, [0, 30], V

  geometry::CameraModel camera{geometry::CameraModel::from_fov(640, 480, 80.0 * geometry::kPi / 180.0)};
  /// Height of the optical centre above the vehicle origin (the depth reference), so the
  /// camera is depth - mount_height_m below the surface. Default 0.1, [0, 1], m.
  double mount_height_m{0.1};
  RenderOptions render{};       ///< texture, noise, blur, lighting (renderer.hpp)
  int jpeg_quality{85};         ///< default 85, [1, 100]
  std::uint64_t noise_seed{1};  ///< per-frame noise seeds are derived from it and the frame seq, default 1
};

/// The camera of the sim backend; see sim_backend.hpp's header comment for threading.
class SimCamera final : public CameraSource {
 public:
  /// Draws the surface texture (0.1-0.3 s). Throws std::invalid_argument as SurfaceRenderer.
  SimCamera(const scenario::Scenario& sc, const SimBackendParams& p);

  /// Renders the first simulated state after the call (waiting up to 50 ms for the next
  /// step, else the latest one), so the frame's stamp, the time of that state, is its
  /// exposure and the render starts right after it.
  bool grab(CameraFrame& out) override;
  uint64_t errors() const override { return errors_; }
  bool set_jpeg_quality(int quality) override {
    jpeg_quality_ = quality < 1 ? 1 : (quality > 100 ? 100 : quality);
    return true;
  }
  bool set_reduce(int factor) override {
    reduce_ = factor < 1 ? 1 : (factor > 4 ? 4 : factor);
    return true;
  }

  /// Called by the backend after each step: what the camera sees from, and when. Wakes a
  /// grab() waiting for the next state.
  void update(const geometry::Pose2& pose, double camera_distance_m, int64_t stamp_ns);

 private:
  struct Snapshot {
    geometry::Pose2 pose{};
    double h_m{0.0};
    int64_t stamp_ns{0};
  };

  SurfaceRenderer renderer_;
  int jpeg_quality_;  // camera thread only
  int reduce_{1};     // camera thread only
  std::uint64_t noise_seed_;
  std::mutex m_;
  std::condition_variable updated_;
  std::optional<Snapshot> snap_;  // guarded by m_
  uint64_t updates_{0};           // guarded by m_: update() calls so far
  cv::Mat image_;                 // camera thread only
  cv::Mat reduced_;               // camera thread only: image_ reduced by reduce_
  uint32_t seq_{0};               // camera thread only
  uint64_t errors_{0};            // camera thread only
};

class SimBackend final : public Backend {
 public:
  /// Throws std::invalid_argument for parameters the cores reject (see SimVehicle,
  /// SurfaceRenderer) or a start depth that puts the camera at or above the surface.
  SimBackend(const scenario::Scenario& sc, const SimBackendParams& p);

  std::string_view name() const override { return "sim"; }
  void apply(const Setpoint& sp, bool armed) override;
  void advance(double dt_s, int64_t now_ns) override;
  Measurement state() const override;
  bool has_truth() const override { return true; }
  bool truth(GroundTruth& out) const override;
  bool reset(const geometry::Pose2& pose) override;
  CameraSource* camera() override { return camera_.get(); }

 private:
  double camera_distance_m() const { return depth_m_ - params_.mount_height_m; }
  void refresh(int64_t now_ns);

  scenario::Scenario scenario_;
  SimBackendParams params_;
  sim::SimVehicle vehicle_;
  std::unique_ptr<SimCamera> camera_;
  double time_base_s_{0.0};  // sim time of the vehicles before the last reset
  double depth_m_;
  double depth_target_m_;
  double min_depth_m_;  // keeps the camera below the surface
  int64_t stamp_ns_{0};
  GroundTruth truth_{};
  scenario::TruthTracker tracker_;  ///< the reference by continuity (issue 15)
};

}  // namespace cohelm::vehicle_io
