#include "services/haptic_console/display.hpp"

#include <sys/socket.h>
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

}  // namespace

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
  draw_overlays(m, cam, p, view);
  if (p.top_down_view) cv::flip(view, view, 1);
  if (image_bgr.empty()) text(view, "no camera image", 12, 24, kText);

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
  try {
    cv::namedWindow(p_.window_name, cv::WINDOW_AUTOSIZE | cv::WINDOW_GUI_NORMAL);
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
      render(model, image, cam, p_, canvas);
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
