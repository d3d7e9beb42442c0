#include "services/camera_source/core/calibration.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <set>
#include <stdexcept>

namespace cohelm::camera_source {

namespace {

[[noreturn]] void fail(const std::string& src, const std::string& key, const std::string& what) {
  throw std::invalid_argument(src + ": " + key + ": " + what);
}

double number(const YAML::Node& root, const std::string& src, const std::string& key, bool required,
              double dflt) {
  const YAML::Node n = root[key];
  if (!n) {
    if (required) fail(src, key, "missing");
    return dflt;
  }
  double v = 0.0;
  try {
    v = n.as<double>();
  } catch (const YAML::Exception&) {
    fail(src, key, "not a number");
  }
  if (!std::isfinite(v)) fail(src, key, "not a finite number");
  return v;
}

void check_range(const std::string& src, const std::string& key, double v, double lo, double hi) {
  if (!(v >= lo && v <= hi))
    fail(src, key,
         std::to_string(v) + " out of range [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
}

}  // namespace

bool Calibration::has_distortion() const {
  for (double d : distortion)
    if (d != 0.0) return true;
  return false;
}

Calibration parse_calibration(const std::string& yaml_text, const std::string& src) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    fail(src, "(file)", std::string("not YAML: ") + e.what());
  }
  if (!root.IsMap()) fail(src, "(file)", "want a mapping of keys");
  static const std::set<std::string> known{"camera", "width_px", "height_px",  "fx_px",       "fy_px",
                                           "cx_px",  "cy_px",    "distortion", "offset_xi_m", "offset_eta_m"};
  for (const auto& kv : root) {
    const std::string k = kv.first.as<std::string>();
    if (known.count(k) == 0) fail(src, k, "unknown key");
  }
  Calibration c;
  if (root["camera"]) c.name = root["camera"].as<std::string>();
  const double w = number(root, src, "width_px", true, 0);
  const double h = number(root, src, "height_px", true, 0);
  check_range(src, "width_px", w, 16, 8192);
  check_range(src, "height_px", h, 16, 8192);
  if (w != std::floor(w)) fail(src, "width_px", "not a whole number");
  if (h != std::floor(h)) fail(src, "height_px", "not a whole number");
  c.model.width_px = static_cast<int>(w);
  c.model.height_px = static_cast<int>(h);
  c.model.fx_px = number(root, src, "fx_px", true, 0);
  c.model.fy_px = number(root, src, "fy_px", true, 0);
  check_range(src, "fx_px", c.model.fx_px, 1e-3, 100.0 * w);
  check_range(src, "fy_px", c.model.fy_px, 1e-3, 100.0 * w);
  c.model.cx_px = number(root, src, "cx_px", false, (w - 1) / 2.0);
  c.model.cy_px = number(root, src, "cy_px", false, (h - 1) / 2.0);
  check_range(src, "cx_px", c.model.cx_px, 0.0, w);
  check_range(src, "cy_px", c.model.cy_px, 0.0, h);
  if (const YAML::Node d = root["distortion"]) {
    if (!d.IsSequence() || d.size() < 4 || d.size() > 5)
      fail(src, "distortion", "want [k1, k2, p1, p2] or [k1, k2, p1, p2, k3]");
    for (std::size_t i = 0; i < d.size(); ++i) {
      double v = 0.0;
      try {
        v = d[i].as<double>();
      } catch (const YAML::Exception&) {
        fail(src, "distortion", "element " + std::to_string(i) + " is not a number");
      }
      check_range(src, "distortion", v, -10.0, 10.0);
      c.distortion[i] = v;
    }
  }
  c.model.offset_body_m.x = number(root, src, "offset_xi_m", false, 0.0);
  c.model.offset_body_m.y = number(root, src, "offset_eta_m", false, 0.0);
  check_range(src, "offset_xi_m", c.model.offset_body_m.x, -2.0, 2.0);
  check_range(src, "offset_eta_m", c.model.offset_body_m.y, -2.0, 2.0);
  return c;
}

std::optional<Calibration> for_frame_size(const Calibration& c, int w, int h) {
  if (w <= 0 || h <= 0) return std::nullopt;
  if (w == c.model.width_px && h == c.model.height_px) return c;
  const double aspect_cal = static_cast<double>(c.model.width_px) / c.model.height_px;
  const double aspect = static_cast<double>(w) / h;
  if (std::abs(aspect / aspect_cal - 1.0) > 0.01) return std::nullopt;
  const double sx = static_cast<double>(w) / c.model.width_px;
  const double sy = static_cast<double>(h) / c.model.height_px;
  Calibration s = c;
  s.model.width_px = w;
  s.model.height_px = h;
  s.model.fx_px = c.model.fx_px * sx;
  s.model.fy_px = c.model.fy_px * sy;
  // Pixel centres at integers: the image edge is at -0.5, so the scaling is about it.
  s.model.cx_px = (c.model.cx_px + 0.5) * sx - 0.5;
  s.model.cy_px = (c.model.cy_px + 0.5) * sy - 0.5;
  return s;
}

}  // namespace cohelm::camera_source
