// The HUD of the real haptic_console process under Xvfb, in each state a pilot meets: the
// test publishes camera/image, vehicle/state, control/status and control/guidance over DDS,
// switches the state, and screenshots the X screen with `import`. Checked on the pixels:
// the banner's colour where the banner is (none / red / amber), the guidance target's place
// on the yaw scale, the assistance line's colour, and text in the HUD's boxes.
// COHELM_HUD_SHOT_DIR=dir keeps the window of every state there (the operator guide's images).
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <thread>

#include "services/haptic_console/display.hpp"
#include "tests/integration/haptic_console/console_bus.hpp"
#include "tests/integration/haptic_console/display_bus.hpp"
#include "tests/integration/haptic_console/xvfb.hpp"
#include "tests/unit/haptic_console/pixels.hpp"

using namespace cohelm;
using namespace cohelm::testing;
namespace hc = cohelm::haptic_console;

namespace {

constexpr double kPhiMax = 0.35;  // yaw.phi_max_rad default
constexpr double kPhiD = -0.175;  // guidance half right

enum class State { kNormal, kAssistOff, kFailsafe, kStaleVideo, kDisarmed };

cv::Mat camera_picture(const geometry::CameraModel& cam) {
  cv::Mat img(cam.height_px, cam.width_px, CV_8UC3);
  cv::RNG rng(5);
  rng.fill(img, cv::RNG::UNIFORM, cv::Scalar(50, 70, 60), cv::Scalar(150, 170, 140));
  cv::GaussianBlur(img, img, {7, 7}, 2.0);
  for (int i = 0; i < 30; ++i)
    cv::circle(img, {rng.uniform(0, img.cols), rng.uniform(0, img.rows)}, rng.uniform(6, 30),
               cv::Scalar(rng.uniform(40, 160), rng.uniform(40, 160), rng.uniform(40, 160)), cv::FILLED);
  return img;
}

// The right edge of the green target bracket on the yaw scale minus its half width: the
// target's x (the arrow, when there is one, lies on the stick's side, left of it here).
int target_x(const cv::Mat& screen, const cv::Rect& yaw, int half_width) {
  cv::Mat mask, cols;
  cv::inRange(screen(yaw), hc::display_colours::kYawTarget, hc::display_colours::kYawTarget, mask);
  cv::reduce(mask, cols, 0, cv::REDUCE_MAX, -1);
  int last = -1;
  for (int x = 0; x < cols.cols; ++x)
    if (cols.at<std::uint8_t>(0, x) > 0) last = x;
  return last < 0 ? -1 : yaw.x + last - half_width;
}

}  // namespace

TEST(HapticConsoleHud, EachStateShowsWhatThePilotMustSee) {
  Xvfb x;
  ASSERT_TRUE(x.proc) << "could not start Xvfb";
  auto console = start_window_console(x);
  ASSERT_TRUE(console);
  // A recorder on the bus: the HUD shows REC with its red dot (discovery: its participant's
  // name), and NOT RECORDING once it has stopped.
  const std::filesystem::path rec_dir =
      std::filesystem::temp_directory_path() / ("cohelm_hud_rec_" + std::to_string(getpid()));
  struct Cleanup {
    std::filesystem::path dir;
    ~Cleanup() { std::filesystem::remove_all(dir); }
  } cleanup{rec_dir};
  auto recorder = std::make_unique<Process>(
      "recorder", std::vector<std::string>{bin("recorder"), "--out", rec_dir.string()});
  ASSERT_TRUE(recorder->wait_ready(std::chrono::seconds(20)));
  DisplayBus bus;
  const geometry::CameraModel cam = geometry::CameraModel::from_fov(640, 480, 80.0 * geometry::kPi / 180.0);
  const cv::Mat src = camera_picture(cam);
  std::vector<std::uint8_t> jpeg;
  const cv::Mat sent = jpeg_of(src, jpeg);  // what the console can show

  std::atomic<State> state{State::kNormal};
  Repeater publisher(
      [&] {
        const State s = state.load();
        if (s != State::kStaleVideo) bus.image(cam, jpeg);
        cohelm_vehicle_VehicleState vs{};
        vs.stamp_ns = dds::now_ns();
        vs.depth_m = 1.8;
        vs.camera_distance_m = 0.7;
        vs.yaw_rad = 0.4;
        vs.armed = s != State::kDisarmed;
        vs.failsafe = s == State::kFailsafe || s == State::kDisarmed;
        vs.failsafe_reason = s == State::kFailsafe   ? cohelm_vehicle_FAILSAFE_COMMAND_TIMEOUT
                             : s == State::kDisarmed ? cohelm_vehicle_FAILSAFE_DISARMED
                                                     : cohelm_vehicle_FAILSAFE_NONE;
        vs.battery_v = 15.8;
        vs.link_ok = true;
        vs.vehicle_mode = 19;
        bus.vehicle_w.write(vs);
        const bool off = s == State::kAssistOff;
        bus.status(!off, off ? cohelm_control_ASSIST_PATH_INVALID : cohelm_control_ASSIST_ACTIVE,
                   off ? 0.0 : 1.0);
        bus.guidance(kPhiD, !off);
      },
      std::chrono::milliseconds(33));

  const hc::HudLayout l = hc::hud_layout(cam.width_px, cam.height_px);
  const int hw = std::max(4, (l.yaw_x1 - l.yaw_x0) / 40);
  const cv::Scalar amber{0, 190, 255};
  const char* keep = std::getenv("COHELM_HUD_SHOT_DIR");
  auto shoot = [&](State s, const char* name) {
    state.store(s);
    // The stream settles (stale video needs > display.stale_s without frames; the guidance
    // weight fades in 0.25 s) and the window redraws at 15 Hz.
    std::this_thread::sleep_for(std::chrono::milliseconds(2000));
    // The first state also waits for discovery and the first frames: retry until the
    // camera image is on the screen.
    std::string why;
    cv::Mat screen;
    double best = 0.0;
    cv::Point origin;
    for (int attempt = 0; attempt < 8; ++attempt) {
      screen = screenshot(x, name, &why);
      if (screen.empty()) break;
      origin = locate_image(screen, sent, kHudFreePatch, &best);
      if (best > 0.9) break;
      std::this_thread::sleep_for(std::chrono::milliseconds(1000));
    }
    EXPECT_FALSE(screen.empty()) << why;
    if (screen.empty()) return std::pair<cv::Mat, cv::Point>{};
    EXPECT_GT(best, 0.9) << name << ": the camera image is not on the screen";
    const cv::Rect win(origin.x, origin.y, cam.width_px, cam.height_px + hc::kPanelHeightPx);
    if ((cv::Rect(0, 0, screen.cols, screen.rows) & win) != win) {
      ADD_FAILURE() << name << ": the window is not (all) on the screen";
      return std::pair<cv::Mat, cv::Point>{};
    }
    if (keep != nullptr) cv::imwrite(std::string(keep) + "/hud_" + name + ".png", screen(win));
    std::printf("%s: window at (%d, %d), match %.3f\n", name, origin.x, origin.y, best);
    return std::pair<cv::Mat, cv::Point>{screen, origin};
  };

  {
    const auto [screen, o] = shoot(State::kNormal, "normal");
    ASSERT_FALSE(screen.empty());
    EXPECT_LT(share_of(screen, l.banner + o, hc::display_colours::kBannerAlarm), 0.01) << "no banner";
    EXPECT_LT(share_of(screen, l.banner + o, hc::display_colours::kBannerWarn), 0.01) << "no banner";
    EXPECT_GT(bright(screen, l.left + o), 100) << "depth, battery, armed, mode";
    EXPECT_GT(bright(screen, l.right + o), 200) << "video and link health";
    EXPECT_GT(bright(screen, l.heading + o), 80) << "heading tape";
    const int want = hc::yaw_scale_x(l, kPhiD / kPhiMax) + o.x;
    const int got = target_x(screen, l.yaw + o, hw);
    EXPECT_NEAR(got, want, 3) << "the guidance target half right on the yaw scale";
    EXPECT_GT(got, hc::yaw_scale_x(l, 0.0) + o.x + 50) << "right of centre";
    EXPECT_GT(share_of(screen, l.right + o, hc::display_colours::kRecDot) * (l.right + o).area(), 60)
        << "the recording dot";
  }
  {
    const auto [screen, o] = shoot(State::kAssistOff, "assist_off");
    ASSERT_FALSE(screen.empty());
    EXPECT_GT(near_colour(screen, l.assistance + o, amber, 40), 60) << "ASSIST OFF: no valid path, in amber";
    EXPECT_EQ(target_x(screen, l.yaw + o, hw), -1) << "no target while the guidance is inactive";
    EXPECT_LT(share_of(screen, l.banner + o, hc::display_colours::kBannerAlarm), 0.01);
  }
  {
    const auto [screen, o] = shoot(State::kFailsafe, "failsafe");
    ASSERT_FALSE(screen.empty());
    EXPECT_GT(share_of(screen, l.banner + o, hc::display_colours::kBannerAlarm), 0.6) << "red banner";
    EXPECT_GT(bright(screen, l.banner + o), 150) << "its text";
  }
  {
    const auto [screen, o] = shoot(State::kStaleVideo, "stale_video");
    ASSERT_FALSE(screen.empty());
    EXPECT_GT(share_of(screen, l.banner + o, hc::display_colours::kBannerWarn), 0.6) << "amber banner";
    EXPECT_GT(near_colour(screen, l.right + o, amber, 40), 30) << "the video line in amber";
  }
  {
    const auto [screen, o] = shoot(State::kDisarmed, "disarmed");
    ASSERT_FALSE(screen.empty());
    EXPECT_GT(share_of(screen, l.banner + o, hc::display_colours::kBannerWarn), 0.6) << "amber banner";
    EXPECT_LT(share_of(screen, l.banner + o, hc::display_colours::kBannerAlarm), 0.01)
        << "not a failsafe alarm";
    EXPECT_GT(near_colour(screen, l.left + o, amber, 40), 30) << "DISARMED in amber";
  }
  recorder->stop();
  {
    const auto [screen, o] = shoot(State::kNormal, "not_recording");
    ASSERT_FALSE(screen.empty());
    EXPECT_EQ(share_of(screen, l.right + o, hc::display_colours::kRecDot), 0.0) << "no recording dot";
    const cv::Rect rec_line(l.right.x, l.right.y + 20, l.right.width, 20);
    EXPECT_GT(near_colour(screen, rec_line + o, amber, 40), 30) << "NOT RECORDING in amber";
  }
  EXPECT_TRUE(console->running());
  console->stop();
  EXPECT_TRUE(console->wait_for("display: [0-9]+ frames drawn, 0 decode errors", std::chrono::seconds(2)));
}
