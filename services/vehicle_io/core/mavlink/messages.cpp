#include "services/vehicle_io/core/mavlink/messages.hpp"

#include <algorithm>
#include <bit>
#include <cstring>

#include "services/vehicle_io/core/mavlink/crc.hpp"

namespace cohelm::vehicle_io::mavlink {
namespace {

// Field lists in wire order (see the header). Names and types are those of common.xml.
constexpr FieldDef kHeartbeat[] = {
    {"uint32_t", "custom_mode"}, {"uint8_t", "type"},          {"uint8_t", "autopilot"},
    {"uint8_t", "base_mode"},    {"uint8_t", "system_status"}, {"uint8_t", "mavlink_version"},
};
constexpr FieldDef kSysStatus[] = {
    {"uint32_t", "onboard_control_sensors_present"},
    {"uint32_t", "onboard_control_sensors_enabled"},
    {"uint32_t", "onboard_control_sensors_health"},
    {"uint16_t", "load"},
    {"uint16_t", "voltage_battery"},
    {"int16_t", "current_battery"},
    {"uint16_t", "drop_rate_comm"},
    {"uint16_t", "errors_comm"},
    {"uint16_t", "errors_count1"},
    {"uint16_t", "errors_count2"},
    {"uint16_t", "errors_count3"},
    {"uint16_t", "errors_count4"},
    {"int8_t", "battery_remaining"},
    {"uint32_t", "onboard_control_sensors_present_extended", 0, true},
    {"uint32_t", "onboard_control_sensors_enabled_extended", 0, true},
    {"uint32_t", "onboard_control_sensors_health_extended", 0, true},
};
constexpr FieldDef kAttitude[] = {
    {"uint32_t", "time_boot_ms"}, {"float", "roll"},       {"float", "pitch"},    {"float", "yaw"},
    {"float", "rollspeed"},       {"float", "pitchspeed"}, {"float", "yawspeed"},
};
constexpr FieldDef kManualControl[] = {
    {"int16_t", "x"},
    {"int16_t", "y"},
    {"int16_t", "z"},
    {"int16_t", "r"},
    {"uint16_t", "buttons"},
    {"uint8_t", "target"},
    {"uint16_t", "buttons2", 0, true},
    {"uint8_t", "enabled_extensions", 0, true},
    {"int16_t", "s", 0, true},
    {"int16_t", "t", 0, true},
    {"int16_t", "aux1", 0, true},
    {"int16_t", "aux2", 0, true},
    {"int16_t", "aux3", 0, true},
    {"int16_t", "aux4", 0, true},
    {"int16_t", "aux5", 0, true},
    {"int16_t", "aux6", 0, true},
};
constexpr FieldDef kCommandLong[] = {
    {"float", "param1"},          {"float", "param2"},
    {"float", "param3"},          {"float", "param4"},
    {"float", "param5"},          {"float", "param6"},
    {"float", "param7"},          {"uint16_t", "command"},
    {"uint8_t", "target_system"}, {"uint8_t", "target_component"},
    {"uint8_t", "confirmation"},
};
constexpr FieldDef kCommandAck[] = {
    {"uint16_t", "command"},
    {"uint8_t", "result"},
    {"uint8_t", "progress", 0, true},
    {"int32_t", "result_param2", 0, true},
    {"uint8_t", "target_system", 0, true},
    {"uint8_t", "target_component", 0, true},
};
constexpr FieldDef kScaledPressure2[] = {
    {"uint32_t", "time_boot_ms"},
    {"float", "press_abs"},
    {"float", "press_diff"},
    {"int16_t", "temperature"},
    {"int16_t", "temperature_press_diff", 0, true},
};
constexpr FieldDef kStatustext[] = {
    {"uint8_t", "severity"},
    {"char", "text", 50},
    {"uint16_t", "id", 0, true},
    {"uint8_t", "chunk_seq", 0, true},
};

// CRC_EXTRA and lengths as FIELD.md section 1 states them (from the MAVLink XML).
constexpr MessageDef kTable[] = {
    {Heartbeat::kId, "HEARTBEAT", 50, 9, 9, kHeartbeat},
    {SysStatus::kId, "SYS_STATUS", 124, 31, 43, kSysStatus},
    {Attitude::kId, "ATTITUDE", 39, 28, 28, kAttitude},
    {ManualControl::kId, "MANUAL_CONTROL", 243, 11, 30, kManualControl},
    {CommandLong::kId, "COMMAND_LONG", 152, 33, 33, kCommandLong},
    {CommandAck::kId, "COMMAND_ACK", 143, 3, 10, kCommandAck},
    {ScaledPressure2::kId, "SCALED_PRESSURE2", 195, 14, 16, kScaledPressure2},
    {Statustext::kId, "STATUSTEXT", 83, 51, 54, kStatustext},
};

}  // namespace

std::span<const MessageDef> message_table() { return kTable; }

const MessageDef* find_message(std::uint32_t id) {
  const auto it = std::lower_bound(std::begin(kTable), std::end(kTable), id,
                                   [](const MessageDef& d, std::uint32_t v) { return d.id < v; });
  return it != std::end(kTable) && it->id == id ? &*it : nullptr;
}

std::size_t type_size(std::string_view type) {
  if (type == "char" || type == "uint8_t" || type == "int8_t") return 1;
  if (type == "uint16_t" || type == "int16_t") return 2;
  if (type == "uint32_t" || type == "int32_t" || type == "float") return 4;
  if (type == "uint64_t" || type == "int64_t" || type == "double") return 8;
  return 0;
}

std::uint8_t compute_crc_extra(const MessageDef& def) {
  std::uint16_t crc = crc_accumulate(def.name, kCrcInit);
  crc = crc_accumulate(std::uint8_t{' '}, crc);
  for (const FieldDef& f : def.fields) {
    if (f.extension) continue;
    crc = crc_accumulate(f.type, crc);
    crc = crc_accumulate(std::uint8_t{' '}, crc);
    crc = crc_accumulate(f.name, crc);
    crc = crc_accumulate(std::uint8_t{' '}, crc);
    if (f.array_len > 0) crc = crc_accumulate(f.array_len, crc);
  }
  return static_cast<std::uint8_t>((crc & 0xFF) ^ (crc >> 8));
}

void Writer::u16(std::uint16_t v) {
  u8(static_cast<std::uint8_t>(v & 0xFF));
  u8(static_cast<std::uint8_t>(v >> 8));
}
void Writer::u32(std::uint32_t v) {
  u16(static_cast<std::uint16_t>(v & 0xFFFF));
  u16(static_cast<std::uint16_t>(v >> 16));
}
void Writer::f32(float v) { u32(std::bit_cast<std::uint32_t>(v)); }
void Writer::chars(std::string_view s, std::size_t n) {
  for (std::size_t i = 0; i < n; ++i) u8(i < s.size() ? static_cast<std::uint8_t>(s[i]) : 0);
}

std::uint16_t Reader::u16() {
  const std::uint16_t lo = u8();
  return static_cast<std::uint16_t>(lo | (u8() << 8));
}
std::uint32_t Reader::u32() {
  const std::uint32_t lo = u16();
  return lo | (static_cast<std::uint32_t>(u16()) << 16);
}
float Reader::f32() { return std::bit_cast<float>(u32()); }
void Reader::chars(char* out, std::size_t n) {
  for (std::size_t i = 0; i < n; ++i) out[i] = static_cast<char>(u8());
  out[n] = '\0';
}

void Heartbeat::pack(Writer& w) const {
  w.u32(custom_mode);
  w.u8(type);
  w.u8(autopilot);
  w.u8(base_mode);
  w.u8(system_status);
  w.u8(mavlink_version);
}
void Heartbeat::unpack(Reader& r) {
  custom_mode = r.u32();
  type = r.u8();
  autopilot = r.u8();
  base_mode = r.u8();
  system_status = r.u8();
  mavlink_version = r.u8();
}

void SysStatus::pack(Writer& w) const {
  w.u32(onboard_control_sensors_present);
  w.u32(onboard_control_sensors_enabled);
  w.u32(onboard_control_sensors_health);
  w.u16(load);
  w.u16(voltage_battery);
  w.i16(current_battery);
  w.u16(drop_rate_comm);
  w.u16(errors_comm);
  w.u16(errors_count1);
  w.u16(errors_count2);
  w.u16(errors_count3);
  w.u16(errors_count4);
  w.i8(battery_remaining);
  w.u32(onboard_control_sensors_present_extended);
  w.u32(onboard_control_sensors_enabled_extended);
  w.u32(onboard_control_sensors_health_extended);
}
void SysStatus::unpack(Reader& r) {
  onboard_control_sensors_present = r.u32();
  onboard_control_sensors_enabled = r.u32();
  onboard_control_sensors_health = r.u32();
  load = r.u16();
  voltage_battery = r.u16();
  current_battery = r.i16();
  drop_rate_comm = r.u16();
  errors_comm = r.u16();
  errors_count1 = r.u16();
  errors_count2 = r.u16();
  errors_count3 = r.u16();
  errors_count4 = r.u16();
  battery_remaining = r.i8();
  onboard_control_sensors_present_extended = r.u32();
  onboard_control_sensors_enabled_extended = r.u32();
  onboard_control_sensors_health_extended = r.u32();
}

void Attitude::pack(Writer& w) const {
  w.u32(time_boot_ms);
  for (const float v : {roll, pitch, yaw, rollspeed, pitchspeed, yawspeed}) w.f32(v);
}
void Attitude::unpack(Reader& r) {
  time_boot_ms = r.u32();
  for (float* v : {&roll, &pitch, &yaw, &rollspeed, &pitchspeed, &yawspeed}) *v = r.f32();
}

void ManualControl::pack(Writer& w) const {
  for (const std::int16_t v : {x, y, z, r}) w.i16(v);
  w.u16(buttons);
  w.u8(target);
  w.u16(buttons2);
  w.u8(enabled_extensions);
  w.i16(s);
  w.i16(t);
  for (const std::int16_t v : aux) w.i16(v);
}
void ManualControl::unpack(Reader& rd) {
  for (std::int16_t* v : {&x, &y, &z, &r}) *v = rd.i16();
  buttons = rd.u16();
  target = rd.u8();
  buttons2 = rd.u16();
  enabled_extensions = rd.u8();
  s = rd.i16();
  t = rd.i16();
  for (std::int16_t& v : aux) v = rd.i16();
}

void CommandLong::pack(Writer& w) const {
  for (const float v : param) w.f32(v);
  w.u16(command);
  w.u8(target_system);
  w.u8(target_component);
  w.u8(confirmation);
}
void CommandLong::unpack(Reader& r) {
  for (float& v : param) v = r.f32();
  command = r.u16();
  target_system = r.u8();
  target_component = r.u8();
  confirmation = r.u8();
}

void CommandAck::pack(Writer& w) const {
  w.u16(command);
  w.u8(result);
  w.u8(progress);
  w.i32(result_param2);
  w.u8(target_system);
  w.u8(target_component);
}
void CommandAck::unpack(Reader& r) {
  command = r.u16();
  result = r.u8();
  progress = r.u8();
  result_param2 = r.i32();
  target_system = r.u8();
  target_component = r.u8();
}

void ScaledPressure2::pack(Writer& w) const {
  w.u32(time_boot_ms);
  w.f32(press_abs);
  w.f32(press_diff);
  w.i16(temperature);
  w.i16(temperature_press_diff);
}
void ScaledPressure2::unpack(Reader& r) {
  time_boot_ms = r.u32();
  press_abs = r.f32();
  press_diff = r.f32();
  temperature = r.i16();
  temperature_press_diff = r.i16();
}

void Statustext::pack(Writer& w) const {
  w.u8(severity);
  w.chars(std::string_view(text.data(), strnlen(text.data(), 50)), 50);
  w.u16(id);
  w.u8(chunk_seq);
}
void Statustext::unpack(Reader& r) {
  severity = r.u8();
  r.chars(text.data(), 50);
  id = r.u16();
  chunk_seq = r.u8();
}

}  // namespace cohelm::vehicle_io::mavlink
