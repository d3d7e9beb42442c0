#include "common/dds/qos_config.hpp"

#include "common/config/config.hpp"

namespace cohelm::dds {

std::string_view profile_name(Profile p) {
  switch (p) {
    case Profile::Sensor:
      return "sensor";
    case Profile::Command:
      return "command";
    case Profile::Latched:
      return "latched";
  }
  return "?";
}

void describe(config::Binder& b, QosConfig& q) {
  b.num("dds.command_deadline_s", q.command_deadline_s, 0.005, 10.0, "s",
        "deadline of the command profile: a reader reports deadline missed when no sample came within it");
  b.num("dds.command_lease_s", q.command_lease_s, 0.05, 30.0, "s",
        "liveliness lease of the command profile: a killed writer is declared not alive after it");
  b.num("dds.reliable_max_blocking_s", q.reliable_max_blocking_s, 0.001, 1.0, "s",
        "longest a reliable write may block on a full history");
  b.flag("dds.ros2_names", q.ros2_names,
         "also publish every topic as rt/cohelm/<name> with type cohelm::msg::dds_::<Type>_ (ROS 2 names)");
}

}  // namespace cohelm::dds
