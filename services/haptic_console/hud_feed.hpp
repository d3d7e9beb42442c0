// The node's side of the HUD: bus samples -> HudInputs (core/hud.hpp). Called on the DDS
// thread as samples are taken; the display thread gets the result with the DisplayModel.
#pragma once

#include "camera.h"
#include "control.h"
#include "services/haptic_console/core/hud.hpp"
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

}  // namespace cohelm::haptic_console
