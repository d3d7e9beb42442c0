// The tape measurement on painted frames (synthetic_scene.hpp): sign conventions,
// accuracy on lines and arcs over the pose envelope, gaps, out of view, distractors,
// direction choice. Ground truth is geometry::path_error at the reference point.
#include <cmath>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "services/vision/core/tape_detector.hpp"
#include "synthetic_scene.hpp"
#include "test_support.hpp"

namespace cohelm::vision {
namespace {

using test::kDeg;
using test::kH;

test::SyntheticScene line_scene() {
  test::SyntheticScene sc;
  sc.path = geometry::Path({-2.0, 0.0, 0.0}, {{4.0, 0.0}});
  return sc;
}

test::SyntheticScene arc_scene(double k) {
  test::SyntheticScene sc;
  // Line, arc of 1.2 rad, line: the middle of the arc is at s = 1 + 0.6 / |k|.
  sc.path = geometry::Path({-1.0, 0.0, 0.0}, {{1.0, 0.0}, {1.2 / std::abs(k), k}, {1.0, 0.0}});
  return sc;
}

struct Measured {
  TapeEstimate est;
  geometry::PathError truth;
};

Measured measure(const test::SyntheticScene& sc, const geometry::Pose2& q, std::uint64_t seed = 1,
                 geometry::Vec2 offset = {}, TapePrior prior = {}) {
  const geometry::CameraModel cam = test::default_camera(offset);
  const cv::Mat img = test::paint(sc, cam, q, kH, seed);
  TapeDetector det{TapeParams{}};
  return {det.detect(img, cam, kH, prior), geometry::path_error(sc.path, test::reference_pose(q, offset))};
}

TEST(Tape, SignConventionsFollowFramesHpp) {
  const test::SyntheticScene sc = line_scene();
  // Vehicle 0.2 m to the right of a path along +x, same heading: the path is on its left.
  Measured m = measure(sc, {0.0, -0.2, 0.0});
  ASSERT_EQ(m.est.status, ObservationStatus::kOk) << m.est.reason;
  EXPECT_NEAR(m.est.e2_m, 0.2, 2e-3);
  EXPECT_NEAR(m.est.e3_rad, 0.0, 0.3 * kDeg);
  // Turned 0.3 rad left of the path: the path heads clockwise of the vehicle.
  m = measure(sc, {0.0, 0.0, 0.3});
  ASSERT_EQ(m.est.status, ObservationStatus::kOk) << m.est.reason;
  EXPECT_NEAR(m.est.e3_rad, -0.3, 0.3 * kDeg);
  EXPECT_NEAR(m.truth.err.e3, -0.3, 1e-9);

  // And the camera mirror: a path on the vehicle's left lies in the image's right half.
  const cv::Mat img = test::paint(sc, test::default_camera(), {0.0, -0.2, 0.0}, kH, 1);
  cv::Mat hsv;
  cv::cvtColor(img, hsv, cv::COLOR_BGR2HSV_FULL);
  cv::Mat red;
  cv::inRange(hsv, cv::Scalar(0, 100, 60), cv::Scalar(15, 255, 255), red);
  const cv::Moments mo = cv::moments(red, true);
  EXPECT_GT(mo.m10 / mo.m00, 320.0 + 0.15 * 381.0);
}

TEST(Tape, StraightAccuracyOverThePoseEnvelope) {
  const test::SyntheticScene sc = line_scene();
  double ss2 = 0.0;
  double ss3 = 0.0;
  int n = 0;
  std::uint64_t seed = 1;
  for (double e2 = -0.4; e2 <= 0.401; e2 += 0.1) {
    for (double e3 = -45.0; e3 <= 45.1; e3 += 15.0) {
      const geometry::Pose2 q = test::pose_for(sc.path, 2.0, e2, e3 * kDeg);
      const Measured m = measure(sc, q, seed++);
      SCOPED_TRACE(testing::Message() << "e2 " << e2 << " e3 " << e3);
      ASSERT_EQ(m.est.status, ObservationStatus::kOk) << m.est.reason;
      EXPECT_NEAR(m.truth.err.e2, e2, 1e-9);
      EXPECT_NEAR(m.est.e2_m, m.truth.err.e2, 3e-3) << "e2 " << e2 << " e3 " << e3;
      EXPECT_NEAR(m.est.e3_rad, m.truth.err.e3, 0.5 * kDeg) << "e2 " << e2 << " e3 " << e3;
      EXPECT_NEAR(m.est.width_m, sc.tape_width_m, 4e-3);  // blur widens the mask ~1 px
      EXPECT_GT(m.est.confidence, 0.8);
      ss2 += std::pow(m.est.e2_m - m.truth.err.e2, 2);
      ss3 += std::pow(m.est.e3_rad - m.truth.err.e3, 2);
      ++n;
    }
  }
  // Measured: 0.1 mm and 0.04 deg RMS.
  EXPECT_LT(std::sqrt(ss2 / n), 0.5e-3);
  EXPECT_LT(std::sqrt(ss3 / n), 0.15 * kDeg);
}

TEST(Tape, ArcsGiveLocalTangentAndCurvatureSign) {
  for (double k : {-1.0 / 0.7, 1.0 / 0.7, -2.0, 2.0}) {
    const test::SyntheticScene sc = arc_scene(k);
    const double s_mid = 1.0 + 0.6 / std::abs(k);
    std::uint64_t seed = 10;
    for (double e2 : {-0.3, 0.0, 0.3}) {
      for (double e3 : {-40.0, 0.0, 40.0}) {
        const geometry::Pose2 q = test::pose_for(sc.path, s_mid, e2, e3 * kDeg);
        const Measured m = measure(sc, q, seed++);
        ASSERT_EQ(m.est.status, ObservationStatus::kOk) << "k " << k << " e2 " << e2 << " e3 " << e3;
        ASSERT_NEAR(m.truth.proj.curvature_1_m, k, 1e-9);
        EXPECT_NEAR(m.est.e2_m, m.truth.err.e2, 3e-3) << "k " << k << " e2 " << e2 << " e3 " << e3;
        EXPECT_NEAR(m.est.e3_rad, m.truth.err.e3, 0.5 * kDeg) << "k " << k << " e2 " << e2 << " e3 " << e3;
        // The fallback curvature of the local fit: right sign, within 10 %.
        EXPECT_NEAR(m.est.rho_fit_1_m, k, 0.1 * std::abs(k)) << "k " << k << " e2 " << e2 << " e3 " << e3;
      }
    }
  }
}

TEST(Tape, CameraOffsetMovesTheReferencePoint) {
  const test::SyntheticScene sc = arc_scene(-1.0 / 0.7);
  const geometry::Vec2 off{0.12, -0.05};
  const geometry::Pose2 q = test::pose_for(sc.path, 1.5, 0.15, 20 * kDeg, off);
  const Measured m = measure(sc, q, 3, off);
  ASSERT_EQ(m.est.status, ObservationStatus::kOk) << m.est.reason;
  EXPECT_NEAR(m.truth.err.e2, 0.15, 1e-9);
  EXPECT_NEAR(m.est.e2_m, 0.15, 3e-3);
  EXPECT_NEAR(m.est.e3_rad, m.truth.err.e3, 0.5 * kDeg);
  // The offset matters: the vehicle origin's own errors are different.
  const geometry::PathError origin = geometry::path_error(sc.path, q);
  EXPECT_GT(std::abs(origin.err.e2 - m.truth.err.e2), 0.03);
}

TEST(Tape, GapsAndTapeEndsAreNoPath) {
  test::SyntheticScene sc = line_scene();
  sc.gaps = {{1.8, 2.1}};
  for (double s : {1.88, 1.95, 2.02}) {  // >= 5 cm inside the gap
    for (double e2 : {-0.3, 0.0, 0.3}) {
      const Measured m = measure(sc, test::pose_for(sc.path, s, e2, 15 * kDeg));
      EXPECT_EQ(m.est.status, ObservationStatus::kNoPath)
          << "s " << s << " e2 " << e2 << ": " << m.est.reason;
    }
  }
  for (double s : {1.70, 1.75, 2.15, 2.2}) {  // >= 5 cm outside it
    const Measured m = measure(sc, test::pose_for(sc.path, s, 0.1, -15 * kDeg));
    EXPECT_EQ(m.est.status, ObservationStatus::kOk) << "s " << s << ": " << m.est.reason;
  }
  // The path's end behaves like a gap edge: tape must continue 2 cm past the foot.
  EXPECT_EQ(measure(sc, test::pose_for(sc.path, 3.95, 0.0, 0.0)).est.status, ObservationStatus::kOk);
  EXPECT_EQ(measure(sc, test::pose_for(sc.path, 4.0, 0.0, 0.0)).est.status, ObservationStatus::kNoPath);
  const Measured past = measure(sc, {2.15, 0.0, 0.0});
  EXPECT_EQ(past.est.status, ObservationStatus::kNoPath) << past.est.reason;
}

// Past a gap, turned 55 deg: the tape before the gap is nearer to the reference point,
// but the lateral axis crosses the tape after it, and that crossing is the measurement.
TEST(Tape, TheLateralAxisPicksThePieceItCrosses) {
  test::SyntheticScene sc = line_scene();
  sc.gaps = {{1.8, 2.1}};
  const geometry::Pose2 q = test::pose_for(sc.path, 2.16, 0.3, 55 * kDeg);
  const geometry::Vec2 r = q.position();  // no camera offset
  ASSERT_LT(geometry::norm(r - sc.path.pose_at(1.8).position()),
            geometry::norm(r - sc.path.pose_at(2.1).position()));
  const Measured m = measure(sc, q);
  ASSERT_EQ(m.est.status, ObservationStatus::kOk) << m.est.reason;
  EXPECT_NEAR(m.truth.err.e2, 0.3, 1e-9);
  EXPECT_NEAR(m.est.e2_m, 0.3, 3e-3);
  EXPECT_NEAR(m.est.e3_rad, 55 * kDeg, 0.5 * kDeg);
}

TEST(Tape, TapeCutByTheImageBorderIsOutOfView) {
  const test::SyntheticScene sc = line_scene();
  // The tape's centre line 0.575 m to the left: only its inner edge is inside the image.
  const Measured m = measure(sc, test::pose_for(sc.path, 2.0, 0.575, 0.0));
  EXPECT_EQ(m.est.status, ObservationStatus::kOutOfView) << m.est.reason;
  // Nothing in view at all.
  const Measured none = measure(sc, test::pose_for(sc.path, 2.0, 1.5, 0.0));
  EXPECT_EQ(none.est.status, ObservationStatus::kNoPath);
}

TEST(Tape, TagsDiscsAndTapeColouredBlobsDoNotMoveTheEstimate) {
  test::SyntheticScene sc = line_scene();
  const geometry::Pose2 q = test::pose_for(sc.path, 2.0, 0.1, 10 * kDeg);
  const Measured clean = measure(sc, q);
  sc.tags.push_back({5, {0.0, 0.12}, 0.3, 0.1});
  sc.discs.push_back({{0.15, -0.12}, 0.06});
  sc.discs.push_back({{-0.1, -0.25}, 0.08});
  const Measured busy = measure(sc, q);
  ASSERT_EQ(busy.est.status, ObservationStatus::kOk) << busy.est.reason;
  EXPECT_NEAR(busy.est.e2_m, clean.est.e2_m, 1e-3);
  EXPECT_NEAR(busy.est.e3_rad, clean.est.e3_rad, 0.2 * kDeg);

  // A red disc right under the camera, nearer than the tape: rejected by its shape.
  sc.disc_bgr = sc.tape_bgr;
  sc.discs = {{geometry::body_to_world(q, {0.0, -0.05}), 0.07}};
  const Measured decoy = measure(sc, q);
  ASSERT_EQ(decoy.est.status, ObservationStatus::kOk) << decoy.est.reason;
  EXPECT_NEAR(decoy.est.e2_m, clean.est.e2_m, 1e-3);
}

TEST(Tape, DirectionFollowsThePriorElseTheForwardAxis) {
  const test::SyntheticScene sc = arc_scene(1.5);
  const geometry::Pose2 q = test::pose_for(sc.path, 1.4, 0.1, 30 * kDeg);
  const Measured fwd = measure(sc, q);
  ASSERT_EQ(fwd.est.status, ObservationStatus::kOk);
  EXPECT_NEAR(fwd.est.e3_rad, 30 * kDeg, 0.5 * kDeg);
  // A prior pointing backward: the same tape travelled the other way.
  const Measured back = measure(sc, q, 1, {}, TapePrior{true, 30 * kDeg - geometry::kPi});
  ASSERT_EQ(back.est.status, ObservationStatus::kOk);
  EXPECT_NEAR(geometry::wrap_pi(back.est.e3_rad - (30 * kDeg - geometry::kPi)), 0.0, 0.5 * kDeg);
  EXPECT_NEAR(back.est.e2_m, fwd.est.e2_m, 1e-9);
  EXPECT_NEAR(back.est.rho_fit_1_m, -fwd.est.rho_fit_1_m, 1e-9);
  EXPECT_GT(fwd.est.rho_fit_1_m, 0.0);
  // Without a prior, a vehicle turned 110 deg from the path takes the tape's other way.
  const Measured turned = measure(sc, test::pose_for(sc.path, 1.4, 0.0, 110 * kDeg));
  ASSERT_EQ(turned.est.status, ObservationStatus::kOk) << turned.est.reason;
  EXPECT_NEAR(turned.est.e3_rad, (110 - 180) * kDeg, 0.5 * kDeg);
  // Across the lateral axis (80 deg) the crossing is ill-conditioned: refused.
  const Measured across = measure(sc, test::pose_for(sc.path, 1.4, 0.0, 80 * kDeg));
  EXPECT_EQ(across.est.status, ObservationStatus::kLowConfidence);
}

TEST(Tape, GrayFramesAndLargerImages) {
  const test::SyntheticScene sc = arc_scene(-1.0 / 0.7);
  const geometry::Pose2 q = test::pose_for(sc.path, 1.5, -0.2, -25 * kDeg);
  const geometry::PathError truth = geometry::path_error(sc.path, q);
  const geometry::CameraModel cam = test::default_camera();
  cv::Mat gray;
  cv::cvtColor(test::paint(sc, cam, q, kH, 4), gray, cv::COLOR_BGR2GRAY);
  TapeParams p;
  p.colour = TapeColour::from_bgr(40, 40, 210);
  TapeDetector det{p};
  const TapeEstimate g = det.detect(gray, cam, kH, {});
  ASSERT_EQ(g.status, ObservationStatus::kOk) << g.reason;
  EXPECT_NEAR(g.e2_m, truth.err.e2, 3e-3);
  EXPECT_NEAR(g.e3_rad, truth.err.e3, 0.5 * kDeg);

  const geometry::CameraModel hd = test::default_camera({}, 1280, 720);
  const TapeEstimate big = det.detect(test::paint(sc, hd, q, kH, 4), hd, kH, {});
  ASSERT_EQ(big.status, ObservationStatus::kOk) << big.reason;
  EXPECT_NEAR(big.e2_m, truth.err.e2, 2e-3);
  EXPECT_NEAR(big.e3_rad, truth.err.e3, 0.3 * kDeg);
}

TEST(TapeColour, FromBgrCentresTheHueWindow) {
  const TapeColour red = TapeColour::from_bgr(40, 40, 210);
  EXPECT_NEAR(red.hue_center_deg, 0.0, 1.5);
  EXPECT_GT(red.sat_min, 80);
  const TapeColour green = TapeColour::from_bgr(40, 200, 40);
  EXPECT_NEAR(green.hue_center_deg, 120.0, 1.5);
  const TapeColour blue = TapeColour::from_bgr(200, 60, 30);
  EXPECT_NEAR(blue.hue_center_deg, 229.0, 3.0);
}

}  // namespace
}  // namespace cohelm::vision
