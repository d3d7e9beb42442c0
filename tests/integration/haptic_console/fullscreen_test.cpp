// display.fullscreen for real: the haptic_console process under Xvfb with a window manager
// (openbox, which honours _NET_WM_STATE_FULLSCREEN as a pilot's desktop does), and the screen
// must be the console's: the drawing stretched to the screen's height with its aspect kept,
// centred, and the HUD where the layout puts it, scaled (the banner of a console that has no
// vehicle state yet). Without a window manager the request does nothing (Xvfb alone), so the
// test needs one: openbox is in deploy/debian-packages.txt.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <opencv2/imgproc.hpp>
#include <thread>

#include "services/haptic_console/display.hpp"
#include "tests/integration/haptic_console/console_bus.hpp"
#include "tests/integration/haptic_console/xvfb.hpp"
#include "tests/unit/haptic_console/pixels.hpp"

using namespace cohelm;
using namespace cohelm::testing;
namespace hc = cohelm::haptic_console;

namespace {

constexpr int kScreenW = 1280;
constexpr int kScreenH = 800;

// True once a window manager has announced itself on the root window (EWMH), within 10 s.
bool wait_for_window_manager(const Xvfb& x) {
  for (int i = 0; i < 100; ++i) {
    const auto [rc, out] = run("xprop", {which("xprop"), "-root", "_NET_SUPPORTING_WM_CHECK"},
                               std::chrono::seconds(5), {"DISPLAY=" + x.display});
    if (rc == 0 && out.find("window id") != std::string::npos) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  return false;
}

// The bounding box of the console's drawing on the screen: its pixels are dark (the panel
// and the empty video are grey, the HUD boxes dark grey), the rest of a full-screen window
// is the toolkit's light background, and the bare X root is black (so a window that did not
// go full screen shows as a small box at its natural size).
cv::Rect drawing_box(const cv::Mat& screen) {
  cv::Mat grey, mask;
  cv::cvtColor(screen, grey, cv::COLOR_BGR2GRAY);
  cv::inRange(grey, 10, 200, mask);  // the drawing's greys (28-70), neither black nor light (239)
  return cv::boundingRect(mask);
}

}  // namespace

TEST(HapticConsoleFullscreen, TheDrawingFillsTheScreenWithItsAspectKept) {
  Xvfb x("1280x800x24");
  ASSERT_TRUE(x.proc) << "could not start Xvfb";
  // The X server answers before the window manager starts. (A CI run and a local run of the
  // suite saw openbox fail to open the display; the cause was the server's reset after this
  // poll's last client left, which Xvfb's -noreset now rules out, see xvfb.hpp.)
  bool answers = false;
  for (int i = 0; i < 50 && !answers; ++i) {
    answers =
        run("xprop", {which("xprop"), "-root"}, std::chrono::seconds(5), {"DISPLAY=" + x.display}).first == 0;
    if (!answers) std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  ASSERT_TRUE(answers) << "Xvfb " << x.display << " does not answer";
  Process wm("openbox", {which("openbox")}, {"DISPLAY=" + x.display});
  ASSERT_TRUE(wait_for_window_manager(x)) << "openbox did not come up (deploy/debian-packages.txt has it)";

  auto console = start_console(
      {"--hand", "none", "--display", "--set", "display.rate_hz=15", "--set", "display.fullscreen=true"},
      {"DISPLAY=" + x.display});
  ASSERT_TRUE(console);
  ASSERT_TRUE(console->wait_for("display window", std::chrono::seconds(10)));

  // What the console draws at display.scale 1: the 640 x 480 view (no camera yet: the
  // default camera model) over the status panel.
  const int canvas_w = 640;
  const int canvas_h = 480 + hc::kPanelHeightPx;
  const double k = static_cast<double>(kScreenH) / canvas_h;  // stretched to the height
  const int want_w = static_cast<int>(std::lround(canvas_w * k));

  // The window manager maps, then resizes the window; HighGUI redraws at 15 Hz: retry until
  // the drawing has its full-screen size (or give up after 10 s).
  cv::Mat screen;
  cv::Rect box;
  std::string why;
  for (int attempt = 0; attempt < 20; ++attempt) {
    std::this_thread::sleep_for(std::chrono::milliseconds(500));
    screen = screenshot(x, "fullscreen", &why);
    ASSERT_FALSE(screen.empty()) << why;
    box = drawing_box(screen);
    if (box.height >= kScreenH - 2) break;
  }
  std::printf("screen %dx%d, drawing at (%d, %d) %dx%d, expected %dx%d centred\n", screen.cols, screen.rows,
              box.x, box.y, box.width, box.height, want_w, kScreenH);
  ASSERT_EQ(screen.cols, kScreenW);
  ASSERT_EQ(screen.rows, kScreenH);
  EXPECT_GE(box.height, kScreenH - 2) << "the drawing does not fill the screen's height";
  EXPECT_NEAR(box.width, want_w, 4) << "the drawing's aspect is not kept";
  EXPECT_NEAR(box.x, (kScreenW - want_w) / 2, 4) << "the drawing is not centred";

  // The HUD where its layout says, scaled: the red banner (no vehicle state yet), inner part
  // (the text and the scaled edges are not the banner's colour).
  const hc::HudLayout l = hc::hud_layout(canvas_w, 480);
  const cv::Rect banner(box.x + static_cast<int>(std::lround(l.banner.x * k)) + 10,
                        box.y + static_cast<int>(std::lround(l.banner.y * k)) + 3,
                        static_cast<int>(std::lround(l.banner.width * k)) - 20,
                        static_cast<int>(std::lround(l.banner.height * k)) - 6);
  ASSERT_EQ(cv::Rect(0, 0, screen.cols, screen.rows) & banner, banner);
  const double red = share_of(screen, banner, hc::display_colours::kBannerAlarm);
  std::printf("banner region (%d, %d) %dx%d: %.2f red\n", banner.x, banner.y, banner.width, banner.height,
              red);
  EXPECT_GT(red, 0.6) << "the banner is not where the scaled layout puts it";
  if (std::getenv("COHELM_KEEP_SCREENSHOT") != nullptr) cv::imwrite("fullscreen.png", screen);

  console.reset();  // stops it (SIGTERM) while the X server is still up
}
