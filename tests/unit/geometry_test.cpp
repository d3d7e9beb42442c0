#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "common/geometry/camera.hpp"
#include "common/geometry/path.hpp"

using namespace cohelm::geometry;

TEST(Geometry, WrapPi) {
  EXPECT_NEAR(wrap_pi(3.0 * kPi), -kPi, 1e-12);
  EXPECT_NEAR(wrap_pi(-0.5 * kPi), -0.5 * kPi, 1e-12);
  EXPECT_NEAR(wrap_pi(2.0 * kPi + 0.1), 0.1, 1e-12);
}

TEST(Geometry, ErrorSignsOnAStraightPath) {
  // Path along +x from the origin. A vehicle below it (y < 0), heading +x, has the path
  // to its left: e2 > 0. A vehicle heading slightly right (theta < 0) must turn left: e3 > 0.
  // The reference point is where the vehicle's lateral axis crosses the path (e1 = 0):
  // e2 = d / cos(e3), not the perpendicular distance d.
  Path path({0, 0, 0}, {{10.0, 0.0}});
  PathError pe = path_error(path, {3.0, -0.2, -0.1});
  EXPECT_TRUE(pe.lateral);
  EXPECT_NEAR(pe.proj.s_m, 3.0 + 0.2 * std::tan(0.1), 1e-12);
  EXPECT_NEAR(pe.err.e2, 0.2 / std::cos(0.1), 1e-12);
  EXPECT_NEAR(pe.err.e1, 0.0, 1e-12);
  EXPECT_NEAR(pe.err.e3, 0.1, 1e-12);
  // The closest point is the other, perpendicular foot.
  Projection c = path.project({3.0, -0.2});
  EXPECT_NEAR(c.s_m, 3.0, 1e-12);
}

TEST(Geometry, ArcChainingAndCurvatureSign) {
  // A left quarter circle of radius 1 from the origin heading +x ends at (1, 1) heading +y.
  Path path({0, 0, 0}, {{0.5 * kPi, 1.0}, {2.0, 0.0}});
  Pose2 end_arc = path.pose_at(0.5 * kPi);
  EXPECT_NEAR(end_arc.x, 1.0, 1e-12);
  EXPECT_NEAR(end_arc.y, 1.0, 1e-12);
  EXPECT_NEAR(end_arc.theta, 0.5 * kPi, 1e-12);
  Pose2 end = path.pose_at(path.length());
  EXPECT_NEAR(end.x, 1.0, 1e-12);
  EXPECT_NEAR(end.y, 3.0, 1e-12);
  EXPECT_DOUBLE_EQ(path.curvature_at(0.1), 1.0);
  EXPECT_DOUBLE_EQ(path.curvature_at(2.0), 0.0);
}

TEST(Geometry, ProjectionMatchesBruteForce) {
  Path path({0.5, 0.3, 0.2}, {{1.5, 0.0}, {1.2, 1.3}, {0.8, 0.0}, {2.0, -0.9}, {1.0, 0.0}});
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> ux(-1.0, 4.0), uy(-1.0, 4.0);
  for (int i = 0; i < 500; ++i) {
    Vec2 p{ux(rng), uy(rng)};
    Projection pr = path.project(p);
    double best = 1e9;
    for (double s = 0; s <= path.length(); s += 1e-4)
      best = std::min(best, norm(p - path.pose_at(s).position()));
    ASSERT_NEAR(pr.distance_m, best, 1e-6) << "point " << p.x << "," << p.y;
    // At an interior closest point the offset is perpendicular to the tangent: e1 = 0.
    if (pr.s_m > 1e-6 && pr.s_m < path.length() - 1e-6) {
      Vec2 t{std::cos(pr.ref.theta), std::sin(pr.ref.theta)};
      EXPECT_NEAR(dot(p - pr.ref.position(), t), 0.0, 1e-6);
    }
  }
}

TEST(Geometry, HintPrefersContinuityBetweenEquallyCloseLegs) {
  // A U: out along +x, half circle left, back along -x, 1 m apart. The midpoint between
  // the two legs is equally close to both.
  Path path({0, 0, 0}, {{3.0, 0.0}, {kPi * 0.5, 2.0}, {3.0, 0.0}});
  Vec2 mid{1.5, 0.5};
  EXPECT_LT(path.project(mid, 1.5).s_m, 3.0);
  EXPECT_GT(path.project(mid, 6.0).s_m, 3.0 + kPi * 0.5);
}

TEST(Geometry, CameraLooksUpSoLeftIsImageRight) {
  CameraModel cam = CameraModel::from_fov(640, 480, 90.0 * kPi / 180.0);
  const double h = 1.0;
  Pixel left = project_body(cam, {0.0, 0.3}, h);
  EXPECT_GT(left.u, cam.cx_px);  // vehicle's left is the image's right
  EXPECT_NEAR(left.v, cam.cy_px, 1e-9);
  Pixel fwd = project_body(cam, {0.3, 0.0}, h);
  EXPECT_LT(fwd.v, cam.cy_px);  // forward is the image's top
  // Round trip in the world for a rotated vehicle.
  Pose2 q{1.0, 2.0, 0.7};
  Vec2 w{1.4, 1.9};
  Vec2 back = unproject_world(cam, q, project_world(cam, q, w, h), h);
  EXPECT_NEAR(back.x, w.x, 1e-12);
  EXPECT_NEAR(back.y, w.y, 1e-12);
  // The image is the top-down map mirrored: the orientation of a triangle flips.
  Vec2 a{0, 0}, b{0.2, 0}, c{0, 0.2};
  Pixel pa = project_world(cam, q, q.position() + a, h), pb = project_world(cam, q, q.position() + b, h),
        pc = project_world(cam, q, q.position() + c, h);
  double map_orient = cross(b - a, c - a);  // > 0 in the map (x right, y up)
  // In the image (u right, v down) a triangle with the map's orientation would have a
  // negative pixel cross product; the mirror makes it positive.
  double img_orient = (pb.u - pa.u) * (pc.v - pa.v) - (pb.v - pa.v) * (pc.u - pa.u);
  EXPECT_GT(map_orient, 0.0);
  EXPECT_GT(img_orient, 0.0);
}

// Absolute geometry, pinned with numbers worked out by hand rather than through
// CameraModel (every other test projects and unprojects through the same model, so a
// consistent scale error there would cancel).
TEST(Geometry, CameraIntrinsicsAndAKnownPointAtAKnownPixel) {
  // The live camera: 640 x 480, horizontal field of view 80 deg, square pixels.
  // fx = (640 / 2) / tan(40 deg) = 320 / 0.839099631 = 381.36115 px; the image centre is
  // the middle of pixels 0..639 and 0..479.
  const CameraModel cam = CameraModel::from_fov(640, 480, 80.0 * kPi / 180.0, {0.1, 0.0});
  EXPECT_NEAR(cam.fx_px, 381.36115, 1e-5);
  EXPECT_NEAR(cam.fy_px, 381.36115, 1e-5);
  EXPECT_DOUBLE_EQ(cam.cx_px, 319.5);
  EXPECT_DOUBLE_EQ(cam.cy_px, 239.5);
  // Vehicle at (2, 1) heading +y (90 deg), optical centre 0.1 m ahead of the origin, the
  // surface 0.7 m above the camera. The world point (1.9, 1.25) is 0.25 m ahead and 0.1 m
  // to the left of the origin, so 0.15 m ahead of and 0.1 m left of the optical centre.
  // Looking up, left is image right and ahead is image up:
  //   u = 319.5 + 381.36115 * 0.10 / 0.7 = 373.98016,  v = 239.5 - 381.36115 * 0.15 / 0.7 = 157.77975.
  const Pose2 q{2.0, 1.0, 0.5 * kPi};
  const Pixel px = project_world(cam, q, {1.9, 1.25}, 0.7);
  EXPECT_NEAR(px.u, 373.98016, 1e-4);
  EXPECT_NEAR(px.v, 157.77975, 1e-4);
  const Vec2 w = unproject_world(cam, q, {373.98016, 157.77975}, 0.7);
  EXPECT_NEAR(w.x, 1.9, 1e-6);
  EXPECT_NEAR(w.y, 1.25, 1e-6);
  // Twice the distance halves the offset from the centre: u = 319.5 + 27.24008.
  EXPECT_NEAR(project_world(cam, q, {1.9, 1.25}, 1.4).u, 346.74008, 1e-4);
}

TEST(Geometry, AReducedImageSeesEveryPointAtTheReducedPixel) {
  // Pixel i of the half image covers pixels 2i and 2i+1: its centre is full pixel 2i + 0.5.
  const CameraModel cam = CameraModel::from_fov(640, 480, 80.0 * kPi / 180.0);
  const CameraModel half = reduced(cam, 2);
  EXPECT_EQ(half.width_px, 320);
  EXPECT_EQ(half.height_px, 240);
  EXPECT_DOUBLE_EQ(half.cx_px, 159.5);  // the centre of a 320-px image
  EXPECT_DOUBLE_EQ(half.fx_px, cam.fx_px / 2.0);
  for (const Vec2 p : {Vec2{0.3, 0.2}, Vec2{-0.4, 0.5}, Vec2{0.1, -0.6}}) {
    const Pixel f = project_body(cam, p, 1.1);
    const Pixel h = project_body(half, p, 1.1);
    EXPECT_NEAR(h.u, (f.u - 0.5) / 2.0, 1e-9);
    EXPECT_NEAR(h.v, (f.v - 0.5) / 2.0, 1e-9);
  }
  EXPECT_EQ(reduced(cam, 1).fx_px, cam.fx_px);
}

TEST(Geometry, LateralReferenceHasZeroE1OnArcsAndPicksTheNearCrossing) {
  // A U path: its lateral line crosses both legs; the nearer one must win.
  Path path({0, 0, 0}, {{3.0, 0.0}, {kPi * 0.5, 2.0}, {3.0, 0.0}, {1.0, -1.3}});
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> us(0.2, path.length() - 0.2), ud(-0.3, 0.3), ua(-0.7, 0.7);
  int lateral = 0;
  for (int i = 0; i < 400; ++i) {
    const Pose2 on = path.pose_at(us(rng));
    const Vec2 off = rotate({0.0, ud(rng)}, on.theta);
    const Pose2 q{on.x + off.x, on.y + off.y, wrap_pi(on.theta + ua(rng))};
    const PathError pe = path_error(path, q);
    if (!pe.lateral) continue;
    ++lateral;
    ASSERT_NEAR(pe.err.e1, 0.0, 1e-9);
    // No crossing of the lateral axis is nearer than the one chosen (brute force in s).
    double best = 1e9;
    const Vec2 fwd{std::cos(q.theta), std::sin(q.theta)};
    double prev = dot(path.pose_at(0).position() - q.position(), fwd);
    for (double s = 1e-4; s <= path.length(); s += 1e-4) {
      const Vec2 d = path.pose_at(s).position() - q.position();
      const double f = dot(d, fwd);
      if ((f > 0) != (prev > 0)) best = std::min(best, std::abs(cross(fwd, d)));
      prev = f;
    }
    EXPECT_NEAR(std::abs(pe.err.e2), best, 2e-3);
  }
  EXPECT_GT(lateral, 390);
}

TEST(Geometry, HintDoesNotFreezeTheReferenceAtASegmentJoint) {
  // Driving along a line into an arc with the previous s as hint: s must keep advancing
  // past the joint (the clamped end of the line is about as close as the arc point).
  Path path({0, 0, 0}, {{2.0, 0.0}, {kPi * 0.7 * 0.5, -1.0 / 0.7}, {2.0, 0.0}});
  std::optional<double> hint;
  double prev = -1.0;
  for (double s = 1.5; s < 3.5; s += 0.01) {
    const Pose2 on = path.pose_at(s);
    const Vec2 off = rotate({0.0, 0.03}, on.theta);  // 3 cm to the left of the path
    const Projection pr = path.project(on.position() + off, hint);
    hint = pr.s_m;
    EXPECT_GT(pr.s_m, prev) << "s stuck at " << pr.s_m << " while driving at " << s;
    EXPECT_NEAR(pr.s_m, s, 0.05);
    prev = pr.s_m;
  }
}

// --- Reference tracking by continuity (issue 15) -------------------------------------

namespace {
// The deploy u_path's shape: 3.4 m -x, right quarter circle r 0.7, 0.3 m, right quarter, 3.4 m +x.
Path u_path() {
  return Path({4.9, 0.55, kPi},
              {{3.4, 0.0}, {0.35 * kPi, -1.0 / 0.7}, {0.3, 0.0}, {0.35 * kPi, -1.0 / 0.7}, {3.4, 0.0}});
}
}  // namespace

TEST(ReferenceTracker, StartBesideTheStartNeverTakesTheFarLeg) {
  // 0.25 m beside the start, heading 20 deg toward the tape: the lateral axis misses the
  // first leg (it crosses its line behind the path's start) but crosses the last leg
  // 1.6 m away. The stateless path_error takes that crossing (s near the end: the false
  // goal of issue 15); the tracker takes the start.
  const Path path = u_path();
  const Pose2 q{4.9, 0.8, kPi + 20.0 * kPi / 180.0};
  const PathError stateless = path_error(path, q);
  EXPECT_GT(stateless.proj.s_m, 8.0);  // the defect the tracker avoids
  ReferenceTracker tr;
  const std::optional<PathError> pe = tr.update(path, q);
  ASSERT_TRUE(pe.has_value());
  EXPECT_LT(pe->proj.s_m, 0.3);
  EXPECT_LT(std::abs(pe->err.e2), 0.3);
}

TEST(ReferenceTracker, ApproachAtAnAngleIsContinuous) {
  // From 0.45 m beside the first leg the vehicle drives at 30 deg toward it, crosses it and
  // goes on along it. Its lateral axis first meets the tape's line behind the path's start:
  // the closest point is the reference until the crossing is on the path, then s moves
  // once by the difference of the two (e2 tan e3, here about 0.24 m); otherwise it moves
  // smoothly.
  const Path path = u_path();
  ReferenceTracker tr;
  Pose2 q{4.7, 1.0, kPi + 30.0 * kPi / 180.0};
  std::optional<double> prev;
  int with_ref = 0;
  int switches = 0;
  for (int i = 0; i < 400; ++i) {
    q.x += 0.005 * std::cos(q.theta);
    q.y += 0.005 * std::sin(q.theta);
    if (q.y < 0.55) q.theta = kPi;  // on the tape: along it
    const std::optional<PathError> pe = tr.update(path, q);
    if (!pe) continue;
    ++with_ref;
    EXPECT_LT(std::abs(pe->err.e2), 0.5 + 1e-9);
    if (prev && std::abs(pe->proj.s_m - *prev) >= 0.02) {
      ++switches;
      EXPECT_LT(std::abs(pe->proj.s_m - *prev), 0.3) << "step " << i;
      EXPECT_TRUE(pe->lateral) << "step " << i;
    }
    prev = pe->proj.s_m;
  }
  EXPECT_LE(switches, 1);
  EXPECT_GT(with_ref, 380);
  EXPECT_GT(*prev, 1.0);
  EXPECT_LT(*prev, 3.4);
}

TEST(ReferenceTracker, WanderOffGivesNoReferenceAndComesBackWithoutSkippingAhead) {
  const Path path = u_path();
  ReferenceTracker tr;
  // On the first leg at s = 1.
  ASSERT_TRUE(tr.update(path, {3.9, 0.55, kPi}).has_value());
  // Drifts off sideways (toward the last leg, 1.7 m away): no reference beyond 0.5 m, and
  // never the last leg on the way.
  bool lost = false;
  for (double y = 0.55; y <= 2.2; y += 0.01) {
    const std::optional<PathError> pe = tr.update(path, {3.9, y, kPi});
    if (!pe) {
      lost = true;
      continue;
    }
    EXPECT_LT(pe->proj.s_m, 1.6) << "y " << y;  // never the far leg (s 7.6 there)
  }
  EXPECT_TRUE(lost);
  EXPECT_FALSE(tr.s().has_value());
  // Right over the last leg now: not picked up, it is far ahead of where the vehicle was.
  EXPECT_FALSE(tr.update(path, {3.9, 2.25, 0.0}).has_value());
  // Back over the first leg: the reference is there again.
  const std::optional<PathError> back = tr.update(path, {3.7, 0.6, kPi});
  ASSERT_TRUE(back.has_value());
  EXPECT_NEAR(back->proj.s_m, 1.2, 0.05);
  // evaluate() does not change the state.
  EXPECT_TRUE(tr.evaluate(path, {3.9, 2.25, 0.0}) == std::nullopt);
  tr.reset();
  EXPECT_FALSE(tr.s_max().has_value());
}

TEST(ReferenceTracker, ReversingFollowsTheUBackwardsWithDecreasingS) {
  // Issue 15, reversing: from the path's end back to its start, heading along the path,
  // 0.1 m to the left with heading errors of +-0.3 rad: s decreases smoothly, never a far
  // leg, and the crossings equal path_error's.
  const Path path = u_path();
  ReferenceTracker tr;
  double prev = path.length() + 1.0;
  for (double s = path.length() - 0.05; s > 0.05; s -= 0.01) {
    const Pose2 on = path.pose_at(s);
    const Vec2 off = rotate({0.0, 0.1}, on.theta);
    const Pose2 q{on.x + off.x, on.y + off.y, wrap_pi(on.theta + 0.3 * std::sin(3.0 * s))};
    const std::optional<PathError> pe = tr.update(path, q, Travel::kDecreasing);
    ASSERT_TRUE(pe.has_value()) << "s " << s;
    EXPECT_NEAR(pe->proj.s_m, path_error(path, q, pe->proj.s_m).proj.s_m, 1e-9) << "s " << s;
    EXPECT_LT(pe->proj.s_m, prev + 0.02) << "s " << s;
    EXPECT_NEAR(pe->proj.s_m, s, 0.15) << "s " << s;
    prev = pe->proj.s_m;
  }
  EXPECT_LT(prev, 0.2);
  EXPECT_LT(*tr.s_min(), 0.2);
}

TEST(ReferenceTracker, ReversingNeverReacquiresAheadInItsDirectionOfTravel) {
  // Reversing along the last leg (s 6.8), the vehicle drifts off toward the first leg
  // 1.7 m away: no reference there, which lies "further on" (lower s) for a reversing
  // trial; back over the last leg it is picked up again. Forward travel would accept the
  // first leg (lower s is behind it), which is what the direction is for.
  const Path path = u_path();
  ReferenceTracker tr;
  ASSERT_TRUE(tr.update(path, {2.4, 2.25, 0.0}, Travel::kDecreasing).has_value());
  EXPECT_NEAR(*tr.s(), 6.8, 0.01);  // the last leg starts at s 5.90, x 1.5
  for (double y = 2.25; y >= 0.6; y -= 0.01) tr.update(path, {2.4, y, 0.0}, Travel::kDecreasing);
  EXPECT_FALSE(tr.update(path, {2.4, 0.55, 0.0}, Travel::kDecreasing).has_value());
  EXPECT_TRUE(tr.evaluate(path, {2.4, 0.55, 0.0}, Travel::kIncreasing).has_value());
  const std::optional<PathError> back = tr.update(path, {2.6, 2.2, 0.0}, Travel::kDecreasing);
  ASSERT_TRUE(back.has_value());
  EXPECT_NEAR(back->proj.s_m, 7.0, 0.05);
}

TEST(ReferenceTracker, FollowsTheUTurnAndAgreesWithPathErrorOnThePath) {
  // Along the whole path 0.1 m to the left with heading errors of +-0.3 rad: the tracker
  // gives the lateral crossing path_error gives there (no far leg is near), s increases.
  const Path path = u_path();
  ReferenceTracker tr;
  double prev = -1.0;
  for (double s = 0.05; s < path.length() - 0.05; s += 0.01) {
    const Pose2 on = path.pose_at(s);
    const Vec2 off = rotate({0.0, 0.1}, on.theta);
    const Pose2 q{on.x + off.x, on.y + off.y, wrap_pi(on.theta + 0.3 * std::sin(3.0 * s))};
    const std::optional<PathError> pe = tr.update(path, q);
    ASSERT_TRUE(pe.has_value()) << "s " << s;
    const PathError st = path_error(path, q, pe->proj.s_m);
    EXPECT_NEAR(pe->proj.s_m, st.proj.s_m, 1e-9) << "s " << s;
    EXPECT_GT(pe->proj.s_m, prev - 0.02);
    prev = pe->proj.s_m;
  }
  EXPECT_THROW(ReferenceTracker({0.0, 0.5}), std::invalid_argument);
  EXPECT_THROW(ReferenceTracker({0.5, -1.0}), std::invalid_argument);
}
