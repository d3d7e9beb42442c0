// The three QoS profiles of DESIGN.md section 3, defined here and nowhere else.
//   sensor : best effort, keep last 1, volatile
//   command: reliable, keep last 1, volatile, deadline, automatic liveliness with a lease
//   latched: reliable, keep last 1, transient local
#pragma once

#include <dds/dds.h>

#include <memory>
#include <string_view>

namespace cohelm::config {
class Binder;
}

namespace cohelm::dds {

enum class Profile { Sensor, Command, Latched };

std::string_view profile_name(Profile p);

/// Timeouts of the profiles; every service reads them from its config's `dds` section.
struct QosConfig {
  double command_deadline_s{0.1};        ///< default 0.1, range [0.005, 10], s
  double command_lease_s{0.5};           ///< default 0.5, range [0.05, 30], s
  double reliable_max_blocking_s{0.05};  ///< write() blocking limit for reliable writers, [0.001, 1], s
  bool ros2_names{false};                ///< writers also publish as rt/cohelm/<name>, ROS 2 type names
};

/// Binds QosConfig to the keys dds.command_deadline_s, dds.command_lease_s, dds.reliable_max_blocking_s,
/// dds.ros2_names.
void describe(config::Binder& b, QosConfig& q);

/// Owner of a dds_qos_t.
using Qos = std::unique_ptr<dds_qos_t, void (*)(dds_qos_t*)>;

/// The QoS of a profile, for both readers and writers.
Qos make_qos(Profile p, const QosConfig& cfg);

/// A reader QoS of a profile that asks for no deadline and no liveliness lease, so it
/// matches any writer of that profile (used by tools that only listen, e.g. cohelm-topic).
/// depth > 1 keeps that many samples per reader (a recorder that drains in bursts).
Qos make_listener_qos(Profile p, const QosConfig& cfg, int32_t depth = 1);

/// Seconds -> dds_duration_t (ns), saturating; non-positive or non-finite -> infinity.
dds_duration_t to_duration(double seconds);

}  // namespace cohelm::dds
