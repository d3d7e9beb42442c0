#include "common/dds/topics.hpp"

#include <array>
#include <stdexcept>

#include "common/config/config.hpp"

namespace cohelm::dds::topics {
namespace {

constexpr std::array<Info, 12> kAll{{
    {kCameraImage, "cohelm::camera::CameraImage", Profile::Sensor},
    {kCameraFeedback, "cohelm::camera::CameraFeedback", Profile::Sensor},
    {kCameraStatus, "cohelm::camera::CameraStatus", Profile::Latched},
    {kVehicleState, "cohelm::vehicle::VehicleState", Profile::Sensor},
    {kVisionPath, "cohelm::perception::PathObservation", Profile::Command},
    {kOperatorInput, "cohelm::input::OperatorInput", Profile::Command},
    {kControlCommand, "cohelm::control::VelocityCommand", Profile::Command},
    {kControlGuidance, "cohelm::control::HapticGuidance", Profile::Command},
    {kControlStatus, "cohelm::control::ControlStatus", Profile::Sensor},
    {kSimTruth, "cohelm::sim::SimTruth", Profile::Sensor},
    {kMissionPath, "cohelm::mission::PathMap", Profile::Latched},
    {kTrialEvent, "cohelm::mission::TrialEvent", Profile::Latched},
}};

}  // namespace

const Info* all(std::size_t& count) {
  count = kAll.size();
  return kAll.data();
}

const Info* find(std::string_view name) {
  for (const Info& i : kAll) {
    if (i.name == name) return &i;
  }
  return nullptr;
}

Profile profile_of(std::string_view default_name) {
  const Info* i = find(default_name);
  if (i == nullptr) throw std::logic_error("not a topic of the table: " + std::string(default_name));
  return i->profile;
}

std::string configured(const Names& n, std::string_view d) {
  if (d == kCameraImage) return n.camera_image;
  if (d == kCameraFeedback) return n.camera_feedback;
  if (d == kCameraStatus) return n.camera_status;
  if (d == kVehicleState) return n.vehicle_state;
  if (d == kVisionPath) return n.vision_path;
  if (d == kOperatorInput) return n.operator_input;
  if (d == kControlCommand) return n.control_command;
  if (d == kControlGuidance) return n.control_guidance;
  if (d == kControlStatus) return n.control_status;
  if (d == kSimTruth) return n.sim_truth;
  if (d == kMissionPath) return n.mission_path;
  if (d == kTrialEvent) return n.trial_event;
  return std::string(d);
}

void describe(config::Binder& b, Names& n) {
  const char* doc = "DDS topic name";
  b.text("topics.camera_image", n.camera_image, doc);
  b.text("topics.camera_feedback", n.camera_feedback, doc);
  b.text("topics.camera_status", n.camera_status, doc);
  b.text("topics.vehicle_state", n.vehicle_state, doc);
  b.text("topics.vision_path", n.vision_path, doc);
  b.text("topics.operator_input", n.operator_input, doc);
  b.text("topics.control_command", n.control_command, doc);
  b.text("topics.control_guidance", n.control_guidance, doc);
  b.text("topics.control_status", n.control_status, doc);
  b.text("topics.sim_truth", n.sim_truth, doc);
  b.text("topics.mission_path", n.mission_path, doc);
  b.text("topics.trial_event", n.trial_event, doc);
}

}  // namespace cohelm::dds::topics
