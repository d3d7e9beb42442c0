// The operator display's drawing (no window): where the detected path goes in the upward
// camera's image (mirrored: image right = vehicle left), the top-down flip, the guidance bar,
// stale and invalid inputs, frame decoding and the feed.
#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "services/haptic_console/display.hpp"

namespace cohelm::haptic_console {
namespace {

constexpr double kH = 0.7;  // camera to surface, m

geometry::CameraModel camera() {
  return geometry::CameraModel::from_fov(640, 480, 80.0 * geometry::kPi / 180.0);
}

// A textured source image with no overlay colour in it (channels in [20, 200]).
cv::Mat source_image() {
  cv::Mat img(480, 640, CV_8UC3);
  cv::RNG rng(7);
  rng.fill(img, cv::RNG::UNIFORM, cv::Scalar(20, 20, 20), cv::Scalar(200, 200, 200));
  cv::GaussianBlur(img, img, {5, 5}, 1.5);
  return img;
}

DisplayModel valid_path(double e2, double e3) {
  DisplayModel m;
  m.t_s = 10.0;
  m.has_path = true;
  m.path_received_s = 9.95;
  m.path_valid = true;
  m.path_status = "OK";
  m.e2_m = e2;
  m.e3_rad = e3;
  m.has_camera_distance = true;
  m.camera_distance_m = kH;
  m.device_ok = true;
  return m;
}

bool is_colour(const cv::Mat& img, int u, int v, const cv::Scalar& c) {
  const cv::Vec3b p = img.at<cv::Vec3b>(v, u);
  return p[0] == c[0] && p[1] == c[1] && p[2] == c[2];
}

int count_colour(const cv::Mat& img, const cv::Rect& r, const cv::Scalar& c) {
  int n = 0;
  for (int v = r.y; v < r.y + r.height; ++v)
    for (int u = r.x; u < r.x + r.width; ++u) n += is_colour(img, u, v, c) ? 1 : 0;
  return n;
}

TEST(Display, APathToTheVehiclesLeftIsDrawnRightOfTheImageCentre) {
  const geometry::CameraModel cam = camera();
  const auto [a, b] = path_line_pixels(cam, 0.1, 0.0, kH, 0.4);
  // u = cx + fx eta / h; v = cy - fy xi / h (camera.hpp).
  EXPECT_NEAR(a.u, cam.cx_px + cam.fx_px * 0.1 / kH, 1e-9);
  EXPECT_NEAR(b.u, a.u, 1e-9);
  EXPECT_GT(a.u, cam.cx_px + 50.0) << "e2 > 0: right of centre";
  EXPECT_NEAR(a.v, cam.cy_px + cam.fy_px * 0.4 / kH, 1e-9) << "the first point is behind: image bottom";
  EXPECT_NEAR(b.v, cam.cy_px - cam.fy_px * 0.4 / kH, 1e-9);
}

TEST(Display, APathHeadingLeftLeansToTheImageRightAtTheTop) {
  const geometry::CameraModel cam = camera();
  const auto [a, b] = path_line_pixels(cam, 0.0, 0.3, kH, 0.4);
  // Forward end: body (0.4 cos 0.3, 0.4 sin 0.3) -> right of centre and up.
  EXPECT_NEAR(b.u, cam.cx_px + cam.fx_px * 0.4 * std::sin(0.3) / kH, 1e-9);
  EXPECT_NEAR(b.v, cam.cy_px - cam.fy_px * 0.4 * std::cos(0.3) / kH, 1e-9);
  EXPECT_GT(b.u, a.u);
  EXPECT_LT(b.v, a.v);
  // With an offset camera the line passes through the reference point (its optical centre).
  geometry::CameraModel off = cam;
  off.offset_body_m = {0.15, -0.05};
  const auto [c, d] = path_line_pixels(off, 0.0, 0.3, kH, 0.4);
  EXPECT_NEAR(0.5 * (c.u + d.u), off.cx_px, 1e-9);
  EXPECT_NEAR(0.5 * (c.v + d.v), off.cy_px, 1e-9);
}

TEST(Display, RenderDrawsTheImageThePathAndNothingMirrored) {
  const geometry::CameraModel cam = camera();
  const cv::Mat src = source_image();
  cv::Mat out;
  render(valid_path(0.1, 0.3), src, cam, DisplayParams{}, out);
  ASSERT_EQ(out.rows, 480 + kPanelHeightPx);
  ASSERT_EQ(out.cols, 640);
  const cv::Rect image_area(0, 0, 640, 480);
  ASSERT_EQ(count_colour(src, image_area, display_colours::kPath), 0);
  const geometry::Vec2 crossing{0.0, 0.1};
  for (double t : {-0.3, -0.15, 0.0, 0.15, 0.3}) {
    const geometry::Vec2 p = crossing + t * geometry::Vec2{std::cos(0.3), std::sin(0.3)};
    const geometry::Pixel px = geometry::project_body(cam, p, kH);
    const int u = static_cast<int>(std::lround(px.u));
    const int v = static_cast<int>(std::lround(px.v));
    EXPECT_TRUE(is_colour(out, u, v, display_colours::kPath)) << "t " << t << " at " << u << "," << v;
    const int u_mirror = static_cast<int>(std::lround(2.0 * cam.cx_px - px.u));
    EXPECT_FALSE(is_colour(out, u_mirror, v, display_colours::kPath)) << "nothing at the mirrored place";
  }
  // The reference point is marked at the principal point.
  EXPECT_TRUE(is_colour(out, 319 + 6, 239, display_colours::kReference) ||
              is_colour(out, 320 + 6, 240, display_colours::kReference));
  // Away from the overlays (and the HUD's boxes) the image is the source, pixel for pixel.
  const cv::Rect corner(200, 100, 60, 100);
  EXPECT_EQ(cv::norm(out(corner), src(corner), cv::NORM_INF), 0.0);
}

TEST(Display, TopDownViewFlipsTheImageAndItsPathButNotThePanel) {
  const geometry::CameraModel cam = camera();
  const cv::Mat src = source_image();
  DisplayParams p;
  p.top_down_view = true;
  cv::Mat out;
  render(valid_path(0.1, 0.0), src, cam, p, out);
  const geometry::Pixel px = geometry::project_body(cam, {0.0, 0.1}, kH);
  const int u = static_cast<int>(std::lround(px.u));
  const int u_flip = 639 - u;
  EXPECT_TRUE(is_colour(out, u_flip, 240, display_colours::kPath))
      << "the path to the left is on the left now";
  EXPECT_FALSE(is_colour(out, u, 240, display_colours::kPath));
  cv::Mat flipped;
  cv::flip(src, flipped, 1);
  const cv::Rect corner(200, 100, 60, 100);
  EXPECT_EQ(cv::norm(out(corner), flipped(corner), cv::NORM_INF), 0.0);
}

TEST(Display, InvalidOrStalePathsDrawNoLine) {
  const geometry::CameraModel cam = camera();
  const cv::Mat src = source_image();
  const cv::Rect image_area(0, 0, 640, 480);
  cv::Mat out;
  DisplayModel m = valid_path(0.1, 0.0);
  render(m, src, cam, DisplayParams{}, out);
  EXPECT_GT(count_colour(out, image_area, display_colours::kPath), 600) << "the line is there when valid";
  m.path_valid = false;
  render(m, src, cam, DisplayParams{}, out);
  EXPECT_EQ(count_colour(out, image_area, display_colours::kPath), 0);
  m = valid_path(0.1, 0.0);
  m.path_received_s = m.t_s - 0.6;  // older than stale_s = 0.5
  render(m, src, cam, DisplayParams{}, out);
  EXPECT_EQ(count_colour(out, image_area, display_colours::kPath), 0);
}

TEST(Display, TheGuidanceBarShowsTheStickAndTheTargetInTheSticksFrame) {
  const geometry::CameraModel cam = camera();
  DisplayModel m = valid_path(0.0, 0.0);
  m.phi_max_rad = 0.35;
  m.phi_y_rad = 0.175;  // half left
  m.phi_d_rad = -0.35;  // full right
  m.guidance_fresh = true;
  m.guidance_weight = 1.0;
  cv::Mat out;
  render(m, source_image(), cam, DisplayParams{}, out);
  const int y = 480 + kPanelHeightPx - 30 + 8;  // bar middle
  const int x0 = 40, x1 = 640 - 40, xc = (x0 + x1) / 2, half = (x1 - x0) / 2;
  EXPECT_TRUE(is_colour(out, xc - half / 2, y, display_colours::kStick)) << "stick left = bar left";
  EXPECT_TRUE(is_colour(out, xc + half, y - 10, display_colours::kTarget)) << "target right = bar right";
  const cv::Rect bar(0, 480, 640, kPanelHeightPx);
  EXPECT_GT(count_colour(out, bar, display_colours::kTarget), 100) << "marker and arrow toward the target";
  // Without fresh guidance there is no target marker.
  m.guidance_fresh = false;
  render(m, source_image(), cam, DisplayParams{}, out);
  EXPECT_EQ(count_colour(out, bar, display_colours::kTarget), 0);
  EXPECT_GT(count_colour(out, bar, display_colours::kStick), 50);
}

TEST(Display, ScaledImagesKeepTheOverlayOnThePath) {
  const geometry::CameraModel cam = camera();
  DisplayParams p;
  p.scale = 0.5;
  cv::Mat out;
  render(valid_path(0.1, 0.0), source_image(), cam, p, out);
  EXPECT_EQ(out.rows, 240 + kPanelHeightPx);
  EXPECT_EQ(out.cols, 560) << "the panel keeps a readable width";
  const geometry::Pixel px = geometry::project_body(cam, {0.0, 0.1}, kH);
  EXPECT_TRUE(is_colour(out, static_cast<int>(std::lround(px.u * 0.5)), 120, display_colours::kPath));
}

TEST(Display, FramesDecodeFromEveryEncodingAndMalformedOnesAreRejected) {
  const cv::Mat src = source_image();
  CameraFrame f;
  cv::imencode(".jpg", src, f.data, {cv::IMWRITE_JPEG_QUALITY, 90});
  f.encoding = CameraFrame::Encoding::kJpeg;
  cv::Mat out;
  ASSERT_TRUE(decode_frame(f, out));
  // Measured 3.98 grey levels mean absolute error for this noise texture at quality 90.
  EXPECT_LT(cv::norm(out, src, cv::NORM_L1) / static_cast<double>(src.total() * 3), 5.0);

  f.encoding = CameraFrame::Encoding::kBgr8;
  f.width_px = src.cols;
  f.height_px = src.rows;
  f.data.assign(src.data, src.data + src.total() * 3);
  ASSERT_TRUE(decode_frame(f, out));
  EXPECT_EQ(cv::norm(out, src, cv::NORM_INF), 0.0);
  f.data.pop_back();
  EXPECT_FALSE(decode_frame(f, out)) << "size does not match width x height x 3";

  cv::Mat gray;
  cv::cvtColor(src, gray, cv::COLOR_BGR2GRAY);
  f.encoding = CameraFrame::Encoding::kGray8;
  f.data.assign(gray.data, gray.data + gray.total());
  ASSERT_TRUE(decode_frame(f, out));
  EXPECT_EQ(out.channels(), 3);
  EXPECT_EQ(out.at<cv::Vec3b>(100, 100)[1], gray.at<std::uint8_t>(100, 100));

  f.encoding = CameraFrame::Encoding::kJpeg;
  f.data.assign(1000, 0x55);
  EXPECT_FALSE(decode_frame(f, out)) << "not a JPEG";
}

TEST(Display, TheFeedHandsOverEachFrameOnceAndTheNewestModel) {
  DisplayFeed feed;
  CameraFrame in;
  in.data.assign(10, 1);
  in.seq = 5;
  feed.put_frame(in);
  DisplayModel m;
  m.e2_m = 0.25;
  feed.put_model(m);
  DisplayModel got;
  CameraFrame f;
  EXPECT_TRUE(feed.take(got, f));
  EXPECT_EQ(f.seq, 5u);
  EXPECT_EQ(f.data.size(), 10u);
  EXPECT_EQ(got.e2_m, 0.25);
  EXPECT_FALSE(feed.take(got, f)) << "no new frame";
  EXPECT_EQ(f.seq, 5u) << "the last frame stays";
}

}  // namespace
}  // namespace cohelm::haptic_console
