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

using namespace cohelm;
using namespace cohelm::testing;
namespace hc = cohelm::haptic_console;

namespace {

constexpr double kH = 0.7;
constexpr double kE2 = 0.1;
constexpr double kE3 = 0.3;

bool exists(const std::string& p) {
  struct stat st {};
  return ::stat(p.c_str(), &st) == 0;
}

// The harness execs without a PATH search: find the tool.
std::string which(const std::string& name) {
  const char* path = std::getenv("PATH");
  std::string dirs = path != nullptr ? path : "/usr/bin:/bin";
  std::size_t i = 0;
  while (i <= dirs.size()) {
    const std::size_t j = std::min(dirs.find(':', i), dirs.size());
    const std::string cand = dirs.substr(i, j - i) + "/" + name;
    if (::access(cand.c_str(), X_OK) == 0) return cand;
    i = j + 1;
  }
  return name;
}

// The socket and lock file of X display n (snprintf: GCC 12 warns falsely on string + here).
std::string x_socket(int n) {
  char b[64];
  std::snprintf(b, sizeof b, "/tmp/.X11-unix/X%d", n);
  return b;
}
std::string x_lock(int n) {
  char b[64];
  std::snprintf(b, sizeof b, "/tmp/.X%d-lock", n);
  return b;
}

// An X server on a free display number of its own.
struct Xvfb {
  std::unique_ptr<Process> proc;
  std::string display;
  Xvfb() {
    for (int n = 140 + static_cast<int>(getpid() % 40); n < 240 && !proc; ++n) {
      if (exists(x_socket(n)) || exists(x_lock(n))) continue;
      char d[16];
      std::snprintf(d, sizeof d, ":%d", n);
      auto p = std::make_unique<Process>("Xvfb", std::vector<std::string>{which("Xvfb"), d, "-screen", "0",
                                                                          "1024x768x24", "-nolisten", "tcp"});
      for (int i = 0; i < 100 && p->running() && !exists(x_socket(n)); ++i)
        std::this_thread::sleep_for(std::chrono::milliseconds(50));
      if (p->running() && exists(x_socket(n))) {
        proc = std::move(p);
        display = d;
      }
    }
  }
};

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
  auto console =
      start_console({"--hand", "none", "--display", "--set", "display.rate_hz=15"}, {"DISPLAY=" + x.display});
  ASSERT_TRUE(console);
  ASSERT_TRUE(console->wait_for("display window", std::chrono::seconds(5)));

  dds::Participant pp(dds::resolve_domain(std::nullopt));
  dds::Writer<cohelm_camera_CameraImage> image_w(pp, "camera/image", dds::Profile::Sensor, dds::QosConfig{});
  dds::Writer<cohelm_perception_PathObservation> path_w(pp, "vision/path", dds::Profile::Command,
                                                        dds::QosConfig{});
  dds::Writer<cohelm_control_ControlStatus> status_w(pp, "control/status", dds::Profile::Sensor,
                                                     dds::QosConfig{});
  dds::Writer<cohelm_vehicle_VehicleState> vehicle_w(pp, "vehicle/state", dds::Profile::Sensor,
                                                     dds::QosConfig{});
  dds::Writer<cohelm_control_HapticGuidance> guidance_w(pp, "control/guidance", dds::Profile::Command,
                                                        dds::QosConfig{});

  const geometry::CameraModel cam = geometry::CameraModel::from_fov(640, 480, 80.0 * geometry::kPi / 180.0);
  const cv::Mat src = camera_picture(cam);
  std::vector<std::uint8_t> jpeg;
  cv::imencode(".jpg", src, jpeg, {cv::IMWRITE_JPEG_QUALITY, 92});
  const cv::Mat sent = cv::imdecode(jpeg, cv::IMREAD_COLOR);  // what the console can show

  // The bus keeps flowing until the screenshot is taken: on a loaded machine `import` can
  // take longer than the guidance staleness timeout, and a stopped stream would then show
  // "stale" (found when the suite ran beside four builds).
  std::atomic<bool> publishing{true};
  std::uint32_t seq = 0;
  auto publish_once = [&] {
    cohelm_camera_CameraImage img{};
    img.stamp_ns = dds::now_ns();
    img.seq = ++seq;
    img.encoding = cohelm_camera_ENCODING_JPEG;
    img.width = static_cast<std::uint16_t>(cam.width_px);
    img.height = static_cast<std::uint16_t>(cam.height_px);
    img.fx_px = cam.fx_px;
    img.fy_px = cam.fy_px;
    img.cx_px = cam.cx_px;
    img.cy_px = cam.cy_px;
    img.data = {static_cast<std::uint32_t>(jpeg.size()), static_cast<std::uint32_t>(jpeg.size()), jpeg.data(),
                false};
    image_w.write(img);
    cohelm_perception_PathObservation obs{};
    obs.stamp_ns = dds::now_ns();
    obs.valid = true;
    obs.status = cohelm_perception_OBS_OK;
    obs.e2_m = kE2;
    obs.e3_rad = kE3;
    obs.confidence = 1.0;
    obs.last_tag_id = -1;
    path_w.write(obs);
    cohelm_control_ControlStatus st{};
    st.stamp_ns = dds::now_ns();
    st.mode = cohelm_control_MODE_CC;
    st.assist_active = true;
    st.reason = cohelm_control_ASSIST_ACTIVE;
    st.blend = 1.0;
    status_w.write(st);
    cohelm_vehicle_VehicleState vs{};
    vs.stamp_ns = dds::now_ns();
    vs.camera_distance_m = kH;
    vehicle_w.write(vs);
    cohelm_control_HapticGuidance g{};
    g.stamp_ns = dds::now_ns();
    g.phi_d_rad = -0.2;
    g.kp_n_rad = 4.0;
    g.kd_n_s_rad = 0.1;
    g.active = true;
    g.blend = 1.0;
    guidance_w.write(g);
  };
  std::thread publisher([&] {
    while (publishing.load()) {
      publish_once();
      std::this_thread::sleep_for(std::chrono::milliseconds(33));
    }
  });
  struct Join {
    std::atomic<bool>& flag;
    std::thread& t;
    ~Join() {
      flag.store(false);
      if (t.joinable()) t.join();
    }
  } join{publishing, publisher};
  std::this_thread::sleep_for(std::chrono::seconds(3));
  const std::string shot =
      (std::filesystem::temp_directory_path() / ("cohelm_display_" + std::to_string(getpid()) + ".png"))
          .string();
  const auto [rc, out] = run("import", {which("import"), "-window", "root", shot}, std::chrono::seconds(20),
                             {"DISPLAY=" + x.display});
  ASSERT_EQ(rc, 0) << out;
  const cv::Mat screen = cv::imread(shot, cv::IMREAD_COLOR);
  if (std::getenv("COHELM_KEEP_SCREENSHOT") == nullptr) std::filesystem::remove(shot);
  ASSERT_FALSE(screen.empty());

  // Where is the camera image? A patch from its upper left (no overlay there) locates it.
  const cv::Rect patch_r(40, 40, 200, 150);
  cv::Mat score;
  cv::matchTemplate(screen, sent(patch_r), score, cv::TM_CCOEFF_NORMED);
  double best = 0.0;
  cv::Point at;
  cv::minMaxLoc(score, nullptr, &best, nullptr, &at);
  std::printf("camera image found at (%d, %d) of the screen, match %.4f\n", at.x - patch_r.x,
              at.y - patch_r.y, best);
  ASSERT_GT(best, 0.95) << "the camera image is not on the screen";
  const cv::Point origin(at.x - patch_r.x, at.y - patch_r.y);
  const cv::Rect shown(origin.x, origin.y, cam.width_px, cam.height_px);
  ASSERT_TRUE((cv::Rect(0, 0, screen.cols, screen.rows) & shown) == shown) << "the image is cut off";

  // Same picture: the same statistics away from the overlay, to JPEG precision.
  const cv::Rect left(0, 0, 200, cam.height_px);  // the path and the reference mark are right of u = 300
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
