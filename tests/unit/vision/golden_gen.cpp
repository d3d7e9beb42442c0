// Writes the golden frames of tests/data/vision: a handful of u_path views rendered by the
// simulator's renderer (JPEG as vehicle_io sends them) with their ground truth and what the
// vision core measured when they were made. Run it only to refresh the goldens, then
// review the diff of golden.json:  vision_golden_gen <repo>/tests/data/vision
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "common/scenario/scenario.hpp"
#include "services/vehicle_io/core/render/renderer.hpp"
#include "services/vision/core/vision_pipeline.hpp"
#include "test_support.hpp"

namespace {

using cohelm::vision::test::kDeg;

struct Shot {
  const char* name;
  double s_m, e2_m, e3_deg;
};

}  // namespace

int main(int argc, char** argv) {
  using namespace cohelm;
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s <output dir>\n", argv[0]);
    return 2;
  }
  const std::string dir = argv[1];
  const scenario::Scenario sc = scenario::load_scenario(scenario::find_scenario("u_path"));
  const geometry::CameraModel cam = vision::test::default_camera();
  const vehicle_io::SurfaceRenderer renderer(sc, cam, vehicle_io::RenderOptions{});
  vision::VisionConfig cfg;
  cfg.tape.tape_width_m = sc.tape_width_m;
  cfg.tape.colour = vision::TapeColour::from_bgr(sc.colours.tape.b, sc.colours.tape.g, sc.colours.tape.r);
  const std::vector<Shot> shots = {
      {"straight_centred", 0.8, 0.0, 0.0},   {"straight_offset", 2.5, 0.3, -30.0},
      {"arc1_middle", 3.95, -0.15, 20.0},    {"gap_a", 1.75, 0.1, 10.0},
      {"tag0_ahead", 3.25, 0.05, 0.0},       {"out_of_view", 6.5, 0.575, 0.0},
      {"arc2_heading40", 5.35, 0.25, -40.0},
  };
  nlohmann::json root;
  root["scenario"] = "u_path";
  root["camera"] = {{"width_px", cam.width_px}, {"height_px", cam.height_px}, {"hfov_deg", 80.0}};
  root["h_m"] = vision::test::kH;
  root["jpeg_quality"] = 90;
  std::uint64_t seed = 100;
  for (const Shot& shot : shots) {
    const geometry::Pose2 q = vision::test::pose_for(sc.path, shot.s_m, shot.e2_m, shot.e3_deg * kDeg);
    const scenario::Truth tr = sc.truth(q);
    cv::Mat img;
    renderer.render(q, vision::test::kH, seed++, img);
    std::vector<std::uint8_t> jpg;
    if (!vehicle_io::encode_jpeg(img, 90, jpg)) return 1;
    const std::string file = std::string(shot.name) + ".jpg";
    std::ofstream(dir + "/" + file, std::ios::binary)
        .write(reinterpret_cast<const char*>(jpg.data()), static_cast<std::streamsize>(jpg.size()));
    vision::VisionPipeline pipe(cfg);
    const vision::Observation o = pipe.process(vision::test::jpeg_view(jpg), cam, vision::test::kH, {}, 0);
    root["frames"].push_back({
        {"file", file},
        {"pose", {q.x, q.y, q.theta}},
        {"truth",
         {{"s_m", tr.s_m},
          {"e2_m", tr.e2_m},
          {"e3_rad", tr.e3_rad},
          {"rho_1_m", tr.rho_1_m},
          {"in_gap", tr.in_gap}}},
        {"measured",
         {{"status", std::string(vision::to_string(o.status))},
          {"e2_m", o.e2_m},
          {"e3_rad", o.e3_rad},
          {"rho_fit_1_m", o.rho_fit_1_m},
          {"tag_ids", o.tag_ids}}},
    });
    std::printf("%-18s %-14s e2 %+.4f (truth %+.4f) e3 %+.4f (truth %+.4f)\n", shot.name,
                std::string(vision::to_string(o.status)).c_str(), o.e2_m, tr.e2_m, o.e3_rad, tr.e3_rad);
  }
  std::ofstream(dir + "/golden.json") << root.dump(2) << "\n";
  return 0;
}
