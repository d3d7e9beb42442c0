// Accuracy against ground truth on frames of the simulator's renderer over the paper's
// U path (deploy/scenarios/u_path.yaml), JPEG-coded as vehicle_io sends them.
//
// Envelope: lateral errors up to 0.4 m, heading errors up to 45 deg, on the straights and
// on both arcs. Truth: scenario::Scenario::truth() at the reference point (the lateral-
// axis crossing, frames.hpp). The band at gap edges (and at the ends of the path) where
// either answer is accepted: kEdgeBandM = 5 cm of arc length.
#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "common/scenario/scenario.hpp"
#include "services/vehicle_io/core/render/renderer.hpp"
#include "services/vision/core/vision_pipeline.hpp"
#include "test_support.hpp"

namespace cohelm::vision {
namespace {

using test::kDeg;

constexpr double kEdgeBandM = 0.05;
constexpr int kJpegQuality = 85;

struct Rig {
  scenario::Scenario sc = scenario::load_scenario(scenario::find_scenario("u_path"));
  geometry::CameraModel cam = test::default_camera({0.05, 0.0});
  vehicle_io::SurfaceRenderer renderer;
  TagTable tags;
  VisionConfig cfg;
  int jpeg_quality = kJpegQuality;

  explicit Rig(const vehicle_io::RenderOptions& opt = {}) : renderer(sc, cam, opt) {
    for (const scenario::Tag& t : sc.tags) tags.tags.push_back({t.id, t.curvature_after_1_m});
    cfg.tape.tape_width_m = sc.tape_width_m;
    cfg.tape.colour = TapeColour::from_bgr(sc.colours.tape.b, sc.colours.tape.g, sc.colours.tape.r);
  }

  // Arc-length distance to the nearest gap edge or path end.
  double edge_distance(double s) const {
    double d = std::min(s, sc.path.length() - s);
    for (const scenario::Gap& g : sc.gaps)
      d = std::min({d, std::abs(s - g.s_start_m), std::abs(s - g.s_end_m)});
    return d;
  }

  Observation look(VisionPipeline& pipe, const geometry::Pose2& q, double h, std::uint64_t seed,
                   std::int64_t t_ns) const {
    cv::Mat img;
    renderer.render(q, h, seed, img);
    std::vector<std::uint8_t> jpg;
    EXPECT_TRUE(vehicle_io::encode_jpeg(img, jpeg_quality, jpg));
    return pipe.process(FrameView{jpg, Encoding::kJpeg, cam.width_px, cam.height_px}, cam, h, tags, t_ns);
  }
};

struct Stats {
  double ss2 = 0.0, ss3 = 0.0, max2 = 0.0, max3 = 0.0;
  int valid = 0, path = 0, path_valid = 0, gap = 0, gap_valid = 0;
  void add(const Observation& o, const scenario::Truth& tr, double edge) {
    if (o.valid) {
      const double d2 = o.e2_m - tr.e2_m;
      const double d3 = geometry::wrap_pi(o.e3_rad - tr.e3_rad);
      ss2 += d2 * d2;
      ss3 += d3 * d3;
      max2 = std::max(max2, std::abs(d2));
      max3 = std::max(max3, std::abs(d3));
      ++valid;
    }
    if (edge < kEdgeBandM) return;
    if (tr.in_gap) {
      ++gap;
      gap_valid += o.valid ? 1 : 0;
    } else {
      ++path;
      path_valid += o.valid ? 1 : 0;
    }
  }
  double rms2() const { return std::sqrt(ss2 / std::max(1, valid)); }
  double rms3() const { return std::sqrt(ss3 / std::max(1, valid)); }
};

TEST(UPathAccuracy, RandomPosesOverTheEnvelope) {
  const Rig rig;
  VisionPipeline pipe(rig.cfg);
  std::mt19937 rng(2024);
  std::uniform_real_distribution<double> us(0.0, rig.sc.path.length());
  std::uniform_real_distribution<double> u2(-0.4, 0.4);
  std::uniform_real_distribution<double> u3(-45.0, 45.0);
  std::uniform_real_distribution<double> uh(0.6, 0.8);
  Stats st;
  for (int i = 0; i < 500; ++i) {
    // Gap frames are rare under uniform s; every fourth frame is drawn inside a gap.
    double s = us(rng);
    if (i % 4 == 0) {
      const scenario::Gap& g = rig.sc.gaps[static_cast<std::size_t>(i / 4) % rig.sc.gaps.size()];
      s = g.s_start_m + (g.s_end_m - g.s_start_m) * (0.5 + 0.5 * std::sin(i * 1.7));
    }
    const double e2 = u2(rng);
    const double e3 = u3(rng) * kDeg;
    const double h = uh(rng);
    const geometry::Pose2 q = test::pose_for(rig.sc.path, s, e2, e3, rig.cam.offset_body_m);
    const scenario::Truth tr = rig.sc.truth(test::reference_pose(q, rig.cam.offset_body_m));
    // Frames 10 s apart: no direction prior carries over between unrelated poses.
    const Observation o = rig.look(pipe, q, h, static_cast<std::uint64_t>(i), i * 10'000'000'000LL);
    st.add(o, tr, rig.edge_distance(tr.s_m));
    if (o.valid && std::abs(o.e2_m - tr.e2_m) > 0.01) {
      ADD_FAILURE() << "s " << tr.s_m << " e2 " << tr.e2_m << " e3 " << tr.e3_rad << ": e2 " << o.e2_m;
    }
  }
  std::printf(
      "u_path random poses: %d valid, e2 RMS %.2f mm (max %.2f), e3 RMS %.3f deg (max %.3f); "
      "path frames valid %d/%d, gap frames valid %d/%d\n",
      st.valid, 1e3 * st.rms2(), 1e3 * st.max2, st.rms3() / kDeg, st.max3 / kDeg, st.path_valid, st.path,
      st.gap_valid, st.gap);
  EXPECT_LT(st.rms2(), 0.01);
  EXPECT_LT(st.rms3(), 1.0 * kDeg);
  // Measured: 0.05 mm and 0.13 deg (issue 13: edges refined on the interpolated colour, the
  // tape on the half-size decode; before: 0.12 mm and 0.18 deg); the requirement above, a
  // regression guard here.
  EXPECT_LT(st.rms2(), 0.0005);
  EXPECT_LT(st.rms3(), 0.3 * kDeg);
  ASSERT_GT(st.path, 300);
  ASSERT_GT(st.gap, 80);
  EXPECT_GE(st.path_valid, 0.99 * st.path);
  EXPECT_EQ(st.gap_valid, 0);
}

// Harsher camera: 4x the noise, 2.5x the blur, 3.5x the lighting variation, JPEG q60.
// Measured: e2 RMS 0.09 mm, e3 RMS 0.08 deg, every path frame valid (before issue 13: 0.14 mm,
// 0.10 deg).
TEST(UPathAccuracy, HoldsUnderNoiseBlurLightingAndCoarseJpeg) {
  vehicle_io::RenderOptions opt;
  opt.noise_sigma = 8.0;
  opt.blur_sigma_px = 1.5;
  opt.brightness_variation = 0.35;
  Rig rig(opt);
  rig.jpeg_quality = 60;
  VisionPipeline pipe(rig.cfg);
  std::mt19937 rng(99);
  std::uniform_real_distribution<double> us(0.0, rig.sc.path.length());
  std::uniform_real_distribution<double> u2(-0.4, 0.4);
  std::uniform_real_distribution<double> u3(-45.0, 45.0);
  Stats st;
  for (int i = 0; i < 150; ++i) {
    const geometry::Pose2 q =
        test::pose_for(rig.sc.path, us(rng), u2(rng), u3(rng) * kDeg, rig.cam.offset_body_m);
    const scenario::Truth tr = rig.sc.truth(test::reference_pose(q, rig.cam.offset_body_m));
    st.add(rig.look(pipe, q, 0.7, static_cast<std::uint64_t>(i), i * 10'000'000'000LL), tr,
           rig.edge_distance(tr.s_m));
  }
  std::printf("u_path harsh camera: %d valid, e2 RMS %.2f mm, e3 RMS %.3f deg; path frames valid %d/%d\n",
              st.valid, 1e3 * st.rms2(), st.rms3() / kDeg, st.path_valid, st.path);
  EXPECT_LT(st.rms2(), 0.01);
  EXPECT_LT(st.rms3(), 1.0 * kDeg);
  ASSERT_GT(st.path, 100);
  EXPECT_GE(st.path_valid, 0.99 * st.path);
  EXPECT_EQ(st.gap_valid, 0);
}

TEST(UPathAccuracy, DriveAlongWithTagsGivesTheArcCurvature) {
  const Rig rig;
  VisionPipeline pipe(rig.cfg);
  Stats st;
  int arc = 0, arc_ok = 0;
  std::uint64_t seed = 7;
  std::int64_t t_ns = 0;
  const double ds = 0.015;  // 0.23 m/s at 15 Hz
  for (double s = 0.05; s < rig.sc.goal_s_m; s += ds) {
    const double e2 = 0.15 * std::sin(2.1 * s);
    const double e3 = 20.0 * kDeg * std::sin(1.3 * s + 0.5);
    const geometry::Pose2 q = test::pose_for(rig.sc.path, s, e2, e3, rig.cam.offset_body_m);
    const scenario::Truth tr = rig.sc.truth(test::reference_pose(q, rig.cam.offset_body_m));
    const Observation o = rig.look(pipe, q, 0.7, seed++, t_ns);
    t_ns += 66'666'667;
    st.add(o, tr, rig.edge_distance(tr.s_m));
    // Arc frames: curvature from the tags, outside kEdgeBandM of the arc's ends (where
    // the switch happens within about a frame step of the tag).
    const geometry::Segment& sg = rig.sc.path.segments()[tr.segment];
    const bool inner = tr.s_m - sg.s0_m > kEdgeBandM && sg.s0_m + sg.length_m - tr.s_m > kEdgeBandM;
    if (o.valid && tr.rho_1_m != 0.0 && inner) {
      ++arc;
      const bool ok =
          o.rho_1_m * tr.rho_1_m > 0.0 && std::abs(o.rho_1_m - tr.rho_1_m) <= 0.1 * std::abs(tr.rho_1_m);
      arc_ok += ok ? 1 : 0;
      EXPECT_TRUE(o.rho_from_tag) << "s " << tr.s_m;
    }
    if (o.valid && tr.rho_1_m == 0.0 && inner && o.rho_from_tag) {
      EXPECT_EQ(o.rho_1_m, 0.0) << "s " << tr.s_m;
    }
  }
  std::printf(
      "u_path drive: %d valid, e2 RMS %.2f mm, e3 RMS %.3f deg; path frames valid %d/%d, gap frames "
      "valid %d/%d; arc frames with the right curvature %d/%d\n",
      st.valid, 1e3 * st.rms2(), st.rms3() / kDeg, st.path_valid, st.path, st.gap_valid, st.gap, arc_ok, arc);
  EXPECT_LT(st.rms2(), 0.01);
  EXPECT_LT(st.rms3(), 1.0 * kDeg);
  EXPECT_GE(st.path_valid, 0.99 * st.path);
  EXPECT_EQ(st.gap_valid, 0);
  ASSERT_GT(arc, 100);
  EXPECT_EQ(arc_ok, arc);
}

}  // namespace
}  // namespace cohelm::vision
