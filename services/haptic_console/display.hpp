// The operator display: the latest camera image with the detected path drawn over it, and a
// panel with e2 / e3, the assistance state and its reason, the guidance direction (the
// stick phi_y against the guidance target phi_d) and the speed.
//
// Geometry: the camera looks UP, so the image is the surface seen from below: image right
// is the vehicle's LEFT (frames.hpp). The detected path is the line through the point where
// it crosses the vehicle's lateral axis at the reference point (body (xi_c, eta_c + e2),
// (xi_c, eta_c) = the camera's optical centre, whose surface point is the reference point)
// with direction e3 from the vehicle's forward axis, projected with camera.hpp's
// project_body at the camera's distance to the surface. A path to the vehicle's left
// (e2 > 0) is therefore drawn RIGHT of the image centre. With top_down_view the image and
// its path overlay are flipped left-right, so the picture reads like the top-down map
// (forward up, left on the left); the panel is never flipped.
//
// Threads: render() is pure (OpenCV drawing only). DisplayFeed is a mutex-protected
// mailbox between the DDS thread and the display thread (the haptic loop never uses it).
// DisplayWindow owns the display thread, the only thread that calls HighGUI.
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <mutex>
#include <opencv2/core.hpp>
#include <string>
#include <string_view>
#include <thread>
#include <vector>

#include "common/geometry/camera.hpp"
#include "services/haptic_console/core/hud.hpp"

namespace cohelm::haptic_console {

struct DisplayParams {
  /// Redraw rate of the window; default 30, range [1, 30], Hz.
  double rate_hz{30.0};
  /// Scale of the camera image on screen; default 1, range [0.25, 4], 1.
  double scale{1.0};
  /// Flip the image (and its path overlay) left-right so it reads like the top-down map;
  /// default false (the raw upward view: image right = vehicle left).
  bool top_down_view{false};
  /// Camera to surface distance used until vehicle/state reports one; default 0.7, range
  /// [0.05, 10], m.
  double camera_distance_m{0.7};
  /// Inputs older than this are shown as stale (grey, no path line); default 0.5, range
  /// [0.05, 10], s.
  double stale_s{0.5};
  /// Half length of the drawn path line on the surface; default 0.4, range [0.05, 5], m.
  double path_half_length_m{0.4};
  /// Window title; default "cohelm haptic console".
  std::string window_name{"cohelm haptic console"};
  /// Draw the HUD (core/hud.hpp) over the video; default true.
  bool hud{true};
  /// Full-screen window: asks the window manager for full screen and lets HighGUI stretch
  /// the drawing (at scale) to it, aspect kept; default false.
  bool fullscreen{false};
  /// Nice value of the display thread (and of the OpenCV worker threads it starts), so that
  /// drawing yields the CPU to the 1 kHz loop and the DDS threads; default 0 (unchanged),
  /// range [0, 19].
  int nice{0};
  /// Thresholds of the HUD's levels (hud.* keys; stale_s is display.stale_s).
  HudParams hud_params{};
};

/// Colours of the overlays (BGR), fixed so that tests and people can find them.
namespace display_colours {
inline const cv::Scalar kPath{255, 0, 255};        ///< magenta: the detected path
inline const cv::Scalar kReference{255, 255, 0};   ///< cyan: the reference point
inline const cv::Scalar kStick{0, 255, 255};       ///< yellow: phi_y on the guidance bar
inline const cv::Scalar kTarget{0, 255, 0};        ///< green: phi_d on the guidance bar
inline const cv::Scalar kBannerAlarm{0, 0, 210};   ///< red: the HUD banner at HudLevel::kAlarm
inline const cv::Scalar kBannerWarn{0, 150, 255};  ///< amber: the HUD banner at HudLevel::kWarn
inline const cv::Scalar kYawTarget{0, 255, 0};     ///< green: the guidance target on the HUD's yaw scale
inline const cv::Scalar kYawStick{0, 255, 255};    ///< yellow: the stick on the HUD's yaw scale
inline const cv::Scalar kRecDot{0, 0, 255};        ///< red: the recording dot
}  // namespace display_colours

/// Where the HUD draws on the video (view pixels, before the top-down flip; the HUD itself
/// is drawn after it, so it never mirrors). Depends only on the view's size.
struct HudLayout {
  double k{1.0};             ///< text and line scale (1 at 640 px wide)
  cv::Rect heading;          ///< the heading tape, top
  cv::Rect banner;           ///< the banner, full width below the tape
  cv::Rect left;             ///< depth, battery, armed, mode
  cv::Rect right;            ///< video, recording, link health
  cv::Rect assistance;       ///< the assistance line above the yaw scale
  cv::Rect yaw;              ///< the yaw scale, bottom
  int yaw_x0{0}, yaw_x1{0};  ///< the scale's ends (full travel), px
};
HudLayout hud_layout(int view_w, int view_h);
/// x of a yaw-scale position (HudYawScale: > 0 = stick left = scale left).
int yaw_scale_x(const HudLayout& l, double pos);

/// One camera frame as received (camera/image).
struct CameraFrame {
  enum class Encoding : std::uint8_t { kJpeg, kGray8, kBgr8 };
  std::vector<std::uint8_t> data;
  Encoding encoding{Encoding::kJpeg};
  int width_px{0};
  int height_px{0};
  geometry::CameraModel camera;  ///< intrinsics and optical-centre offset from the message
  std::uint32_t seq{0};
  double received_s{0.0};  ///< monotonic receipt time, s
};

/// Everything the panel shows besides the image. Strings are views of static names.
struct DisplayModel {
  double t_s{0.0};  ///< monotonic time of the model, s
  // vision/path
  bool has_path{false};
  double path_received_s{0.0};
  bool path_valid{false};
  std::string_view path_status{"-"};
  double e2_m{0.0};
  double e3_rad{0.0};
  double rho_1_m{0.0};
  // control/status
  bool has_status{false};
  double status_received_s{0.0};
  std::string_view mode{"-"};
  bool assist_active{false};
  std::string_view reason{"-"};
  double blend{0.0};
  // vehicle/state
  bool has_camera_distance{false};
  double camera_distance_m{0.0};
  // the console itself
  double phi_y_rad{0.0};
  double phi_d_rad{0.0};        ///< guidance target as rendered (filtered), rad
  double guidance_weight{0.0};  ///< 0..1
  bool guidance_fresh{false};
  double phi_max_rad{0.35};
  double speed_m_s{0.0};
  double stick_x{0.0};
  bool device_ok{false};
  bool armed{true};
  bool assist_off{false};
  std::string_view mode_request{"-"};
  std::string_view device{"-"};
  double image_age_s{-1.0};  ///< age of the shown image, s (< 0: none); set by the display thread
  HudInputs hud;             ///< the HUD's inputs (hud.t_s is taken from t_s)
};

/// The two image points of the detected path line (see the header), in the camera's pixels.
std::pair<geometry::Pixel, geometry::Pixel> path_line_pixels(const geometry::CameraModel& cam, double e2_m,
                                                             double e3_rad, double distance_m,
                                                             double half_length_m);

/// Height of the panel below the image, px.
inline constexpr int kPanelHeightPx = 112;

/// Draws the whole window content into `out` (resized as needed): the image (BGR, may be
/// empty: a grey placeholder of the camera's size, 640 x 480 if unknown) scaled by
/// p.scale, its overlays, the HUD over it (p.hud), and the panel below it.
void render(const DisplayModel& m, const cv::Mat& image_bgr, const geometry::CameraModel& cam,
            const DisplayParams& p, cv::Mat& out);

/// Decodes a frame into BGR; false (out untouched) when it is malformed.
bool decode_frame(const CameraFrame& f, cv::Mat& out_bgr);

/// Mailbox between the DDS thread (put_*) and the display thread (take). Thread-safe; each
/// call holds the lock only to move or copy.
class DisplayFeed {
 public:
  /// Moves a frame in (the old frame's buffer comes back in `f` for reuse).
  void put_frame(CameraFrame& f);
  void put_model(const DisplayModel& m);
  /// Copies the newest model; swaps in the newest frame when one came since the last take
  /// (returns true then).
  bool take(DisplayModel& m, CameraFrame& f);

 private:
  std::mutex m_;
  DisplayModel model_;
  CameraFrame frame_;
  bool new_frame_{false};
};

/// The display thread: at p.rate_hz it takes from the feed, decodes a new frame, renders and
/// shows the window (cv::imshow + cv::waitKey(1)). Counters are readable from any thread.
class DisplayWindow {
 public:
  DisplayWindow(const DisplayParams& p, DisplayFeed& feed);
  ~DisplayWindow();
  DisplayWindow(const DisplayWindow&) = delete;
  DisplayWindow& operator=(const DisplayWindow&) = delete;

  /// Starts the thread. False (and why) when no display server can be reached: HighGUI
  /// would abort the process instead of failing.
  bool start(std::string* why);
  void stop();

  std::uint64_t frames_drawn() const { return drawn_.load(std::memory_order_relaxed); }
  std::uint64_t decode_errors() const { return decode_errors_.load(std::memory_order_relaxed); }
  double draw_max_ms() const { return draw_max_ms_.load(std::memory_order_relaxed); }
  /// Set when HighGUI threw; the thread has ended.
  bool failed() const { return failed_.load(std::memory_order_relaxed); }

 private:
  void main();

  DisplayParams p_;
  DisplayFeed& feed_;
  std::thread th_;
  std::atomic<bool> stop_{false};
  std::atomic<std::uint64_t> drawn_{0};
  std::atomic<std::uint64_t> decode_errors_{0};
  std::atomic<double> draw_max_ms_{0.0};
  std::atomic<bool> failed_{false};
};

/// True when $DISPLAY names an X server this process can connect to (a local ":N" display
/// is probed through its socket; a remote one is trusted). `why` says what is missing.
bool display_reachable(std::string* why);

}  // namespace cohelm::haptic_console
