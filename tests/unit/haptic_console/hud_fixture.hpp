// The HUD's inputs in a healthy CC run at t = 100 s: everything fresh, armed, battery
// full, assistance on, recording, the guidance half right (phi_d = -phi_max / 2).
#pragma once

#include "services/haptic_console/core/hud.hpp"

namespace cohelm::haptic_console {

inline HudInputs healthy_hud() {
  HudInputs in;
  in.t_s = 100.0;
  HudVehicle v;
  v.received_s = 99.98;
  v.depth_m = 1.25;
  v.yaw_rad = 0.0;  // facing map +x: compass east
  v.armed = true;
  v.battery_v = 15.9;
  v.vehicle_mode = 19;
  in.vehicle = v;
  in.status = HudStatus{99.99, ControlMode::kCooperative, true, AssistReason::kActive, 1.0};
  in.video = {true, 99.97, 30.0, 0.08, true};
  in.path_valid = {true, 99.97, 25.0, 0.0, false};
  for (auto& r : in.received) r = 99.98;
  in.recording = HudRecording::kOn;
  in.phi_d_rad = -0.175;
  in.guidance_weight = 1.0;
  in.guidance_fresh = true;
  in.phi_max_rad = 0.35;
  return in;
}

}  // namespace cohelm::haptic_console
