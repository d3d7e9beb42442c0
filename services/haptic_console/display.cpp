#include "services/haptic_console/display.hpp"

#include <sys/resource.h>
#include <sys/socket.h>
#include <sys/syscall.h>
#include <sys/un.h>
#include <unistd.h>

#include <fmt/format.h>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>

#include <opencv2/highgui.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "services/haptic_console/devices/mono_clock.hpp"

namespace cohelm::haptic_console {

namespace {

cv::Point to_point(const geometry::Pixel& px, double sx, double sy) {
  return {static_cast<int>(std::lround(px.u * sx)), static_cast<int>(std::lround(px.v * sy))};
}

const cv::Scalar kPanelBg{32, 32, 32};
const cv::Scalar kText{235, 235, 235};
const cv::Scalar kDim{140, 140, 140};
const cv::Scalar kOn{80, 210, 80};
const cv::Scalar kOff{60, 150, 235};
const cv::Scalar kAlarm{60, 60, 230};
constexpr int kFont = cv::FONT_HERSHEY_SIMPLEX;
constexpr double kFontScale = 0.5;
constexpr int kMinWidthPx = 560;  // room for the panel's text

void text(cv::Mat& img, const std::string& s, int x, int y, const cv::Scalar& c) {
  cv::putText(img, s, {x, y}, kFont, kFontScale, c, 1, cv::LINE_AA);
}

bool fresh(bool has, double received_s, const DisplayModel& m, const DisplayParams& p) {
  return has && m.t_s - received_s <= p.stale_s;
}

void draw_overlays(const DisplayModel& m, const geometry::CameraModel& cam, const DisplayParams& p,
                   cv::Mat& view) {
  const double sx = static_cast<double>(view.cols) / std::max(1, cam.width_px);
  const double sy = static_cast<double>(view.rows) / std::max(1, cam.height_px);
  const double h = m.has_camera_distance ? m.camera_distance_m : p.camera_distance_m;
  const cv::Point ref = to_point(geometry::project_body(cam, cam.offset_body_m, h), sx, sy);
  if (fresh(m.has_path, m.path_received_s, m, p) && m.path_valid) {
    const auto [a, b] = path_line_pixels(cam, m.e2_m, m.e3_rad, h, p.path_half_length_m);
    cv::line(view, to_point(a, sx, sy), to_point(b, sx, sy), display_colours::kPath, 3, cv::LINE_8);
  }
  constexpr int kArm = 10;
  cv::line(view, ref - cv::Point(kArm, 0), ref + cv::Point(kArm, 0), display_colours::kReference, 2);
  cv::line(view, ref - cv::Point(0, kArm), ref + cv::Point(0, kArm), display_colours::kReference, 2);
}

void draw_bar(const DisplayModel& m, cv::Mat& out, int y0, int width) {
  const int x0 = 40;
  const int x1 = width - 40;
  const int xc = (x0 + x1) / 2;
  const int half = (x1 - x0) / 2;
  constexpr int kH = 16;
  const double phi_max = m.phi_max_rad > 0.0 ? m.phi_max_rad : 1.0;
  // The bar is in the stick's frame: stick LEFT (phi > 0) is bar left.
  auto x_of = [&](double phi) {
    return xc - static_cast<int>(std::lround(std::clamp(phi / phi_max, -1.0, 1.0) * half));
  };
  cv::rectangle(out, {x0, y0}, {x1, y0 + kH}, kDim, 1);
  cv::line(out, {xc, y0 - 3}, {xc, y0 + kH + 3}, kDim, 1);
  text(out, "L", x0 - 18, y0 + 13, kText);
  text(out, "R", x1 + 8, y0 + 13, kText);
  const int xs = x_of(m.phi_y_rad);
  if (m.guidance_fresh && m.guidance_weight > 0.0) {
    const int xd = x_of(m.phi_d_rad);
    if (std::abs(xd - xs) > 6) {
      cv::arrowedLine(out, {xs, y0 + kH / 2}, {xd, y0 + kH / 2}, display_colours::kTarget, 2, cv::LINE_8, 0,
                      0.3);
    }
    cv::rectangle(out, {xd - 2, y0 - 6}, {xd + 2, y0 + kH + 6}, display_colours::kTarget, cv::FILLED);
  }
  cv::rectangle(out, {xs - 3, y0 + 1}, {xs + 3, y0 + kH - 1}, display_colours::kStick, cv::FILLED);
}

// ---- the HUD

cv::Scalar level_colour(HudLevel l) {
  switch (l) {
    case HudLevel::kOk:
      return {90, 230, 90};
    case HudLevel::kInfo:
      return {240, 240, 240};
    case HudLevel::kWarn:
      return {0, 190, 255};
    case HudLevel::kAlarm:
      return {70, 70, 255};
  }
  return {240, 240, 240};
}

// Darkens a rectangle so text over video stays readable.
void shade(cv::Mat& img, cv::Rect r) {
  r &= cv::Rect(0, 0, img.cols, img.rows);
  if (r.area() <= 0) return;
  cv::Mat roi = img(r);
  roi.convertTo(roi, -1, 0.4, 0.0);
}

void hud_text(cv::Mat& img, const std::string& s, cv::Point at, double k, const cv::Scalar& c) {
  cv::putText(img, s, at, kFont, kFontScale * k, c, std::max(1, static_cast<int>(std::lround(k))),
              cv::LINE_AA);
}

void draw_heading_tape(const HudView& v, const HudLayout& l, cv::Mat& img) {
  shade(img, l.heading);
  const int xc = l.heading.x + l.heading.width / 2;
  const int y1 = l.heading.y + l.heading.height;
  if (!v.heading_valid) {
    hud_text(img, v.heading.text, {xc - static_cast<int>(30 * l.k), y1 - static_cast<int>(10 * l.k)}, l.k,
             level_colour(v.heading.level));
    return;
  }
  constexpr double kSpanDeg = 60.0;  // each side of the centre
  const double px_per_deg = (l.heading.width / 2.0) / kSpanDeg;
  const int first = static_cast<int>(std::ceil((v.heading_deg - kSpanDeg) / 10.0)) * 10;
  for (int d = first; d <= v.heading_deg + kSpanDeg; d += 10) {
    const int x = xc + static_cast<int>(std::lround((d - v.heading_deg) * px_per_deg));
    const int dd = ((d % 360) + 360) % 360;
    const bool major = dd % 30 == 0;
    cv::line(img, {x, y1 - 1}, {x, y1 - static_cast<int>((major ? 12 : 6) * l.k)}, kText, 1);
    if (major) {
      static const char* kCard[] = {"N", "E", "S", "W"};
      char b[8];
      if (dd % 90 == 0) {
        std::snprintf(b, sizeof b, "%s", kCard[dd / 90]);
      } else {
        std::snprintf(b, sizeof b, "%03d", dd);
      }
      hud_text(img, b, {x - static_cast<int>(10 * l.k), y1 - static_cast<int>(15 * l.k)}, 0.8 * l.k, kText);
    }
  }
  // The lubber line and the numeric heading.
  cv::line(img, {xc, l.heading.y}, {xc, y1}, level_colour(v.heading.level), 2);
  const cv::Rect box(xc - static_cast<int>(34 * l.k), y1, static_cast<int>(68 * l.k),
                     static_cast<int>(18 * l.k));
  shade(img, box);
  hud_text(img, v.heading.text, {box.x + static_cast<int>(4 * l.k), box.y + static_cast<int>(14 * l.k)},
           0.9 * l.k, level_colour(v.heading.level));
}

// s drawn from `at` within `width` px: at the HUD's size if it fits, else smaller (down to
// 70 %, still readable), else at 70 % cut with ".." (a long reason must not run out of its box
// over the video).
void hud_text_within(cv::Mat& img, const std::string& s, cv::Point at, double k, int width,
                     const cv::Scalar& c) {
  const int thickness = std::max(1, static_cast<int>(std::lround(k)));
  const auto text_w = [&](const std::string& t, double scale) {
    int base = 0;
    return cv::getTextSize(t, kFont, scale, thickness, &base).width;
  };
  double scale = kFontScale * k;
  const int w = text_w(s, scale);
  std::string t = s;
  if (w > width) {
    scale = std::max(0.7 * kFontScale * k, scale * width / w);
    for (std::size_t n = s.size(); n > 0 && text_w(t, scale) > width; --n) t = s.substr(0, n - 1) + "..";
  }
  cv::putText(img, t, at, kFont, scale, c, thickness, cv::LINE_AA);
}

void draw_lines(cv::Mat& img, const cv::Rect& r, double k, const std::vector<const HudItem*>& items) {
  shade(img, r);
  const int step = static_cast<int>(std::lround(20 * k));
  const int pad = static_cast<int>(6 * k);
  int y = r.y + static_cast<int>(std::lround(15 * k));
  for (const HudItem* it : items) {
    hud_text_within(img, it->text, {r.x + pad, y}, k, r.width - 2 * pad, level_colour(it->level));
    y += step;
  }
}

void draw_yaw_scale(const HudView& v, const HudLayout& l, cv::Mat& img) {
  shade(img, l.yaw);
  const int yc = l.yaw.y + l.yaw.height / 2;
  const int xc = yaw_scale_x(l, 0.0);
  cv::line(img, {l.yaw_x0, yc}, {l.yaw_x1, yc}, kText, 1);
  for (int i = -4; i <= 4; ++i) {
    const int x = yaw_scale_x(l, i / 4.0);
    const int h = static_cast<int>((i == 0 ? 10 : 5) * l.k);
    cv::line(img, {x, yc - h}, {x, yc + h}, kText, 1);
  }
  hud_text(img, "L", {l.yaw_x0 - static_cast<int>(18 * l.k), yc + static_cast<int>(5 * l.k)}, l.k, kText);
  hud_text(img, "R", {l.yaw_x1 + static_cast<int>(8 * l.k), yc + static_cast<int>(5 * l.k)}, l.k, kText);
  (void)xc;
  const int xs = yaw_scale_x(l, v.yaw.stick_pos);
  const int half_h = l.yaw.height / 2 - 2;
  if (v.yaw.target_shown) {
    const int xt = yaw_scale_x(l, v.yaw.target_pos);
    // A bracket as wide as the on-target tolerance; filled when the stick is in it.
    const int hw = std::max(4, (l.yaw_x1 - l.yaw_x0) / 40);
    const cv::Rect tgt(xt - hw, yc - half_h, 2 * hw + 1, 2 * half_h + 1);
    if (v.yaw.on_target) {
      cv::rectangle(img, tgt, display_colours::kYawTarget, cv::FILLED);
    } else {
      cv::rectangle(img, tgt, display_colours::kYawTarget, std::max(2, static_cast<int>(2 * l.k)));
      const int dir = xt > xs ? 1 : -1;
      const int ax = xt - dir * (hw + 4);
      if (std::abs(ax - xs) > 8)
        cv::arrowedLine(img, {xs, yc}, {ax, yc}, display_colours::kYawTarget, 2, cv::LINE_8, 0,
                        std::min(0.5, 12.0 / std::abs(ax - xs)));
    }
  }
  cv::rectangle(img, {xs - 3, yc - half_h + 3}, {xs + 3, yc + half_h - 3}, display_colours::kYawStick,
                cv::FILLED);
}

void draw_hud(const HudView& v, cv::Mat& img) {
  const HudLayout l = hud_layout(img.cols, img.rows);
  draw_heading_tape(v, l, img);
  draw_lines(img, l.left, l.k, {&v.depth, &v.battery, &v.armed, &v.flight_mode});
  std::vector<const HudItem*> right{&v.video, &v.recording, &v.path};
  for (const HudItem& it : v.links) right.push_back(&it);
  draw_lines(img, l.right, l.k, right);
  if (v.recording.text == "REC") {
    const int r = static_cast<int>(6 * l.k);
    cv::circle(img, {l.right.x + l.right.width - 3 * r, l.right.y + static_cast<int>(std::lround(30 * l.k))},
               r, display_colours::kRecDot, cv::FILLED);
  }
  draw_lines(img, l.assistance, l.k, {&v.assistance});
  draw_yaw_scale(v, l, img);
  if (v.banner) {
    const bool alarm = v.banner_item.level == HudLevel::kAlarm;
    cv::rectangle(img, l.banner, alarm ? display_colours::kBannerAlarm : display_colours::kBannerWarn,
                  cv::FILLED);
    const double fs = 1.3 * l.k;
    int base = 0;
    const cv::Size ts = cv::getTextSize(v.banner_item.text, kFont, kFontScale * fs, 2, &base);
    const int x = l.banner.x + std::max(4, (l.banner.width - ts.width) / 2);
    const int y = l.banner.y + (l.banner.height + ts.height) / 2;
    cv::putText(img, v.banner_item.text, {x, y}, kFont, kFontScale * fs,
                alarm ? cv::Scalar(255, 255, 255) : cv::Scalar(0, 0, 0), 2, cv::LINE_AA);
    if (v.warnings.size() > 1) {
      char more[32];
      std::snprintf(more, sizeof more, "+%zu more", v.warnings.size() - 1);
      hud_text(img, more,
               {l.banner.x + l.banner.width - static_cast<int>(80 * l.k), l.banner.y + l.banner.height - 4},
               0.8 * l.k, alarm ? cv::Scalar(255, 255, 255) : cv::Scalar(0, 0, 0));
    }
  }
}

}  // namespace

HudLayout hud_layout(int view_w, int view_h) {
  HudLayout l;
  l.k = std::clamp(view_w / 640.0, 0.5, 3.0);
  auto s = [&](double v) { return static_cast<int>(std::lround(v * l.k)); };
  l.heading = {0, 0, view_w, s(36)};
  l.banner = {0, l.heading.height + s(22), view_w, s(40)};
  const int top = l.banner.y + l.banner.height + s(6);
  l.left = {s(6), top, s(190), s(4 * 20 + 4)};
  l.right = {view_w - s(236), top, s(230), s(8 * 20 + 4)};
  l.yaw = {s(30), view_h - s(34), view_w - s(60), s(28)};
  l.assistance = {s(30), l.yaw.y - s(26), view_w - s(60), s(24)};
  l.yaw_x0 = l.yaw.x + s(24);
  l.yaw_x1 = l.yaw.x + l.yaw.width - s(24);
  return l;
}

int yaw_scale_x(const HudLayout& l, double pos) {
  const double xc = 0.5 * (l.yaw_x0 + l.yaw_x1);
  const double half = 0.5 * (l.yaw_x1 - l.yaw_x0);
  return static_cast<int>(std::lround(xc - std::clamp(pos, -1.0, 1.0) * half));
}

std::pair<geometry::Pixel, geometry::Pixel> path_line_pixels(const geometry::CameraModel& cam, double e2_m,
                                                             double e3_rad, double distance_m,
                                                             double half_length_m) {
  // The crossing of the lateral axis through the reference point, and the path's direction
  // in the body frame (theta_r - theta = e3 from the forward axis).
  const geometry::Vec2 crossing = cam.offset_body_m + geometry::Vec2{0.0, e2_m};
  const geometry::Vec2 dir{std::cos(e3_rad), std::sin(e3_rad)};
  return {geometry::project_body(cam, crossing - half_length_m * dir, distance_m),
          geometry::project_body(cam, crossing + half_length_m * dir, distance_m)};
}

void render(const DisplayModel& m, const cv::Mat& image_bgr, const geometry::CameraModel& cam,
            const DisplayParams& p, cv::Mat& out) {
  const int w0 = cam.width_px > 0 ? cam.width_px : 640;
  const int h0 = cam.height_px > 0 ? cam.height_px : 480;
  const int vw = std::max(1, static_cast<int>(std::lround(w0 * p.scale)));
  const int vh = std::max(1, static_cast<int>(std::lround(h0 * p.scale)));
  cv::Mat view;
  if (image_bgr.empty()) {
    view = cv::Mat(vh, vw, CV_8UC3, cv::Scalar(70, 70, 70));
  } else if (image_bgr.cols == vw && image_bgr.rows == vh) {
    image_bgr.copyTo(view);
  } else {
    cv::resize(image_bgr, view, {vw, vh}, 0.0, 0.0, cv::INTER_LINEAR);
  }
  // The path and the reference mark go on a layer of their own, laid over the HUD at the end
  // so that no HUD box hides where the path is.
  cv::Mat layer(view.size(), CV_8UC3, cv::Scalar(0, 0, 0));
  draw_overlays(m, cam, p, layer);
  if (p.top_down_view) {
    cv::flip(view, view, 1);
    cv::flip(layer, layer, 1);
  }
  if (image_bgr.empty()) text(view, "no camera image", vw / 2 - 60, vh / 2 + 40, kText);
  if (p.hud) {
    HudInputs hi = m.hud;
    hi.t_s = m.t_s;
    HudParams hp = p.hud_params;
    hp.stale_s = p.stale_s;
    draw_hud(build_hud(hi, hp), view);
  }
  cv::Mat mask;
  cv::cvtColor(layer, mask, cv::COLOR_BGR2GRAY);
  layer.copyTo(view, mask);

  const int width = std::max(vw, kMinWidthPx);
  out.create(vh + kPanelHeightPx, width, CV_8UC3);
  out.setTo(kPanelBg);
  view.copyTo(out(cv::Rect(0, 0, vw, vh)));

  int y = vh + 20;
  const int x = 10;
  if (!m.has_path) {
    text(out, "path: no observation", x, y, kDim);
  } else if (!fresh(true, m.path_received_s, m, p)) {
    text(out, fmt::format("path: stale ({:.1f} s)", m.t_s - m.path_received_s), x, y, kAlarm);
  } else if (!m.path_valid) {
    text(out, "path: " + std::string(m.path_status) + " (not valid)", x, y, kOff);
  } else {
    text(
        out,
        fmt::format("path OK   e2 {:+.3f} m   e3 {:+.3f} rad   rho {:+.2f} 1/m", m.e2_m, m.e3_rad, m.rho_1_m),
        x, y, kText);
  }
  y += 22;
  if (!fresh(m.has_status, m.status_received_s, m, p)) {
    text(out, m.has_status ? "control: status stale" : "control: no status", x, y, kAlarm);
  } else if (m.assist_active) {
    text(out, std::string(m.mode) + "   assistance ON   blend " + fmt::format("{:.2f}", m.blend), x, y, kOn);
  } else {
    text(out, std::string(m.mode) + "   assistance off: " + std::string(m.reason), x, y, kOff);
  }
  y += 22;
  std::string l3 = fmt::format("V {:+.2f} m/s   stick x {:+.2f}", m.speed_m_s, m.stick_x) + "   request " +
                   std::string(m.mode_request) + "   " + std::string(m.device);
  l3 += !m.device_ok ? "   DEVICE MISSING" : (!m.armed ? "   DISARMED" : "");
  if (m.assist_off) l3 += "   ASSIST-OFF held";
  if (m.image_age_s > p.stale_s) l3 += fmt::format("   image {:.1f} s old", m.image_age_s);
  text(out, l3, x, y, m.device_ok && m.armed ? kText : kAlarm);
  draw_bar(m, out, vh + kPanelHeightPx - 30, width);
}

bool decode_frame(const CameraFrame& f, cv::Mat& out_bgr) {
  if (f.data.empty()) return false;
  switch (f.encoding) {
    case CameraFrame::Encoding::kJpeg: {
      cv::Mat img = cv::imdecode(
          cv::Mat(1, static_cast<int>(f.data.size()), CV_8UC1, const_cast<std::uint8_t*>(f.data.data())),
          cv::IMREAD_COLOR);
      if (img.empty()) return false;
      out_bgr = img;
      return true;
    }
    case CameraFrame::Encoding::kGray8: {
      if (f.width_px <= 0 || f.height_px <= 0 ||
          f.data.size() != static_cast<std::size_t>(f.width_px) * static_cast<std::size_t>(f.height_px))
        return false;
      const cv::Mat g(f.height_px, f.width_px, CV_8UC1, const_cast<std::uint8_t*>(f.data.data()));
      cv::cvtColor(g, out_bgr, cv::COLOR_GRAY2BGR);
      return true;
    }
    case CameraFrame::Encoding::kBgr8: {
      if (f.width_px <= 0 || f.height_px <= 0 ||
          f.data.size() != 3 * static_cast<std::size_t>(f.width_px) * static_cast<std::size_t>(f.height_px))
        return false;
      cv::Mat(f.height_px, f.width_px, CV_8UC3, const_cast<std::uint8_t*>(f.data.data())).copyTo(out_bgr);
      return true;
    }
  }
  return false;
}

void DisplayFeed::put_frame(CameraFrame& f) {
  std::lock_guard<std::mutex> lk(m_);
  std::swap(frame_, f);
  new_frame_ = true;
}

void DisplayFeed::put_model(const DisplayModel& m) {
  std::lock_guard<std::mutex> lk(m_);
  model_ = m;
}

bool DisplayFeed::take(DisplayModel& m, CameraFrame& f) {
  std::lock_guard<std::mutex> lk(m_);
  m = model_;
  if (!new_frame_) return false;
  std::swap(frame_, f);
  new_frame_ = false;
  return true;
}

DisplayWindow::DisplayWindow(const DisplayParams& p, DisplayFeed& feed) : p_(p), feed_(feed) {}

DisplayWindow::~DisplayWindow() { stop(); }

bool DisplayWindow::start(std::string* why) {
  if (th_.joinable()) return true;
  if (!display_reachable(why)) return false;
  stop_.store(false);
  th_ = std::thread([this] { main(); });
  return true;
}

void DisplayWindow::stop() {
  stop_.store(true);
  if (th_.joinable()) th_.join();
}

void DisplayWindow::main() {
  // Raising one's own nice value is never refused; the threads OpenCV starts from here inherit it.
  if (p_.nice != 0) setpriority(PRIO_PROCESS, static_cast<id_t>(syscall(SYS_gettid)), p_.nice);
  try {
    DisplayParams p = p_;
    if (p_.fullscreen) {
      // HighGUI stretches the drawing (at display.scale) to the screen, aspect kept. Asking
      // the window's size each frame (cv::getWindowImageRect) to draw at the screen's size
      // stalled the display thread under Xvfb after a few frames: not done.
      cv::namedWindow(p_.window_name, cv::WINDOW_NORMAL | cv::WINDOW_KEEPRATIO | cv::WINDOW_GUI_NORMAL);
      cv::setWindowProperty(p_.window_name, cv::WND_PROP_FULLSCREEN, cv::WINDOW_FULLSCREEN);
    } else {
      cv::namedWindow(p_.window_name, cv::WINDOW_AUTOSIZE | cv::WINDOW_GUI_NORMAL);
    }
    const auto period_ns = static_cast<long long>(std::llround(1e9 / p_.rate_hz));
    timespec next{};
    clock_gettime(CLOCK_MONOTONIC, &next);
    DisplayModel model;
    CameraFrame frame;
    cv::Mat image;
    cv::Mat canvas;
    geometry::CameraModel cam = geometry::CameraModel::from_fov(640, 480, 1.4);
    double image_received_s = -1.0;
    while (!stop_.load(std::memory_order_relaxed)) {
      const double t0 = mono_now_s();
      if (feed_.take(model, frame)) {
        if (decode_frame(frame, image)) {
          cam = frame.camera;
          image_received_s = frame.received_s;
        } else {
          decode_errors_.fetch_add(1, std::memory_order_relaxed);
        }
      }
      model.image_age_s = image_received_s >= 0.0 ? model.t_s - image_received_s : -1.0;
      render(model, image, cam, p, canvas);
      cv::imshow(p_.window_name, canvas);
      cv::waitKey(1);
      drawn_.fetch_add(1, std::memory_order_relaxed);
      const double ms = (mono_now_s() - t0) * 1e3;
      if (ms > draw_max_ms_.load(std::memory_order_relaxed))
        draw_max_ms_.store(ms, std::memory_order_relaxed);
      const long long ns = next.tv_nsec + period_ns;
      next.tv_sec += static_cast<time_t>(ns / 1000000000LL);
      next.tv_nsec = static_cast<long>(ns % 1000000000LL);
      const timespec now = [] {
        timespec t{};
        clock_gettime(CLOCK_MONOTONIC, &t);
        return t;
      }();
      // After a slow frame start the next period from now rather than drawing back to back.
      if (now.tv_sec > next.tv_sec || (now.tv_sec == next.tv_sec && now.tv_nsec > next.tv_nsec)) next = now;
      while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &next, nullptr) == EINTR) {
      }
    }
    cv::destroyWindow(p_.window_name);
    cv::waitKey(1);
  } catch (const std::exception&) {  // cv::Exception from HighGUI, or a failed allocation
    failed_.store(true);
  }
}

bool display_reachable(std::string* why) {
  auto fail = [&](const std::string& s) {
    if (why != nullptr) *why = s;
    return false;
  };
  if (const char* qpa = std::getenv("QT_QPA_PLATFORM"); qpa != nullptr && std::string(qpa) == "offscreen")
    return true;
  const char* d = std::getenv("DISPLAY");
  if (d == nullptr || *d == '\0') return fail("DISPLAY is not set");
  const std::string disp = d;
  const std::size_t colon = disp.rfind(':');
  if (colon == std::string::npos) return fail("DISPLAY='" + disp + "' is not [host]:N");
  const std::string host = disp.substr(0, colon);
  if (!host.empty() && host != "unix") return true;  // a remote or TCP display: HighGUI will tell
  const std::string num = disp.substr(colon + 1, disp.find('.', colon) - colon - 1);
  if (num.empty() || num.find_first_not_of("0123456789") != std::string::npos)
    return fail("DISPLAY='" + disp + "' is not [host]:N");
  const std::string path = "/tmp/.X11-unix/X" + num;
  // X servers listen on the socket file and (Linux) on the same name in the abstract namespace.
  for (int abstract = 0; abstract < 2; ++abstract) {
    const int fd = socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0);
    if (fd < 0) break;
    sockaddr_un a{};
    a.sun_family = AF_UNIX;
    const std::size_t off = abstract != 0 ? 1 : 0;
    std::snprintf(a.sun_path + off, sizeof a.sun_path - off, "%s", path.c_str());
    const auto len =
        static_cast<socklen_t>(offsetof(sockaddr_un, sun_path) + off + path.size() + (abstract ? 0 : 1));
    const bool ok = connect(fd, reinterpret_cast<const sockaddr*>(&a), len) == 0;
    close(fd);
    if (ok) return true;
  }
  return fail("no X server answers on " + path + " (DISPLAY=" + disp + ")");
}

}  // namespace cohelm::haptic_console
