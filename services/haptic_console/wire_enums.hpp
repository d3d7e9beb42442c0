// The console's mirrors of the IDL enums (devices/device.hpp, core/pilot_actions.hpp,
// core/sim_operator.hpp) are cast to and from the wire: every enumerator is pinned here, and
// the counts match; and the enums' names for logs and the display. Node only (DDS types).
#pragma once

#include <cstddef>
#include <string_view>

#include "common/dds/typed.hpp"
#include "services/haptic_console/core/pilot_actions.hpp"
#include "services/haptic_console/core/sim_operator.hpp"
#include "services/haptic_console/devices/device.hpp"

namespace cohelm::haptic_console {

static_assert(static_cast<int>(ModeRequest::kNone) == cohelm_input_MODE_REQUEST_NONE);
static_assert(static_cast<int>(ModeRequest::kMc) == cohelm_input_MODE_REQUEST_MC);
static_assert(static_cast<int>(ModeRequest::kCc) == cohelm_input_MODE_REQUEST_CC);
static_assert(msgs::EnumInfo<cohelm_input_ModeRequest>::names.size() == 3);
static_assert(static_cast<int>(ArmRequest::kNone) == cohelm_input_ARM_REQUEST_NONE);
static_assert(static_cast<int>(ArmRequest::kArm) == cohelm_input_ARM_REQUEST_ARM);
static_assert(static_cast<int>(ArmRequest::kDisarm) == cohelm_input_ARM_REQUEST_DISARM);
static_assert(msgs::EnumInfo<cohelm_input_ArmRequest>::names.size() == 3);
static_assert(static_cast<int>(ControlMode::kManual) == cohelm_control_MODE_MC);
static_assert(static_cast<int>(ControlMode::kCooperative) == cohelm_control_MODE_CC);
static_assert(msgs::EnumInfo<cohelm_control_Mode>::names.size() == 2);
static_assert(static_cast<int>(AssistReason::kActive) == cohelm_control_ASSIST_ACTIVE);
static_assert(static_cast<int>(AssistReason::kManualMode) == cohelm_control_ASSIST_MANUAL_MODE);
static_assert(static_cast<int>(AssistReason::kPathInvalid) == cohelm_control_ASSIST_PATH_INVALID);
static_assert(static_cast<int>(AssistReason::kPathStale) == cohelm_control_ASSIST_PATH_STALE);
static_assert(static_cast<int>(AssistReason::kOperatorOff) == cohelm_control_ASSIST_OPERATOR_OFF);
static_assert(static_cast<int>(AssistReason::kDeadman) == cohelm_control_ASSIST_DEADMAN);
static_assert(static_cast<int>(AssistReason::kNoVehicle) == cohelm_control_ASSIST_NO_VEHICLE);
static_assert(msgs::EnumInfo<cohelm_control_AssistReason>::names.size() == 7);

template <class E>
inline std::string_view enum_name(E v, std::size_t prefix) {
  const auto& names = msgs::EnumInfo<E>::names;
  const auto i = static_cast<std::size_t>(v);
  return i < names.size() ? names[i].substr(prefix) : std::string_view("?");
}

inline std::string_view mode_request_name(ModeRequest m) {
  return enum_name(static_cast<cohelm_input_ModeRequest>(m), 13);  // drop "MODE_REQUEST_"
}

}  // namespace cohelm::haptic_console
