// YAML -> Scenario with validation. Every problem is reported as a ScenarioError naming the
// file and the dotted key path, so that an author can fix a file without reading this code.
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <limits>
#include <sstream>
#include <string>

#include "common/scenario/scenario.hpp"

namespace cohelm::scenario {
namespace {

using geometry::kPi;
using geometry::Pose2;
using geometry::Vec2;

// Tolerances of the checks, stated in deploy/scenarios/README.md.
constexpr double kStartTolerance_m = 1e-3;        // explicit segment start vs the chain
constexpr double kStartTolerance_deg = 0.1;       // explicit segment heading vs the chain
constexpr double kJointSnap_m = 1e-3;             // a tag this close to a joint is "at" it
constexpr double kCurvatureTolerance_1_m = 5e-3;  // stated vs derived curvature_after
// A tag's curvature before it is taken this far before its s (tags are snapped onto joints).
constexpr double kBeforeJointM = 1e-6;
constexpr double kPoolSample_m = 0.01;  // spacing of the path's inside-the-pool check

double deg2rad(double d) { return d * kPi / 180.0; }
double rad2deg(double r) { return r * 180.0 / kPi; }

std::string fmt(double v) {
  std::ostringstream os;
  os.precision(6);
  os << v;
  return os.str();
}

std::string join(const std::string& path, const std::string& key) {
  return path.empty() ? key : path + "." + key;
}
std::string comma_list(std::initializer_list<const char*> items) {
  std::string list;
  for (const char* a : items) list += (list.empty() ? "" : ", ") + std::string(a);
  return list;
}
std::string index(const std::string& path, std::size_t i) { return path + "[" + std::to_string(i) + "]"; }

// Reads typed values out of YAML nodes, failing with the file, the key path and the line.
class Reader {
 public:
  explicit Reader(std::string file) : file_(std::move(file)) {}

  [[noreturn]] void fail(const std::string& key, const std::string& problem, const YAML::Node& at) const {
    std::string p = problem;
    if (at.IsDefined() && !at.Mark().is_null()) p += " (line " + std::to_string(at.Mark().line + 1) + ")";
    throw ScenarioError(file_, key, p);
  }
  [[noreturn]] void fail(const std::string& key, const std::string& problem) const {
    throw ScenarioError(file_, key, problem);
  }

  // A map whose keys all come from `allowed`.
  void expect_map(const YAML::Node& n, const std::string& path,
                  std::initializer_list<const char*> allowed) const {
    if (!n.IsMap()) fail(path, "expected a mapping", n);
    for (const auto& kv : n) {
      const std::string k = kv.first.IsScalar() ? kv.first.Scalar() : std::string("?");
      const bool ok = std::any_of(allowed.begin(), allowed.end(), [&](const char* a) { return k == a; });
      if (!ok) fail(join(path, k), "unknown key (allowed: " + comma_list(allowed) + ")", kv.first);
    }
  }

  void expect_sequence(const YAML::Node& n, const std::string& path) const {
    if (!n.IsSequence()) fail(path, "expected a list", n);
  }

  const YAML::Node required(const YAML::Node& map, const std::string& path, const char* key) const {
    const YAML::Node v = map[key];
    if (!v.IsDefined() || v.IsNull()) fail(join(path, key), "missing", map);
    return v;
  }

  double number(const YAML::Node& v, const std::string& key) const {
    if (!v.IsScalar()) fail(key, "expected a number", v);
    double d = 0.0;
    try {
      d = v.as<double>();
    } catch (const YAML::Exception&) {
      fail(key, "expected a number, got '" + v.Scalar() + "'", v);
    }
    if (!std::isfinite(d)) fail(key, "must be finite", v);
    return d;
  }
  double number(const YAML::Node& map, const std::string& path, const char* key) const {
    return number(required(map, path, key), join(path, key));
  }
  std::optional<double> opt_number(const YAML::Node& map, const std::string& path, const char* key) const {
    const YAML::Node v = map[key];
    if (!v.IsDefined() || v.IsNull()) return std::nullopt;
    return number(v, join(path, key));
  }
  // A number in [lo, hi] (or (lo, hi] when lo_open).
  double ranged(const YAML::Node& map, const std::string& path, const char* key, double lo, double hi,
                bool lo_open) const {
    const double d = number(map, path, key);
    check_range(map[key], join(path, key), d, lo, hi, lo_open);
    return d;
  }
  void check_range(const YAML::Node& at, const std::string& key, double d, double lo, double hi,
                   bool lo_open) const {
    if ((lo_open ? d <= lo : d < lo) || d > hi) {
      fail(key, fmt(d) + " is out of range " + (lo_open ? "(" : "[") + fmt(lo) + ", " + fmt(hi) + "]", at);
    }
  }

  long integer(const YAML::Node& map, const std::string& path, const char* key) const {
    const YAML::Node v = required(map, path, key);
    const std::string k = join(path, key);
    if (!v.IsScalar()) fail(k, "expected an integer", v);
    try {
      return v.as<long>();
    } catch (const YAML::Exception&) {
      fail(k, "expected an integer, got '" + v.Scalar() + "'", v);
    }
  }

  std::string string(const YAML::Node& map, const std::string& path, const char* key) const {
    const YAML::Node v = required(map, path, key);
    if (!v.IsScalar()) fail(join(path, key), "expected a string", v);
    return v.Scalar();
  }

  std::string choice(const YAML::Node& map, const std::string& path, const char* key,
                     std::initializer_list<const char*> options) const {
    const std::string s = string(map, path, key);
    for (const char* o : options) {
      if (s == o) return s;
    }
    fail(join(path, key), "'" + s + "' is not one of: " + comma_list(options), map[key]);
  }

  Pose2 pose(const YAML::Node& n, const std::string& path) const {
    expect_map(n, path, {"x_m", "y_m", "heading_deg"});
    return {number(n, path, "x_m"), number(n, path, "y_m"),
            geometry::wrap_pi(deg2rad(number(n, path, "heading_deg")))};
  }

  Bgr colour(const YAML::Node& n, const std::string& key) const {
    if (!n.IsSequence() || n.size() != 3) fail(key, "expected [b, g, r]", n);
    std::array<std::uint8_t, 3> c{};
    for (std::size_t i = 0; i < 3; ++i) {
      const std::string k = index(key, i);
      const YAML::Node e = n[i];
      int v = 0;
      if (!e.IsScalar()) fail(k, "expected an integer 0..255", e);
      try {
        v = e.as<int>();
      } catch (const YAML::Exception&) {
        fail(k, "expected an integer 0..255, got '" + e.Scalar() + "'", e);
      }
      if (v < 0 || v > 255) fail(k, std::to_string(v) + " is out of range [0, 255]", e);
      c[i] = static_cast<std::uint8_t>(v);
    }
    return {c[0], c[1], c[2]};
  }

 private:
  std::string file_;
};

// Position at arc length s, offset sideways (left of the direction of travel: +).
Vec2 beside_path(const geometry::Path& path, double s, double left_m) {
  const Pose2 p = path.pose_at(s);
  return p.position() + left_m * Vec2{-std::sin(p.theta), std::cos(p.theta)};
}

void parse_path(const Reader& rd, const YAML::Node& root, Scenario& sc) {
  const YAML::Node pn = rd.required(root, "", "path");
  rd.expect_map(pn, "path", {"start", "segments"});
  sc.path_start = rd.pose(rd.required(pn, "path", "start"), "path.start");
  const YAML::Node segs = rd.required(pn, "path", "segments");
  rd.expect_sequence(segs, "path.segments");
  if (segs.size() == 0) rd.fail("path.segments", "needs at least one segment", segs);

  Pose2 at = sc.path_start;
  for (std::size_t i = 0; i < segs.size(); ++i) {
    const std::string p = index("path.segments", i);
    const YAML::Node sn = segs[i];
    if (!sn.IsMap()) rd.fail(p, "expected a mapping", sn);
    const std::string type = rd.choice(sn, p, "type", {"line", "arc"});
    geometry::SegmentSpec spec;
    if (type == "line") {
      rd.expect_map(sn, p, {"type", "length_m", "start"});
      spec.length_m = rd.ranged(sn, p, "length_m", 0.0, 1000.0, true);
    } else {
      rd.expect_map(sn, p, {"type", "radius_m", "angle_deg", "turn", "start"});
      const double r = rd.ranged(sn, p, "radius_m", 0.0, 1000.0, true);
      const double a = rd.ranged(sn, p, "angle_deg", 0.0, 360.0, true);
      const bool left = rd.choice(sn, p, "turn", {"left", "right"}) == "left";
      spec.length_m = r * deg2rad(a);
      spec.curvature_1_m = (left ? 1.0 : -1.0) / r;
    }
    if (sn["start"].IsDefined()) {
      // The author states where the segment should begin; the chain must agree, which is
      // what "the segments connect with continuous position and heading" means for a file.
      const Pose2 want = rd.pose(sn["start"], p + ".start");
      const double dpos = geometry::norm(want.position() - at.position());
      const double dhead = std::abs(rad2deg(geometry::wrap_pi(want.theta - at.theta)));
      if (dpos > kStartTolerance_m || dhead > kStartTolerance_deg) {
        rd.fail(p + ".start",
                "does not continue the previous segment, which ends at (" + fmt(at.x) + ", " + fmt(at.y) +
                    ") heading " + fmt(rad2deg(at.theta)) + " deg (off by " + fmt(dpos) + " m, " +
                    fmt(dhead) + " deg; tolerance " + fmt(kStartTolerance_m) + " m, " +
                    fmt(kStartTolerance_deg) + " deg)",
                sn["start"]);
      }
    }
    sc.segments.push_back(spec);
    at = geometry::Segment{at, 0.0, spec.length_m, spec.curvature_1_m}.pose_at(spec.length_m);
  }
  sc.path = geometry::Path(sc.path_start, sc.segments);

  const double half_w = 0.5 * sc.tape_width_m;
  for (std::size_t i = 0; i < sc.path.segments().size(); ++i) {
    const geometry::Segment& sg = sc.path.segments()[i];
    const int n = std::max(1, static_cast<int>(std::ceil(sg.length_m / kPoolSample_m)));
    for (int k = 0; k <= n; ++k) {
      const Vec2 q = sg.pose_at(sg.length_m * k / n).position();
      if (q.x < half_w || q.y < half_w || q.x > sc.pool_x_m - half_w || q.y > sc.pool_y_m - half_w) {
        rd.fail(index("path.segments", i), "leaves the pool at (" + fmt(q.x) + ", " + fmt(q.y) + ")",
                segs[i]);
      }
    }
  }
}

void parse_gaps(const Reader& rd, const YAML::Node& root, Scenario& sc) {
  const YAML::Node gn = root["gaps"];
  if (!gn.IsDefined() || gn.IsNull()) return;
  rd.expect_sequence(gn, "gaps");
  std::vector<std::size_t> file_index;
  for (std::size_t i = 0; i < gn.size(); ++i) {
    const std::string p = index("gaps", i);
    const YAML::Node g = gn[i];
    rd.expect_map(g, p, {"label", "s_start_m", "s_end_m"});
    Gap gap{rd.string(g, p, "label"), rd.number(g, p, "s_start_m"), rd.number(g, p, "s_end_m")};
    if (gap.label.empty()) rd.fail(join(p, "label"), "must not be empty", g);
    if (gap.s_start_m < 0.0 || gap.s_start_m >= sc.path.length()) {
      rd.fail(join(p, "s_start_m"),
              fmt(gap.s_start_m) + " is outside the path [0, " + fmt(sc.path.length()) + ")", g["s_start_m"]);
    }
    if (gap.s_end_m <= gap.s_start_m) {
      rd.fail(join(p, "s_end_m"), "must be > s_start_m (" + fmt(gap.s_start_m) + ")", g["s_end_m"]);
    }
    if (gap.s_end_m > sc.path.length()) {
      rd.fail(join(p, "s_end_m"),
              fmt(gap.s_end_m) + " is beyond the path end (" + fmt(sc.path.length()) + " m)", g["s_end_m"]);
    }
    for (std::size_t j = 0; j < sc.gaps.size(); ++j) {
      if (sc.gaps[j].label == gap.label) {
        rd.fail(join(p, "label"),
                "duplicate label '" + gap.label + "' (also gaps[" + std::to_string(j) + "])", g);
      }
    }
    sc.gaps.push_back(gap);
    file_index.push_back(i);
  }
  std::vector<std::size_t> order(sc.gaps.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(),
            [&](std::size_t a, std::size_t b) { return sc.gaps[a].s_start_m < sc.gaps[b].s_start_m; });
  std::vector<Gap> sorted;
  for (std::size_t k = 0; k < order.size(); ++k) {
    const Gap& g = sc.gaps[order[k]];
    if (k > 0) {
      const Gap& prev = sc.gaps[order[k - 1]];
      if (g.s_start_m < prev.s_end_m) {
        const std::size_t later = std::max(file_index[order[k]], file_index[order[k - 1]]);
        const std::size_t earlier = std::min(file_index[order[k]], file_index[order[k - 1]]);
        rd.fail(index("gaps", later),
                "overlaps gaps[" + std::to_string(earlier) + "] ('" + sc.gaps[order[k - 1]].label + "' " +
                    fmt(prev.s_start_m) + ".." + fmt(prev.s_end_m) + " and '" + g.label + "' " +
                    fmt(g.s_start_m) + ".." + fmt(g.s_end_m) + ")",
                gn[later]);
      }
    }
    sorted.push_back(g);
  }
  sc.gaps = sorted;
}

// A disc that bounds an object, for the overlap and inside-the-pool checks.
struct Footprint {
  std::string key;
  Vec2 c;
  double r;
};

void check_clear_of_tape(const Reader& rd, const Scenario& sc, const Footprint& f, const YAML::Node& at) {
  const double d = sc.path.project(f.c).distance_m;
  if (d < f.r + 0.5 * sc.tape_width_m) {
    rd.fail(f.key,
            "overlaps the tape (centre " + fmt(d) + " m from the path, needs > " +
                fmt(f.r + 0.5 * sc.tape_width_m) + ")",
            at);
  }
}

void check_inside_pool(const Reader& rd, const Scenario& sc, const Footprint& f, const YAML::Node& at) {
  if (f.c.x - f.r < 0.0 || f.c.y - f.r < 0.0 || f.c.x + f.r > sc.pool_x_m || f.c.y + f.r > sc.pool_y_m) {
    rd.fail(
        f.key,
        "is not inside the pool (centre (" + fmt(f.c.x) + ", " + fmt(f.c.y) + "), extent " + fmt(f.r) + " m)",
        at);
  }
}

// The arc length of the joint within kJointSnap_m of s, else s: a tag typed at a curve's
// start with four decimals is then exactly at it.
double snap_to_joint(const geometry::Path& path, double s) {
  for (const geometry::Segment& sg : path.segments()) {
    if (std::abs(sg.s0_m - s) <= kJointSnap_m) return sg.s0_m;
  }
  if (std::abs(path.length() - s) <= kJointSnap_m) return path.length();
  return s;
}

// Position beside the path from (s_m, side, offset_m) in map n; snap: see snap_to_joint.
Vec2 parse_beside(const Reader& rd, const YAML::Node& n, const std::string& p, const Scenario& sc, bool snap,
                  double* s_out) {
  double s = rd.number(n, p, "s_m");
  if (s < 0.0 || s > sc.path.length()) {
    rd.fail(join(p, "s_m"), fmt(s) + " is beyond the path (length " + fmt(sc.path.length()) + " m)",
            n["s_m"]);
  }
  if (snap) s = snap_to_joint(sc.path, s);
  const bool left = rd.choice(n, p, "side", {"left", "right"}) == "left";
  const double off = rd.ranged(n, p, "offset_m", 0.0, 10.0, false);
  if (s_out) *s_out = s;
  return beside_path(sc.path, s, left ? off : -off);
}

void parse_tags(const Reader& rd, const YAML::Node& root, Scenario& sc, std::vector<Footprint>& objects) {
  const YAML::Node tn = root["tags"];
  if (!tn.IsDefined() || tn.IsNull()) return;
  rd.expect_sequence(tn, "tags");
  const TagFamilyLayout layout = *tag_family_layout(sc.tag_family);
  for (std::size_t i = 0; i < tn.size(); ++i) {
    const std::string p = index("tags", i);
    const YAML::Node t = tn[i];
    rd.expect_map(t, p, {"id", "s_m", "side", "offset_m", "size_m", "yaw_deg", "curvature_after_1_m"});
    const long id = rd.integer(t, p, "id");
    if (id < 0 || id >= layout.ncodes) {
      rd.fail(join(p, "id"),
              std::to_string(id) + " is not an id of " + sc.tag_family + " (0.." +
                  std::to_string(layout.ncodes - 1) + ")",
              t["id"]);
    }
    for (std::size_t j = 0; j < sc.tags.size(); ++j) {
      if (sc.tags[j].id == id) {
        rd.fail(join(p, "id"),
                "duplicate id " + std::to_string(id) + " (also tags[" + std::to_string(j) + "])", t["id"]);
      }
    }
    Tag tag{};
    tag.id = static_cast<int>(id);
    tag.center = parse_beside(rd, t, p, sc, true, &tag.s_m);
    tag.size_m = rd.ranged(t, p, "size_m", 0.01, 1.0, false);
    const double yaw_deg = rd.opt_number(t, p, "yaw_deg").value_or(0.0);
    tag.yaw_rad = geometry::wrap_pi(sc.path.pose_at(tag.s_m).theta + deg2rad(yaw_deg));
    // At a joint, Path::curvature_at gives the segment that starts there: the curvature after.
    tag.curvature_after_1_m = sc.path.curvature_at(tag.s_m);
    // Just before s_m: the segment that ends at the joint (or holds s_m).
    tag.curvature_before_1_m = sc.path.curvature_at(std::max(0.0, tag.s_m - kBeforeJointM));
    if (const auto stated = rd.opt_number(t, p, "curvature_after_1_m")) {
      if (std::abs(*stated - tag.curvature_after_1_m) > kCurvatureTolerance_1_m) {
        rd.fail(join(p, "curvature_after_1_m"),
                fmt(*stated) + " does not match the path, whose curvature from s = " + fmt(tag.s_m) + " is " +
                    fmt(tag.curvature_after_1_m) + " (tolerance " + fmt(kCurvatureTolerance_1_m) + ")",
                t["curvature_after_1_m"]);
      }
    }
    // The circumscribed disc of the printed square, whatever its yaw.
    const Footprint f{p, tag.center, tag_printed_size_m(layout, tag.size_m) / std::sqrt(2.0)};
    check_inside_pool(rd, sc, f, t);
    check_clear_of_tape(rd, sc, f, t);
    objects.push_back(f);
    sc.tags.push_back(tag);
  }
}

void parse_targets(const Reader& rd, const YAML::Node& root, Scenario& sc, std::vector<Footprint>& objects) {
  const YAML::Node tn = root["targets"];
  if (!tn.IsDefined() || tn.IsNull()) return;
  rd.expect_sequence(tn, "targets");
  for (std::size_t i = 0; i < tn.size(); ++i) {
    const std::string p = index("targets", i);
    const YAML::Node t = tn[i];
    rd.expect_map(t, p, {"id", "x_m", "y_m", "s_m", "side", "offset_m", "radius_m", "slits"});
    const long id = rd.integer(t, p, "id");
    if (id < 0 || id > std::numeric_limits<int>::max()) rd.fail(join(p, "id"), "must be >= 0", t["id"]);
    for (std::size_t j = 0; j < sc.targets.size(); ++j) {
      if (sc.targets[j].id == id) {
        rd.fail(join(p, "id"),
                "duplicate id " + std::to_string(id) + " (also targets[" + std::to_string(j) + "])", t["id"]);
      }
    }
    Target tg{};
    tg.id = static_cast<int>(id);
    const bool by_xy = t["x_m"].IsDefined() || t["y_m"].IsDefined();
    const bool by_s = t["s_m"].IsDefined() || t["side"].IsDefined() || t["offset_m"].IsDefined();
    if (by_xy == by_s) rd.fail(p, "give the position either as x_m, y_m or as s_m, side, offset_m", t);
    tg.center = by_xy ? Vec2{rd.number(t, p, "x_m"), rd.number(t, p, "y_m")}
                      : parse_beside(rd, t, p, sc, false, nullptr);
    tg.radius_m = rd.ranged(t, p, "radius_m", 0.0, 1.0, true);
    const long slits = rd.integer(t, p, "slits");
    if (slits < 0 || slits > 32)
      rd.fail(join(p, "slits"), std::to_string(slits) + " is out of range [0, 32]", t["slits"]);
    tg.slits = static_cast<int>(slits);
    const Footprint f{p, tg.center, tg.radius_m};
    check_inside_pool(rd, sc, f, t);
    check_clear_of_tape(rd, sc, f, t);
    objects.push_back(f);
    sc.targets.push_back(tg);
  }
}

}  // namespace

Scenario parse_scenario(const YAML::Node& root, const std::string& source_name) {
  const Reader rd(source_name);
  rd.expect_map(root, "",
                {"name", "description", "pool", "tag_family", "tape_width_m", "colours", "path", "gaps",
                 "tags", "targets", "vehicle_start", "goal_s_m", "direction"});
  Scenario sc{};
  sc.name = rd.string(root, "", "name");
  if (const YAML::Node d = root["description"]; d.IsDefined() && !d.IsScalar()) {
    rd.fail("description", "expected a string", d);
  }

  const YAML::Node pool = rd.required(root, "", "pool");
  rd.expect_map(pool, "pool", {"x_m", "y_m"});
  sc.pool_x_m = rd.ranged(pool, "pool", "x_m", 0.0, 1000.0, true);
  sc.pool_y_m = rd.ranged(pool, "pool", "y_m", 0.0, 1000.0, true);

  sc.tag_family = rd.choice(root, "", "tag_family", {"tag36h11", "tag25h9", "tag16h5"});
  sc.tape_width_m = rd.ranged(root, "", "tape_width_m", 0.0, 0.5, true);

  if (const YAML::Node cn = root["colours"]; cn.IsDefined() && !cn.IsNull()) {
    rd.expect_map(cn, "colours", {"tape_bgr", "background_bgr", "wall_bgr", "target_bgr"});
    const std::pair<const char*, Bgr*> fields[] = {{"tape_bgr", &sc.colours.tape},
                                                   {"background_bgr", &sc.colours.background},
                                                   {"wall_bgr", &sc.colours.wall},
                                                   {"target_bgr", &sc.colours.target}};
    for (const auto& [key, dst] : fields) {
      if (cn[key].IsDefined()) *dst = rd.colour(cn[key], join("colours", key));
    }
  }

  if (root["direction"].IsDefined())
    sc.reverse = rd.choice(root, "", "direction", {"forward", "reverse"}) == "reverse";
  parse_path(rd, root, sc);
  parse_gaps(rd, root, sc);
  std::vector<Footprint> objects;
  parse_tags(rd, root, sc, objects);
  parse_targets(rd, root, sc, objects);
  for (std::size_t i = 0; i < objects.size(); ++i) {
    for (std::size_t j = 0; j < i; ++j) {
      if (geometry::norm(objects[i].c - objects[j].c) < objects[i].r + objects[j].r) {
        rd.fail(objects[i].key, "overlaps " + objects[j].key);
      }
    }
  }

  if (const YAML::Node vs = root["vehicle_start"]; vs.IsDefined() && !vs.IsNull()) {
    sc.vehicle_start = rd.pose(vs, "vehicle_start");
    const Vec2 v = sc.vehicle_start.position();
    if (v.x < 0.0 || v.y < 0.0 || v.x > sc.pool_x_m || v.y > sc.pool_y_m) {
      rd.fail("vehicle_start", "is not inside the pool", vs);
    }
  } else {
    // Reversing starts at the path's end, heading along the path (it backs toward s = 0).
    sc.vehicle_start = sc.reverse ? sc.path.pose_at(sc.path.length()) : sc.path_start;
  }
  sc.goal_s_m = sc.reverse ? 0.0 : sc.path.length();
  if (root["goal_s_m"].IsDefined()) {
    // Forward (0, length]; reversing [0, length] (the goal is approached from above).
    sc.goal_s_m = rd.ranged(root, "", "goal_s_m", 0.0, sc.path.length(), !sc.reverse);
  }
  return sc;
}

}  // namespace cohelm::scenario
