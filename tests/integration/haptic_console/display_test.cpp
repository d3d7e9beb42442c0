// The display window of the real haptic_console process under Xvfb: camera/image, vision/path,
// control/status, vehicle/state and guidance come over DDS from the test, a screenshot of the
// X screen is taken with ImageMagick's `import`, and it must show the camera image (found by
// template matching, same pixel statistics) with the path overlay where the upward camera
// sees the path (mirrored: image right = vehicle left), the reference mark and the bar.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <thread>

#include "services/haptic_console/display.hpp"
#include "tests/integration/haptic_console/console_bus.hpp"
#include "tests/integration/haptic_console/display_bus.hpp"
#include "tests/integration/haptic_console/xvfb.hpp"

using namespace cohelm;
using namespace cohelm::testing;
namespace hc = cohelm::haptic_console;

namespace {

constexpr double kH = 0.7;
constexpr double kE2 = 0.1;
constexpr double kE3 = 0.3;

// A picture with structure (gradient, blobs, fine noise), no overlay colour in it, and a dark
// tape along the path the observation reports.
cv::Mat camera_picture(const geometry::CameraModel& cam) {
  cv::Mat img(cam.height_px, cam.width_px, CV_8UC3);
  for (int v = 0; v < img.rows; ++v)
    for (int u = 0; u < img.cols; ++u)
      img.at<cv::Vec3b>(v, u) =
          cv::Vec3b(static_cast<std::uint8_t>(40 + u / 5), static_cast<std::uint8_t>(60 + v / 4),
                    static_cast<std::uint8_t>(90));
  cv::RNG rng(11);
  for (int i = 0; i < 40; ++i) {
    const cv::Point c(rng.uniform(0, img.cols), rng.uniform(0, img.rows));
    cv::circle(img, c, rng.uniform(8, 40),
               cv::Scalar(rng.uniform(30, 200), rng.uniform(30, 200), rng.uniform(30, 180)), cv::FILLED);
  }
  cv::Mat noise(img.size(), CV_8UC3);
  rng.fill(noise, cv::RNG::UNIFORM, cv::Scalar(0, 0, 0), cv::Scalar(20, 20, 20));
  img += noise;
  const auto [a, b] = hc::path_line_pixels(cam, kE2, kE3, kH, 0.6);
  cv::line(img, {static_cast<int>(a.u), static_cast<int>(a.v)},
           {static_cast<int>(b.u), static_cast<int>(b.v)}, cv::Scalar(30, 30, 30), 14);
  return img;
}

int count_colour(const cv::Mat& img, const cv::Rect& r, const cv::Scalar& c) {
  cv::Mat mask;
  cv::inRange(img(r), c, c, mask);
  return cv::countNonZero(mask);
}

}  // namespace

TEST(HapticConsoleDisplay, TheWindowShowsTheCameraImagePathOverlayAndGuidanceBar) {
  Xvfb x;
  ASSERT_TRUE(x.proc) << "could not start Xvfb";
  auto console = start_window_console(x);
  ASSERT_TRUE(console);
  DisplayBus bus;
  const geometry::CameraModel cam = geometry::CameraModel::from_fov(640, 480, 80.0 * geometry::kPi / 180.0);
  const cv::Mat src = camera_picture(cam);
  std::vector<std::uint8_t> jpeg;
  const cv::Mat sent = jpeg_of(src, jpeg);  // what the console can show

  Repeater publisher(
      [&] {
        bus.image(cam, jpeg);
        cohelm_perception_PathObservation obs{};
        obs.stamp_ns = dds::now_ns();
        obs.valid = true;
        obs.status = cohelm_perception_OBS_OK;
        obs.e2_m = kE2;
        obs.e3_rad = kE3;
        obs.confidence = 1.0;
        obs.last_tag_id = -1;
        bus.path_w.write(obs);
        bus.status(true, cohelm_control_ASSIST_ACTIVE, 1.0);
        cohelm_vehicle_VehicleState vs{};
        vs.stamp_ns = dds::now_ns();
        vs.camera_distance_m = kH;
        bus.vehicle_w.write(vs);
        bus.guidance(-0.2, true);
      },
      std::chrono::milliseconds(33));
  std::this_thread::sleep_for(std::chrono::seconds(3));
  std::string why;
  const cv::Mat screen = screenshot(x, "display", &why);
  ASSERT_FALSE(screen.empty()) << why;

  // Where is the camera image? A patch clear of the HUD's boxes and the overlay locates it.
  double best = 0.0;
  const cv::Point origin = locate_image(screen, sent, kHudFreePatch, &best);
  std::printf("camera image found at (%d, %d) of the screen, match %.4f\n", origin.x, origin.y, best);
  ASSERT_GT(best, 0.95) << "the camera image is not on the screen";
  const cv::Rect shown(origin.x, origin.y, cam.width_px, cam.height_px);
  ASSERT_TRUE((cv::Rect(0, 0, screen.cols, screen.rows) & shown) == shown) << "the image is cut off";

  // Same picture: the same statistics away from the overlay, to JPEG precision.
  const cv::Rect left = kHudFreePatch;  // the path and the reference mark are right of u = 300
  cv::Scalar m_src, s_src, m_scr, s_scr;
  cv::meanStdDev(sent(left), m_src, s_src);
  cv::meanStdDev(screen(left + origin), m_scr, s_scr);
  for (int c = 0; c < 3; ++c) {
    EXPECT_NEAR(m_scr[c], m_src[c], 2.0) << "channel " << c;
    EXPECT_NEAR(s_scr[c], s_src[c], 2.0) << "channel " << c;
  }
  EXPECT_GT(s_scr[1], 15.0) << "not a blank window";

  // The path overlay runs along the tape, right of centre (e2 > 0: path to the LEFT).
  const int path_px = count_colour(screen, shown, hc::display_colours::kPath);
  EXPECT_GT(path_px, 1000);
  int on_line = 0, mirrored = 0;
  for (double t = -0.35; t <= 0.35; t += 0.05) {
    const geometry::Vec2 p = geometry::Vec2{0.0, kE2} + t * geometry::Vec2{std::cos(kE3), std::sin(kE3)};
    const geometry::Pixel px = geometry::project_body(cam, p, kH);
    const cv::Point c(origin.x + static_cast<int>(std::lround(px.u)),
                      origin.y + static_cast<int>(std::lround(px.v)));
    const cv::Point cm(origin.x + static_cast<int>(std::lround(2.0 * cam.cx_px - px.u)), c.y);
    on_line += count_colour(screen, cv::Rect(c.x - 1, c.y - 1, 3, 3), hc::display_colours::kPath) > 0 ? 1 : 0;
    // Where the path crosses the image centre line it is its own mirror image.
    if (std::abs(px.u - cam.cx_px) > 20.0)
      mirrored +=
          count_colour(screen, cv::Rect(cm.x - 1, cm.y - 1, 3, 3), hc::display_colours::kPath) > 0 ? 1 : 0;
  }
  EXPECT_EQ(on_line, 15) << "every sampled point of the path has the overlay";
  EXPECT_EQ(mirrored, 0) << "nothing at the unmirrored place";
  EXPECT_GT(count_colour(screen, shown, hc::display_colours::kReference), 40) << "reference mark";

  // The panel below: the stick (yellow) and the guidance target (green, to the right).
  const cv::Rect panel(origin.x, origin.y + cam.height_px, 560, hc::kPanelHeightPx);
  ASSERT_TRUE((cv::Rect(0, 0, screen.cols, screen.rows) & panel) == panel);
  EXPECT_GT(count_colour(screen, panel, hc::display_colours::kStick), 50);
  EXPECT_GT(count_colour(screen, panel, hc::display_colours::kTarget), 50);
  cv::Mat green;
  cv::inRange(screen(panel), hc::display_colours::kTarget, hc::display_colours::kTarget, green);
  const cv::Moments mo = cv::moments(green, true);
  EXPECT_GT(mo.m10 / mo.m00, 280.0) << "phi_d < 0 (right) is drawn right of the bar's centre";

  EXPECT_TRUE(console->running());
  console->stop();
  EXPECT_TRUE(console->wait_for("display: [0-9]+ frames drawn, 0 decode errors", std::chrono::seconds(2)));
}
