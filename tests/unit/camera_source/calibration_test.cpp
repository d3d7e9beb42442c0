#include "services/camera_source/core/calibration.hpp"

#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "services/camera_source/core/frame_pipe.hpp"

using namespace cohelm::camera_source;

namespace {
const char* kGood = R"(
camera: "test"
width_px: 640
height_px: 480
fx_px: 400
fy_px: 401
cx_px: 320.5
cy_px: 240
distortion: [0.1, -0.01, 0, 0]
offset_xi_m: 0.12
offset_eta_m: -0.01
)";

std::string expect_error(const std::string& text) {
  try {
    parse_calibration(text, "f.yaml");
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  ADD_FAILURE() << "accepted: " << text;
  return {};
}
}  // namespace

TEST(Calibration, ParsesEveryKey) {
  const Calibration c = parse_calibration(kGood, "f.yaml");
  EXPECT_EQ(c.name, "test");
  EXPECT_EQ(c.model.width_px, 640);
  EXPECT_EQ(c.model.height_px, 480);
  EXPECT_DOUBLE_EQ(c.model.fx_px, 400);
  EXPECT_DOUBLE_EQ(c.model.fy_px, 401);
  EXPECT_DOUBLE_EQ(c.model.cx_px, 320.5);
  EXPECT_DOUBLE_EQ(c.model.cy_px, 240);
  EXPECT_DOUBLE_EQ(c.distortion[0], 0.1);
  EXPECT_DOUBLE_EQ(c.distortion[4], 0.0);
  EXPECT_TRUE(c.has_distortion());
  EXPECT_DOUBLE_EQ(c.model.offset_body_m.x, 0.12);
  EXPECT_DOUBLE_EQ(c.model.offset_body_m.y, -0.01);
}

TEST(Calibration, DefaultsPrincipalPointToTheCentreAndNoDistortion) {
  const Calibration c = parse_calibration("width_px: 640\nheight_px: 480\nfx_px: 400\nfy_px: 400\n", "f");
  EXPECT_DOUBLE_EQ(c.model.cx_px, 319.5);
  EXPECT_DOUBLE_EQ(c.model.cy_px, 239.5);
  EXPECT_FALSE(c.has_distortion());
}

TEST(Calibration, RejectsBadFilesNamingTheKey) {
  EXPECT_NE(expect_error("width_px: 640\nheight_px: 480\nfy_px: 400\n").find("f.yaml: fx_px: missing"),
            std::string::npos);
  EXPECT_NE(expect_error("width_px: 640\nheight_px: 480\nfx_px: -4\nfy_px: 400\n").find("fx_px"),
            std::string::npos);
  EXPECT_NE(expect_error("width_px: 64.5\nheight_px: 480\nfx_px: 4\nfy_px: 400\n").find("width_px"),
            std::string::npos);
  EXPECT_NE(expect_error("width_px: 640\nheight_px: 480\nfx_px: 4\nfy_px: 4\ncx_px: 700\n").find("cx_px"),
            std::string::npos);
  EXPECT_NE(expect_error("width_px: 640\nheight_px: 480\nfx_px: 4\nfy_px: 4\nfocal: 3\n")
                .find("focal: unknown key"),
            std::string::npos);
  EXPECT_NE(expect_error("width_px: 640\nheight_px: 480\nfx_px: 4\nfy_px: 4\ndistortion: [1, 2]\n")
                .find("distortion"),
            std::string::npos);
  EXPECT_NE(expect_error("width_px: 640\nheight_px: 480\nfx_px: x\nfy_px: 4\n").find("not a number"),
            std::string::npos);
  EXPECT_NE(expect_error("[1, 2").find("not YAML"), std::string::npos);
  EXPECT_NE(expect_error("- 1\n").find("mapping"), std::string::npos);
  EXPECT_NE(
      expect_error("width_px: 640\nheight_px: 480\nfx_px: 4\nfy_px: 4\noffset_xi_m: 3\n").find("offset_xi_m"),
      std::string::npos);
}

TEST(Calibration, ScalesToTheSameAspectAndRefusesAnother) {
  const Calibration c = parse_calibration(kGood, "f.yaml");
  const auto same = for_frame_size(c, 640, 480);
  ASSERT_TRUE(same);
  EXPECT_DOUBLE_EQ(same->model.fx_px, 400);
  const auto half = for_frame_size(c, 320, 240);
  ASSERT_TRUE(half);
  EXPECT_EQ(half->model.width_px, 320);
  EXPECT_DOUBLE_EQ(half->model.fx_px, 200);
  EXPECT_DOUBLE_EQ(half->model.fy_px, 200.5);
  EXPECT_DOUBLE_EQ(half->model.cx_px, (320.5 + 0.5) / 2 - 0.5);
  EXPECT_DOUBLE_EQ(half->model.offset_body_m.x, 0.12);
  EXPECT_FALSE(for_frame_size(c, 640, 360));  // 16:9 from a 4:3 calibration: a crop
  EXPECT_FALSE(for_frame_size(c, 0, 480));
  EXPECT_NE(cohelm::geometry::intrinsics_id(same->model), cohelm::geometry::intrinsics_id(half->model));
}

TEST(Calibration, TheShippedFilesLoad) {
  for (const char* name : {"bluerov2_lowlight", "ardusub_sim"}) {
    SCOPED_TRACE(name);
    const char* src = std::getenv("COHELM_SOURCE_DIR");
    ASSERT_NE(src, nullptr);
    std::ifstream f(std::string(src) + "/deploy/camera/" + name + ".yaml");
    ASSERT_TRUE(f.good());
    std::stringstream ss;
    ss << f.rdbuf();
    const Calibration c = parse_calibration(ss.str(), name);
    EXPECT_GT(c.model.fx_px, 100.0);
  }
}

TEST(FramePipe, ReassemblesFramesSplitAnywhereAndRefusesBadHeaders) {
  std::vector<std::uint8_t> stream;
  for (std::uint32_t i = 0; i < 3; ++i) {
    std::uint8_t h[kFrameHeaderBytes];
    encode_header({4, 2 + i, 1000 + static_cast<std::int64_t>(i)}, h);
    stream.insert(stream.end(), h, h + kFrameHeaderBytes);
    for (std::uint32_t k = 0; k < 4 * (2 + i) * 3; ++k) stream.push_back(static_cast<std::uint8_t>(i + k));
  }
  for (std::size_t chunk : {1u, 7u, 100u, 100000u}) {
    FrameAssembler a;
    for (std::size_t off = 0; off < stream.size(); off += chunk)
      a.feed(std::span<const std::uint8_t>(stream.data() + off, std::min(chunk, stream.size() - off)));
    FrameHeader h;
    std::vector<std::uint8_t> px;
    for (std::uint32_t i = 0; i < 3; ++i) {
      ASSERT_TRUE(a.take(h, px)) << chunk;
      EXPECT_EQ(h.width, 4u);
      EXPECT_EQ(h.height, 2 + i);
      EXPECT_EQ(h.stamp_ns, 1000 + static_cast<std::int64_t>(i));
      ASSERT_EQ(px.size(), 4u * (2 + i) * 3);
      EXPECT_EQ(px[5], static_cast<std::uint8_t>(i + 5));
    }
    EXPECT_FALSE(a.take(h, px));
    EXPECT_TRUE(a.error().empty());
  }
  FrameAssembler a;
  a.feed(stream);
  EXPECT_EQ(a.drop_all_but_newest(), 2u);
  FrameHeader h;
  std::vector<std::uint8_t> px;
  ASSERT_TRUE(a.take(h, px));
  EXPECT_EQ(h.height, 4u);

  FrameAssembler bad;
  std::vector<std::uint8_t> junk(64, 0xab);
  EXPECT_EQ(bad.feed(junk), 0u);
  EXPECT_FALSE(bad.error().empty());
  std::uint8_t huge[kFrameHeaderBytes];
  encode_header({100000, 2, 0}, huge);
  FrameAssembler big;
  big.feed(std::span<const std::uint8_t>(huge, kFrameHeaderBytes));
  EXPECT_FALSE(big.error().empty());
}
