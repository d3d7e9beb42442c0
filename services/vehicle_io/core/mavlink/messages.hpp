// The MAVLink messages cohelm speaks, from one table (FIELD.md section 1): their ids,
// CRC_EXTRA bytes, payload lengths and field lists in wire order, plus one plain struct per
// message with pack() / unpack() to the little-endian payload.
//
// Wire order is MAVLink's: the base fields sorted by type size (largest first, stable),
// then the extension fields in declaration order. CRC_EXTRA is derived from the message
// name and its base fields (compute_crc_extra); the table also states it, and a unit test
// checks that the two agree for every message, so a typo in a field list cannot pass.
//
// Pure and thread-safe (the table is immutable). Units are those of the MAVLink spec and
// are stated per field.
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <string_view>

namespace cohelm::vehicle_io::mavlink {

inline constexpr std::size_t kMaxPayload = 255;
using Payload = std::array<std::uint8_t, kMaxPayload>;

struct FieldDef {
  std::string_view type;      ///< C type as the XML names it for the CRC ("uint16_t", "float", "char")
  std::string_view name;      ///< field name as in the XML
  std::uint8_t array_len{0};  ///< 0: scalar; else the array length
  bool extension{false};      ///< a v2 extension field (not part of CRC_EXTRA nor the v1 length)
};

struct MessageDef {
  std::uint32_t id;
  std::string_view name;             ///< "HEARTBEAT", ...
  std::uint8_t crc_extra;            ///< as stated in the MAVLink XML / FIELD.md
  std::uint8_t base_len;             ///< payload length without extensions (the v1 length), bytes
  std::uint8_t max_len;              ///< payload length with extensions, bytes
  std::span<const FieldDef> fields;  ///< wire order
};

/// Every message we use, sorted by id.
std::span<const MessageDef> message_table();
/// The table entry of `id`, or nullptr when we do not know it.
const MessageDef* find_message(std::uint32_t id);
/// Size in bytes of one element of a MAVLink base type; 0 for an unknown type.
std::size_t type_size(std::string_view type);
/// CRC_EXTRA as MAVLink derives it from the definition (name, base field types and names,
/// array lengths), independently of def.crc_extra.
std::uint8_t compute_crc_extra(const MessageDef& def);

/// Sequential little-endian writer over a zeroed payload buffer.
class Writer {
 public:
  explicit Writer(Payload& p) : p_(p) { p_.fill(0); }
  void u8(std::uint8_t v) { p_[pos_++] = v; }
  void i8(std::int8_t v) { u8(static_cast<std::uint8_t>(v)); }
  void u16(std::uint16_t v);
  void i16(std::int16_t v) { u16(static_cast<std::uint16_t>(v)); }
  void u32(std::uint32_t v);
  void i32(std::int32_t v) { u32(static_cast<std::uint32_t>(v)); }
  void f32(float v);
  void chars(std::string_view s, std::size_t n);  ///< exactly n bytes, zero-padded, not terminated when full
  std::size_t size() const { return pos_; }

 private:
  Payload& p_;
  std::size_t pos_{0};
};

/// Sequential little-endian reader over a zero-extended payload (reads past the received
/// length give zeros, as MAVLink v2 requires).
class Reader {
 public:
  explicit Reader(const Payload& p) : p_(p) {}
  std::uint8_t u8() { return p_[pos_++]; }
  std::int8_t i8() { return static_cast<std::int8_t>(u8()); }
  std::uint16_t u16();
  std::int16_t i16() { return static_cast<std::int16_t>(u16()); }
  std::uint32_t u32();
  std::int32_t i32() { return static_cast<std::int32_t>(u32()); }
  float f32();
  void chars(char* out, std::size_t n);  ///< n bytes into out (out holds n + 1, terminated)
  std::size_t size() const { return pos_; }

 private:
  const Payload& p_;
  std::size_t pos_{0};
};

// --- MAV enums we need (common.xml / ardupilotmega.xml) ---
inline constexpr std::uint8_t kMavTypeGcs = 6;
inline constexpr std::uint8_t kMavTypeSubmarine = 12;
inline constexpr std::uint8_t kMavAutopilotInvalid = 8;
inline constexpr std::uint8_t kMavAutopilotArdupilotmega = 3;
inline constexpr std::uint8_t kMavModeFlagSafetyArmed = 128;
inline constexpr std::uint8_t kMavModeFlagCustomModeEnabled = 1;
inline constexpr std::uint8_t kMavStateActive = 4;
inline constexpr std::uint8_t kMavStateStandby = 3;
inline constexpr std::uint16_t kCmdDoSetMode = 176;
inline constexpr std::uint16_t kCmdComponentArmDisarm = 400;
inline constexpr std::uint16_t kCmdSetMessageInterval = 511;
inline constexpr std::uint8_t kResultAccepted = 0;
inline constexpr std::uint8_t kResultTemporarilyRejected = 1;
inline constexpr std::uint8_t kResultDenied = 2;
inline constexpr std::uint8_t kResultUnsupported = 3;
inline constexpr std::uint8_t kResultFailed = 4;

/// HEARTBEAT (0).
struct Heartbeat {
  static constexpr std::uint32_t kId = 0;
  std::uint32_t custom_mode{0};   ///< autopilot mode number (ArduSub: ALT_HOLD 2, ...)
  std::uint8_t type{0};           ///< MAV_TYPE
  std::uint8_t autopilot{0};      ///< MAV_AUTOPILOT
  std::uint8_t base_mode{0};      ///< MAV_MODE_FLAG bits; 128 = armed
  std::uint8_t system_status{0};  ///< MAV_STATE
  std::uint8_t mavlink_version{3};
  void pack(Writer& w) const;
  void unpack(Reader& r);
};

/// SYS_STATUS (1).
struct SysStatus {
  static constexpr std::uint32_t kId = 1;
  std::uint32_t onboard_control_sensors_present{0};
  std::uint32_t onboard_control_sensors_enabled{0};
  std::uint32_t onboard_control_sensors_health{0};
  std::uint16_t load{0};             ///< d%
  std::uint16_t voltage_battery{0};  ///< mV; UINT16_MAX: unknown
  std::int16_t current_battery{0};   ///< cA; -1: unknown
  std::uint16_t drop_rate_comm{0};   ///< c%
  std::uint16_t errors_comm{0};
  std::uint16_t errors_count1{0};
  std::uint16_t errors_count2{0};
  std::uint16_t errors_count3{0};
  std::uint16_t errors_count4{0};
  std::int8_t battery_remaining{0};  ///< %; -1: unknown
  std::uint32_t onboard_control_sensors_present_extended{0};
  std::uint32_t onboard_control_sensors_enabled_extended{0};
  std::uint32_t onboard_control_sensors_health_extended{0};
  void pack(Writer& w) const;
  void unpack(Reader& r);
};

/// ATTITUDE (30). MAVLink's body frame is FRD and NED: yaw clockwise from north.
struct Attitude {
  static constexpr std::uint32_t kId = 30;
  std::uint32_t time_boot_ms{0};  ///< ms
  float roll{0};                  ///< rad
  float pitch{0};                 ///< rad
  float yaw{0};                   ///< rad
  float rollspeed{0};             ///< rad/s
  float pitchspeed{0};            ///< rad/s
  float yawspeed{0};              ///< rad/s
  void pack(Writer& w) const;
  void unpack(Reader& r);
};

/// MANUAL_CONTROL (69). x forward, y right, r yaw (clockwise) in -1000..1000; z 0..1000,
/// 500 neutral. INT16_MAX marks an axis as invalid.
struct ManualControl {
  static constexpr std::uint32_t kId = 69;
  std::int16_t x{0};
  std::int16_t y{0};
  std::int16_t z{500};
  std::int16_t r{0};
  std::uint16_t buttons{0};
  std::uint8_t target{0};  ///< system to be controlled
  std::uint16_t buttons2{0};
  std::uint8_t enabled_extensions{0};
  std::int16_t s{0};
  std::int16_t t{0};
  std::array<std::int16_t, 6> aux{};  ///< aux1..aux6
  void pack(Writer& w) const;
  void unpack(Reader& r);
};

/// COMMAND_LONG (76).
struct CommandLong {
  static constexpr std::uint32_t kId = 76;
  std::array<float, 7> param{};  ///< param1..param7
  std::uint16_t command{0};      ///< MAV_CMD
  std::uint8_t target_system{0};
  std::uint8_t target_component{0};
  std::uint8_t confirmation{0};  ///< 0 first transmission, then 1, 2, ... for retries
  void pack(Writer& w) const;
  void unpack(Reader& r);
};

/// COMMAND_ACK (77).
struct CommandAck {
  static constexpr std::uint32_t kId = 77;
  std::uint16_t command{0};
  std::uint8_t result{0};  ///< MAV_RESULT
  std::uint8_t progress{0};
  std::int32_t result_param2{0};
  std::uint8_t target_system{0};
  std::uint8_t target_component{0};
  void pack(Writer& w) const;
  void unpack(Reader& r);
};

/// SCALED_PRESSURE2 (137): ArduSub's Bar30 depth sensor.
struct ScaledPressure2 {
  static constexpr std::uint32_t kId = 137;
  std::uint32_t time_boot_ms{0};           ///< ms
  float press_abs{0};                      ///< hPa
  float press_diff{0};                     ///< hPa
  std::int16_t temperature{0};             ///< cdegC
  std::int16_t temperature_press_diff{0};  ///< cdegC
  void pack(Writer& w) const;
  void unpack(Reader& r);
};

/// STATUSTEXT (253).
struct Statustext {
  static constexpr std::uint32_t kId = 253;
  std::uint8_t severity{6};     ///< MAV_SEVERITY (6 info, 4 warning, 2 critical)
  std::array<char, 51> text{};  ///< 50 characters, always terminated here
  std::uint16_t id{0};
  std::uint8_t chunk_seq{0};
  void pack(Writer& w) const;
  void unpack(Reader& r);
};

}  // namespace cohelm::vehicle_io::mavlink
