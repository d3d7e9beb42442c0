#include "services/vehicle_io/mavlink_backend.hpp"

#include <arpa/inet.h>
#include <fcntl.h>
#include <spdlog/spdlog.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstring>
#include <stdexcept>

namespace cohelm::vehicle_io {
namespace mav = mavlink;

namespace {
constexpr double kGravity = 9.80665;
constexpr double kHpaToPa = 100.0;
constexpr int kBurstForeignBase = 1000;  // BurstLimiter keys: ParseError values, then 1000 + sysid

double mono_s() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

sockaddr_in make_addr(const std::string& host, int port) {
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(static_cast<std::uint16_t>(port));
  if (inet_pton(AF_INET, host.c_str(), &a.sin_addr) != 1)
    throw std::runtime_error("mavlink.host: " + host + ": not an IPv4 address");
  return a;
}

std::string to_string(const sockaddr_in& a) {
  char buf[INET_ADDRSTRLEN] = {};
  inet_ntop(AF_INET, &a.sin_addr, buf, sizeof buf);
  return std::string(buf) + ":" + std::to_string(ntohs(a.sin_port));
}

const char* command_name(std::uint16_t c) {
  switch (c) {
    case mav::kCmdDoSetMode:
      return "DO_SET_MODE";
    case mav::kCmdComponentArmDisarm:
      return "COMPONENT_ARM_DISARM";
    case mav::kCmdSetMessageInterval:
      return "SET_MESSAGE_INTERVAL";
    default:
      return "command";
  }
}

}  // namespace

/// Collects the frames of one datagram and counts and logs the rejections once per burst.
class MavlinkBackend::Sink final : public mav::FrameSink {
 public:
  Sink(MavlinkBackend& be, double now_s, const sockaddr_in& from) : be_(be), now_s_(now_s), from_(from) {}
  void on_frame(const mav::Frame& f) override { be_.frames_.push_back(f); }
  void on_error(const mav::ParseFault& e) override {
    ++be_.rejected_;
    const int key = static_cast<int>(e.error);
    if (be_.bursts_.first_of_burst(key, now_s_))
      be_.log_->warn("mavlink: {} from {} (msgid {}, sysid {}, {} bytes); {} so far, logged once per burst",
                     mav::to_string(e.error), to_string(from_), e.msgid, e.sysid, e.bytes,
                     be_.bursts_.count(key));
  }

 private:
  MavlinkBackend& be_;
  double now_s_;
  sockaddr_in from_;
};

MavlinkBackend::MavlinkBackend(const MavlinkBackendParams& p, std::shared_ptr<spdlog::logger> log)
    : p_(p),
      log_(std::move(log)),
      encoder_(p.gcs.self),
      session_(p.gcs),
      bursts_(p.log_quiet_s),
      reference_(p.feed_forward.reference_time_s) {
  if (p_.link != "udpin" && p_.link != "udpout")
    throw std::runtime_error("mavlink.link: " + p_.link + ": must be udpin or udpout");
  const sockaddr_in addr = make_addr(p_.host, p_.port);
  fd_ = ::socket(AF_INET, SOCK_DGRAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
  if (fd_ < 0) throw std::runtime_error(std::string("mavlink: socket: ") + std::strerror(errno));
  if (p_.link == "udpin") {
    const int one = 1;
    ::setsockopt(fd_, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one);
    if (::bind(fd_, reinterpret_cast<const sockaddr*>(&addr), sizeof addr) != 0) {
      const std::string why = std::strerror(errno);
      ::close(fd_);
      throw std::runtime_error("mavlink: cannot bind " + to_string(addr) + ": " + why);
    }
  } else {
    peer_ = addr;
    have_peer_ = true;
  }
  m_.link_ok = false;
  m_.link_age_s = 1e9;
  m_.telemetry_stale = true;
  log_->info(
      "mavlink: {} {} as sysid {} compid {}, vehicle sysid {}, MANUAL_CONTROL {} Hz, mode {} on connect",
      p_.link, to_string(addr), p_.gcs.self.sysid, p_.gcs.self.compid, p_.gcs.target_system, p_.gcs.manual_hz,
      p_.gcs.mode);
}

MavlinkBackend::~MavlinkBackend() {
  if (fd_ >= 0) ::close(fd_);
}

void MavlinkBackend::apply(const Setpoint& sp, bool armed) {
  sp_ = sp;
  const double now_s = mono_s();
  const double dt_s = last_apply_s_ < 0.0 ? 0.0 : std::clamp(now_s - last_apply_s_, 0.0, 0.1);
  last_apply_s_ = now_s;
  // Disarmed or in failsafe the sticks are neutral; the next setpoint starts from rest.
  if (!armed || sp.failsafe) reference_.reset();
  const mav::VelocityReference::Out ref = reference_.update(sp.v_xi_m_s, sp.v_eta_m_s, dt_s);
  mav::StickInput in;
  in.v_xi_m_s = std::isfinite(sp.v_xi_m_s) ? ref.u_m_s : sp.v_xi_m_s;
  in.v_eta_m_s = std::isfinite(sp.v_eta_m_s) ? ref.v_m_s : sp.v_eta_m_s;
  in.a_xi_m_s2 = ref.a_u_m_s2;
  in.a_eta_m_s2 = ref.a_v_m_s2;
  in.omega_rad_s = sp.omega_rad_s;
  in.depth_target_m = sp.depth_m;
  in.depth_m = m_.depth_m;
  in.depth_known = session_.vehicle().pressure_s >= 0.0 && !m_.telemetry_stale;
  in.yaw_rate_rad_s = m_.yaw_rate_rad_s;
  in.yaw_rate_known =
      p_.feed_forward.coriolis_from_gyro && session_.vehicle().attitude_s >= 0.0 && !m_.telemetry_stale;
  // Disarmed (our wish): neutral sticks, still sent (ArduSub ignores them while disarmed).
  // Failsafe: neutral sticks too, and the arming wish unchanged: never disarm for it.
  session_.set_sticks(armed && !sp.failsafe
                          ? mav::sticks_for(in, p_.feed_forward, p_.ardusub, p_.gcs.target_system)
                          : mav::neutral_sticks(p_.gcs.target_system));
  session_.set_arm_wanted(armed);
}

void MavlinkBackend::receive(double now_s) {
  std::array<std::uint8_t, 2048> buf{};
  for (int i = 0; i < 256; ++i) {  // bounded: a flood cannot hold the control step
    sockaddr_in from{};
    socklen_t len = sizeof from;
    const ssize_t n = ::recvfrom(fd_, buf.data(), buf.size(), 0, reinterpret_cast<sockaddr*>(&from), &len);
    if (n < 0) {
      if (errno != EAGAIN && errno != EWOULDBLOCK && errno != EINTR && errno != ECONNREFUSED)
        log_->warn("mavlink: recvfrom: {}", std::strerror(errno));
      return;
    }
    frames_.clear();
    Sink sink(*this, now_s, from);
    parser_.feed(std::span<const std::uint8_t>(buf.data(), static_cast<std::size_t>(n)), sink);
    parser_.end_of_datagram(sink);
    for (const mav::Frame& f : frames_) {
      // udpin: answer where the vehicle's own frames come from, and nobody else.
      if (p_.link == "udpin" && f.sysid == p_.gcs.target_system) {
        if (!have_peer_ || peer_.sin_addr.s_addr != from.sin_addr.s_addr || peer_.sin_port != from.sin_port) {
          log_->info("mavlink: vehicle sysid {} at {}", f.sysid, to_string(from));
          peer_ = from;
          have_peer_ = true;
        }
      }
      session_.on_frame(f, now_s, events_);
    }
  }
}

void MavlinkBackend::send(const mav::Outgoing& msg) {
  if (!have_peer_) return;  // udpin before the vehicle spoke: nowhere to send yet
  std::array<std::uint8_t, mav::kMaxFrame> frame{};
  const std::size_t n = std::visit([&](const auto& m) { return encoder_.encode(m, frame); }, msg);
  if (std::holds_alternative<mav::ManualControl>(msg)) ++manual_sent_;
  if (::sendto(fd_, frame.data(), n, 0, reinterpret_cast<const sockaddr*>(&peer_), sizeof peer_) < 0) {
    ++send_errors_;
    if (bursts_.first_of_burst(-1, mono_s()))
      log_->warn("mavlink: sendto {}: {} ({} so far)", to_string(peer_), std::strerror(errno), send_errors_);
  }
}

void MavlinkBackend::log_events(double now_s) {
  using K = mav::SessionEvent::Kind;
  for (const auto& e : events_) {
    switch (e.kind) {
      case K::kLinkUp:
        log_->info("mavlink: vehicle heard (mode {}, {}); requesting streams", e.value,
                   session_.vehicle().armed ? "armed" : "disarmed");
        break;
      case K::kLinkLost:
        log_->warn("mavlink: link lost: no vehicle heartbeat for {} s", p_.gcs.link_timeout_s);
        break;
      case K::kArmedChanged:
        log_->warn("mavlink: vehicle {}", e.value != 0            ? "armed"
                                          : session_.arm_wanted() ? "DISARMED (by the vehicle side)"
                                                                  : "disarmed (as asked)");
        break;
      case K::kModeChanged:
        log_->info("mavlink: vehicle mode {}", e.value);
        break;
      case K::kCommandAccepted:
        log_->info("mavlink: {} accepted", command_name(e.command));
        break;
      case K::kCommandFailed:
        if (e.value == 255)
          log_->error("mavlink: {} got no COMMAND_ACK after {} attempts; given up", command_name(e.command),
                      p_.gcs.max_retries + 1);
        else
          log_->error("mavlink: {} refused (MAV_RESULT {})", command_name(e.command), e.value);
        break;
      case K::kForeignSystem: {
        const int key = kBurstForeignBase + e.sysid;
        if (bursts_.first_of_burst(key, now_s))
          log_->warn(
              "mavlink: frame from system {} (msgid {}) on the vehicle link, ignored{}; {} so far", e.sysid,
              e.value,
              e.value == mav::ManualControl::kId ? ": another pilot input source would fight ours" : "",
              bursts_.count(key));
        break;
      }
      case K::kStatusText:
        log_->info("mavlink: vehicle says [{}] {}", e.value, session_.last_status_text().text.data());
        break;
    }
  }
  events_.clear();
}

void MavlinkBackend::update_measurement(double now_s, int64_t now_ns) {
  const mav::VehicleView& v = session_.vehicle();
  m_.stamp_ns = now_ns;
  m_.time_s = now_s;
  if (v.attitude_s >= 0.0) {
    // MAVLink: FRD body, NED world (yaw clockwise from north). Ours: body xi forward, eta
    // left, z up; world yaw counter-clockwise. Roll keeps its sign; pitch and yaw flip.
    m_.roll_rad = v.attitude.roll;
    m_.pitch_rad = -static_cast<double>(v.attitude.pitch);
    m_.yaw_rad = std::remainder(p_.heading_offset_rad - static_cast<double>(v.attitude.yaw), 2.0 * M_PI);
    m_.yaw_rate_rad_s = -static_cast<double>(v.attitude.yawspeed);
  }
  if (v.pressure_s >= 0.0) {
    m_.depth_m = (static_cast<double>(v.pressure.press_abs) - p_.surface_pressure_hpa) * kHpaToPa /
                 (p_.water_density_kg_m3 * kGravity);
    m_.camera_distance_m = m_.depth_m - p_.camera_mount_height_m;
  }
  if (v.sys_status_s >= 0.0 && v.sys_status.voltage_battery != UINT16_MAX)
    m_.battery_v = v.sys_status.voltage_battery / 1000.0;
  m_.v_xi_m_s = 0.0;  // no velocity estimate without a DVL
  m_.v_eta_m_s = 0.0;
  m_.armed = session_.link_up() && v.armed;
  m_.link_ok = session_.link_up();
  m_.link_age_s = std::min(session_.link_age_s(now_s), 1e9);
  m_.telemetry_stale = v.attitude_s < 0.0 || v.pressure_s < 0.0 ||
                       now_s - v.attitude_s > p_.telemetry_timeout_s ||
                       now_s - v.pressure_s > p_.telemetry_timeout_s;
  m_.vehicle_mode = v.mode;
  m_.link_errors =
      static_cast<std::uint32_t>(std::min<std::uint64_t>(rejected_ + session_.foreign_frames(), UINT32_MAX));
}

void MavlinkBackend::advance(double /*dt_s*/, int64_t now_ns) {
  const double now_s = mono_s();
  receive(now_s);
  out_.clear();
  session_.tick(now_s, out_, events_);
  for (const auto& msg : out_) send(msg);
  log_events(now_s);
  update_measurement(now_s, now_ns);
}

}  // namespace cohelm::vehicle_io
