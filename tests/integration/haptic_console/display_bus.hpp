// The bus the display tests feed the console's window from: one writer per topic the
// display reads, message builders, and a thread that keeps publishing until destroyed (on
// a loaded machine `import` can take longer than the staleness timeouts, and a stopped
// stream would then show "stale": found when the suite ran beside four builds).
#pragma once

#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>
#include <optional>
#include <thread>
#include <utility>
#include <vector>

#include "common/dds/typed.hpp"
#include "common/geometry/camera.hpp"

namespace cohelm::testing {

struct DisplayBus {
  dds::Participant pp{dds::resolve_domain(std::nullopt)};
  dds::Writer<cohelm_camera_CameraImage> image_w{pp, "camera/image", dds::Profile::Sensor, dds::QosConfig{}};
  dds::Writer<cohelm_perception_PathObservation> path_w{pp, "vision/path", dds::Profile::Command,
                                                        dds::QosConfig{}};
  dds::Writer<cohelm_control_ControlStatus> status_w{pp, "control/status", dds::Profile::Sensor,
                                                     dds::QosConfig{}};
  dds::Writer<cohelm_vehicle_VehicleState> vehicle_w{pp, "vehicle/state", dds::Profile::Sensor,
                                                     dds::QosConfig{}};
  dds::Writer<cohelm_control_HapticGuidance> guidance_w{pp, "control/guidance", dds::Profile::Command,
                                                        dds::QosConfig{}};
  std::uint32_t seq{0};

  /// A JPEG frame of camera `cam`, stamped now (the buffer must outlive the write).
  void image(const geometry::CameraModel& cam, std::vector<std::uint8_t>& jpeg) {
    cohelm_camera_CameraImage img{};
    img.stamp_ns = dds::now_ns();
    img.seq = ++seq;
    img.encoding = cohelm_camera_ENCODING_JPEG;
    img.width = static_cast<std::uint16_t>(cam.width_px);
    img.height = static_cast<std::uint16_t>(cam.height_px);
    img.fx_px = cam.fx_px;
    img.fy_px = cam.fy_px;
    img.cx_px = cam.cx_px;
    img.cy_px = cam.cy_px;
    img.data = {static_cast<std::uint32_t>(jpeg.size()), static_cast<std::uint32_t>(jpeg.size()), jpeg.data(),
                false};
    image_w.write(img);
  }
  void status(bool active, cohelm_control_AssistReason reason, double blend) {
    cohelm_control_ControlStatus st{};
    st.stamp_ns = dds::now_ns();
    st.mode = cohelm_control_MODE_CC;
    st.assist_active = active;
    st.reason = reason;
    st.blend = blend;
    status_w.write(st);
  }
  void guidance(double phi_d_rad, bool active) {
    cohelm_control_HapticGuidance g{};
    g.stamp_ns = dds::now_ns();
    g.phi_d_rad = phi_d_rad;
    g.kp_n_rad = 4.0;
    g.kd_n_s_rad = 0.1;
    g.active = active;
    g.blend = active ? 1.0 : 0.0;
    guidance_w.write(g);
  }
};

/// Calls fn every period on its own thread until destroyed.
class Repeater {
 public:
  Repeater(std::function<void()> fn, std::chrono::milliseconds period)
      : th_([this, f = std::move(fn), period] {
          while (!stop_.load()) {
            f();
            std::this_thread::sleep_for(period);
          }
        }) {}
  ~Repeater() {
    stop_.store(true);
    th_.join();
  }
  Repeater(const Repeater&) = delete;
  Repeater& operator=(const Repeater&) = delete;

 private:
  std::atomic<bool> stop_{false};
  std::thread th_;
};

}  // namespace cohelm::testing
