#include "services/vision/core/tape_detector.hpp"

#include "services/vision/core/colour_mask.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <optional>
#include <vector>

#include <opencv2/imgproc.hpp>

namespace cohelm::vision {
namespace {

using geometry::CameraModel;
using geometry::Pixel;
using geometry::Vec2;

Vec2 left_of(Vec2 t) { return {-t.y, t.x}; }

Vec2 unit(Vec2 v) {
  const double n = geometry::norm(v);
  return n > 0.0 ? (1.0 / n) * v : Vec2{1.0, 0.0};
}

// The four pixels around p and their bilinear weights; false outside the image (also NaN).
struct Cell {
  const std::uint8_t* r0;  // row v0
  const std::uint8_t* r1;  // row v0 + 1 (clamped)
  int u0, u1;
  double w00, w01, w10, w11;
  double at(int k, int ch) const {
    return w00 * r0[u0 * ch + k] + w01 * r0[u1 * ch + k] + w10 * r1[u0 * ch + k] + w11 * r1[u1 * ch + k];
  }
};

bool cell_at(const cv::Mat& m, Pixel p, Cell& c) {
  if (!(p.u >= 0.0 && p.v >= 0.0 && p.u <= m.cols - 1.0 && p.v <= m.rows - 1.0)) return false;
  const int v0 = static_cast<int>(p.v);
  c.u0 = static_cast<int>(p.u);
  c.u1 = std::min(c.u0 + 1, m.cols - 1);
  c.r0 = m.ptr<std::uint8_t>(v0);
  c.r1 = m.ptr<std::uint8_t>(std::min(v0 + 1, m.rows - 1));
  const double fu = p.u - c.u0;
  const double fv = p.v - v0;
  c.w00 = (1.0 - fu) * (1.0 - fv);
  c.w01 = fu * (1.0 - fv);
  c.w10 = (1.0 - fu) * fv;
  c.w11 = fu * fv;
  return true;
}

// Bilinear value of a 0/255 mask, scaled to 0..1; false outside the image.
bool sample_mask(const cv::Mat& m, Pixel p, double& out) {
  Cell c{};
  if (!cell_at(m, p, c)) return false;
  out = c.at(0, 1) / 255.0;
  return true;
}

// Bisection steps of an edge between two profile samples (half a pixel apart): 1/32 px.
constexpr int kEdgeBisections = 4;
// How many samples the edge's bracket may move from the mask's edge.
constexpr int kEdgeBracketSamples = 2;

enum class Probe : std::uint8_t { kOk, kNoTape, kOutside, kBadWidth, kTruncated };

struct Profile {
  double a{0.0};  // station along the frame tangent, m
  Probe result{Probe::kNoTape};
  double mid{0.0};    // centre of the tape cross-section along the frame normal, m
  double width{0.0};  // m
};

// Local frame of the fit: origin o, tangent t, left normal n (body frame, m).
struct Frame {
  Vec2 o;
  Vec2 t;
  Vec2 n;
};

// Whether the colour of the image, bilinearly interpolated at p, is tape colour: the test
// the mask makes per pixel, between pixels. False outside the image.
bool tape_colour_at(const cv::Mat& img, const ColourMask& table, const TapeColour& c, Pixel p) {
  Cell cell{};
  if (!cell_at(img, p, cell)) return false;
  const int ch = img.channels();
  std::array<std::uint8_t, 3> px{};
  for (int k = 0; k < ch; ++k)
    px[static_cast<std::size_t>(k)] = cv::saturate_cast<std::uint8_t>(cell.at(k, ch));
  if (ch == 1) return px[0] >= c.gray_min && px[0] <= c.gray_max;
  return table.contains(px[0], px[1], px[2]);
}

struct ProbeSetup {
  const cv::Mat* sel;
  const cv::Mat* image;      // the frame the mask came from (edges are refined on it)
  const ColourMask* table;   // its colour window
  const TapeColour* colour;  // (the intensity window of gray frames)
  const CameraModel* cam;
  double h_m;
  double half_span_m;  // how far each side of the expected centreline a profile looks
  double step_m;       // profile sampling step (about half a pixel)
  double width_m;
  double width_tol;
};

// One cross-section: the tape run nearest the expected centreline, with sub-pixel edges.
Profile probe(const ProbeSetup& s, const Frame& f, double a, std::vector<double>& vals,
              std::vector<std::uint8_t>& inside) {
  Profile pr;
  pr.a = a;
  const Vec2 c = f.o + a * f.t;
  const int n = static_cast<int>(std::ceil(2.0 * s.half_span_m / s.step_m)) + 1;
  vals.assign(static_cast<std::size_t>(n), 0.0);
  inside.assign(static_cast<std::size_t>(n), 0);
  bool any_outside = false;
  for (int j = 0; j < n; ++j) {
    const double m = -s.half_span_m + j * s.step_m;
    const Pixel px = geometry::project_body(*s.cam, c + m * f.n, s.h_m);
    double v = 0.0;
    const bool in = sample_mask(*s.sel, px, v);
    inside[static_cast<std::size_t>(j)] = in ? 1 : 0;
    vals[static_cast<std::size_t>(j)] = in ? v : 0.0;
    any_outside = any_outside || !in;
  }
  const auto pos = [&](int j) { return -s.half_span_m + j * s.step_m; };
  // Position where the profile crosses 0.5 between samples j0 and j0 + 1.
  const auto crossing = [&](int j0) {
    const double v0 = vals[static_cast<std::size_t>(j0)];
    const double v1 = vals[static_cast<std::size_t>(j0 + 1)];
    const double f01 = std::abs(v1 - v0) > 1e-9 ? (0.5 - v0) / (v1 - v0) : 0.5;
    return pos(j0) + std::clamp(f01, 0.0, 1.0) * s.step_m;
  };
  // The edge between samples j0 and j0 + 1, refined on the image itself: where its colour,
  // interpolated between pixels, leaves the tape window (bisection). The mask only knows
  // whole pixels, so on a half-size image its edges are coarse; the interpolated colour
  // carries the sub-pixel position the decoder's low-pass kept. Without a bracket (speckle,
  // an opening that moved the edge), the mask's crossing.
  const auto is_tape = [&](double m) {
    return tape_colour_at(*s.image, *s.table, *s.colour, geometry::project_body(*s.cam, c + m * f.n, s.h_m));
  };
  const auto edge = [&](int j0) {
    if (s.image == nullptr) return crossing(j0);
    double x_out = pos(j0);
    double x_in = pos(j0 + 1);
    const bool rising = vals[static_cast<std::size_t>(j0 + 1)] >= 0.5;  // tape after the edge
    if (!rising) std::swap(x_out, x_in);
    // The mask's edge may sit a sample or two off the colour's (the opening, whole pixels).
    const double out_dir = x_out < x_in ? -s.step_m : s.step_m;
    int widen = 0;
    while (is_tape(x_out) && widen < kEdgeBracketSamples) {
      x_in = x_out;
      x_out += out_dir;
      ++widen;
    }
    while (!is_tape(x_in) && widen < kEdgeBracketSamples) {
      x_out = x_in;
      x_in -= out_dir;
      ++widen;
    }
    if (is_tape(x_out) || !is_tape(x_in)) return crossing(j0);
    for (int k = 0; k < kEdgeBisections; ++k) {
      const double mid = 0.5 * (x_out + x_in);
      (is_tape(mid) ? x_in : x_out) = mid;
    }
    return 0.5 * (x_out + x_in);
  };
  double best_dist = 1e9;
  bool found = false;
  Probe best_result = Probe::kNoTape;
  int j = 0;
  while (j < n) {
    if (vals[static_cast<std::size_t>(j)] < 0.5) {
      ++j;
      continue;
    }
    const int js = j;
    while (j < n && vals[static_cast<std::size_t>(j)] >= 0.5) ++j;
    const int je = j - 1;  // last sample of the run
    Probe result = Probe::kOk;
    double lo = pos(js);
    double hi = pos(je);
    if (js == 0 || je == n - 1) {
      result = Probe::kTruncated;
    } else if (!inside[static_cast<std::size_t>(js - 1)] || !inside[static_cast<std::size_t>(je + 1)]) {
      result = Probe::kOutside;
    } else {
      lo = edge(js - 1);
      hi = edge(je);
    }
    const double mid = 0.5 * (lo + hi);
    const double dist = (lo <= 0.0 && hi >= 0.0) ? 0.0 : std::min(std::abs(lo), std::abs(hi));
    if (dist < best_dist) {
      best_dist = dist;
      found = true;
      best_result = result;
      pr.mid = mid;
      pr.width = hi - lo;
    }
  }
  if (!found) {
    pr.result = any_outside ? Probe::kOutside : Probe::kNoTape;
    return pr;
  }
  if (best_result == Probe::kOk && std::abs(pr.width - s.width_m) > s.width_tol * s.width_m) {
    best_result = Probe::kBadWidth;
  }
  pr.result = best_result;
  return pr;
}

// m(a) = c0 + c1 a + c2 a^2, the centreline's offset along the frame normal.
struct Quad {
  double c0{0.0}, c1{0.0}, c2{0.0};
  double at(double a) const { return c0 + a * (c1 + a * c2); }
  double slope(double a) const { return c1 + 2.0 * c2 * a; }
};

// Least squares; a line when there are too few profiles for a curvature.
// Tricube weights around the frame origin (the crossing, once settled) make it a local
// regression: where the curvature jumps (line -> arc joints) the far profiles no longer
// tilt the tangent there.
bool fit_quad(const std::vector<Profile>& ps, const std::vector<std::uint8_t>& use, double weight_half_m,
              Quad& q) {
  // Normal equations of [1 a a^2] in double: the window is centred, so they stay well conditioned.
  std::array<double, 5> sa{};  // sums of a^k
  std::array<double, 3> sm{};  // sums of m a^k
  std::size_t cnt = 0;
  for (std::size_t i = 0; i < ps.size(); ++i) {
    if (!use[i]) continue;
    const double a = ps[i].a;
    double w = 1.0;
    if (weight_half_m > 0.0) {
      const double x = std::min(1.0, std::abs(a) / weight_half_m);
      w = std::pow(1.0 - x * x * x, 3);
    }
    double ak = w;
    for (std::size_t k = 0; k < 5; ++k) {
      sa[k] += ak;
      if (k < 3) sm[k] += ps[i].mid * ak;
      ak *= a;
    }
    ++cnt;
  }
  if (cnt < 2) return false;
  if (cnt < 4) {
    const double det = sa[0] * sa[2] - sa[1] * sa[1];
    if (std::abs(det) < 1e-15) return false;
    q.c2 = 0.0;
    q.c1 = (sa[0] * sm[1] - sa[1] * sm[0]) / det;
    q.c0 = (sm[0] - q.c1 * sa[1]) / sa[0];
    return true;
  }
  double m[3][4] = {{sa[0], sa[1], sa[2], sm[0]}, {sa[1], sa[2], sa[3], sm[1]}, {sa[2], sa[3], sa[4], sm[2]}};
  for (int col = 0; col < 3; ++col) {
    int piv = col;
    for (int r = col + 1; r < 3; ++r) {
      if (std::abs(m[r][col]) > std::abs(m[piv][col])) piv = r;
    }
    if (std::abs(m[piv][col]) < 1e-18) return false;
    if (piv != col) {
      for (int k = 0; k < 4; ++k) std::swap(m[piv][k], m[col][k]);
    }
    for (int r = 0; r < 3; ++r) {
      if (r == col) continue;
      const double f = m[r][col] / m[col][col];
      for (int k = col; k < 4; ++k) m[r][k] -= f * m[col][k];
    }
  }
  q.c0 = m[0][3] / m[0][0];
  q.c1 = m[1][3] / m[1][1];
  q.c2 = m[2][3] / m[2][2];
  return true;
}

// Where the fitted centreline crosses the vehicle's lateral axis (the body line
// xi = ref.x through the reference point): the paper's reference robot, e1 = 0
// (frames.hpp). In the fit frame xi(a) is quadratic in a; of its roots within a_max the
// one with the smallest |e2| is taken, as the ground truth does.
std::optional<double> crossing_param(const Quad& q, const Frame& f, Vec2 ref, double a_max) {
  const Vec2 d = f.o - ref;
  const double c2 = q.c2 * f.n.x;
  const double c1 = f.t.x + q.c1 * f.n.x;
  const double c0 = d.x + q.c0 * f.n.x;
  std::array<double, 2> roots{};
  std::size_t n = 0;
  if (std::abs(c2) < 1e-9 * std::max(1.0, std::abs(c1))) {
    if (std::abs(c1) > 1e-12) roots[n++] = -c0 / c1;
  } else {
    const double disc = c1 * c1 - 4.0 * c2 * c0;
    if (disc >= 0.0) {
      // The cancellation-free pair of roots.
      const double t = -0.5 * (c1 + std::copysign(std::sqrt(disc), c1));
      roots[n++] = t / c2;
      if (std::abs(t) > 0.0) roots[n++] = c0 / t;
    }
  }
  std::optional<double> best;
  double best_abs = 1e18;
  for (std::size_t i = 0; i < n; ++i) {
    const double a = roots[i];
    if (!(std::abs(a) <= a_max)) continue;
    const double eta = std::abs(d.y + a * f.t.y + q.at(a) * f.n.y);
    if (eta < best_abs) {
      best_abs = eta;
      best = a;
    }
  }
  return best;
}

ObservationStatus status_of(Probe p) {
  switch (p) {
    case Probe::kOutside:
      return ObservationStatus::kOutOfView;
    case Probe::kNoTape:
      return ObservationStatus::kNoPath;
    default:
      return ObservationStatus::kLowConfidence;
  }
}

const char* reason_of(Probe p) {
  switch (p) {
    case Probe::kOutside:
      return "the tape beside the reference point is outside the image";
    case Probe::kNoTape:
      return "no tape at the reference point (gap or tape end)";
    case Probe::kBadWidth:
      return "tape width at the reference point does not match";
    default:
      return "tape cross-section at the reference point is not bounded";
  }
}

TapeEstimate failed(ObservationStatus s, std::string why) {
  TapeEstimate e;
  e.status = s;
  e.reason = std::move(why);
  return e;
}

}  // namespace

TapeColour TapeColour::from_bgr(std::uint8_t b, std::uint8_t g, std::uint8_t r) {
  cv::Mat px(1, 1, CV_8UC3, cv::Scalar(b, g, r));
  cv::Mat hsv;
  cv::Mat gray;
  cv::cvtColor(px, hsv, cv::COLOR_BGR2HSV_FULL);
  cv::cvtColor(px, gray, cv::COLOR_BGR2GRAY);
  const cv::Vec3b v = hsv.at<cv::Vec3b>(0, 0);
  TapeColour c;
  c.hue_center_deg = v[0] * 360.0 / 256.0;
  c.hue_halfwidth_deg = 20.0;
  c.sat_min = v[1] / 2;
  c.val_min = (v[2] * 3) / 10;
  const int luma = gray.at<std::uint8_t>(0, 0);
  c.gray_min = std::max(0, luma - 45);
  c.gray_max = std::min(255, luma + 45);
  return c;
}

TapeDetector::TapeDetector(const TapeParams& params)
    : params_(params), colour_mask_(ColourMask::for_colour(params.colour)) {
  if (params_.open_px >= 3) {
    kernel_ = cv::getStructuringElement(cv::MORPH_RECT, cv::Size(params_.open_px, params_.open_px));
  }
}

// The state of one frame's local fit, from the initial frame to the measurement.
struct TapeDetector::Fit {
  double px_per_m{0.0};
  Vec2 ref_body;     // the reference point, body frame, m
  cv::Point2f seed;  // pixel of the selected component nearest the lateral axis' crossing
  std::vector<Profile> profiles;
  std::vector<std::uint8_t> use;  // profiles in the final fit
  Quad q;
  double a_star{0.0};  // the crossing, along the used frame's tangent, m
  double shift{1e9};   // how far the last re-centring moved the window, m
  Frame used;          // the frame the final fit was made in
};

TapeEstimate TapeDetector::detect(const cv::Mat& image, const CameraModel& cam, double h_m,
                                  const TapePrior& prior) {
  if (image.empty() || (image.type() != CV_8UC3 && image.type() != CV_8UC1)) {
    return failed(ObservationStatus::kBadFrame, "unsupported image type");
  }
  if (!std::isfinite(h_m) || h_m <= 0.0 || !(cam.fx_px > 0.0) || !(cam.fy_px > 0.0)) {
    return failed(ObservationStatus::kNoCameraDistance, "camera distance or intrinsics not usable");
  }
  segment(image);
  Fit fit;
  fit.px_per_m = cam.fx_px / h_m;
  fit.ref_body = cam.offset_body_m;
  if (auto f = select_component(cam, h_m, fit)) return *f;
  if (auto f = fit_centreline(image, cam, h_m, fit)) return *f;
  if (auto f = check_crossing(fit)) return *f;
  return measure(fit, prior);
}

void TapeDetector::segment(const cv::Mat& image) {
  const TapeParams& p = params_;
  if (image.type() == CV_8UC3) {
    colour_mask_->apply(image, mask_);  // = hsv_window_mask(), bit for bit
  } else {
    cv::inRange(image, cv::Scalar(p.colour.gray_min), cv::Scalar(p.colour.gray_max), mask_);
  }
  if (!kernel_.empty()) cv::morphologyEx(mask_, mask_, cv::MORPH_OPEN, kernel_);
}

std::optional<TapeEstimate> TapeDetector::select_component(const CameraModel& cam, double h_m, Fit& fit) {
  const TapeParams& p = params_;
  const double px_per_m = fit.px_per_m;
  const double w_px = p.tape_width_m * px_per_m;
  const double min_len_px = p.min_length_m * px_per_m;
  std::vector<std::vector<cv::Point>> contours;
  cv::findContours(mask_, contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_SIMPLE);
  const Pixel ref_px = geometry::project_body(cam, fit.ref_body, h_m);
  const cv::Point2f ref_pt(static_cast<float>(ref_px.u), static_cast<float>(ref_px.v));
  std::vector<int> accepted;
  int rejected = 0;
  for (std::size_t i = 0; i < contours.size(); ++i) {
    const std::vector<cv::Point>& c = contours[i];
    const double area = cv::contourArea(c);
    if (area < p.min_area_frac * w_px * min_len_px) {
      if (area > p.rejected_area_frac * w_px * w_px) ++rejected;
      continue;
    }
    const double perim = cv::arcLength(c, true);
    const double w_est = perim > 0.0 ? 2.0 * area / perim : 0.0;
    // P^2 / 4A is L/w + 2 + w/L for an L x w strip and pi for any disc: blobs
    // (targets, reflections, tape-coloured decoys) are not elongated enough.
    const double elongation = perim * perim / (4.0 * area);
    if (w_est < p.region_width_min * w_px || w_est > p.region_width_max * w_px ||
        elongation < p.min_elongation) {
      ++rejected;
      continue;
    }
    accepted.push_back(static_cast<int>(i));
  }
  if (accepted.empty()) {
    return failed(ObservationStatus::kNoPath,
                  rejected > 0 ? "no tape-shaped region in view" : "no tape-coloured region in view");
  }
  // The lateral axis through the reference point is the image row through it. The piece
  // that this row crosses nearest to the reference point is the one to measure (the
  // nearest piece may end short of the axis, e.g. at a gap edge while the other side of
  // the gap crosses it); without such a crossing, the piece nearest the point.
  int best = -1;
  cv::Point2f seed = ref_pt;
  const int row = static_cast<int>(std::lround(ref_px.v));
  if (row >= 0 && row < mask_.rows) {
    const std::uint8_t* m = mask_.ptr<std::uint8_t>(row);
    double best_du = 1e18;
    for (int u = 0; u < mask_.cols;) {
      if (m[u] == 0) {
        ++u;
        continue;
      }
      const int u0 = u;
      while (u < mask_.cols && m[u] != 0) ++u;
      const cv::Point2f mid(0.5f * static_cast<float>(u0 + u - 1), static_cast<float>(row));
      const double du = std::abs(mid.x - ref_pt.x);
      if (du >= best_du) continue;
      for (int k : accepted) {
        if (cv::pointPolygonTest(contours[static_cast<std::size_t>(k)], mid, false) >= 0.0) {
          best_du = du;
          best = k;
          seed = mid;
          break;
        }
      }
    }
  }
  if (best < 0) {
    double best_d = 1e18;
    for (int k : accepted) {
      const std::vector<cv::Point>& c = contours[static_cast<std::size_t>(k)];
      // Nearest point of the polygon's edges (SIMPLE chains keep only the vertices).
      for (std::size_t j = 0; j < c.size(); ++j) {
        const cv::Point2f a(c[j]);
        const cv::Point2f b(c[(j + 1) % c.size()]);
        const cv::Point2f ab = b - a;
        const float len2 = ab.dot(ab);
        const float t = len2 > 0.0f ? std::clamp((ref_pt - a).dot(ab) / len2, 0.0f, 1.0f) : 0.0f;
        const cv::Point2f pt = a + t * ab;
        const double d = std::hypot(pt.x - ref_pt.x, pt.y - ref_pt.y);
        if (d < best_d) {
          best_d = d;
          best = k;
          seed = pt;
        }
      }
    }
  }
  sel_.create(mask_.size(), CV_8UC1);
  sel_.setTo(0);
  cv::drawContours(sel_, contours, best, cv::Scalar(255), cv::FILLED);
  cv::bitwise_and(sel_, mask_, sel_);
  fit.seed = seed;
  return std::nullopt;
}

std::optional<TapeEstimate> TapeDetector::fit_centreline(const cv::Mat& image, const CameraModel& cam,
                                                         double h_m, Fit& fit) {
  const TapeParams& p = params_;
  const double px_per_m = fit.px_per_m;
  const cv::Point2f seed = fit.seed;
  // The initial frame from the component's moments around the seed.
  const int half = std::max(3, static_cast<int>(p.fit_half_length_m * px_per_m));
  const cv::Rect roi =
      cv::Rect(static_cast<int>(seed.x) - half, static_cast<int>(seed.y) - half, 2 * half + 1, 2 * half + 1) &
      cv::Rect(0, 0, sel_.cols, sel_.rows);
  if (roi.area() <= 0) return failed(ObservationStatus::kNoPath, "tape region empty");
  const cv::Moments mo = cv::moments(sel_(roi), true);
  if (mo.m00 < 1.0) return failed(ObservationStatus::kNoPath, "tape region empty");
  const Pixel cpx{roi.x + mo.m10 / mo.m00, roi.y + mo.m01 / mo.m00};
  const double phi = 0.5 * std::atan2(2.0 * mo.mu11, mo.mu20 - mo.mu02);
  Frame fr;
  fr.o = geometry::unproject_body(cam, cpx, h_m);
  // Pixel direction (du, dv) -> body: du is +eta, dv is -xi (frames.hpp).
  fr.t = unit({-std::sin(phi) / cam.fy_px, std::cos(phi) / cam.fx_px});
  fr.n = left_of(fr.t);

  // The local fit, re-centred on the crossing with the lateral axis.
  const double A = p.fit_half_length_m;
  const int K = std::max(1, static_cast<int>(std::lround(A / p.station_step_m)));
  ProbeSetup ps{&sel_,
                p.refine_edges_on_image ? &image : nullptr,
                colour_mask_.get(),
                &p.colour,
                &cam,
                h_m,
                p.profile_half_span_widths * p.tape_width_m,
                p.profile_step_px / px_per_m,
                p.tape_width_m,
                p.width_tol};
  std::vector<double> vals;
  std::vector<std::uint8_t> inside;
  std::vector<Profile>& profiles = fit.profiles;
  std::vector<std::uint8_t>& use = fit.use;
  const double weight_half = p.weighted_fit ? A + p.station_step_m : 0.0;
  Quad& q = fit.q;
  fit.used = fr;
  for (int it = 0; it < p.max_iterations; ++it) {
    profiles.clear();
    for (int k = -K; k <= K; ++k) profiles.push_back(probe(ps, fr, k * p.station_step_m, vals, inside));
    use.assign(profiles.size(), 0);
    std::size_t n_ok = 0;
    std::array<int, 5> fails{};
    for (std::size_t i = 0; i < profiles.size(); ++i) {
      // Next to a tape end the profile may clip the end cap, which shifts its mid-point.
      const bool by_end = (i > 0 && profiles[i - 1].result == Probe::kNoTape) ||
                          (i + 1 < profiles.size() && profiles[i + 1].result == Probe::kNoTape);
      if (profiles[i].result == Probe::kOk && !by_end) {
        use[i] = 1;
        ++n_ok;
      } else {
        ++fails[static_cast<std::size_t>(profiles[i].result)];
      }
    }
    if (n_ok < static_cast<std::size_t>(p.min_samples)) {
      const auto worst = static_cast<Probe>(std::max_element(fails.begin(), fails.end()) - fails.begin());
      // Mostly missing tape is a gap or a tape end; mostly outside, the image border.
      return failed(status_of(worst), n_ok == 0 ? reason_of(worst) : "too few tape profiles for a fit");
    }
    if (!fit_quad(profiles, use, weight_half, q)) {
      return failed(ObservationStatus::kLowConfidence, "centreline fit failed");
    }
    // One pass of outlier rejection: a profile cut by a neighbouring blob or a tag
    // corner should not bend the fit.
    double ss = 0.0;
    for (std::size_t i = 0; i < profiles.size(); ++i) {
      if (use[i]) ss += std::pow(profiles[i].mid - q.at(profiles[i].a), 2);
    }
    const double rms0 = std::sqrt(ss / static_cast<double>(n_ok));
    const double gate = std::max(p.outlier_rms_factor * rms0, p.outlier_min_widths * p.tape_width_m);
    bool dropped = false;
    for (std::size_t i = 0; i < profiles.size(); ++i) {
      if (use[i] && std::abs(profiles[i].mid - q.at(profiles[i].a)) > gate) {
        use[i] = 0;
        dropped = true;
      }
    }
    if (dropped && !fit_quad(profiles, use, weight_half, q)) {
      return failed(ObservationStatus::kLowConfidence, "centreline fit failed");
    }
    const std::optional<double> root = crossing_param(q, fr, fit.ref_body, p.max_crossing_m);
    if (!root) {
      return failed(ObservationStatus::kOutOfView,
                    "the tape does not cross the lateral axis near the reference point");
    }
    // Long jumps go through several windows: the quadratic is only trusted near its data.
    fit.a_star = std::clamp(*root, -A, A);
    fit.used = fr;
    const Vec2 cross = fr.o + fit.a_star * fr.t + q.at(fit.a_star) * fr.n;
    fit.shift = geometry::norm(cross - fr.o);
    Frame next;
    next.o = cross;
    next.t = unit(fr.t + q.slope(fit.a_star) * fr.n);
    next.n = left_of(next.t);
    fr = next;
    if (fit.shift < p.settled_shift_m) break;
  }
  return std::nullopt;
}

std::optional<TapeEstimate> TapeDetector::check_crossing(const Fit& fit) const {
  const TapeParams& p = params_;
  // Is the tape really there at the crossing (gaps, tape ends, image border)? Checked
  // before convergence: a window stuck at a tape end is a gap, not a bad fit.
  for (const Profile& pr : fit.profiles) {
    if (std::abs(pr.a - fit.a_star) <= std::max(p.end_margin_m, 0.5 * p.station_step_m) &&
        pr.result != Probe::kOk) {
      return failed(status_of(pr.result), reason_of(pr.result));
    }
  }
  if (fit.shift > p.unsettled_shift_m)
    return failed(ObservationStatus::kLowConfidence, "centreline fit did not settle");
  return std::nullopt;
}

TapeEstimate TapeDetector::measure(const Fit& fit, const TapePrior& prior) const {
  const TapeParams& p = params_;
  const Quad& q = fit.q;
  const Frame& used = fit.used;
  const double a_star = fit.a_star;
  const std::vector<Profile>& profiles = fit.profiles;
  const Vec2 cross = used.o + a_star * used.t + q.at(a_star) * used.n;

  TapeEstimate e;
  Vec2 tangent = unit(used.t + q.slope(a_star) * used.n);
  const double d1 = q.slope(a_star);
  double rho = 2.0 * q.c2 / std::pow(1.0 + d1 * d1, 1.5);
  Vec2 want{1.0, 0.0};
  if (prior.has_direction) want = {std::cos(prior.e3_rad), std::sin(prior.e3_rad)};
  if (geometry::dot(tangent, want) < 0.0) {
    // Travelled the other way, a curve bends to the other side.
    tangent = -1.0 * tangent;
    rho = -rho;
  }
  if (std::abs(tangent.x) < std::cos(p.max_abs_e3_rad)) {
    return failed(ObservationStatus::kLowConfidence, "tape nearly parallel to the lateral axis");
  }
  e.e2_m = cross.y - fit.ref_body.y;
  e.e3_rad = geometry::wrap_pi(std::atan2(tangent.y, tangent.x));
  e.rho_fit_1_m = rho;

  std::vector<double> widths;
  std::size_t n_in_view = 0;
  double ss = 0.0;
  for (std::size_t i = 0; i < profiles.size(); ++i) {
    if (profiles[i].result != Probe::kOutside) ++n_in_view;
    if (!fit.use[i]) continue;
    widths.push_back(profiles[i].width);
    ss += std::pow(profiles[i].mid - q.at(profiles[i].a), 2);
  }
  e.samples = static_cast<int>(widths.size());
  e.rms_m = std::sqrt(ss / static_cast<double>(std::max<std::size_t>(1, widths.size())));
  std::nth_element(widths.begin(), widths.begin() + static_cast<std::ptrdiff_t>(widths.size() / 2),
                   widths.end());
  e.width_m = widths[widths.size() / 2];
  const double coverage =
      static_cast<double>(widths.size()) / static_cast<double>(std::max<std::size_t>(1, n_in_view));
  const double q_fit = std::exp(-std::pow(e.rms_m / (p.confidence_rms_widths * p.tape_width_m), 2));
  // Up to width_slack off is blur and the saturation threshold widening the edges, not doubt.
  const double q_width =
      std::clamp(1.0 - std::max(0.0, std::abs(e.width_m / p.tape_width_m - 1.0) - p.width_slack) /
                           (p.width_tol - p.width_slack),
                 0.0, 1.0);
  e.confidence = std::clamp(coverage * q_fit * q_width, 0.0, 1.0);
  e.status = ObservationStatus::kOk;
  return e;
}

}  // namespace cohelm::vision
