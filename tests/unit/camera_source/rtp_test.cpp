#include "services/camera_source/core/rtp.hpp"

#include <gtest/gtest.h>

#include <vector>

using namespace cohelm::camera_source;

namespace {
std::vector<std::uint8_t> rtp(std::uint8_t pt, bool marker, std::vector<std::uint8_t> payload) {
  const std::uint8_t header[12] = {0x80, static_cast<std::uint8_t>(pt | (marker ? 0x80 : 0)),
                                   0x12, 0x34,
                                   0,    0,
                                   0x0b, 0xb8,
                                   0xde, 0xad,
                                   0xbe, 0xef};
  std::vector<std::uint8_t> p(12 + payload.size());
  for (std::size_t i = 0; i < 12; ++i) p[i] = header[i];
  for (std::size_t i = 0; i < payload.size(); ++i) p[12 + i] = payload[i];
  return p;
}
}  // namespace

TEST(Rtp, ReadsTheHeaderAndSingleNalUnits) {
  const auto r = inspect_rtp(rtp(96, true, {0x65, 1, 2, 3}), 96);
  ASSERT_TRUE(r.valid) << r.why;
  EXPECT_TRUE(r.marker);
  EXPECT_EQ(r.seq, 0x1234);
  EXPECT_EQ(r.timestamp, 3000u);
  EXPECT_EQ(r.ssrc, 0xdeadbeefu);
  EXPECT_TRUE(r.has_idr);
  EXPECT_FALSE(r.has_sps);
  EXPECT_TRUE(inspect_rtp(rtp(96, false, {0x67, 0x42}), 96).has_sps);
  EXPECT_TRUE(inspect_rtp(rtp(96, false, {0x68, 0xce}), 96).has_pps);
}

TEST(Rtp, ReadsStapAAndFuA) {
  // STAP-A with an SPS (2 bytes) and a PPS (2 bytes).
  const auto s = inspect_rtp(rtp(96, false, {0x78, 0, 2, 0x67, 0x42, 0, 2, 0x68, 0xce}), 96);
  ASSERT_TRUE(s.valid) << s.why;
  EXPECT_TRUE(s.has_sps);
  EXPECT_TRUE(s.has_pps);
  EXPECT_FALSE(inspect_rtp(rtp(96, false, {0x78, 0, 9, 0x67, 0x42}), 96).valid);  // truncated
  // FU-A: the start fragment names the NAL type, later fragments do not.
  const auto start = inspect_rtp(rtp(96, false, {0x7c, 0x85, 1, 2}), 96);
  ASSERT_TRUE(start.valid);
  EXPECT_TRUE(start.has_idr);
  const auto mid = inspect_rtp(rtp(96, true, {0x7c, 0x45, 1, 2}), 96);
  ASSERT_TRUE(mid.valid);
  EXPECT_FALSE(mid.has_idr);
}

TEST(Rtp, RefusesWhatIsNotOurStream) {
  EXPECT_FALSE(inspect_rtp(std::vector<std::uint8_t>(5, 0x80), 96).valid);  // short
  EXPECT_FALSE(inspect_rtp(rtp(97, false, {0x65, 1}), 96).valid);           // other PT
  auto v1 = rtp(96, false, {0x65, 1});
  v1[0] = 0x40;
  EXPECT_FALSE(inspect_rtp(v1, 96).valid);                         // version 1
  EXPECT_FALSE(inspect_rtp(rtp(96, false, {0xe5, 1}), 96).valid);  // forbidden bit
  EXPECT_FALSE(inspect_rtp(rtp(96, false, {0x79, 1}), 96).valid);  // STAP-B
  auto ext = rtp(96, false, {0x65});
  ext[0] |= 0x10;  // extension past the end
  EXPECT_FALSE(inspect_rtp(ext, 96).valid);
  auto pad = rtp(96, false, {0x65, 1, 2, 40});
  pad[0] |= 0x20;  // padding longer than the packet
  EXPECT_FALSE(inspect_rtp(pad, 96).valid);
  std::vector<std::uint8_t> noise(1200);
  for (std::size_t i = 0; i < noise.size(); ++i) noise[i] = static_cast<std::uint8_t>(i * 37 + 11);
  const auto n = inspect_rtp(noise, 96);
  EXPECT_FALSE(n.valid);
  EXPECT_STRNE(n.why, "");
}
