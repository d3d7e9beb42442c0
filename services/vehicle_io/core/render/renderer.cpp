#include "services/vehicle_io/core/render/renderer.hpp"

#include <apriltag/apriltag.h>
#include <apriltag/tag16h5.h>
#include <apriltag/tag25h9.h>
#include <apriltag/tag36h11.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <memory>
#include <stdexcept>
#include <string>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

namespace cohelm::vehicle_io {
namespace {

using geometry::kPi;
using geometry::Vec2;

// Seedable randomness with a fixed algorithm: the std:: distributions are
// implementation-defined, so frames drawn with them could change with the toolchain.
std::uint64_t splitmix64(std::uint64_t& state) {
  std::uint64_t z = (state += 0x9E3779B97F4A7C15ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}
double uniform01(std::uint64_t& state) { return static_cast<double>(splitmix64(state) >> 11) * 0x1.0p-53; }
double uniform_pm1(std::uint64_t& state) { return 2.0 * uniform01(state) - 1.0; }

void check_option(bool ok, const char* what) {
  if (!ok) throw std::invalid_argument(std::string("RenderOptions: ") + what);
}

void validate(const RenderOptions& o, const geometry::CameraModel& cam) {
  check_option(o.texture_px_per_m >= 100 && o.texture_px_per_m <= 2000,
               "texture_px_per_m must be in [100, 2000]");
  check_option(o.noise_sigma >= 0 && o.noise_sigma <= 50, "noise_sigma must be in [0, 50]");
  check_option(o.blur_sigma_px >= 0 && o.blur_sigma_px <= 5, "blur_sigma_px must be in [0, 5]");
  check_option(o.brightness_variation >= 0 && o.brightness_variation <= 0.5,
               "brightness_variation must be in [0, 0.5]");
  check_option(o.background_texture_amplitude >= 0 && o.background_texture_amplitude <= 0.5,
               "background_texture_amplitude must be in [0, 0.5]");
  check_option(o.background_texture_scale_m >= 0.05 && o.background_texture_scale_m <= 5,
               "background_texture_scale_m must be in [0.05, 5]");
  check_option(o.slit_width_fraction > 0 && o.slit_width_fraction <= 1,
               "slit_width_fraction must be in (0, 1]");
  check_option(o.slit_inner_fraction >= 0 && o.slit_inner_fraction < 1,
               "slit_inner_fraction must be in [0, 1)");
  if (cam.width_px <= 0 || cam.height_px <= 0 || !(cam.fx_px > 0) || !(cam.fy_px > 0) ||
      !std::isfinite(cam.fx_px) || !std::isfinite(cam.fy_px) || !std::isfinite(cam.cx_px) ||
      !std::isfinite(cam.cy_px)) {
    throw std::invalid_argument("SurfaceRenderer: camera needs a positive size and focal lengths");
  }
}

// Fraction of a texel covered by the inside of an edge at signed distance d (texels,
// > 0 inside): a box filter across a straight edge, the cheap form of anti-aliasing.
float coverage(double d_texels) { return static_cast<float>(std::clamp(0.5 + d_texels, 0.0, 1.0)); }

// Blends colour c into texel px with weight a in [0, 1].
void blend(cv::Vec3b& px, const scenario::Bgr& c, float a) {
  if (a <= 0.0f) return;
  const float b = 1.0f - a;
  px[0] = cv::saturate_cast<std::uint8_t>(b * px[0] + a * c.b);
  px[1] = cv::saturate_cast<std::uint8_t>(b * px[1] + a * c.g);
  px[2] = cv::saturate_cast<std::uint8_t>(b * px[2] + a * c.r);
}

// Maps between the world and the texture: texel (col j, row i) covers world
// x in [x0 + j/ppm, x0 + (j+1)/ppm], y in [y1 - (i+1)/ppm, y1 - i/ppm] (row 0 on top: the map
// is drawn as seen from above, y up).
struct TexFrame {
  double ppm, x0, y1;
  Vec2 centre(int col, int row) const { return {x0 + (col + 0.5) / ppm, y1 - (row + 0.5) / ppm}; }
  // Texel range (inclusive) covering a world box, clipped to the texture.
  cv::Rect box(Vec2 lo, Vec2 hi, const cv::Mat& tex) const {
    const int c0 = std::max(0, static_cast<int>(std::floor((lo.x - x0) * ppm)) - 1);
    const int c1 = std::min(tex.cols - 1, static_cast<int>(std::ceil((hi.x - x0) * ppm)) + 1);
    const int r0 = std::max(0, static_cast<int>(std::floor((y1 - hi.y) * ppm)) - 1);
    const int r1 = std::min(tex.rows - 1, static_cast<int>(std::ceil((y1 - lo.y) * ppm)) + 1);
    if (c1 < c0 || r1 < r0) return {};
    return {c0, r0, c1 - c0 + 1, r1 - r0 + 1};
  }
};

void draw_background(const scenario::Scenario& sc, const RenderOptions& opt, const TexFrame& tf,
                     cv::Mat& tex) {
  // Low-frequency brightness: random values on coarse grids, smoothly interpolated; two
  // octaves so the surface does not look like a regular grid.
  std::uint64_t rng = opt.texture_seed ^ 0x5CE4A410ull;
  cv::Mat field = cv::Mat::zeros(tex.size(), CV_32F);
  const double octaves[][2] = {{1.0, 1.0}, {0.4, 0.5}};  // {scale factor, weight}
  double weight_sum = 0.0;
  for (const auto& oc : octaves) {
    const double cell_m = opt.background_texture_scale_m * oc[0];
    const int gw = static_cast<int>(std::ceil(sc.pool_x_m / cell_m)) + 2;
    const int gh = static_cast<int>(std::ceil(sc.pool_y_m / cell_m)) + 2;
    cv::Mat grid(gh, gw, CV_32F);
    for (int i = 0; i < gh; ++i) {
      for (int j = 0; j < gw; ++j) grid.at<float>(i, j) = static_cast<float>(uniform_pm1(rng));
    }
    cv::Mat up;
    cv::resize(grid, up, tex.size(), 0, 0, cv::INTER_CUBIC);
    cv::scaleAdd(up, oc[1], field, field);
    weight_sum += oc[1];
  }
  const double amp = opt.background_texture_amplitude / weight_sum;
  const scenario::Bgr bg = sc.colours.background;
  for (int i = 0; i < tex.rows; ++i) {
    const float* f = field.ptr<float>(i);
    cv::Vec3b* px = tex.ptr<cv::Vec3b>(i);
    for (int j = 0; j < tex.cols; ++j) {
      const double g = 1.0 + amp * static_cast<double>(f[j]);
      px[j] = {cv::saturate_cast<std::uint8_t>(bg.b * g), cv::saturate_cast<std::uint8_t>(bg.g * g),
               cv::saturate_cast<std::uint8_t>(bg.r * g)};
      // The last column and row may reach past the pool's edge: wall there.
      const Vec2 c = tf.centre(j, i);
      const float in = std::min(coverage((sc.pool_x_m - c.x) * tf.ppm), coverage(c.y * tf.ppm));
      blend(px[j], sc.colours.wall, 1.0f - in);
    }
  }
}

void draw_tape(const scenario::Scenario& sc, const TexFrame& tf, cv::Mat& tex) {
  // Arc-length intervals that carry tape: the path minus its gaps (sorted by the loader).
  std::vector<std::pair<double, double>> on;
  double from = 0.0;
  for (const scenario::Gap& g : sc.gaps) {
    if (g.s_start_m > from) on.emplace_back(from, g.s_start_m);
    from = std::max(from, g.s_end_m);
  }
  if (from < sc.path.length()) on.emplace_back(from, sc.path.length());

  const double hw = 0.5 * sc.tape_width_m;
  const double texel = 1.0 / tf.ppm;
  cv::Mat alpha = cv::Mat::zeros(tex.size(), CV_32F);
  for (const geometry::Segment& sg : sc.path.segments()) {
    const double k = sg.curvature_1_m;
    const bool line = std::abs(k) < 1e-9;
    const Vec2 p0 = sg.start.position();
    const Vec2 dir{std::cos(sg.start.theta), std::sin(sg.start.theta)};
    const Vec2 centre = line ? p0 : p0 + (1.0 / k) * Vec2{-dir.y, dir.x};
    const Vec2 r0 = p0 - centre;  // arc: from the centre to the start
    const double radius = line ? 0.0 : 1.0 / std::abs(k);

    Vec2 lo{1e300, 1e300}, hi{-1e300, -1e300};
    const int n = 64;
    for (int i = 0; i <= n; ++i) {
      const Vec2 q = sg.pose_at(sg.length_m * i / n).position();
      lo = {std::min(lo.x, q.x), std::min(lo.y, q.y)};
      hi = {std::max(hi.x, q.x), std::max(hi.y, q.y)};
    }
    // The chord sampling can cut inside an arc by at most radius * (1 - cos(sweep / 2n)).
    const double pad =
        hw + 2.0 * texel + (line ? 0.0 : radius * (1.0 - std::cos(std::abs(k) * sg.length_m / n)));
    const cv::Rect box = tf.box(lo - Vec2{pad, pad}, hi + Vec2{pad, pad}, tex);

    for (int i = box.y; i < box.y + box.height; ++i) {
      float* a = alpha.ptr<float>(i);
      for (int j = box.x; j < box.x + box.width; ++j) {
        const Vec2 p = tf.centre(j, i);
        double t = 0.0, lat = 0.0;  // along the segment and to its left, m
        if (line) {
          t = geometry::dot(p - p0, dir);
          lat = geometry::cross(dir, p - p0);
        } else {
          const Vec2 r = p - centre;
          const double phi = std::atan2(geometry::cross(r0, r), geometry::dot(r0, r));  // CCW from the start
          t = (k > 0 ? phi : -phi) * radius;
          if (t < -2.0 * texel) t += 2.0 * kPi * radius;  // sweeps beyond half a turn
          lat = (k > 0 ? 1.0 : -1.0) * (radius - geometry::norm(r));
        }
        // Beyond its ends a segment leaves the texel to its neighbour, which draws it.
        if (t < -texel || t > sg.length_m + texel) continue;
        const double s = sg.s0_m + t;
        float along = 0.0f;
        for (const auto& [s_a, s_b] : on)
          along = std::max(along, coverage(std::min(s - s_a, s_b - s) * tf.ppm));
        const float cov = coverage((hw - std::abs(lat)) * tf.ppm) * along;
        a[j] = std::max(a[j], cov);  // max, not sum: neighbours overlap by a texel at joints
      }
    }
  }
  for (int i = 0; i < tex.rows; ++i) {
    const float* a = alpha.ptr<float>(i);
    cv::Vec3b* px = tex.ptr<cv::Vec3b>(i);
    for (int j = 0; j < tex.cols; ++j) blend(px[j], sc.colours.tape, a[j]);
  }
}

void draw_targets(const scenario::Scenario& sc, const RenderOptions& opt, const TexFrame& tf, cv::Mat& tex) {
  for (const scenario::Target& tg : sc.targets) {
    const double R = tg.radius_m;
    const double half_slit = 0.5 * opt.slit_width_fraction * R;
    const double r_in = opt.slit_inner_fraction * R;
    const cv::Rect box = tf.box(tg.center - Vec2{R, R}, tg.center + Vec2{R, R}, tex);
    for (int i = box.y; i < box.y + box.height; ++i) {
      cv::Vec3b* px = tex.ptr<cv::Vec3b>(i);
      for (int j = box.x; j < box.x + box.width; ++j) {
        const Vec2 d = tf.centre(j, i) - tg.center;
        const double r = geometry::norm(d);
        const float disc = coverage((R - r) * tf.ppm);
        if (disc <= 0.0f) continue;
        float slit = 0.0f;
        if (tg.slits > 0) {
          // Slits evenly spaced, the first pointing to world +y.
          const double step = 2.0 * kPi / tg.slits;
          const double rel = std::atan2(d.y, d.x) - 0.5 * kPi;
          const double axis = std::round(rel / step) * step;
          const double off = rel - axis;
          const double perp = std::cos(off) > 0.0 ? r * std::abs(std::sin(off)) : r;
          slit = coverage((half_slit - perp) * tf.ppm) * coverage((r - r_in) * tf.ppm);
        }
        blend(px[j], sc.colours.target, disc * (1.0f - slit));
      }
    }
  }
}

struct FamilyDeleter {
  void (*destroy)(apriltag_family_t*);
  void operator()(apriltag_family_t* f) const { destroy(f); }
};
using FamilyPtr = std::unique_ptr<apriltag_family_t, FamilyDeleter>;

FamilyPtr make_family(const std::string& name) {
  if (name == "tag36h11") return FamilyPtr(tag36h11_create(), FamilyDeleter{tag36h11_destroy});
  if (name == "tag25h9") return FamilyPtr(tag25h9_create(), FamilyDeleter{tag25h9_destroy});
  if (name == "tag16h5") return FamilyPtr(tag16h5_create(), FamilyDeleter{tag16h5_destroy});
  throw std::invalid_argument("SurfaceRenderer: unsupported tag family '" + name + "'");
}

// apriltag_to_image allocates the image and its buffer with calloc; the library exports no
// image_u8_destroy (it lives in apriltag-utils), so free them the way it would.
struct BitmapDeleter {
  void operator()(image_u8_t* im) const {
    if (im == nullptr) return;
    std::free(im->buf);
    std::free(im);
  }
};

void draw_tags(const scenario::Scenario& sc, const TexFrame& tf, cv::Mat& tex) {
  if (sc.tags.empty()) return;
  const FamilyPtr fam = make_family(sc.tag_family);
  const auto layout = scenario::tag_family_layout(sc.tag_family);
  if (!layout || layout->width_at_border != fam->width_at_border || layout->total_width != fam->total_width) {
    throw std::invalid_argument("SurfaceRenderer: libapriltag's layout of " + sc.tag_family +
                                " differs from scenario::tag_family_layout");
  }
  // Printed ink, not pure black and white: paper reflects, ink is not perfectly black.
  const scenario::Bgr ink{25, 25, 25}, paper{245, 245, 245};
  constexpr int kSub = 4;  // supersamples per texel side: edges to ~1/8 texel
  for (const scenario::Tag& tag : sc.tags) {
    const std::unique_ptr<image_u8_t, BitmapDeleter> bm(apriltag_to_image(fam.get(), tag.id));
    if (!bm) throw std::invalid_argument("SurfaceRenderer: no bitmap for tag id " + std::to_string(tag.id));
    const int tw = fam->total_width;
    const double cell = tag.size_m / fam->width_at_border;
    const Vec2 fwd{std::cos(tag.yaw_rad), std::sin(tag.yaw_rad)};
    const Vec2 left{-fwd.y, fwd.x};
    const double reach = 0.5 * tw * cell * std::sqrt(2.0);
    const cv::Rect box = tf.box(tag.center - Vec2{reach, reach}, tag.center + Vec2{reach, reach}, tex);
    for (int i = box.y; i < box.y + box.height; ++i) {
      cv::Vec3b* px = tex.ptr<cv::Vec3b>(i);
      for (int j = box.x; j < box.x + box.width; ++j) {
        int inside = 0, white = 0;
        for (int si = 0; si < kSub; ++si) {
          for (int sj = 0; sj < kSub; ++sj) {
            const Vec2 p{tf.x0 + (j + (sj + 0.5) / kSub) / tf.ppm, tf.y1 - (i + (si + 0.5) / kSub) / tf.ppm};
            const Vec2 d = p - tag.center;
            // Face down: bitmap columns run to the vehicle's left, rows backward (see
            // scenario::tag_corners_world), which mirrors the bitmap in this top-down map.
            const double col = 0.5 * tw + geometry::dot(d, left) / cell;
            const double row = 0.5 * tw - geometry::dot(d, fwd) / cell;
            if (col < 0.0 || row < 0.0 || col >= tw || row >= tw) continue;
            ++inside;
            const int c = static_cast<int>(col), r = static_cast<int>(row);
            if (bm->buf[r * bm->stride + c] > 127) ++white;
          }
        }
        if (inside == 0) continue;
        const float a = static_cast<float>(inside) / (kSub * kSub);
        const float w = static_cast<float>(white) / static_cast<float>(inside);
        const scenario::Bgr c{cv::saturate_cast<std::uint8_t>(ink.b + w * (paper.b - ink.b)),
                              cv::saturate_cast<std::uint8_t>(ink.g + w * (paper.g - ink.g)),
                              cv::saturate_cast<std::uint8_t>(ink.r + w * (paper.r - ink.r))};
        blend(px[j], c, a);
      }
    }
  }
}

constexpr std::size_t kNoiseSamples = std::size_t{1} << 20;

}  // namespace

SurfaceRenderer::SurfaceRenderer(const scenario::Scenario& sc, const geometry::CameraModel& cam,
                                 const RenderOptions& opt)
    : cam_(cam), opt_(opt) {
  validate(opt, cam);
  if (!(sc.pool_x_m > 0) || !(sc.pool_y_m > 0)) throw std::invalid_argument("SurfaceRenderer: empty pool");
  x0_m_ = 0.0;
  y1_m_ = sc.pool_y_m;
  const TexFrame tf{opt.texture_px_per_m, x0_m_, y1_m_};
  texture_.create(static_cast<int>(std::ceil(sc.pool_y_m * tf.ppm)),
                  static_cast<int>(std::ceil(sc.pool_x_m * tf.ppm)), CV_8UC3);
  draw_background(sc, opt, tf, texture_);
  draw_tape(sc, tf, texture_);
  draw_targets(sc, opt, tf, texture_);
  draw_tags(sc, tf, texture_);
  wall_ = cv::Scalar(sc.colours.wall.b, sc.colours.wall.g, sc.colours.wall.r);

  // Noise in whole grey levels (the output is whole grey levels anyway). Enough samples
  // that per-row offsets into it do not visibly repeat, and more than a row needs.
  noise_.resize(std::max(kNoiseSamples, static_cast<std::size_t>(cam.width_px) * 3 * 8));
  std::uint64_t rng = opt.texture_seed ^ 0x0A15Eull;
  for (std::size_t i = 0; i + 1 < noise_.size(); i += 2) {
    // Box-Muller: two normals per pair of uniforms.
    const double u1 = std::max(uniform01(rng), 1e-300);
    const double u2 = uniform01(rng);
    const double m = opt.noise_sigma * std::sqrt(-2.0 * std::log(u1));
    noise_[i] = static_cast<std::int16_t>(std::clamp(std::lround(m * std::cos(2.0 * kPi * u2)), -255L, 255L));
    noise_[i + 1] =
        static_cast<std::int16_t>(std::clamp(std::lround(m * std::sin(2.0 * kPi * u2)), -255L, 255L));
  }
}

cv::Point2d SurfaceRenderer::world_to_texture(geometry::Vec2 p) const {
  return {(p.x - x0_m_) * opt_.texture_px_per_m - 0.5, (y1_m_ - p.y) * opt_.texture_px_per_m - 0.5};
}

void SurfaceRenderer::render(const geometry::Pose2& q, double h_m, std::uint64_t seed, cv::Mat& out) const {
  if (!(h_m > 0.0) || !std::isfinite(h_m) || !std::isfinite(q.x) || !std::isfinite(q.y) ||
      !std::isfinite(q.theta)) {
    throw std::invalid_argument("SurfaceRenderer::render: h_m must be > 0 and the pose finite");
  }
  const int w = cam_.width_px, h = cam_.height_px;
  out.create(h, w, CV_8UC3);

  // The map image pixel -> texture position is affine (a plane parallel to the sensor);
  // read it off unproject_world at three pixels rather than re-deriving the camera model.
  const cv::Point2d t00 = world_to_texture(geometry::unproject_world(cam_, q, {0.0, 0.0}, h_m));
  const cv::Point2d tu =
      world_to_texture(geometry::unproject_world(cam_, q, {static_cast<double>(w), 0.0}, h_m));
  const cv::Point2d tv =
      world_to_texture(geometry::unproject_world(cam_, q, {0.0, static_cast<double>(h)}, h_m));
  const cv::Matx23d m((tu.x - t00.x) / w, (tv.x - t00.x) / h, t00.x, (tu.y - t00.y) / w, (tv.y - t00.y) / h,
                      t00.y);
  cv::warpAffine(texture_, out, m, out.size(), cv::INTER_LINEAR | cv::WARP_INVERSE_MAP, cv::BORDER_CONSTANT,
                 wall_);

  // Optics blur the scene before the sensor adds its noise, so blur first.
  // Kernel radius 2 sigma (OpenCV's default for 8 bit is 3 sigma): at the default 0.6 px a
  // 3x3 kernel, which drops 0.5 % of the weight and costs half of a 5x5.
  if (opt_.blur_sigma_px > 0.0) {
    const int k = 2 * std::max(1, static_cast<int>(std::lround(2.0 * opt_.blur_sigma_px))) + 1;
    cv::GaussianBlur(out, out, cv::Size(k, k), opt_.blur_sigma_px);
  }

  std::uint64_t rng = seed * 0xD1B54A32D192ED03ull + 0x1234567ull;
  const double bv = opt_.brightness_variation;
  const double g0 = 1.0 + bv * uniform_pm1(rng);
  const double dir = 2.0 * kPi * uniform01(rng);
  const double slope = 0.5 * bv * uniform01(rng) / std::hypot(0.5 * w, 0.5 * h);  // gain per px
  if (bv == 0.0 && opt_.noise_sigma == 0.0) return;

  // gain(u, v) = g0 + gu (u - w/2) + gv (v - h/2) in 1/512: a column table plus a row term.
  // The sample is scaled by 128 with a half-level bias, so the high 16 bits of the 16-bit
  // product are p * gain rounded: one SIMD multiply per byte (this pass would otherwise
  // cost as much as the warp).
  const double gu = slope * std::cos(dir), gv = slope * std::sin(dir);
  const int n = 3 * w;
  std::vector<std::int16_t> col_gain(static_cast<std::size_t>(n));
  for (int u = 0; u < w; ++u) {
    const auto g = static_cast<std::int16_t>(std::lround(512.0 * (g0 + gu * (u - 0.5 * w))));
    for (int c = 0; c < 3; ++c) col_gain[static_cast<std::size_t>(3 * u + c)] = g;
  }
  const std::size_t span = noise_.size() - static_cast<std::size_t>(n);
  for (int v = 0; v < h; ++v) {
    const auto row_gain = static_cast<std::int16_t>(std::lround(512.0 * gv * (v - 0.5 * h)));
    // A seeded offset per row into the pre-drawn noise (all zero when noise is off): rows
    // do not repeat each other.
    const std::int16_t* nz = noise_.data() + splitmix64(rng) % span;
    const std::int16_t* cg = col_gain.data();
    std::uint8_t* p = out.ptr<std::uint8_t>(v);
    for (int i = 0; i < n; ++i) {
      const auto a = static_cast<std::int16_t>((p[i] << 7) | 64);
      const auto g = static_cast<std::int16_t>(cg[i] + row_gain);
      const auto prod = static_cast<std::int16_t>((static_cast<std::int32_t>(a) * g) >> 16);
      p[i] = static_cast<std::uint8_t>(std::clamp(prod + nz[i], 0, 255));
    }
  }
}

bool encode_jpeg(const cv::Mat& bgr, int quality, std::vector<std::uint8_t>& out) {
  out.clear();
  if (bgr.empty() || (bgr.type() != CV_8UC3 && bgr.type() != CV_8UC1) || quality < 1 || quality > 100)
    return false;
  try {
    if (!cv::imencode(".jpg", bgr, out, {cv::IMWRITE_JPEG_QUALITY, quality})) {
      out.clear();
      return false;
    }
  } catch (const cv::Exception&) {
    out.clear();
    return false;
  }
  return true;
}

}  // namespace cohelm::vehicle_io
