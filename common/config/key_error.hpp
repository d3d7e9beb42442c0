// A broken parameter rule together with the config key it concerns (for example
// "stick_map.phi_deadband_rad"). The pure cores throw it for the invariants between fields that
// a key's own range (declared once, in the service's describe()) cannot state; a service's
// config library turns it into a config::ConfigError (exit 2) from key() and rule(), without
// reading the message. Header-only, so a core uses it without linking the config library.
#pragma once

#include <stdexcept>
#include <string>
#include <utility>

namespace cohelm::config {

class KeyError : public std::invalid_argument {
 public:
  KeyError(std::string key, std::string rule)
      : std::invalid_argument(key + ": " + rule), key_(std::move(key)), rule_(std::move(rule)) {}
  /// The dotted config key, e.g. "stick_map.phi_deadband_rad".
  const std::string& key() const noexcept { return key_; }
  /// What is wrong, without the key.
  const std::string& rule() const noexcept { return rule_; }

 private:
  std::string key_;
  std::string rule_;
};

}  // namespace cohelm::config
