#include "services/vehicle_io/core/ardusub_sim/stand_in.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "services/vehicle_io/core/mavlink/stick_map.hpp"

namespace cohelm::vehicle_io::ardusub_sim {
namespace mav = mavlink;

namespace {
constexpr double kGravity = 9.80665;
constexpr std::uint8_t kSeverityCritical = 2;
constexpr double kThrottleDeadZoneUs = 30.0;  // RC3_DZ

bool mode_supported(std::uint32_t m) { return m == 0 || m == 1 || m == 2 || m == 19; }

sim::RigidBodyState start_state(const StandInParams& p) {
  sim::RigidBodyState s;
  s.pose = p.start;
  return s;
}
}  // namespace

StandIn::StandIn(const StandInParams& p)
    : p_(p),
      model_(p.hydro, start_state(p)),
      allocator_(p.thrusters),
      bank_(p.thrusters),
      depth_m_(p.start_depth_m),
      sticks_(mav::neutral_sticks(p.sysid)) {}

void StandIn::reset(const geometry::Pose2& pose) {
  sim::RigidBodyState st;
  st.pose = pose;
  model_ = sim::RigidBodyModel(p_.hydro, st);
  bank_.reset();
  depth_m_ = p_.start_depth_m;
}

void StandIn::text(std::vector<StandInOut>& out, std::uint8_t severity, const char* msg) const {
  mav::Statustext t;
  t.severity = severity;
  std::strncpy(t.text.data(), msg, 50);
  out.emplace_back(t);
}

void StandIn::arm(bool on, double now_s) {
  if (on && !armed_) last_pilot_s_ = now_s;  // the pilot-input timer starts at arming
  armed_ = on;
  if (!on) sticks_ = mav::neutral_sticks(p_.sysid);
}

std::uint8_t StandIn::handle_command(const mav::CommandLong& c, double now_s) {
  switch (c.command) {
    case mav::kCmdDoSetMode: {
      const auto m = static_cast<std::uint32_t>(c.param[1]);
      if (!mode_supported(m)) return mav::kResultDenied;  // needs a position estimate
      mode_ = m;
      return mav::kResultAccepted;
    }
    case mav::kCmdComponentArmDisarm:
      arm(c.param[0] > 0.5f, now_s);
      return mav::kResultAccepted;
    case mav::kCmdSetMessageInterval: {
      const auto id = static_cast<std::uint32_t>(c.param[0]);
      Stream* s = id == mav::Attitude::kId          ? &attitude_
                  : id == mav::ScaledPressure2::kId ? &pressure_
                  : id == mav::SysStatus::kId       ? &sys_status_
                                                    : nullptr;
      if (s == nullptr) return mav::kResultDenied;
      const double us = c.param[1];
      s->period_s = us < 0.0 ? -1.0 : (us == 0.0 ? s->period_s : us * 1e-6);
      s->next_s = now_s;
      return mav::kResultAccepted;
    }
    default:
      return mav::kResultUnsupported;
  }
}

void StandIn::on_frame(const mav::Frame& f, double now_s, std::vector<StandInOut>& out) {
  switch (f.msgid) {
    case mav::Heartbeat::kId:
      if (f.sysid == p_.gcs_sysid && f.as<mav::Heartbeat>().type == mav::kMavTypeGcs) last_gcs_s_ = now_s;
      break;
    case mav::ManualControl::kId: {
      const auto m = f.as<mav::ManualControl>();
      if (f.sysid != p_.gcs_sysid || m.target != p_.sysid) {
        ++manual_dropped_;  // ArduSub drops these silently
        break;
      }
      ++manual_ok_;
      last_pilot_s_ = now_s;
      if (armed_) sticks_ = m;
      break;
    }
    case mav::CommandLong::kId: {
      const auto c = f.as<mav::CommandLong>();
      if (c.target_system != 0 && c.target_system != p_.sysid) break;
      mav::CommandAck a;
      a.command = c.command;
      a.result = handle_command(c, now_s);
      a.target_system = f.sysid;
      a.target_component = f.compid;
      out.emplace_back(a);
      break;
    }
    default:
      break;
  }
}

void StandIn::substep(double h) {
  const sim::RigidBodyState& s = model_.state();
  sim::Tau desired{};
  if (armed_) {
    desired.x_n = mav::thrust_fraction_from_stick(sticks_.x, p_.ardusub) * p_.max_surge_n;
    desired.y_n = -mav::thrust_fraction_from_stick(sticks_.y, p_.ardusub) * p_.max_sway_n;  // MAVLink y right
    const double r_d = -mav::yaw_rate_cw_from_stick(sticks_.r, p_.ardusub);                 // ours CCW
    const double inertia = p_.hydro.iz_kg_m2 - p_.hydro.n_rdot_kg_m2;
    desired.n_nm = mav::damping_force(r_d, p_.hydro.n_r_nm_s_rad, p_.hydro.n_rr_nm_s2_rad2) +
                   inertia * p_.yaw_rate_gain_1_s * (r_d - s.nu.r_rad_s);
    if (mode_ == 2) {
      const double dz_units = kThrottleDeadZoneUs / (0.8 * p_.ardusub.js_gain);
      const double z = sticks_.z - 500.0;
      if (std::abs(z) > dz_units) depth_m_ -= z / 500.0 * p_.pilot_speed_m_s * h;  // z > 500 climbs
      depth_m_ = std::max(depth_m_, 0.0);
    }
  }
  const sim::Allocation a = armed_ ? allocator_.allocate(desired) : sim::Allocation{};
  bank_.step(a.thrust_n, h);
  model_.step(h, allocator_.force(bank_.thrust()));
}

void StandIn::step(double dt_s, double now_s, std::vector<StandInOut>& out) {
  if (dt_s > 0.0 && std::isfinite(dt_s)) {
    const int n = std::max(1, static_cast<int>(std::ceil(dt_s * p_.integration_rate_hz)));
    for (int i = 0; i < n; ++i) substep(dt_s / n);
    time_s_ += dt_s;
  }
  if (armed_ && now_s - last_pilot_s_ > p_.pilot_timeout_s) {
    arm(false, now_s);
    ++pilot_failsafes_;
    text(out, kSeverityCritical, "Failsafe: pilot input, disarmed");
  }
  if (armed_ && last_gcs_s_ >= 0.0 && now_s - last_gcs_s_ > p_.gcs_timeout_s) {
    arm(false, now_s);
    ++gcs_failsafes_;
    text(out, kSeverityCritical, "Failsafe: GCS heartbeat lost, disarmed");
  }
  const auto due = [now_s](Stream& s) {
    if (s.period_s <= 0.0 || now_s < s.next_s) return false;
    s.next_s = now_s - s.next_s > s.period_s ? now_s + s.period_s : s.next_s + s.period_s;
    return true;
  };
  const sim::RigidBodyState& st = model_.state();
  if (due(heartbeat_)) {
    mav::Heartbeat hb;
    hb.type = mav::kMavTypeSubmarine;
    hb.autopilot = mav::kMavAutopilotArdupilotmega;
    hb.custom_mode = mode_;
    hb.base_mode = static_cast<std::uint8_t>(mav::kMavModeFlagCustomModeEnabled |
                                             (armed_ ? mav::kMavModeFlagSafetyArmed : 0));
    hb.system_status = armed_ ? mav::kMavStateActive : mav::kMavStateStandby;
    out.emplace_back(hb);
  }
  if (due(attitude_)) {
    mav::Attitude a;
    a.time_boot_ms = static_cast<std::uint32_t>(time_s_ * 1000.0);
    a.yaw = static_cast<float>(std::remainder(p_.heading_offset_rad - st.pose.theta, 2.0 * M_PI));
    a.yawspeed = static_cast<float>(-st.nu.r_rad_s);
    out.emplace_back(a);
  }
  if (due(pressure_)) {
    mav::ScaledPressure2 sp;
    sp.time_boot_ms = static_cast<std::uint32_t>(time_s_ * 1000.0);
    sp.press_abs =
        static_cast<float>(p_.surface_pressure_hpa + depth_m_ * p_.water_density_kg_m3 * kGravity / 100.0);
    sp.temperature = 1800;
    out.emplace_back(sp);
  }
  if (due(sys_status_)) {
    mav::SysStatus s;
    s.voltage_battery = static_cast<std::uint16_t>(std::lround(p_.battery_v * 1000.0));
    s.current_battery = -1;
    s.battery_remaining = -1;
    out.emplace_back(s);
  }
}

}  // namespace cohelm::vehicle_io::ardusub_sim
