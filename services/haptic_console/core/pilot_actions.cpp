#include "services/haptic_console/core/pilot_actions.hpp"

#include <cmath>
#include <cstdlib>
#include <sstream>

#include "services/haptic_console/core/buttons.hpp"

namespace cohelm::haptic_console {

std::string_view arm_request_name(ArmRequest r) {
  switch (r) {
    case ArmRequest::kArm:
      return "arm";
    case ArmRequest::kDisarm:
      return "disarm";
    case ArmRequest::kNone:
      break;
  }
  return "none";
}

void PilotArm::request(ArmRequest r) {
  s_.request = r;
  ++s_.request_count;
}

const PilotArmState& PilotArm::step(const PilotArmInputs& in) {
  if (!started_) {  // presses before the first cycle are not requests
    started_ = true;
    chords_seen_ = in.arm_chords;
    disarms_seen_ = in.disarm_presses;
  }
  if (!in.connected || !was_connected_) s_.input_armed = in.connected && !p_.require_arm;
  was_connected_ = in.connected;

  // The disarm button first: within one cycle it wins over a chord.
  if (in.disarm_presses != disarms_seen_) {
    disarms_seen_ = in.disarm_presses;
    chords_seen_ = in.arm_chords;
    s_.input_armed = !p_.require_arm && in.connected;
    request(ArmRequest::kDisarm);
  } else if (in.arm_chords != chords_seen_) {
    chords_seen_ = in.arm_chords;
    const bool vehicle_armed = in.vehicle_armed.value_or(false);
    if (vehicle_armed && (s_.input_armed || !p_.require_arm)) {
      s_.input_armed = !p_.require_arm && in.connected;
      request(ArmRequest::kDisarm);
    } else if (!in.sticks_centred) {
      ++s_.refused;
    } else {
      s_.input_armed = in.connected;
      request(ArmRequest::kArm);
    }
  }
  if (!p_.require_arm) s_.input_armed = in.connected;
  return s_;
}

PadActionOutputs PadActions::step(double t_s, std::uint32_t pressed, bool connected, bool sticks_centred,
                                  std::optional<bool> vehicle_armed) {
  if (was_connected_ && !connected) logic_.release_all(t_s);
  was_connected_ = connected;
  const ButtonOutputs& b = logic_.step(t_s, connected ? pressed : 0u);
  PadActionOutputs o;
  o.assist_off = connected && b.assist_off;
  o.mode_toggles = b.mode_toggles;
  o.markers = b.markers;
  o.speed_gain = b.gain;
  o.arm = arm_.step({connected, sticks_centred, b.arm_toggles, b.disarms, vehicle_armed});
  return o;
}

std::optional<std::vector<ScriptedPress>> parse_button_script(std::string_view text, std::string* why) {
  std::vector<ScriptedPress> out;
  auto fail = [&](const std::string& entry, const std::string& rule) {
    if (why != nullptr) *why = "'" + entry + "': " + rule + " (expected 'T NAME[+NAME..] HOLD; ...')";
    return std::nullopt;
  };
  std::size_t start = 0;
  while (start <= text.size()) {
    const std::size_t end = std::min(text.find(';', start), text.size());
    const std::string entry(text.substr(start, end - start));
    start = end + 1;
    std::istringstream in(entry);
    std::string at, names, hold, extra;
    if (!(in >> at)) continue;  // an empty entry
    if (!(in >> names >> hold) || (in >> extra)) return fail(entry, "three fields");
    char* e1 = nullptr;
    char* e2 = nullptr;
    ScriptedPress p;
    p.at_s = std::strtod(at.c_str(), &e1);
    p.hold_s = std::strtod(hold.c_str(), &e2);
    if (*e1 != '\0' || *e2 != '\0' || !std::isfinite(p.at_s) || !std::isfinite(p.hold_s) || p.at_s < 0.0 ||
        p.hold_s <= 0.0)
      return fail(entry, "T >= 0 and HOLD > 0 in seconds");
    std::size_t n0 = 0;
    while (n0 <= names.size()) {
      const std::size_t n1 = std::min(names.find('+', n0), names.size());
      const std::optional<PadButton> b = pad_button_from_name(names.substr(n0, n1 - n0));
      if (!b) {
        // Built with append: GCC 12 warns falsely (-Wrestrict) on "literal" + std::string&&.
        std::string rule(1, '\'');
        rule.append(names, n0, n1 - n0).append("' is not a button name (core/buttons.hpp)");
        return fail(entry, rule);
      }
      p.buttons |= 1u << static_cast<unsigned>(*b);
      n0 = n1 + 1;
    }
    out.push_back(p);
  }
  return out;
}

std::uint32_t scripted_buttons(const std::vector<ScriptedPress>& script, double t_s) {
  std::uint32_t m = 0;
  for (const ScriptedPress& p : script)
    if (t_s >= p.at_s && t_s < p.at_s + p.hold_s) m |= p.buttons;
  return m;
}

}  // namespace cohelm::haptic_console
