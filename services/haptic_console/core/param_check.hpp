// Parameter validation shared by the core's constructors: a value out of range throws
// std::invalid_argument naming the component and the rule (set-up only, never in a loop).
#pragma once

#include <stdexcept>
#include <string>

namespace cohelm::haptic_console {

/// true for lo <= v <= hi (false for NaN).
inline bool in_range(double v, double lo, double hi) { return v >= lo && v <= hi; }

/// Throws std::invalid_argument("<where>: <rule>") unless ok.
inline void require(bool ok, const char* where, const char* rule) {
  if (!ok) throw std::invalid_argument(std::string(where) + ": " + rule);
}

}  // namespace cohelm::haptic_console
