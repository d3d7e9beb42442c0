#include <apriltag/apriltag.h>
#include <apriltag/tag36h11.h>
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "common/geometry/camera.hpp"
#include "common/scenario/scenario.hpp"
#include "services/vehicle_io/core/render/renderer.hpp"

using namespace cohelm;
using geometry::kPi;
using geometry::Pixel;
using geometry::Pose2;
using geometry::Vec2;
using vehicle_io::RenderOptions;
using vehicle_io::SurfaceRenderer;

namespace {

const std::string kDeploy = std::string(COHELM_TEST_SOURCE_DIR) + "/deploy/scenarios/";
constexpr double kDepth_m = 0.7;  // camera below the surface at the default vehicle depth

geometry::CameraModel default_camera() {
  return geometry::CameraModel::from_fov(640, 480, 80.0 * kPi / 180.0);
}

const scenario::Scenario& u_path() {
  static const scenario::Scenario sc = scenario::load_scenario(kDeploy + "u_path.yaml");
  return sc;
}

RenderOptions clean_options() {
  RenderOptions o;
  o.noise_sigma = 0.0;
  o.blur_sigma_px = 0.0;
  o.brightness_variation = 0.0;
  return o;
}

// The pose that puts the world point p at body position (xi, eta) with heading theta.
Pose2 pose_seeing(Vec2 p, double xi, double eta, double theta) {
  const Vec2 o = p - geometry::rotate({xi, eta}, theta);
  return {o.x, o.y, theta};
}

// Bilinear sample of channel c at a sub-pixel position (pixel centres at integers).
// NaN outside the image.
double sample(const cv::Mat& img, Pixel px, int c) {
  const int u0 = static_cast<int>(std::floor(px.u)), v0 = static_cast<int>(std::floor(px.v));
  if (u0 < 0 || v0 < 0 || u0 + 1 >= img.cols || v0 + 1 >= img.rows) return std::nan("");
  const double fu = px.u - u0, fv = px.v - v0;
  auto at = [&](int v, int u) { return static_cast<double>(img.at<cv::Vec3b>(v, u)[c]); };
  return (1 - fv) * ((1 - fu) * at(v0, u0) + fu * at(v0, u0 + 1)) +
         fv * ((1 - fu) * at(v0 + 1, u0) + fu * at(v0 + 1, u0 + 1));
}

// The printed tag (white ring included) lies inside the image with a 2 px margin.
bool fully_in_view(const geometry::CameraModel& cam, const Pose2& q, const scenario::Tag& t) {
  scenario::Tag printed = t;
  printed.size_m = scenario::tag_printed_size_m(*scenario::tag_family_layout("tag36h11"), t.size_m);
  for (const Vec2& w : scenario::tag_corners_world(printed)) {
    const Pixel p = geometry::project_world(cam, q, w, kDepth_m);
    if (p.u < 2 || p.v < 2 || p.u > cam.width_px - 3 || p.v > cam.height_px - 3) return false;
  }
  return true;
}

struct Detection {
  int id;
  std::array<Pixel, 4> corners;  // in the OpenCV / CameraModel pixel convention
};

// The real libapriltag detector on a BGR frame.
std::vector<Detection> detect_tags(const cv::Mat& bgr) {
  cv::Mat gray;
  cv::cvtColor(bgr, gray, cv::COLOR_BGR2GRAY);
  std::unique_ptr<apriltag_family_t, void (*)(apriltag_family_t*)> fam(tag36h11_create(), tag36h11_destroy);
  std::unique_ptr<apriltag_detector_t, void (*)(apriltag_detector_t*)> td(apriltag_detector_create(),
                                                                          apriltag_detector_destroy);
  apriltag_detector_add_family(td.get(), fam.get());
  td->quad_decimate = 1.0f;
  td->nthreads = 1;
  image_u8_t im{gray.cols, gray.rows, static_cast<int32_t>(gray.step), gray.data};
  zarray_t* dets = apriltag_detector_detect(td.get(), &im);
  std::vector<Detection> out;
  for (int i = 0; i < zarray_size(dets); ++i) {
    apriltag_detection_t* d = nullptr;
    zarray_get(dets, i, &d);
    Detection r{d->id, {}};
    // libapriltag's pixel (x, y) spans [x, x+1] (centre at +0.5); CameraModel puts pixel
    // centres at integers (cx = (w-1)/2).
    for (int k = 0; k < 4; ++k) r.corners[static_cast<std::size_t>(k)] = {d->p[k][0] - 0.5, d->p[k][1] - 0.5};
    out.push_back(r);
  }
  apriltag_detections_destroy(dets);
  return out;
}

}  // namespace

TEST(Render, DetectedTagCornersLandOnTheProjectedWorldCorners) {
  const auto& sc = u_path();
  const auto cam = default_camera();
  const SurfaceRenderer r(sc, cam, RenderOptions{});  // default noise, blur and lighting
  cv::Mat frame;
  double worst_px = 0.0;
  int frames = 0;
  std::uint64_t seed = 11;
  for (const scenario::Tag& tag : sc.tags) {
    const double heading = sc.path.pose_at(tag.s_m).theta;
    // Aligned with the path, rotated both ways and upside down; tag off the image centre.
    for (double dyaw_deg : {0.0, 35.0, -60.0, 150.0}) {
      const Pose2 q = pose_seeing(tag.center, 0.12, 0.18, heading + dyaw_deg * kPi / 180.0);
      r.render(q, kDepth_m, seed++, frame);
      const auto dets = detect_tags(frame);
      bool found = false;
      for (const Detection& d : dets) {
        // Every detection (a neighbour tag may be in view too) must be a scenario tag
        // whose world corners project onto the detected ones.
        const scenario::Tag* t = sc.find_tag(d.id);
        ASSERT_NE(t, nullptr) << "spurious id " << d.id;
        found = found || t == &tag;
        const auto world = scenario::tag_corners_world(*t);
        // A neighbour cut by the image border has no white ring there: the detector then
        // finds the border, not the tag's edge. Check fully visible tags only.
        if (t != &tag && !fully_in_view(cam, q, *t)) continue;
        for (std::size_t k = 0; k < 4; ++k) {
          const Pixel want = geometry::project_world(cam, q, world[k], kDepth_m);
          const double err = std::hypot(d.corners[k].u - want.u, d.corners[k].v - want.v);
          worst_px = std::max(worst_px, err);
          EXPECT_LT(err, 1.0) << "tag " << t->id << " yaw " << dyaw_deg << " corner " << k;
        }
      }
      EXPECT_TRUE(found) << "tag " << tag.id << " yaw " << dyaw_deg;
      ++frames;
    }
  }
  EXPECT_EQ(frames, 16);
  // 1 px is the contract; we measure 0.25 px. A half-texel slip of the texture grid
  // (0.55 px) would already show here.
  EXPECT_LT(worst_px, 0.5);
  std::printf("tag corners vs project_world over %d frames: worst %.3f px\n", frames, worst_px);
}

TEST(Render, MirroredTagWouldNotDecode) {
  // The printed face points down: the top-down texture holds the mirror image, so the
  // texture itself (seen from above) must not decode while the camera frame does.
  const auto& sc = u_path();
  const SurfaceRenderer r(sc, default_camera(), clean_options());
  const cv::Point2d c = r.world_to_texture(sc.tags[0].center);
  const cv::Rect roi(static_cast<int>(c.x) - 60, static_cast<int>(c.y) - 60, 120, 120);
  cv::Mat above = r.texture()(roi).clone();
  EXPECT_TRUE(detect_tags(above).empty());
  cv::Mat flipped;
  cv::flip(above, flipped, 0);  // mirror back: as the camera sees it (up to rotation)
  const auto dets = detect_tags(flipped);
  ASSERT_EQ(dets.size(), 1u);
  EXPECT_EQ(dets[0].id, sc.tags[0].id);
}

TEST(Render, PointLeftOfTheVehicleAppearsInTheImageRightHalf) {
  const auto& sc = u_path();
  const auto cam = default_camera();
  const SurfaceRenderer r(sc, cam, clean_options());
  cv::Mat frame, gray;
  // Target 1 lies 0.35 m to the left of the first straight. Put the vehicle on the path
  // abeam of it, then rotated and shifted, and find the dark disc.
  const scenario::Target& tg = sc.targets[0];
  ASSERT_EQ(tg.id, 1);
  const Pose2 on_path = sc.path.pose_at(0.7);
  for (const Pose2& q : {on_path, pose_seeing(tg.center, -0.2, 0.3, on_path.theta + 0.6),
                         pose_seeing(tg.center, 0.25, 0.2, on_path.theta - 0.9)}) {
    ASSERT_GT(geometry::world_to_body(q, tg.center).y, 0.1);  // the target is to the vehicle's left
    r.render(q, kDepth_m, 1, frame);
    cv::cvtColor(frame, gray, cv::COLOR_BGR2GRAY);
    // Near-black blobs (targets are 35, the walls ~60 grey; the threshold erodes edges
    // evenly): each one fully in view must sit where project_world puts a target centre
    // (the slits are symmetric about it).
    const cv::Mat dark = gray < 48;
    cv::Mat labels, stats, centroids;
    const int n = cv::connectedComponentsWithStats(dark, labels, stats, centroids);
    bool found = false;
    for (int i = 1; i < n; ++i) {
      const int x = stats.at<int>(i, cv::CC_STAT_LEFT), y = stats.at<int>(i, cv::CC_STAT_TOP);
      const int w = stats.at<int>(i, cv::CC_STAT_WIDTH), h = stats.at<int>(i, cv::CC_STAT_HEIGHT);
      if (x == 0 || y == 0 || x + w == frame.cols || y + h == frame.rows) continue;  // cut by the border
      const Pixel got{centroids.at<double>(i, 0), centroids.at<double>(i, 1)};
      double best = 1e9;
      const scenario::Target* match = nullptr;
      for (const scenario::Target& t : sc.targets) {
        const Pixel want = geometry::project_world(cam, q, t.center, kDepth_m);
        const double e = std::hypot(got.u - want.u, got.v - want.v);
        if (e < best) {
          best = e;
          match = &t;
        }
      }
      EXPECT_LT(best, 1.0) << "blob at " << got.u << "," << got.v;
      if (match == &tg) {
        found = true;
        EXPECT_GT(got.u, cam.cx_px + 50.0);  // image right = vehicle left (frames.hpp)
      }
    }
    EXPECT_TRUE(found);
  }
}

// Walks across the tape at arc length s along the path normal in 0.1 mm steps and returns
// the lateral offsets (m, + left) where the blue channel crosses the midpoint between tape
// and background: the rendered edges. Empty if the walk leaves the image.
std::vector<double> tape_edges(const scenario::Scenario& sc, const geometry::CameraModel& cam, const Pose2& q,
                               const cv::Mat& frame, double s) {
  const Pose2 p = sc.path.pose_at(s);
  const Vec2 normal{-std::sin(p.theta), std::cos(p.theta)};
  const double mid = 0.5 * (sc.colours.background.b + sc.colours.tape.b);
  std::vector<double> crossings;
  double prev = 0.0;
  for (int i = -600; i <= 600; ++i) {
    const double lat = i * 1e-4;
    const double b = sample(frame, geometry::project_world(cam, q, p.position() + lat * normal, kDepth_m), 0);
    if (std::isnan(b)) return {};
    const double level = b - mid;
    if (i > -600 && (level < 0) != (prev < 0)) crossings.push_back(lat - 1e-4 * level / (level - prev));
    prev = level;
  }
  return crossings;
}

TEST(Render, TapeEdgesAndGapsAreWhereProjectWorldSays) {
  const auto cam = default_camera();
  double worst_m = 0.0;
  // A straight seen off the path and turned nearly across it (so that its gap is in
  // view), and the first curve of u_path seen from a turned vehicle.
  const auto straight = scenario::load_scenario(kDeploy + "straight.yaml");  // y = 1.35, gap [2.0, 2.3)
  struct View {
    const scenario::Scenario* sc;
    Pose2 q;
    std::vector<double> s;
  };
  const Pose2 on_curve = u_path().path.pose_at(3.95);
  const View views[] = {
      {&straight, {2.65, 1.35 - 0.15, 1.2}, {1.75, 1.9, 2.4, 2.55}},
      {&u_path(), {on_curve.x + 0.05, on_curve.y, on_curve.theta + 0.4}, {3.7, 3.85, 3.95, 4.1, 4.2}}};
  cv::Mat frame;
  for (const View& view : views) {
    const SurfaceRenderer r(*view.sc, cam, clean_options());
    r.render(view.q, kDepth_m, 1, frame);
    const double hw = 0.5 * view.sc->tape_width_m;
    for (double s : view.s) {
      const auto e = tape_edges(*view.sc, cam, view.q, frame, s);
      ASSERT_EQ(e.size(), 2u) << view.sc->name << " s " << s;
      // 0.5 mm = 0.27 px at this depth; a half-texel slip of the texture grid is 1 mm.
      EXPECT_NEAR(e[0], -hw, 5e-4) << view.sc->name << " s " << s;
      EXPECT_NEAR(e[1], hw, 5e-4) << view.sc->name << " s " << s;
      worst_m = std::max({worst_m, std::abs(e[0] + hw), std::abs(e[1] - hw)});
    }
    if (view.sc != &straight) continue;
    // The gap: background on the centreline inside it, tape just outside its ends.
    const double bg_b = straight.colours.background.b, tape_b = straight.colours.tape.b;
    auto blue_at = [&](double s) {
      return sample(frame,
                    geometry::project_world(cam, view.q, straight.path.pose_at(s).position(), kDepth_m), 0);
    };
    EXPECT_NEAR(blue_at(2.15), bg_b, 0.15 * bg_b);
    EXPECT_NEAR(blue_at(2.0 + 0.01), bg_b, 0.15 * bg_b);
    EXPECT_NEAR(blue_at(2.3 - 0.01), bg_b, 0.15 * bg_b);
    EXPECT_NEAR(blue_at(2.0 - 0.01), tape_b, 5.0);
    EXPECT_NEAR(blue_at(2.3 + 0.01), tape_b, 5.0);
  }
  std::printf("tape edges vs project_world (straight and arc): worst %.2f mm\n", worst_m * 1e3);
}

// The absolute scale of the image, with numbers worked out by hand (not through
// project_world, which the renderer shares): straight's tape (centre y = 1.35 m, 0.05 m
// wide) seen from (1.0, 1.25) heading +x, 0.7 m below. Its edges are 0.075 and 0.125 m to
// the vehicle's left, i.e. right of the image centre 319.5 by fx * eta / h with
// fx = 320 / tan(40 deg) = 381.36115 px: u = 360.360 and 387.600.
TEST(Render, TapeEdgesAtHandComputedPixels) {
  const auto straight = scenario::load_scenario(kDeploy + "straight.yaml");
  const SurfaceRenderer r(straight, default_camera(), clean_options());
  cv::Mat frame;
  r.render({1.0, 1.25, 0.0}, kDepth_m, 1, frame);
  const int row = 240;
  const double bg_b = straight.colours.background.b, tape_b = straight.colours.tape.b;
  const double mid = 0.5 * (bg_b + tape_b);
  auto blue = [&](int u) { return static_cast<double>(frame.at<cv::Vec3b>(row, u)[0]); };
  // Sub-pixel crossings of the mid level along the row (linear between pixel centres).
  std::vector<double> crossings;
  for (int u = 300; u < 450; ++u) {
    const double a = blue(u) - mid, b = blue(u + 1) - mid;
    if ((a < 0.0) != (b < 0.0)) crossings.push_back(u + a / (a - b));
  }
  ASSERT_EQ(crossings.size(), 2u);
  // Measured 0.046 and 0.015 px off; 0.3 px = 0.55 mm at this depth. A 5 % error in fx
  // moves the edges by 2.0 and 3.4 px.
  EXPECT_NEAR(crossings[0], 360.360, 0.3);
  EXPECT_NEAR(crossings[1], 387.600, 0.3);
  EXPECT_NEAR(blue(374), tape_b, 5.0);  // the centreline, u = 373.98
  std::printf("tape edges at u %.3f and %.3f px (by hand: 360.360, 387.600)\n", crossings[0], crossings[1]);
}

TEST(Render, OutsideThePoolIsWall) {
  const auto sc = scenario::load_scenario(kDeploy + "straight.yaml");
  const auto cam = default_camera();
  const SurfaceRenderer r(sc, cam, clean_options());
  cv::Mat frame;
  const Pose2 q{0.15, 1.0, 0.0};  // near the left wall (x = 0), heading +x: the wall is behind
  r.render(q, kDepth_m, 1, frame);
  const Pixel wall = geometry::project_world(cam, q, {-0.1, 1.0}, kDepth_m);
  const Pixel pool = geometry::project_world(cam, q, {0.1, 1.0}, kDepth_m);
  ASSERT_GT(wall.v, pool.v);  // behind = image bottom
  const cv::Vec3b w = frame.at<cv::Vec3b>(static_cast<int>(wall.v), static_cast<int>(wall.u));
  EXPECT_EQ(w, cv::Vec3b(sc.colours.wall.b, sc.colours.wall.g, sc.colours.wall.r));
  EXPECT_GT(frame.at<cv::Vec3b>(static_cast<int>(pool.v), static_cast<int>(pool.u))[0], 150);
}

TEST(Render, SameSeedSameBytesAndNoiseAsConfigured) {
  const auto& sc = u_path();
  const auto cam = default_camera();
  const RenderOptions opt;
  const SurfaceRenderer a(sc, cam, opt), b(sc, cam, opt);
  const Pose2 q = sc.path.pose_at(2.2);
  cv::Mat f1, f2, f3;
  a.render(q, kDepth_m, 42, f1);
  b.render(q, kDepth_m, 42, f2);  // another instance, same construction
  a.render(q, kDepth_m, 43, f3);
  EXPECT_EQ(cv::norm(f1, f2, cv::NORM_INF), 0.0);
  EXPECT_GT(cv::norm(f1, f3, cv::NORM_L1), 1e5);

  // Noise alone: the difference to a noiseless frame has the configured sigma.
  RenderOptions noise_only = clean_options();
  noise_only.noise_sigma = 2.0;
  const SurfaceRenderer clean(sc, cam, clean_options()), noisy(sc, cam, noise_only);
  cv::Mat c, n, diff;
  clean.render(q, kDepth_m, 7, c);
  noisy.render(q, kDepth_m, 7, n);
  cv::subtract(n, c, diff, cv::noArray(), CV_32F);
  cv::Scalar mean, sd;
  cv::meanStdDev(diff.reshape(1), mean, sd);
  EXPECT_NEAR(mean[0], 0.0, 0.05);
  EXPECT_NEAR(sd[0], 2.0, 0.15);  // rounding to 8 bit adds 1/12 to the variance

  // Lighting alone: the frame mean moves by at most 10 % (+ the gradient, centred).
  RenderOptions light_only = clean_options();
  light_only.brightness_variation = 0.1;
  const SurfaceRenderer lit(sc, cam, light_only);
  const double base = cv::mean(c)[0];
  double lo = 1e9, hi = -1e9;
  for (std::uint64_t s = 0; s < 20; ++s) {
    lit.render(q, kDepth_m, s, n);
    const double ratio = cv::mean(n)[0] / base;
    lo = std::min(lo, ratio);
    hi = std::max(hi, ratio);
  }
  EXPECT_GE(lo, 0.89);
  EXPECT_LE(hi, 1.11);
  EXPECT_GT(hi - lo, 0.05);  // it does vary
}

TEST(Render, OtherCameraSizesAndBadArguments) {
  const auto& sc = u_path();
  const auto cam = geometry::CameraModel::from_fov(1280, 720, 80.0 * kPi / 180.0);
  const SurfaceRenderer r(sc, cam, RenderOptions{});
  cv::Mat f;
  r.render(sc.path.pose_at(1.0), kDepth_m, 1, f);
  EXPECT_EQ(f.cols, 1280);
  EXPECT_EQ(f.rows, 720);
  EXPECT_EQ(f.type(), CV_8UC3);
  EXPECT_THROW(r.render(sc.path.pose_at(1.0), 0.0, 1, f), std::invalid_argument);
  EXPECT_THROW(r.render({std::nan(""), 1.0, 0.0}, kDepth_m, 1, f), std::invalid_argument);
  RenderOptions bad;
  bad.noise_sigma = -1.0;
  EXPECT_THROW(SurfaceRenderer(sc, cam, bad), std::invalid_argument);
  geometry::CameraModel no_focal = cam;
  no_focal.fx_px = 0.0;
  EXPECT_THROW(SurfaceRenderer(sc, no_focal, RenderOptions{}), std::invalid_argument);
}

TEST(Render, JpegRoundTrip) {
  const auto& sc = u_path();
  const SurfaceRenderer r(sc, default_camera(), RenderOptions{});
  cv::Mat f;
  r.render(sc.path.pose_at(4.0), kDepth_m, 3, f);
  std::vector<std::uint8_t> jpg;
  ASSERT_TRUE(vehicle_io::encode_jpeg(f, 90, jpg));
  EXPECT_GT(jpg.size(), 5000u);
  EXPECT_LT(jpg.size(), f.total() * 3 / 4);
  const cv::Mat back = cv::imdecode(jpg, cv::IMREAD_COLOR);
  ASSERT_EQ(back.size(), f.size());
  EXPECT_GT(cv::PSNR(f, back), 35.0);

  EXPECT_FALSE(vehicle_io::encode_jpeg(cv::Mat(), 90, jpg));
  EXPECT_TRUE(jpg.empty());
  EXPECT_FALSE(vehicle_io::encode_jpeg(f, 0, jpg));
  EXPECT_FALSE(vehicle_io::encode_jpeg(f, 101, jpg));
  EXPECT_FALSE(vehicle_io::encode_jpeg(cv::Mat(4, 4, CV_32FC3, cv::Scalar(0.5)), 90, jpg));
  cv::Mat gray;
  cv::cvtColor(f, gray, cv::COLOR_BGR2GRAY);
  EXPECT_TRUE(vehicle_io::encode_jpeg(gray, 80, jpg));
}
