// Golden frames (tests/data/vision, made by golden_gen.cpp): stored JPEGs of the u_path
// renderer with their ground truth and the outputs recorded when they were made. The
// status must match; e2/e3 must be within tolerance of the truth and of the recording.
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "services/vision/core/vision_pipeline.hpp"
#include "test_support.hpp"

namespace cohelm::vision {
namespace {

const std::string kDir = std::string(COHELM_TEST_SOURCE_DIR) + "/tests/data/vision";

std::vector<std::uint8_t> read_file(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>()};
}

TEST(Golden, StoredFramesGiveTheRecordedObservations) {
  std::ifstream f(kDir + "/golden.json");
  ASSERT_TRUE(f.good()) << kDir;
  const nlohmann::json root = nlohmann::json::parse(f);
  const geometry::CameraModel cam = test::default_camera();
  ASSERT_EQ(root["camera"]["width_px"].get<int>(), cam.width_px);
  const double h = root["h_m"].get<double>();
  VisionConfig cfg;
  cfg.tape.colour = TapeColour::from_bgr(40, 40, 210);  // u_path's tape
  int ok = 0;
  ASSERT_GE(root["frames"].size(), 5u);
  for (const nlohmann::json& fr : root["frames"]) {
    const std::string file = fr["file"].get<std::string>();
    SCOPED_TRACE(file);
    const std::vector<std::uint8_t> jpg = read_file(kDir + "/" + file);
    ASSERT_FALSE(jpg.empty());
    VisionPipeline pipe(cfg);
    const Observation o = pipe.process(test::jpeg_view(jpg), cam, h, {}, 0);
    const nlohmann::json& rec = fr["measured"];
    const nlohmann::json& truth = fr["truth"];
    EXPECT_EQ(std::string(to_string(o.status)), rec["status"].get<std::string>()) << o.reason;
    EXPECT_EQ(o.tag_ids, rec["tag_ids"].get<std::vector<int>>());
    if (truth["in_gap"].get<bool>()) {
      EXPECT_FALSE(o.valid);
    }
    if (!o.valid) continue;
    ++ok;
    EXPECT_NEAR(o.e2_m, truth["e2_m"].get<double>(), 3e-3);
    EXPECT_NEAR(o.e3_rad, truth["e3_rad"].get<double>(), 0.5 * test::kDeg);
    EXPECT_NEAR(o.e2_m, rec["e2_m"].get<double>(), 1e-3);
    EXPECT_NEAR(o.e3_rad, rec["e3_rad"].get<double>(), 0.2 * test::kDeg);
    EXPECT_NEAR(o.rho_fit_1_m, rec["rho_fit_1_m"].get<double>(), 0.1);
  }
  EXPECT_GE(ok, 4);
}

}  // namespace
}  // namespace cohelm::vision
