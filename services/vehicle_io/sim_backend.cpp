#include "services/vehicle_io/sim_backend.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <exception>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

namespace cohelm::vehicle_io {

namespace {
// The camera must stay this far below the surface whatever depth is asked for: the
// renderer needs a positive distance, and a real camera at the surface sees nothing.
constexpr double kMinCameraDistanceM = 0.05;
// Longest a grab waits for the next simulated state (a stalled or paused sim: the latest).
constexpr auto kNextStateWait = std::chrono::milliseconds(50);
}  // namespace

SimCamera::SimCamera(const scenario::Scenario& sc, const SimBackendParams& p)
    : renderer_(sc, p.camera, p.render), jpeg_quality_(p.jpeg_quality), noise_seed_(p.noise_seed) {}

void SimCamera::update(const geometry::Pose2& pose, double camera_distance_m, int64_t stamp_ns) {
  {
    std::lock_guard<std::mutex> lock(m_);
    snap_ = Snapshot{pose, camera_distance_m, stamp_ns};
    ++updates_;
  }
  updated_.notify_one();
}

bool SimCamera::grab(CameraFrame& out) {
  Snapshot s;
  {
    // Rendering the latest state at the camera's own tick made every frame up to one sim
    // step (10 ms at 100 Hz) old before its render began: median 9.3 ms from stamp to
    // subscriber in the demo. Waiting for the next step makes the render start at once.
    std::unique_lock<std::mutex> lock(m_);
    const uint64_t seen = updates_;
    updated_.wait_for(lock, kNextStateWait, [&] { return updates_ != seen; });
    if (!snap_) return false;
    s = *snap_;
  }
  // Each frame's noise comes from its own seed, so a frame can be reproduced from the
  // recorded pose, distance and seq alone.
  const std::uint64_t seed = noise_seed_ * 0x9E3779B97F4A7C15ULL + seq_;
  try {
    renderer_.render(s.pose, s.h_m, seed, image_);
  } catch (const std::exception&) {
    ++errors_;
    return false;
  }
  const geometry::CameraModel full = renderer_.camera();
  const geometry::CameraModel model = geometry::reduced(full, reduce_);
  if (reduce_ > 1)
    cv::resize(image_, reduced_, cv::Size(model.width_px, model.height_px), 0, 0, cv::INTER_AREA);
  if (!encode_jpeg(reduce_ > 1 ? reduced_ : image_, jpeg_quality_, out.bytes)) {
    ++errors_;
    return false;
  }
  out.stamp_ns = s.stamp_ns;
  out.seq = seq_++;
  out.encoding = CameraFrame::Encoding::kJpeg;
  out.model = model;
  return true;
}

SimBackend::SimBackend(const scenario::Scenario& sc, const SimBackendParams& p)
    : scenario_(sc),
      params_(p),
      vehicle_(p.vehicle, sc.vehicle_start),
      depth_m_(p.start_depth_m),
      depth_target_m_(p.start_depth_m),
      min_depth_m_(p.mount_height_m + kMinCameraDistanceM) {
  if (!(p.start_depth_m >= min_depth_m_)) {
    throw std::invalid_argument("start depth " + std::to_string(p.start_depth_m) +
                                " m puts the camera less than 0.05 m below the surface (mount height " +
                                std::to_string(p.mount_height_m) + " m)");
  }
  if (!(p.depth_time_constant_s > 0.0)) throw std::invalid_argument("depth time constant must be > 0");
  camera_ = std::make_unique<SimCamera>(scenario_, params_);
  refresh(0);
}

void SimBackend::apply(const Setpoint& sp, bool armed) {
  vehicle_.set_armed(armed);
  vehicle_.set_failsafe(sp.failsafe);
  vehicle_.set_setpoint({sp.v_xi_m_s, sp.v_eta_m_s, sp.omega_rad_s});
  // The 3-DoF dynamics hold depth; targets are followed by a first-order lag standing in
  // for the autopilot's depth hold, which keeps acting while the horizontal thrusters are
  // disarmed (the trials do not study depth).
  depth_target_m_ =
      sp.depth_m < 0.0 || !std::isfinite(sp.depth_m) ? depth_m_ : std::max(sp.depth_m, min_depth_m_);
}

void SimBackend::advance(double dt_s, int64_t now_ns) {
  if (std::isfinite(dt_s) && dt_s > 0.0) {
    vehicle_.step(dt_s);
    depth_m_ =
        depth_target_m_ + (depth_m_ - depth_target_m_) * std::exp(-dt_s / params_.depth_time_constant_s);
  }
  refresh(now_ns);
}

void SimBackend::refresh(int64_t now_ns) {
  stamp_ns_ = now_ns;
  const geometry::Pose2 q = vehicle_.pose();
  const sim::BodyVelocity nu = vehicle_.body_velocity();
  const geometry::Vec2 ref_xy = geometry::body_to_world(q, params_.camera.offset_body_m);
  const geometry::Pose2 ref_pose{ref_xy.x, ref_xy.y, q.theta};
  const std::optional<scenario::Truth> tracked = tracker_.update(scenario_, ref_pose);

  truth_.time_s = time_base_s_ + vehicle_.time_s();
  truth_.pose = q;
  truth_.u_m_s = nu.u_m_s;
  truth_.v_m_s = nu.v_m_s;
  truth_.r_rad_s = nu.r_rad_s;
  truth_.has_reference = tracked.has_value();
  if (tracked) {
    const scenario::Truth& t = *tracked;
    truth_.s_m = t.s_m;
    truth_.e1_m = t.e1_m;
    truth_.e2_m = t.e2_m;
    truth_.e3_rad = t.e3_rad;
    truth_.rho_1_m = t.rho_1_m;
    truth_.in_gap = t.in_gap;
    truth_.goal_reached = truth_.goal_reached || tracker_.at_goal(scenario_, t, ref_pose);
  }
  const sim::Thrusts& th = vehicle_.thrusts();
  std::copy(th.begin(), th.end(), truth_.thrust_n.begin());

  camera_->update(q, camera_distance_m(), now_ns);
}

Measurement SimBackend::state() const {
  Measurement m;
  m.stamp_ns = stamp_ns_;
  m.time_s = truth_.time_s;
  m.depth_m = depth_m_;
  m.camera_distance_m = camera_distance_m();
  m.yaw_rad = truth_.pose.theta;
  // The onboard estimate, never the truth (issue 15; equal to it with the ideal sensor).
  const sim::BodyVelocity est = vehicle_.velocity_estimate();
  m.yaw_rate_rad_s = est.r_rad_s;
  m.v_xi_m_s = est.u_m_s;
  m.v_eta_m_s = est.v_m_s;
  m.armed = vehicle_.armed();
  m.battery_v = params_.battery_v;
  return m;
}

bool SimBackend::truth(GroundTruth& out) const {
  out = truth_;
  return true;
}

bool SimBackend::reset(const geometry::Pose2& pose) {
  time_base_s_ += vehicle_.time_s();
  const bool armed = vehicle_.armed();
  vehicle_ = sim::SimVehicle(params_.vehicle, pose);
  vehicle_.set_armed(armed);
  depth_m_ = depth_target_m_ = params_.start_depth_m;
  tracker_.reset();
  truth_.goal_reached = false;
  refresh(stamp_ns_);
  return true;
}

}  // namespace cohelm::vehicle_io
