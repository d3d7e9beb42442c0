// The QoS profile names and their configuration (the dds.* keys), apart from the Cyclone
// API so that a service's config library can describe them without linking DDS.
#pragma once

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

}  // namespace cohelm::dds
