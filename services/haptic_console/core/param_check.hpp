// Parameter validation shared by the core's constructors (set-up only, never in a loop).
// A parameter out of range throws config::KeyError (a std::invalid_argument) carrying the
// config key ("<section>.<field>", the haptic_console keys of deploy/config), so the node
// reports it without reading the message; other failures throw std::invalid_argument
// naming the component.
#pragma once

#include <stdexcept>
#include <string>

#include "common/config/key_error.hpp"

namespace cohelm::haptic_console {

/// true for lo <= v <= hi (false for NaN).
inline bool in_range(double v, double lo, double hi) { return v >= lo && v <= hi; }

/// Throws std::invalid_argument("<where>: <rule>") unless ok.
inline void require(bool ok, const char* where, const char* rule) {
  if (!ok) throw std::invalid_argument(std::string(where) + ": " + rule);
}

/// Throws config::KeyError("<section>.<field>", rule) unless ok.
inline void require_key(bool ok, const char* section, const char* field, const char* rule) {
  if (!ok) throw config::KeyError(std::string(section) + "." + field, rule);
}

}  // namespace cohelm::haptic_console
