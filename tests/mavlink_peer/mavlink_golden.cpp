// Our codec as a filter for the node-mavlink cross-checks (golden.mjs):
//   mavlink_golden table             our message table as JSON (id, name, crc_extra, lengths, fields)
//   mavlink_golden decode            hex frames on stdin, one datagram a line -> one JSON line each
//   mavlink_golden encode            JSON lines {msgid, sysid, compid, seq, fields} -> hex frames
// Fields are decoded through the typed structs of messages.hpp (not the table), so this
// tests the code the backend runs. Field names are the XML's (snake_case).
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "services/vehicle_io/core/mavlink/codec.hpp"

namespace mav = cohelm::vehicle_io::mavlink;
using nlohmann::json;

namespace cohelm::vehicle_io::mavlink {
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(Heartbeat, custom_mode, type, autopilot, base_mode, system_status,
                                   mavlink_version)
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(SysStatus, onboard_control_sensors_present,
                                   onboard_control_sensors_enabled, onboard_control_sensors_health, load,
                                   voltage_battery, current_battery, drop_rate_comm, errors_comm,
                                   errors_count1, errors_count2, errors_count3, errors_count4,
                                   battery_remaining, onboard_control_sensors_present_extended,
                                   onboard_control_sensors_enabled_extended,
                                   onboard_control_sensors_health_extended)
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(Attitude, time_boot_ms, roll, pitch, yaw, rollspeed, pitchspeed, yawspeed)
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(CommandAck, command, result, progress, result_param2, target_system,
                                   target_component)
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(ScaledPressure2, time_boot_ms, press_abs, press_diff, temperature,
                                   temperature_press_diff)

void to_json(json& j, const ManualControl& m) {
  j = json{{"x", m.x},
           {"y", m.y},
           {"z", m.z},
           {"r", m.r},
           {"buttons", m.buttons},
           {"target", m.target},
           {"buttons2", m.buttons2},
           {"enabled_extensions", m.enabled_extensions},
           {"s", m.s},
           {"t", m.t}};
  for (std::size_t i = 0; i < m.aux.size(); ++i) j["aux" + std::to_string(i + 1)] = m.aux[i];
}
void from_json(const json& j, ManualControl& m) {
  m.x = j.at("x");
  m.y = j.at("y");
  m.z = j.at("z");
  m.r = j.at("r");
  m.buttons = j.at("buttons");
  m.target = j.at("target");
  m.buttons2 = j.at("buttons2");
  m.enabled_extensions = j.at("enabled_extensions");
  m.s = j.at("s");
  m.t = j.at("t");
  for (std::size_t i = 0; i < m.aux.size(); ++i) m.aux[i] = j.at("aux" + std::to_string(i + 1));
}
void to_json(json& j, const CommandLong& m) {
  j = json{{"command", m.command},
           {"target_system", m.target_system},
           {"target_component", m.target_component},
           {"confirmation", m.confirmation}};
  for (std::size_t i = 0; i < m.param.size(); ++i) j["param" + std::to_string(i + 1)] = m.param[i];
}
void from_json(const json& j, CommandLong& m) {
  m.command = j.at("command");
  m.target_system = j.at("target_system");
  m.target_component = j.at("target_component");
  m.confirmation = j.at("confirmation");
  for (std::size_t i = 0; i < m.param.size(); ++i) m.param[i] = j.at("param" + std::to_string(i + 1));
}
void to_json(json& j, const Statustext& m) {
  j = json{{"severity", m.severity},
           {"text", std::string(m.text.data())},
           {"id", m.id},
           {"chunk_seq", m.chunk_seq}};
}
void from_json(const json& j, Statustext& m) {
  m.severity = j.at("severity");
  const std::string t = j.at("text");
  m.text.fill('\0');
  t.copy(m.text.data(), 50);
  m.id = j.at("id");
  m.chunk_seq = j.at("chunk_seq");
}
}  // namespace cohelm::vehicle_io::mavlink

namespace {

template <class Fn>
bool dispatch(std::uint32_t id, Fn&& fn) {
  switch (id) {
    case mav::Heartbeat::kId:
      fn(mav::Heartbeat{});
      return true;
    case mav::SysStatus::kId:
      fn(mav::SysStatus{});
      return true;
    case mav::Attitude::kId:
      fn(mav::Attitude{});
      return true;
    case mav::ManualControl::kId:
      fn(mav::ManualControl{});
      return true;
    case mav::CommandLong::kId:
      fn(mav::CommandLong{});
      return true;
    case mav::CommandAck::kId:
      fn(mav::CommandAck{});
      return true;
    case mav::ScaledPressure2::kId:
      fn(mav::ScaledPressure2{});
      return true;
    case mav::Statustext::kId:
      fn(mav::Statustext{});
      return true;
    default:
      return false;
  }
}

std::vector<std::uint8_t> from_hex(const std::string& s) {
  std::vector<std::uint8_t> out;
  for (std::size_t i = 0; i + 1 < s.size(); i += 2)
    out.push_back(static_cast<std::uint8_t>(std::stoul(s.substr(i, 2), nullptr, 16)));
  return out;
}

struct ToJson : mav::FrameSink {
  json frames = json::array();
  json errors = json::array();
  void on_frame(const mav::Frame& f) override {
    json j{{"msgid", f.msgid},   {"seq", f.seq},         {"sysid", f.sysid},
           {"compid", f.compid}, {"version", f.version}, {"wire_len", f.wire_len}};
    dispatch(f.msgid, [&](auto m) {
      m = f.as<decltype(m)>();
      j["fields"] = m;
    });
    frames.push_back(j);
  }
  void on_error(const mav::ParseFault& e) override {
    errors.push_back({{"error", mav::to_string(e.error)}, {"msgid", e.msgid}, {"bytes", e.bytes}});
  }
};

}  // namespace

int main(int argc, char** argv) {
  const std::string mode = argc > 1 ? argv[1] : "";
  if (mode == "table") {
    json t = json::array();
    for (const auto& d : mav::message_table()) {
      json fields = json::array();
      for (const auto& f : d.fields)
        fields.push_back(
            {{"type", f.type}, {"name", f.name}, {"array_len", f.array_len}, {"extension", f.extension}});
      t.push_back({{"id", d.id},
                   {"name", d.name},
                   {"crc_extra", d.crc_extra},
                   {"computed_crc_extra", mav::compute_crc_extra(d)},
                   {"base_len", d.base_len},
                   {"max_len", d.max_len},
                   {"fields", fields}});
    }
    std::cout << t.dump() << "\n";
    return 0;
  }
  if (mode == "decode") {
    mav::Parser parser;
    std::string line;
    while (std::getline(std::cin, line)) {
      ToJson sink;
      parser.feed(from_hex(line), sink);
      parser.end_of_datagram(sink);
      std::cout << json{{"frames", sink.frames}, {"errors", sink.errors}}.dump() << "\n";
    }
    return 0;
  }
  if (mode == "encode") {
    std::string line;
    while (std::getline(std::cin, line)) {
      const json in = json::parse(line);
      mav::Payload p;
      std::size_t n = 0;
      std::array<std::uint8_t, mav::kMaxFrame> out{};
      const mav::Endpoint from{in.at("sysid").get<std::uint8_t>(), in.at("compid").get<std::uint8_t>()};
      const bool known = dispatch(in.at("msgid").get<std::uint32_t>(), [&](auto m) {
        m = in.at("fields").get<decltype(m)>();
        mav::Writer w(p);
        m.pack(w);
        n = mav::encode_v2(from, in.at("seq").get<std::uint8_t>(), decltype(m)::kId,
                           std::span<const std::uint8_t>(p.data(), w.size()), out);
      });
      if (!known) {
        std::cerr << "unknown msgid " << in.at("msgid") << "\n";
        return 1;
      }
      for (std::size_t i = 0; i < n; ++i) std::printf("%02x", out[i]);
      std::printf("\n");
    }
    return 0;
  }
  std::cerr << "usage: mavlink_golden table|decode|encode\n";
  return 2;
}
