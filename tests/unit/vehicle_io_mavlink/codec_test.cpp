// The MAVLink codec without sockets: CRC, the message table (CRC_EXTRA derived from each
// definition), packing, v2 truncation and zero-extension, sequence numbers and the parser's
// rejections and resynchronisation. Independent checks against node-mavlink are in
// tests/mavlink_peer.
#include <gtest/gtest.h>

#include <cstring>
#include <random>
#include <string>
#include <vector>

#include "services/vehicle_io/core/mavlink/codec.hpp"
#include "services/vehicle_io/core/mavlink/crc.hpp"

namespace mav = cohelm::vehicle_io::mavlink;

namespace {

struct Collect : mav::FrameSink {
  std::vector<mav::Frame> frames;
  std::vector<mav::ParseFault> faults;
  void on_frame(const mav::Frame& f) override { frames.push_back(f); }
  void on_error(const mav::ParseFault& f) override { faults.push_back(f); }
  std::size_t count(mav::ParseError e) const {
    std::size_t n = 0;
    for (const auto& f : faults) n += f.error == e ? 1 : 0;
    return n;
  }
};

template <class M>
std::vector<std::uint8_t> encode(const M& m, mav::Endpoint from = {}, std::uint8_t seq = 0) {
  mav::Payload p;
  mav::Writer w(p);
  m.pack(w);
  std::array<std::uint8_t, mav::kMaxFrame> out{};
  const std::size_t n =
      mav::encode_v2(from, seq, M::kId, std::span<const std::uint8_t>(p.data(), w.size()), out);
  return {out.begin(), out.begin() + static_cast<std::ptrdiff_t>(n)};
}

mav::ManualControl sample_manual() {
  mav::ManualControl m;
  m.x = 512;
  m.y = -300;
  m.z = 500;
  m.r = -1000;
  m.buttons = 0x8001;
  m.target = 1;
  return m;
}

void append(std::vector<std::uint8_t>& to, const std::vector<std::uint8_t>& bytes) {
  to.insert(to.end(), bytes.begin(), bytes.end());
}

// Recomputes the CRC of v2 frame f (unsigned layout) with the given CRC_EXTRA.
void reseal(std::vector<std::uint8_t>& f, std::uint8_t crc_extra) {
  const std::size_t len = f[1];
  std::uint16_t crc =
      mav::crc_accumulate(std::span<const std::uint8_t>(f.data() + 1, 9 + len), mav::kCrcInit);
  crc = mav::crc_accumulate(crc_extra, crc);
  f[10 + len] = static_cast<std::uint8_t>(crc & 0xFF);
  f[11 + len] = static_cast<std::uint8_t>(crc >> 8);
}

}  // namespace

TEST(MavlinkCrc, CheckValueOfCrc16Mcrf4xx) {
  // The catalogue check value of CRC-16/MCRF4XX over "123456789".
  EXPECT_EQ(mav::crc_accumulate(std::string_view("123456789"), mav::kCrcInit), 0x6F91);
}

TEST(MavlinkTable, CrcExtraDerivedFromEveryDefinitionMatchesTheStatedOne) {
  for (const auto& d : mav::message_table()) {
    EXPECT_EQ(mav::compute_crc_extra(d), d.crc_extra) << d.name;
  }
}

TEST(MavlinkTable, LengthsAndWireOrderFollowFromTheFields) {
  std::uint32_t last_id = 0;
  bool first = true;
  for (const auto& d : mav::message_table()) {
    if (!first) {
      EXPECT_GT(d.id, last_id) << "table sorted by id";
    }
    first = false;
    last_id = d.id;
    std::size_t base = 0;
    std::size_t all = 0;
    std::size_t last_size = 8;
    for (const auto& f : d.fields) {
      const std::size_t sz = mav::type_size(f.type);
      ASSERT_GT(sz, 0u) << d.name << "." << f.name;
      const std::size_t bytes = sz * (f.array_len > 0 ? f.array_len : 1);
      all += bytes;
      if (!f.extension) {
        base += bytes;
        EXPECT_LE(sz, last_size) << d.name << "." << f.name << ": base fields sorted by type size";
        last_size = sz;
      }
    }
    EXPECT_EQ(base, d.base_len) << d.name;
    EXPECT_EQ(all, d.max_len) << d.name;
    EXPECT_EQ(mav::find_message(d.id), &d);
  }
  EXPECT_EQ(mav::find_message(2), nullptr);
  EXPECT_EQ(mav::find_message(1u << 20), nullptr);
}

template <class M>
std::size_t packed_size() {
  mav::Payload p;
  mav::Writer w(p);
  M{}.pack(w);
  return w.size();
}

TEST(MavlinkTable, EachStructPacksExactlyItsMaximumLength) {
  EXPECT_EQ(packed_size<mav::Heartbeat>(), mav::find_message(mav::Heartbeat::kId)->max_len);
  EXPECT_EQ(packed_size<mav::SysStatus>(), mav::find_message(mav::SysStatus::kId)->max_len);
  EXPECT_EQ(packed_size<mav::Attitude>(), mav::find_message(mav::Attitude::kId)->max_len);
  EXPECT_EQ(packed_size<mav::ManualControl>(), mav::find_message(mav::ManualControl::kId)->max_len);
  EXPECT_EQ(packed_size<mav::CommandLong>(), mav::find_message(mav::CommandLong::kId)->max_len);
  EXPECT_EQ(packed_size<mav::CommandAck>(), mav::find_message(mav::CommandAck::kId)->max_len);
  EXPECT_EQ(packed_size<mav::ScaledPressure2>(), mav::find_message(mav::ScaledPressure2::kId)->max_len);
  EXPECT_EQ(packed_size<mav::Statustext>(), mav::find_message(mav::Statustext::kId)->max_len);
}

TEST(MavlinkEncode, HeaderFieldsAndTruncation) {
  const auto bytes = encode(sample_manual(), {255, 190}, 7);
  ASSERT_EQ(bytes.size(), 10u + 11u + 2u);  // extensions all zero: truncated to the base 11 bytes
  EXPECT_EQ(bytes[0], 0xFD);
  EXPECT_EQ(bytes[1], 11);
  EXPECT_EQ(bytes[2], 0);
  EXPECT_EQ(bytes[4], 7);
  EXPECT_EQ(bytes[5], 255);
  EXPECT_EQ(bytes[6], 190);
  EXPECT_EQ(bytes[7], 69);
  EXPECT_EQ(bytes[8], 0);
  EXPECT_EQ(bytes[9], 0);
  // x = 512 little-endian
  EXPECT_EQ(bytes[10], 0x00);
  EXPECT_EQ(bytes[11], 0x02);

  mav::ManualControl only_x;
  only_x.z = 0;
  only_x.x = 3;
  EXPECT_EQ(encode(only_x)[1], 1);  // trailing zeros cut down to x's low byte
  mav::ManualControl zero;
  zero.z = 0;
  EXPECT_EQ(encode(zero)[1], 1);  // an all-zero payload keeps one byte
  mav::ManualControl ext = sample_manual();
  ext.aux[5] = -2;
  EXPECT_EQ(encode(ext)[1], 30);
}

TEST(MavlinkEncode, SequenceIncrementsAndWraps) {
  mav::Encoder enc({255, 190});
  std::array<std::uint8_t, mav::kMaxFrame> out{};
  for (int i = 0; i < 300; ++i) {
    ASSERT_GT(enc.encode(mav::Heartbeat{}, out), 0u);
    EXPECT_EQ(out[4], static_cast<std::uint8_t>(i));
  }
  EXPECT_EQ(enc.next_seq(), static_cast<std::uint8_t>(300));
}

TEST(MavlinkParse, RoundTripOfEveryMessageWithZeroExtension) {
  mav::Heartbeat hb{2, 12, 3, 129, 4, 3};
  mav::SysStatus st;
  st.voltage_battery = 15500;
  st.current_battery = -1;
  st.battery_remaining = -1;
  st.onboard_control_sensors_health_extended = 0xDEADBEEF;
  mav::Attitude att{123456, 0.1f, -0.2f, 3.0f, 0.01f, -0.02f, 0.5f};
  mav::CommandLong cl;
  cl.param = {1, 2, 3, 4, 5, 6, 7.5f};
  cl.command = 511;
  cl.target_system = 1;
  cl.target_component = 1;
  cl.confirmation = 2;
  mav::CommandAck ack{400, 4, 0, -7, 255, 190};
  mav::ScaledPressure2 sp{99, 1093.5f, 0.25f, 1850, -3};
  mav::Statustext tx;
  tx.severity = 2;
  std::strcpy(tx.text.data(), "Failsafe: pilot input");
  tx.id = 3;

  std::vector<std::uint8_t> stream;
  append(stream, encode(hb, {1, 1}, 1));
  append(stream, encode(st, {1, 1}, 2));
  append(stream, encode(att, {1, 1}, 3));
  append(stream, encode(sample_manual(), {255, 190}, 4));
  append(stream, encode(cl, {255, 190}, 5));
  append(stream, encode(ack, {1, 1}, 6));
  append(stream, encode(sp, {1, 1}, 7));
  append(stream, encode(tx, {1, 1}, 8));
  mav::Parser parser;
  Collect c;
  parser.feed(stream, c);
  parser.end_of_datagram(c);
  ASSERT_EQ(c.frames.size(), 8u);
  EXPECT_TRUE(c.faults.empty());
  for (std::size_t i = 0; i < 8; ++i) EXPECT_EQ(c.frames[i].seq, i + 1);

  const auto hb2 = c.frames[0].as<mav::Heartbeat>();
  EXPECT_EQ(hb2.custom_mode, 2u);
  EXPECT_EQ(hb2.base_mode, 129);
  EXPECT_EQ(c.frames[0].sysid, 1);
  const auto st2 = c.frames[1].as<mav::SysStatus>();
  EXPECT_EQ(st2.voltage_battery, 15500);
  EXPECT_EQ(st2.current_battery, -1);
  EXPECT_EQ(st2.battery_remaining, -1);
  EXPECT_EQ(st2.onboard_control_sensors_health_extended, 0xDEADBEEFu);
  const auto att2 = c.frames[2].as<mav::Attitude>();
  EXPECT_EQ(att2.time_boot_ms, 123456u);
  EXPECT_FLOAT_EQ(att2.pitch, -0.2f);
  EXPECT_FLOAT_EQ(att2.yawspeed, 0.5f);
  const auto mc = c.frames[3].as<mav::ManualControl>();
  EXPECT_EQ(c.frames[3].wire_len, 11);
  EXPECT_EQ(mc.x, 512);
  EXPECT_EQ(mc.y, -300);
  EXPECT_EQ(mc.z, 500);
  EXPECT_EQ(mc.r, -1000);
  EXPECT_EQ(mc.buttons, 0x8001);
  EXPECT_EQ(mc.target, 1);
  EXPECT_EQ(mc.aux[5], 0);  // zero-extended
  const auto cl2 = c.frames[4].as<mav::CommandLong>();
  EXPECT_FLOAT_EQ(cl2.param[6], 7.5f);
  EXPECT_EQ(cl2.command, 511);
  EXPECT_EQ(cl2.confirmation, 2);
  const auto ack2 = c.frames[5].as<mav::CommandAck>();
  EXPECT_EQ(ack2.result, 4);
  EXPECT_EQ(ack2.result_param2, -7);
  EXPECT_EQ(ack2.target_component, 190);
  const auto sp2 = c.frames[6].as<mav::ScaledPressure2>();
  EXPECT_FLOAT_EQ(sp2.press_abs, 1093.5f);
  EXPECT_EQ(sp2.temperature_press_diff, -3);
  const auto tx2 = c.frames[7].as<mav::Statustext>();
  EXPECT_STREQ(tx2.text.data(), "Failsafe: pilot input");
  EXPECT_EQ(tx2.id, 3);
}

TEST(MavlinkParse, V1FrameIsDecoded) {
  // Build a v1 HEARTBEAT by hand: STX 0xFE, len 9, seq, sys, comp, msgid, payload, CRC.
  mav::Heartbeat hb{19, 12, 3, 0, 3, 3};
  mav::Payload p;
  mav::Writer w(p);
  hb.pack(w);
  std::vector<std::uint8_t> f = {0xFE, 9, 42, 1, 1, 0};
  f.insert(f.end(), p.begin(), p.begin() + 9);
  std::uint16_t crc =
      mav::crc_accumulate(std::span<const std::uint8_t>(f.data() + 1, f.size() - 1), mav::kCrcInit);
  crc = mav::crc_accumulate(std::uint8_t{50}, crc);
  f.push_back(static_cast<std::uint8_t>(crc & 0xFF));
  f.push_back(static_cast<std::uint8_t>(crc >> 8));
  mav::Parser parser;
  Collect c;
  parser.feed(f, c);
  ASSERT_EQ(c.frames.size(), 1u);
  EXPECT_EQ(c.frames[0].version, 1);
  EXPECT_EQ(c.frames[0].seq, 42);
  EXPECT_EQ(c.frames[0].as<mav::Heartbeat>().custom_mode, 19u);
}

TEST(MavlinkParse, GarbageAndCorruptFramesAreRejectedAndTheNextFrameIsFound) {
  const auto good = encode(sample_manual());
  std::vector<std::uint8_t> stream = {0x00, 0x11, 0x22};  // garbage
  append(stream, good);
  auto bad_crc = good;
  bad_crc[12] ^= 0x40;  // a payload bit flipped
  append(stream, bad_crc);
  append(stream, good);
  stream.push_back(0xFD);  // a fake start byte right before a real frame
  stream.push_back(0x05);
  append(stream, good);
  mav::Parser parser;
  Collect c;
  parser.feed(stream, c);
  parser.end_of_datagram(c);
  EXPECT_EQ(c.frames.size(), 3u);
  EXPECT_EQ(c.count(mav::ParseError::kBadCrc), 1u);  // the flipped frame; the fake start is garbage
  EXPECT_GE(c.count(mav::ParseError::kGarbage), 1u);
  EXPECT_EQ(parser.buffered(), 0u);
}

TEST(MavlinkParse, WrongCrcExtraIsABadCrc) {
  // A frame whose CRC was computed with another CRC_EXTRA (a wrong message definition).
  auto f = encode(sample_manual());
  reseal(f, 244);
  mav::Parser parser;
  Collect c;
  parser.feed(f, c);
  parser.end_of_datagram(c);
  EXPECT_TRUE(c.frames.empty());
  EXPECT_EQ(c.count(mav::ParseError::kBadCrc), 1u);
}

TEST(MavlinkParse, UnknownMessageIsSkippedWholeAndReported) {
  // SERVO_OUTPUT_RAW (36) is not ours: skipped with its bytes, the next frame still parses.
  std::vector<std::uint8_t> unknown = {0xFD, 4, 0, 0, 9, 1, 1, 36, 0, 0, 0xFD, 0xFD, 0xFD, 0xFD, 0x12, 0x34};
  std::vector<std::uint8_t> stream = unknown;
  append(stream, encode(sample_manual()));
  mav::Parser parser;
  Collect c;
  parser.feed(stream, c);
  ASSERT_EQ(c.frames.size(), 1u);
  EXPECT_EQ(c.count(mav::ParseError::kUnknownMessage), 1u);
  EXPECT_EQ(c.faults.front().msgid, 36u);
  EXPECT_EQ(c.faults.front().sysid, 1);
}

TEST(MavlinkParse, SignedFrameIsRejectedClearly) {
  auto f = encode(sample_manual());
  f[2] = mav::kIncompatSigned;
  reseal(f, 243);
  f.insert(f.end(), 13, 0xAB);  // link id, timestamp, signature
  append(f, encode(sample_manual()));
  mav::Parser parser;
  Collect c;
  parser.feed(f, c);
  EXPECT_EQ(c.frames.size(), 1u);  // only the unsigned one
  EXPECT_EQ(c.count(mav::ParseError::kSigned), 1u);
  EXPECT_STREQ(mav::to_string(mav::ParseError::kSigned), "signed_frame_rejected");
}

TEST(MavlinkParse, UnknownIncompatFlagsAreRejected) {
  auto f = encode(sample_manual());
  f[2] = 0x02;
  reseal(f, 243);
  mav::Parser parser;
  Collect c;
  parser.feed(f, c);
  EXPECT_TRUE(c.frames.empty());
  EXPECT_EQ(c.count(mav::ParseError::kIncompatibleFlags), 1u);
}

TEST(MavlinkParse, OversizedPayloadIsRejected) {
  // HEARTBEAT declaring 40 payload bytes (its maximum is 9), CRC made valid.
  std::vector<std::uint8_t> f = {0xFD, 40, 0, 0, 0, 1, 1, 0, 0, 0};
  f.insert(f.end(), 40, 0x01);
  std::uint16_t crc =
      mav::crc_accumulate(std::span<const std::uint8_t>(f.data() + 1, f.size() - 1), mav::kCrcInit);
  crc = mav::crc_accumulate(std::uint8_t{50}, crc);
  f.push_back(static_cast<std::uint8_t>(crc & 0xFF));
  f.push_back(static_cast<std::uint8_t>(crc >> 8));
  mav::Parser parser;
  Collect c;
  parser.feed(f, c);
  parser.end_of_datagram(c);
  EXPECT_TRUE(c.frames.empty());
  EXPECT_EQ(c.count(mav::ParseError::kOversized), 1u);
}

TEST(MavlinkParse, TruncatedDatagramIsReportedAndAFrameBehindAFakeStartIsFound) {
  const auto good = encode(sample_manual());
  std::vector<std::uint8_t> d1(good.begin(), good.begin() + 15);  // cut inside the payload
  mav::Parser parser;
  Collect c;
  parser.feed(d1, c);
  parser.end_of_datagram(c);
  EXPECT_EQ(c.count(mav::ParseError::kTruncated), 1u);
  EXPECT_EQ(parser.buffered(), 0u);
  EXPECT_TRUE(c.frames.empty());

  // A start byte with a large length, then a real frame that ends the datagram.
  std::vector<std::uint8_t> d2 = {0xFD, 200, 0};
  append(d2, good);
  parser.feed(d2, c);
  EXPECT_TRUE(c.frames.empty());  // still waiting for 200 bytes
  parser.end_of_datagram(c);
  EXPECT_EQ(c.frames.size(), 1u);
  EXPECT_EQ(c.count(mav::ParseError::kTruncated), 2u);
}

TEST(MavlinkParse, ByteAtATimeEqualsWholeBuffer) {
  std::vector<std::uint8_t> stream;
  for (int i = 0; i < 20; ++i)
    append(stream, encode(sample_manual(), {255, 190}, static_cast<std::uint8_t>(i)));
  mav::Parser parser;
  Collect c;
  for (const std::uint8_t b : stream) parser.feed(std::span<const std::uint8_t>(&b, 1), c);
  EXPECT_EQ(c.frames.size(), 20u);
  EXPECT_TRUE(c.faults.empty());
}

TEST(MavlinkParse, RandomNoiseBetweenFramesNeverLosesMoreThanTheFrameItHits) {
  // Frames separated by random noise without start bytes are all found; noise with start
  // bytes may cost at most the frame it overlaps. The buffer never exceeds one frame.
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> byte(0, 255);
  std::vector<std::uint8_t> stream;
  const int n = 500;
  for (int i = 0; i < n; ++i) {
    const int noise = byte(rng) % 40;
    for (int k = 0; k < noise; ++k) {
      auto b = static_cast<std::uint8_t>(byte(rng));
      if (b == 0xFD || b == 0xFE) b = 0x00;
      stream.push_back(b);
    }
    append(stream, encode(sample_manual(), {255, 190}, static_cast<std::uint8_t>(i)));
  }
  mav::Parser parser;
  Collect c;
  parser.feed(stream, c);
  EXPECT_EQ(c.frames.size(), static_cast<std::size_t>(n));
  EXPECT_EQ(c.count(mav::ParseError::kBadCrc), 0u);

  // Now with start bytes in the noise.
  std::vector<std::uint8_t> noisy;
  for (int i = 0; i < n; ++i) {
    const int noise = byte(rng) % 40;
    for (int k = 0; k < noise; ++k) noisy.push_back(static_cast<std::uint8_t>(byte(rng)));
    append(noisy, encode(sample_manual(), {255, 190}, static_cast<std::uint8_t>(i)));
  }
  mav::Parser p2;
  Collect c2;
  std::size_t max_buffered = 0;
  for (std::size_t i = 0; i < noisy.size(); i += 7) {
    const std::size_t k = std::min<std::size_t>(7, noisy.size() - i);
    p2.feed(std::span<const std::uint8_t>(noisy.data() + i, k), c2);
    max_buffered = std::max(max_buffered, p2.buffered());
  }
  p2.end_of_datagram(c2);
  EXPECT_LE(max_buffered, mav::kMaxFrame + 1);
  EXPECT_GE(c2.frames.size(), static_cast<std::size_t>(n * 9 / 10));
  for (const auto& f : c2.frames) EXPECT_EQ(f.msgid, mav::ManualControl::kId);
}
