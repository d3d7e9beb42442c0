// The HUD as drawn (render(), no window): the banner's colour where the banner is, the
// guidance target at its place on the yaw scale, text in the text boxes, and the scaling.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <string>

#include "services/haptic_console/display.hpp"
#include "tests/unit/haptic_console/hud_fixture.hpp"
#include "tests/unit/haptic_console/pixels.hpp"

namespace cohelm::haptic_console {
namespace {

using testing::bright;
using testing::near_colour;
using testing::share_of;

geometry::CameraModel camera() {
  return geometry::CameraModel::from_fov(640, 480, 80.0 * geometry::kPi / 180.0);
}

// A mid-grey textured picture: none of the HUD's saturated colours in it.
cv::Mat picture() {
  cv::Mat img(480, 640, CV_8UC3);
  cv::RNG rng(3);
  rng.fill(img, cv::RNG::UNIFORM, cv::Scalar(60, 60, 60), cv::Scalar(160, 160, 160));
  return img;
}

// A healthy CC run (hud_fixture.hpp), guidance half right.
DisplayModel normal() {
  DisplayModel m;
  m.t_s = 100.0;
  m.device_ok = true;
  m.phi_max_rad = 0.35;
  m.hud = healthy_hud();
  m.hud.vehicle->yaw_rad = 0.3;
  return m;
}

// COHELM_HUD_PNG_DIR=dir writes every drawn window there (to look at the layout).
cv::Mat draw(const DisplayModel& m, const DisplayParams& p = {}) {
  cv::Mat out;
  render(m, picture(), camera(), p, out);
  if (const char* dir = std::getenv("COHELM_HUD_PNG_DIR"); dir != nullptr) {
    static int n = 0;
    cv::imwrite(std::string(dir) + "/hud_" + std::to_string(n++) + ".png", out);
  }
  return out;
}

TEST(HudDisplay, NormalHasNoBannerAndTextInEveryBox) {
  const cv::Mat out = draw(normal());
  const HudLayout l = hud_layout(640, 480);
  EXPECT_LT(share_of(out, l.banner, display_colours::kBannerAlarm), 0.01);
  EXPECT_LT(share_of(out, l.banner, display_colours::kBannerWarn), 0.01);
  EXPECT_GT(bright(out, l.left), 150) << "depth, battery, armed, mode";
  EXPECT_GT(bright(out, l.right), 300) << "video, recording, links";
  EXPECT_GT(bright(out, l.heading), 100) << "heading tape";
  EXPECT_GT(near_colour(out, l.right, display_colours::kRecDot, 0), 50) << "the recording dot";
}

TEST(HudDisplay, FailsafeIsARedBannerDisarmedAnAmberOne) {
  DisplayModel m = normal();
  m.hud.vehicle->failsafe = true;
  m.hud.vehicle->failsafe_reason = FailsafeReason::kCommandTimeout;
  const HudLayout l = hud_layout(640, 480);
  cv::Mat out = draw(m);
  EXPECT_GT(share_of(out, l.banner, display_colours::kBannerAlarm), 0.7);
  EXPECT_GT(bright(out, l.banner), 200) << "white text on it";
  m = normal();
  m.hud.vehicle->armed = false;
  m.hud.vehicle->failsafe = true;
  m.hud.vehicle->failsafe_reason = FailsafeReason::kDisarmed;
  out = draw(m);
  EXPECT_GT(share_of(out, l.banner, display_colours::kBannerWarn), 0.7);
  EXPECT_LT(share_of(out, l.banner, display_colours::kBannerAlarm), 0.01);
}

TEST(HudDisplay, StaleVideoIsAnAmberBanner) {
  DisplayModel m = normal();
  m.hud.video.last_s = 97.0;
  const cv::Mat out = draw(m);
  EXPECT_GT(share_of(out, hud_layout(640, 480).banner, display_colours::kBannerWarn), 0.7);
}

TEST(HudDisplay, AssistanceOffIsWrittenInAmber) {
  DisplayModel m = normal();
  const HudLayout l = hud_layout(640, 480);
  const cv::Scalar amber{0, 190, 255};
  const cv::Scalar green{90, 230, 90};
  cv::Mat out = draw(m);
  const int green_on = near_colour(out, l.assistance, green, 40);
  EXPECT_GT(green_on, 30);
  EXPECT_EQ(near_colour(out, l.assistance, amber, 40), 0);
  m.hud.status->active = false;
  m.hud.status->reason = AssistReason::kPathInvalid;
  out = draw(m);
  EXPECT_GT(near_colour(out, l.assistance, amber, 40), 60) << "ASSIST OFF: no valid path";
  EXPECT_EQ(near_colour(out, l.assistance, green, 40), 0);
}

TEST(HudDisplay, TheGuidanceTargetSitsAtItsPlaceOnTheYawScale) {
  for (double phi_d : {-0.175, 0.0875, 0.35}) {
    DisplayModel m = normal();
    m.hud.phi_d_rad = phi_d;
    const cv::Mat out = draw(m);
    const HudLayout l = hud_layout(640, 480);
    cv::Mat mask;
    cv::inRange(out(l.yaw), display_colours::kYawTarget, display_colours::kYawTarget, mask);
    // The bracket's columns: its centre is the target's place.
    cv::Mat cols;
    cv::reduce(mask, cols, 0, cv::REDUCE_MAX, -1);
    int first = -1, last = -1;
    for (int x = 0; x < cols.cols; ++x)
      if (cols.at<std::uint8_t>(0, x) > 0) {
        if (first < 0) first = x;
        last = x;
      }
    ASSERT_GE(first, 0) << phi_d;
    // Only the bracket when the arrow is on the other side; the far edge is the bracket's.
    const int want = yaw_scale_x(l, phi_d / 0.35) - l.yaw.x;
    const int hw = std::max(4, (l.yaw_x1 - l.yaw_x0) / 40);
    const int edge = phi_d < 0.0 ? last - hw : first + hw;
    EXPECT_NEAR(edge, want, 2) << "phi_d " << phi_d;
    EXPECT_EQ(phi_d<0.0, want>(l.yaw_x0 + l.yaw_x1) / 2 - l.yaw.x) << "right of centre when phi_d < 0";
  }
  // Stale guidance: no target, the stick still drawn.
  DisplayModel m = normal();
  m.hud.guidance_fresh = false;
  const cv::Mat out = draw(m);
  const HudLayout l = hud_layout(640, 480);
  EXPECT_EQ(share_of(out, l.yaw, display_colours::kYawTarget), 0.0);
  EXPECT_GT(share_of(out, l.yaw, display_colours::kYawStick), 0.0);
}

TEST(HudDisplay, HudOffLeavesTheImageAlone) {
  DisplayParams p;
  p.hud = false;
  const cv::Mat out = draw(normal(), p);
  const cv::Rect top(0, 0, 640, 100);
  EXPECT_EQ(cv::norm(out(top), picture()(top), cv::NORM_INF), 0.0);
}

TEST(HudDisplay, TheHudScalesWithTheVideo) {
  const geometry::CameraModel cam = camera();
  DisplayParams p;
  p.scale = 2.0;
  DisplayModel m = normal();
  m.hud.vehicle->failsafe = true;
  m.hud.vehicle->failsafe_reason = FailsafeReason::kWriterLost;
  cv::Mat out;
  render(m, picture(), cam, p, out);
  ASSERT_EQ(out.cols, 1280);
  const HudLayout l = hud_layout(1280, 960);
  EXPECT_NEAR(l.k, 2.0, 1e-12);
  EXPECT_GT(share_of(out, l.banner, display_colours::kBannerAlarm), 0.7);
  EXPECT_EQ(l.banner.height, 80);
}

TEST(HudDisplay, ALongReasonStaysInsideItsBox) {
  // The path rate degraded with vision's reason, longer than the right box is wide: it is
  // written smaller or cut, never over the video beside the box.
  DisplayModel m = normal();
  m.hud.path_valid.rate_hz = 2.0;
  m.hud.path_reject = "tape lost near the frame's edge in 3 of the last 4 frames";
  const cv::Mat out = draw(m);
  const HudLayout l = hud_layout(640, 480);
  const cv::Scalar amber{0, 190, 255};  // level_colour(kWarn)
  const cv::Rect inside = l.right;
  const cv::Rect beside(l.right.x + l.right.width, l.right.y, 640 - (l.right.x + l.right.width),
                        l.right.height);
  ASSERT_GT(beside.width, 0);
  EXPECT_GT(near_colour(out, inside, amber, 40), 20) << "the degraded path line is drawn";
  EXPECT_EQ(near_colour(out, beside, amber, 40), 0) << "text ran out of the box";
}

}  // namespace
}  // namespace cohelm::haptic_console
