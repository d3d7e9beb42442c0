// The node's side of the HUD: bus samples -> HudInputs (core/hud.hpp). Called on the DDS
// thread as samples are taken; the display thread gets the result with the DisplayModel.
#pragma once

#include "camera.h"
#include "control.h"
#include "services/haptic_console/console_node.hpp"
#include "services/haptic_console/core/hud.hpp"
#include "services/haptic_console/display.hpp"
#include "services/haptic_console/wire_enums.hpp"
#include "vehicle.h"

namespace cohelm::haptic_console {

inline void hud_vehicle(HudInputs& h, const cohelm_vehicle_VehicleState& m, double now_s) {
  HudVehicle v;
  v.received_s = now_s;
  v.depth_m = m.depth_m;
  v.yaw_rad = m.yaw_rad;
  v.armed = m.armed;
  v.failsafe = m.failsafe;
  v.failsafe_reason = m.failsafe_reason >= cohelm_vehicle_FAILSAFE_NONE &&
                              m.failsafe_reason <= cohelm_vehicle_FAILSAFE_DISARMED
                          ? static_cast<FailsafeReason>(m.failsafe_reason)
                          : FailsafeReason::kNone;
  v.battery_v = m.battery_v;
  v.link_ok = m.link_ok;
  v.link_age_s = m.link_age_s;
  v.telemetry_stale = m.telemetry_stale;
  v.vehicle_mode = m.vehicle_mode;
  h.vehicle = v;
  h.received[static_cast<std::size_t>(HudTopic::kVehicle)] = now_s;
}

inline void hud_status(HudInputs& h, const cohelm_control_ControlStatus& m, double now_s) {
  h.status = HudStatus{now_s, static_cast<ControlMode>(m.mode), m.assist_active,
                       static_cast<AssistReason>(m.reason), m.blend};
  h.received[static_cast<std::size_t>(HudTopic::kStatus)] = now_s;
}

inline void hud_seen(HudInputs& h, HudTopic t, double now_s) {
  h.received[static_cast<std::size_t>(t)] = now_s;
}

static_assert(static_cast<int>(FailsafeReason::kDisarmed) == cohelm_vehicle_FAILSAFE_DISARMED);
static_assert(static_cast<int>(FailsafeReason::kWriterLost) == cohelm_vehicle_FAILSAFE_WRITER_LOST);

/// The loop's newest output into the display model (panel and HUD), at now_s.
inline void put_loop_output(DisplayModel& m, const LoopOutbox& o, double now_s, double phi_max_rad) {
  m.t_s = now_s;
  m.phi_y_rad = o.dev.phi_y_rad;
  m.phi_d_rad = o.dev.haptic.phi_d_rad;
  m.guidance_weight = o.dev.haptic.weight;
  m.guidance_fresh = o.dev.haptic.guidance_fresh;
  m.speed_m_s = o.dev.speed_m_s;
  m.stick_x = o.dev.stick_x;
  m.device_ok = o.dev.device_ok;
  m.armed = o.dev.armed;
  m.assist_off = o.dev.assist_off;
  m.mode_request = mode_request_name(o.mode_request);
  // HUD: the console's own state and the video statistics.
  m.hud.phi_y_rad = o.dev.phi_y_rad;
  m.hud.phi_d_rad = o.dev.haptic.phi_d_rad;
  m.hud.guidance_weight = o.dev.haptic.weight;
  m.hud.guidance_fresh = o.dev.haptic.guidance_fresh;
  m.hud.phi_max_rad = phi_max_rad;
  m.hud.device_ok = o.dev.device_ok;
  m.hud.input_armed = o.dev.armed;
  m.hud.assist_off_held = o.dev.assist_off;
  m.hud.speed_gain = o.dev.speed_gain;
  m.hud.markers = o.dev.markers;
}

/// A camera/image sample as the display's frame (copied), received at now_s; false (frame
/// untouched) for a bad encoding, size or intrinsics.
inline bool camera_frame_of(const cohelm_camera_CameraImage& m, double now_s, CameraFrame& f) {
  const bool enc_ok = m.encoding >= cohelm_camera_ENCODING_JPEG && m.encoding <= cohelm_camera_ENCODING_BGR8;
  if (!enc_ok || m.width == 0 || m.height == 0 || m.data._length == 0 || !dds::all_finite(m) ||
      !(m.fx_px > 0.0) || !(m.fy_px > 0.0))
    return false;
  f.data.assign(m.data._buffer, m.data._buffer + m.data._length);
  f.encoding = static_cast<CameraFrame::Encoding>(m.encoding);
  f.width_px = m.width;
  f.height_px = m.height;
  f.camera.width_px = m.width;
  f.camera.height_px = m.height;
  f.camera.fx_px = m.fx_px;
  f.camera.fy_px = m.fy_px;
  f.camera.cx_px = m.cx_px;
  f.camera.cy_px = m.cy_px;
  f.camera.offset_body_m = {m.offset_xi_m, m.offset_eta_m};
  f.seq = m.seq;
  f.received_s = now_s;
  return true;
}

}  // namespace cohelm::haptic_console
