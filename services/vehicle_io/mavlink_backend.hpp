// The `mavlink` backend: ArduSub over MAVLink v2 on UDP (services/vehicle_io/README.md,
// "mavlink backend"). The imperative shell around core/mavlink: a UDP socket, the parser,
// the GcsSession, the stick map, and the conversion of ArduSub's telemetry into a
// Measurement (frames: MAVLink NED / FRD -> ours, frames.hpp).
//
// Link modes: `udpin` binds host:port (BlueOS sends to the topside's 14550) and answers
// the address the vehicle's frames come from (never another system's); `udpout` sends to
// host:port from an ephemeral port (a mavlink-router endpoint, a vehicle at a known
// address).
//
// Thread-safety: like every Backend, used from the node's control thread only. No camera
// (the H.264 source is a separate component).
#pragma once

#include <netinet/in.h>

#include <memory>
#include <string>
#include <vector>

#include "common/runtime/burst.hpp"
#include "services/vehicle_io/backend.hpp"
#include "services/vehicle_io/core/mavlink/codec.hpp"
#include "services/vehicle_io/core/mavlink/gcs_session.hpp"
#include "services/vehicle_io/core/mavlink/stick_map.hpp"

namespace spdlog {
class logger;
}

namespace cohelm::vehicle_io {

struct MavlinkBackendParams {
  std::string link{"udpin"};    ///< udpin (bind host:port, answer the vehicle) or udpout (send to host:port)
  std::string host{"0.0.0.0"};  ///< udpin: address to bind; udpout: the vehicle's (or router's) address
  int port{14550};              ///< udpin: port to bind; udpout: destination port, [1, 65535]
  mavlink::GcsParams gcs{};
  mavlink::ArduSubInputParams ardusub{};
  mavlink::FeedForwardParams feed_forward{};
  double telemetry_timeout_s{0.5};                ///< attitude or depth older than this: telemetry_stale, s
  double surface_pressure_hpa{1013.25};           ///< absolute pressure at the surface, hPa
  double water_density_kg_m3{997.0};              ///< 997 fresh water, 1025 sea water, kg/m^3
  double heading_offset_rad{1.5707963267948966};  ///< theta = offset - yaw_NED (pi/2: map y is north), rad
  double camera_mount_height_m{0.1};              ///< camera distance = depth - this, m
  double log_quiet_s{2.0};                        ///< a burst of bad frames ends after this quiet time, s
};

class MavlinkBackend final : public Backend {
 public:
  /// Opens and binds the socket; throws std::runtime_error naming the address when it cannot.
  MavlinkBackend(const MavlinkBackendParams& p, std::shared_ptr<spdlog::logger> log);
  ~MavlinkBackend() override;
  MavlinkBackend(const MavlinkBackend&) = delete;
  MavlinkBackend& operator=(const MavlinkBackend&) = delete;

  std::string_view name() const override { return "mavlink"; }
  void apply(const Setpoint& sp, bool armed) override;
  void request_arm(bool armed) override { session_.request_arm(armed); }
  void advance(double dt_s, int64_t now_ns) override;
  Measurement state() const override { return m_; }

  /// Frames sent / received, for the node's statistics.
  std::uint64_t manual_sent() const { return manual_sent_; }

 private:
  void receive(double now_s);
  void send(const mavlink::Outgoing& msg);
  void log_events(double now_s);
  void update_measurement(double now_s, int64_t now_ns);

  class Sink;
  MavlinkBackendParams p_;
  std::shared_ptr<spdlog::logger> log_;
  int fd_{-1};
  sockaddr_in peer_{};
  bool have_peer_{false};
  mavlink::Parser parser_;
  mavlink::Encoder encoder_;
  mavlink::GcsSession session_;
  std::vector<mavlink::SessionEvent> events_;
  std::vector<mavlink::Outgoing> out_;
  std::vector<mavlink::Frame> frames_;
  runtime::BurstLimiter<int> bursts_;
  Setpoint sp_{};
  mavlink::VelocityReference reference_;  // the setpoint the feed-forward makes the hull follow
  double last_apply_s_{-1.0};
  Measurement m_{};
  std::uint64_t manual_sent_{0};
  std::uint64_t send_errors_{0};
  std::uint64_t rejected_{0};
};

}  // namespace cohelm::vehicle_io
