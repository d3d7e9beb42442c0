// Every topic of DESIGN.md section 3: its default name, its type and its QoS profile.
// Names are overridable per service through the `topics.*` config keys.
#pragma once

#include <string>
#include <string_view>

#include "common/dds/qos_config.hpp"

namespace cohelm::config {
class Binder;
}

namespace cohelm::dds::topics {

inline constexpr std::string_view kCameraImage = "camera/image";
inline constexpr std::string_view kCameraFeedback = "camera/feedback";
inline constexpr std::string_view kCameraStatus = "camera/status";
inline constexpr std::string_view kVehicleState = "vehicle/state";
inline constexpr std::string_view kVisionPath = "vision/path";
inline constexpr std::string_view kOperatorInput = "operator/input";
inline constexpr std::string_view kControlCommand = "control/command";
inline constexpr std::string_view kControlGuidance = "control/guidance";
inline constexpr std::string_view kControlStatus = "control/status";
inline constexpr std::string_view kSimTruth = "sim/truth";
inline constexpr std::string_view kMissionPath = "mission/path";
inline constexpr std::string_view kTrialEvent = "trial/event";

/// The topic names a service uses; defaults above.
struct Names {
  std::string camera_image{kCameraImage};
  std::string camera_feedback{kCameraFeedback};
  std::string camera_status{kCameraStatus};
  std::string vehicle_state{kVehicleState};
  std::string vision_path{kVisionPath};
  std::string operator_input{kOperatorInput};
  std::string control_command{kControlCommand};
  std::string control_guidance{kControlGuidance};
  std::string control_status{kControlStatus};
  std::string sim_truth{kSimTruth};
  std::string mission_path{kMissionPath};
  std::string trial_event{kTrialEvent};
};

/// Binds Names to the keys topics.<field>.
void describe(config::Binder& b, Names& n);

/// The configured name of a default topic (e.g. kControlCommand -> n.control_command);
/// the default name itself when it is not one of the table's.
std::string configured(const Names& n, std::string_view default_name);

/// What is known of a default topic: its IDL type (as Reflect<T>::type_name) and profile.
struct Info {
  std::string_view name;
  std::string_view type_name;
  Profile profile;
};

/// The table of all default topics, in DESIGN.md order.
const Info* all(std::size_t& count);
/// The entry for a default topic name, or nullptr.
const Info* find(std::string_view name);
/// The QoS profile of a default topic (one of the k* names above). Throws std::logic_error
/// for a name not in the table (a programming error; set-up only).
Profile profile_of(std::string_view default_name);

}  // namespace cohelm::dds::topics
