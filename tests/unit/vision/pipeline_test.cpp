// The pipeline's state: curvature from AprilTags applied where the reference point
// passes them, the fallback before any tag, the direction prior, statuses, determinism.
#include <cmath>
#include <cstdio>
#include <vector>

#include <gtest/gtest.h>

#include "services/vision/core/vision_pipeline.hpp"
#include "synthetic_scene.hpp"
#include "test_support.hpp"

namespace cohelm::vision {
namespace {

using test::kDeg;
using test::kH;

constexpr std::int64_t kFrameNs = 33'333'333;

struct TaggedScene {
  test::SyntheticScene scene;
  TagTable table;
  std::vector<double> tag_s;  // arc length of each tag, in table order
};

// Line, left arc, line, right arc, line; a tag on the left of the path at each curve's
// start and end, announcing the curvature that follows.
TaggedScene s_curve() {
  TaggedScene t;
  const std::vector<geometry::SegmentSpec> segs = {
      {1.0, 0.0}, {1.0, 1.5}, {0.6, 0.0}, {1.0, -1.2}, {1.0, 0.0}};
  t.scene.path = geometry::Path({0.0, 0.0, 0.0}, segs);
  double s = 0.0;
  int id = 10;
  for (std::size_t i = 0; i + 1 < segs.size(); ++i) {
    s += segs[i].length_m;
    const geometry::Pose2 p = t.scene.path.pose_at(s);
    const geometry::Vec2 c = p.position() + geometry::rotate({0.0, 0.25}, p.theta);
    t.scene.tags.push_back({id, c, p.theta, 0.1});
    t.table.tags.push_back({id, segs[i + 1].curvature_1_m});
    t.tag_s.push_back(s);
    ++id;
  }
  return t;
}

struct Drive {
  std::vector<Observation> obs;
  std::vector<geometry::PathError> truth;
};

Drive drive(const TaggedScene& t, VisionConfig cfg, double s0, double s1, double ds = 0.02) {
  VisionPipeline pipe(cfg);
  const geometry::CameraModel cam = test::default_camera();
  Drive d;
  std::int64_t t_ns = 0;
  std::uint64_t seed = 1;
  for (double s = s0; s < s1; s += ds) {
    const geometry::Pose2 q =
        test::pose_for(t.scene.path, s, 0.1 * std::sin(3.0 * s), 20 * kDeg * std::sin(2.0 * s));
    const auto jpg = test::to_jpeg(test::paint(t.scene, cam, q, kH, seed++));
    d.obs.push_back(pipe.process(test::jpeg_view(jpg), cam, kH, t.table, t_ns));
    d.truth.push_back(geometry::path_error(t.scene.path, q));
    t_ns += kFrameNs;
  }
  return d;
}

TEST(PipelineTags, CurvatureSwitchesWhereTheReferencePointPassesEachTag) {
  const TaggedScene t = s_curve();
  // Tags on every frame: the frames here are 2 cm of travel apart (0.6 m/s at 30 fps), so
  // detecting only every 3rd (the default) would make the switch up to 4 cm late by itself.
  VisionConfig every_frame;
  every_frame.tag_every_n_frames = 1;
  const Drive d = drive(t, every_frame, 0.4, 4.5);
  std::vector<double> switch_s;
  int last = -1;
  int arc_frames = 0;
  for (std::size_t i = 0; i < d.obs.size(); ++i) {
    const Observation& o = d.obs[i];
    ASSERT_TRUE(o.valid) << "s " << d.truth[i].proj.s_m << ": " << o.reason;
    if (o.last_tag_id != last) {
      switch_s.push_back(d.truth[i].proj.s_m);
      last = o.last_tag_id;
    }
    const double k = d.truth[i].proj.curvature_1_m;
    if (k != 0.0 && o.rho_from_tag) {
      ++arc_frames;
      EXPECT_NEAR(o.rho_1_m, k, 0.1 * std::abs(k)) << "s " << d.truth[i].proj.s_m;
    }
  }
  ASSERT_EQ(switch_s.size(), t.tag_s.size());
  for (std::size_t k = 0; k < t.tag_s.size(); ++k) {
    // Within one frame step (2 cm) and the tag centre's along-track error.
    EXPECT_NEAR(switch_s[k], t.tag_s[k], 0.04) << "tag " << k;
  }
  EXPECT_GT(arc_frames, 80);
  EXPECT_EQ(d.obs.back().last_tag_id, 13);
  EXPECT_TRUE(d.obs.back().rho_from_tag);
  EXPECT_EQ(d.obs.back().rho_1_m, 0.0);
}

TEST(PipelineTags, FallbackBeforeAnyTagIsTheLocalFitOrZero) {
  TaggedScene t = s_curve();
  t.scene.tags.clear();  // nothing announces the curves
  VisionConfig cfg;
  const Drive fit = drive(t, cfg, 1.3, 1.7);
  cfg.rho_fallback = RhoFallback::kZero;
  const Drive zero = drive(t, cfg, 1.3, 1.7);
  for (std::size_t i = 0; i < fit.obs.size(); ++i) {
    ASSERT_TRUE(fit.obs[i].valid);
    EXPECT_FALSE(fit.obs[i].rho_from_tag);
    EXPECT_EQ(fit.obs[i].last_tag_id, -1);
    EXPECT_NEAR(fit.obs[i].rho_1_m, 1.5, 0.15);
    EXPECT_EQ(zero.obs[i].rho_1_m, 0.0);
    EXPECT_NEAR(zero.obs[i].rho_fit_1_m, 1.5, 0.15);
  }
}

TEST(PipelineTags, StartingInsideACurveTakesTheTagBehind) {
  const TaggedScene t = s_curve();
  // Start 0.15 m past the first curve's start tag: it is seen behind, never passed.
  const Drive d = drive(t, VisionConfig{}, 1.15, 1.4);
  ASSERT_FALSE(d.obs.empty());
  EXPECT_EQ(d.obs.front().last_tag_id, 10);
  EXPECT_NEAR(d.obs.front().rho_1_m, 1.5, 1e-12);
  EXPECT_EQ(d.obs.front().tag_ids, std::vector<int>{10});
}

TEST(PipelineTags, UnknownIdsAreReportedButIgnored) {
  TaggedScene t = s_curve();
  t.table.tags.erase(t.table.tags.begin());  // id 10 no longer in the table
  const Drive d = drive(t, VisionConfig{}, 0.7, 1.3);
  bool seen = false;
  for (const Observation& o : d.obs) {
    for (int id : o.tag_ids) seen = seen || id == 10;
    EXPECT_EQ(o.last_tag_id, -1);
    EXPECT_FALSE(o.rho_from_tag);
  }
  EXPECT_TRUE(seen);
}

TEST(PipelineTags, DetectorRunsEveryNthFrame) {
  const TaggedScene t = s_curve();
  VisionConfig cfg;
  cfg.tag_every_n_frames = 3;
  const Drive d = drive(t, cfg, 0.8, 1.0);
  for (std::size_t i = 0; i < d.obs.size(); ++i) {
    EXPECT_EQ(d.obs[i].tags_run, i % 3 == 0) << i;
    if (!d.obs[i].tags_run) {
      EXPECT_TRUE(d.obs[i].tag_ids.empty());
    }
  }
}

// Issue 13: the tape measured on the half-size decode of 640x480 frames (the default) is
// as accurate as on the full size, and the tags, on that half-size image with half the quad
// decimation (the default) or on a full-size decode of their own, are the same.
TEST(Pipeline, HalfSizeTapeImageIsAsAccurateAndTheTagsAreUnchanged) {
  const TaggedScene t = s_curve();
  VisionConfig full;
  full.limits.reduce_tape_above_width_px = 0;
  const Drive h = drive(t, VisionConfig{}, 0.4, 4.5);
  const Drive f = drive(t, full, 0.4, 4.5);
  VisionConfig own_decode;
  own_decode.tag_full_size_decode = true;  // the tags on a full-size decode of their own
  const Drive o = drive(t, own_decode, 0.4, 4.5);
  ASSERT_EQ(h.obs.size(), f.obs.size());
  ASSERT_EQ(o.obs.size(), f.obs.size());
  int tags_seen = 0;
  for (std::size_t i = 0; i < o.obs.size(); ++i) {
    EXPECT_EQ(o.obs[i].tag_ids, f.obs[i].tag_ids) << i;
    EXPECT_EQ(o.obs[i].e2_m, h.obs[i].e2_m) << i;  // the same tape image as the default
    tags_seen += static_cast<int>(f.obs[i].tag_ids.size());
  }
  EXPECT_GT(tags_seen, 30);
  double ss_h = 0.0, ss_f = 0.0, ss3_h = 0.0, ss3_f = 0.0;
  int n = 0;
  for (std::size_t i = 0; i < h.obs.size(); ++i) {
    EXPECT_EQ(h.obs[i].tag_ids, f.obs[i].tag_ids) << i;
    EXPECT_EQ(h.obs[i].last_tag_id, f.obs[i].last_tag_id) << i;
    ASSERT_EQ(h.obs[i].valid, f.obs[i].valid) << i << " " << h.obs[i].reason << " / " << f.obs[i].reason;
    if (!h.obs[i].valid) continue;
    ss_h += std::pow(h.obs[i].e2_m - h.truth[i].err.e2, 2);
    ss_f += std::pow(f.obs[i].e2_m - f.truth[i].err.e2, 2);
    ss3_h += std::pow(geometry::wrap_pi(h.obs[i].e3_rad - h.truth[i].err.e3), 2);
    ss3_f += std::pow(geometry::wrap_pi(f.obs[i].e3_rad - f.truth[i].err.e3), 2);
    ++n;
  }
  ASSERT_GT(n, 150);
  const double rms_h = std::sqrt(ss_h / n), rms_f = std::sqrt(ss_f / n);
  const double rms3_h = std::sqrt(ss3_h / n), rms3_f = std::sqrt(ss3_f / n);
  std::printf(
      "s-curve drive, %d valid frames: e2 RMS %.4f mm half-size, %.4f mm full size; e3 RMS %.3f / %.3f deg\n",
      n, 1e3 * rms_h, 1e3 * rms_f, rms3_h / kDeg, rms3_f / kDeg);
  EXPECT_LT(rms_h, 1e-3);
  EXPECT_LT(rms3_h, 0.6 * kDeg);
  EXPECT_NE(ss_h, ss_f);  // two different images were measured
  // Not worse than the full size beyond the painted scene's noise.
  EXPECT_LT(rms_h, 1.5 * rms_f + 1e-4);
  EXPECT_LT(rms3_h, 1.5 * rms3_f + 0.02 * kDeg);
}

TEST(Pipeline, UnknownCameraDistance) {
  const TaggedScene t = s_curve();
  const geometry::CameraModel cam = test::default_camera();
  const auto jpg = test::to_jpeg(test::paint(t.scene, cam, {0.3, 0.0, 0.0}, kH, 1));
  VisionPipeline pipe(VisionConfig{});
  for (double h : {std::nan(""), 0.0, -0.7, 1e3, HUGE_VAL}) {
    const Observation o = pipe.process(test::jpeg_view(jpg), cam, h, t.table, 0);
    EXPECT_FALSE(o.valid);
    EXPECT_EQ(o.status, ObservationStatus::kNoCameraDistance) << h;
  }
  const Observation ok = pipe.process(test::jpeg_view(jpg), cam, kH, t.table, 0);
  EXPECT_TRUE(ok.valid) << ok.reason;
  EXPECT_NEAR(ok.e2_m, 0.0, 3e-3);
}

TEST(Pipeline, InvalidFramesZeroTheErrors) {
  TaggedScene t = s_curve();
  t.scene.gaps = {{0.5, 0.9}};
  const geometry::CameraModel cam = test::default_camera();
  const auto jpg =
      test::to_jpeg(test::paint(t.scene, cam, test::pose_for(t.scene.path, 0.7, 0.1, 0.2), kH, 1));
  VisionPipeline pipe(VisionConfig{});
  const Observation o = pipe.process(test::jpeg_view(jpg), cam, kH, t.table, 0);
  EXPECT_FALSE(o.valid);
  EXPECT_EQ(o.status, ObservationStatus::kNoPath);
  EXPECT_EQ(o.e2_m, 0.0);
  EXPECT_EQ(o.e3_rad, 0.0);
  EXPECT_EQ(o.rho_1_m, 0.0);
}

TEST(Pipeline, DirectionPriorExpires) {
  const TaggedScene t = s_curve();
  const geometry::CameraModel cam = test::default_camera();
  // A vehicle turning to 120 deg from the path. Fed a tracked sequence it keeps the path's
  // direction (also across the frames near 90 deg, refused, which are
  // shorter than prior_timeout_s); after a longer pause it falls back to its forward axis.
  VisionPipeline pipe(VisionConfig{});
  std::int64_t t_ns = 0;
  Observation o;
  std::uint64_t seed = 1;
  for (double e3 = 0.0; e3 <= 120.0; e3 += 10.0) {
    const geometry::Pose2 q = test::pose_for(t.scene.path, 0.5, 0.05, e3 * kDeg);
    o = pipe.process(test::jpeg_view(test::to_jpeg(test::paint(t.scene, cam, q, kH, seed++))), cam, kH, {},
                     t_ns);
    if (std::abs(e3 - 90.0) > 15.0) {
      ASSERT_TRUE(o.valid) << e3;
    } else {
      EXPECT_FALSE(o.valid) << e3;
    }
    t_ns += kFrameNs;
  }
  EXPECT_NEAR(o.e3_rad, 120 * kDeg, 0.5 * kDeg);
  const geometry::Pose2 q = test::pose_for(t.scene.path, 0.5, 0.05, 120 * kDeg);
  const auto jpg = test::to_jpeg(test::paint(t.scene, cam, q, kH, 99));
  o = pipe.process(test::jpeg_view(jpg), cam, kH, {}, t_ns + 2'000'000'000LL);
  ASSERT_TRUE(o.valid);
  EXPECT_NEAR(o.e3_rad, -60 * kDeg, 0.5 * kDeg);
}

TEST(Pipeline, WideFramesAreMeasuredAtHalfSizeAsAccurately) {
  const TaggedScene t = s_curve();
  const geometry::CameraModel hd = test::default_camera({0.05, 0.0}, 1280, 720);
  const geometry::Pose2 q = test::pose_for(t.scene.path, 1.5, -0.2, 30 * kDeg, hd.offset_body_m);
  const geometry::PathError truth =
      geometry::path_error(t.scene.path, test::reference_pose(q, hd.offset_body_m));
  const cv::Mat img = test::paint(t.scene, hd, q, kH, 5);
  const auto jpg = test::to_jpeg(img);
  for (int reduce : {960, 0}) {
    VisionConfig cfg;
    cfg.limits.reduce_above_width_px = reduce;
    VisionPipeline pipe(cfg);
    for (const FrameView& f : {test::jpeg_view(jpg), test::bgr_view(img)}) {
      const Observation o = pipe.process(f, hd, kH, t.table, 0);
      ASSERT_TRUE(o.valid) << reduce << " " << o.reason;
      EXPECT_NEAR(o.e2_m, truth.err.e2, 3e-3) << reduce;
      EXPECT_NEAR(o.e3_rad, truth.err.e3, 0.5 * kDeg) << reduce;
      EXPECT_NEAR(o.rho_fit_1_m, 1.5, 0.15) << reduce;
      EXPECT_NEAR(o.tape_width_m, 0.05, 4e-3) << reduce;
    }
  }
  const DecodedFrame half = decode_frame(test::jpeg_view(jpg), DecodeLimits{});
  ASSERT_TRUE(half.ok);
  EXPECT_EQ(half.scale, 2);
  EXPECT_EQ(half.bgr.cols, 640);
  EXPECT_EQ(half.width_px, 1280);
}

TEST(Pipeline, DeterministicForTheSameInputs) {
  const TaggedScene t = s_curve();
  const Drive a = drive(t, VisionConfig{}, 0.8, 1.4, 0.03);
  const Drive b = drive(t, VisionConfig{}, 0.8, 1.4, 0.03);
  ASSERT_EQ(a.obs.size(), b.obs.size());
  for (std::size_t i = 0; i < a.obs.size(); ++i) {
    EXPECT_EQ(a.obs[i].e2_m, b.obs[i].e2_m);
    EXPECT_EQ(a.obs[i].e3_rad, b.obs[i].e3_rad);
    EXPECT_EQ(a.obs[i].rho_1_m, b.obs[i].rho_1_m);
    EXPECT_EQ(a.obs[i].tag_ids, b.obs[i].tag_ids);
  }
}

}  // namespace
}  // namespace cohelm::vision
