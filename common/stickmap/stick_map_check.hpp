// The live cross-check of the stick map h between control and the haptic console: control
// carries the h it computed phi_d = h^-1(u) with in every control/guidance sample
// (idl/control.idl HapticGuidance.stick_*), the console compares it with its own h and
// refuses guidance from a different one (services/haptic_console/core/guidance_map.hpp).
// The key names are the stick_map.* keys of both services' configs (stick_map_config.cpp
// binds these names). Pure functions; thread-safe.
#pragma once

#include <optional>
#include <string>
#include <string_view>

#include "common/stickmap/stick_map.hpp"

namespace cohelm::stickmap {

/// The config keys of StickShape's fields (deploy/config/control.yaml, haptic_console.yaml).
inline constexpr std::string_view kKeyOmegaMax = "stick_map.omega_max_rad_s";
inline constexpr std::string_view kKeyPhiMax = "stick_map.phi_max_rad";
inline constexpr std::string_view kKeyDeadband = "stick_map.phi_deadband_rad";
inline constexpr std::string_view kKeyRounding = "stick_map.rounding";

/// One parameter on which two stick maps differ.
struct StickMapDifference {
  std::string_view key;  ///< one of the kKey* names
  double control{0.0};   ///< control's value, in the key's unit
  double console{0.0};   ///< the console's value
};

/// The first parameter (in the order omega_max, phi_max, deadband, rounding) whose values
/// differ, nullopt when all four are equal. Exact comparison: both services parse the same
/// decimal text of their YAML files and control sends the doubles unchanged, so equal
/// configurations compare equal; a NaN on either side is a difference.
std::optional<StickMapDifference> first_difference(const StickShape& control, const StickShape& console);

/// "stick map differs from control's: <key> control <X> console <Y>" (values in the
/// shortest form that reads back to the same double).
std::string describe(const StickMapDifference& d);

}  // namespace cohelm::stickmap
