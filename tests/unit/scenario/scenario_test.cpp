#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <string>

#include "common/scenario/scenario.hpp"

using namespace cohelm;
using namespace cohelm::scenario;
using geometry::kPi;

namespace {

const std::string kSource = COHELM_TEST_SOURCE_DIR;
const std::string kBroken = kSource + "/tests/data/scenarios/";
const std::string kDeploy = kSource + "/deploy/scenarios/";

// A minimal valid scenario; tests append or replace parts of it.
const std::string kMinimal = R"(
name: t
pool: {x_m: 5.4, y_m: 2.7}
tag_family: tag36h11
tape_width_m: 0.05
path:
  start: {x_m: 0.5, y_m: 1.35, heading_deg: 0}
  segments:
    - {type: line, length_m: 4.0}
)";

Scenario parse(const std::string& text) { return parse_scenario(YAML::Load(text), "inline.yaml"); }

// The error of parsing `text`, or an empty one when it parses.
ScenarioError parse_error(const std::string& text) {
  try {
    parse(text);
  } catch (const ScenarioError& e) {
    return e;
  }
  return ScenarioError("", "", "");
}

struct BrokenCase {
  const char* file;
  const char* key;       // the exact key path the error must name
  const char* fragment;  // part of the problem text
};

}  // namespace

class BrokenFiles : public ::testing::TestWithParam<BrokenCase> {};

TEST_P(BrokenFiles, AreRejectedNamingFileAndKey) {
  const BrokenCase& c = GetParam();
  const std::string path = kBroken + c.file;
  ASSERT_TRUE(std::filesystem::exists(path)) << path;
  try {
    load_scenario(path);
    FAIL() << c.file << " loaded but should not";
  } catch (const ScenarioError& e) {
    const std::string what = e.what();
    EXPECT_EQ(e.file(), path);
    EXPECT_EQ(e.key(), c.key) << what;
    EXPECT_NE(what.find(std::string(c.file) + ": "), std::string::npos) << what;
    if (*c.key != '\0') {
      EXPECT_NE(what.find(std::string(": ") + c.key + ": "), std::string::npos) << what;
    }
    EXPECT_NE(what.find(c.fragment), std::string::npos) << what;
  }
}

INSTANTIATE_TEST_SUITE_P(
    Scenario, BrokenFiles,
    ::testing::Values(
        BrokenCase{"missing_key.yaml", "tape_width_m", "missing"},
        BrokenCase{"bad_value.yaml", "path.segments[1].radius_m", "-0.5 is out of range (0, 1000]"},
        BrokenCase{"wrong_type.yaml", "path.segments[1].length_m", "expected a number, got 'two'"},
        BrokenCase{"discontinuous_start.yaml", "path.segments[2].start",
                   "does not continue the previous segment, which ends at (2.3, 1.4) heading 90 deg"},
        BrokenCase{"heading_kink.yaml", "path.segments[1].start", "off by 0 m, 10 deg"},
        BrokenCase{"gap_outside.yaml", "gaps[1].s_end_m", "4.2 is beyond the path end (4 m)"},
        BrokenCase{"gaps_overlap.yaml", "gaps[2]", "overlaps gaps[0]"},
        BrokenCase{"duplicate_tag.yaml", "tags[2].id", "duplicate id 7 (also tags[0])"},
        BrokenCase{"tag_beyond_path.yaml", "tags[1].s_m", "4.5 is beyond the path (length 4 m)"},
        BrokenCase{"tag_wrong_curvature.yaml", "tags[0].curvature_after_1_m",
                   "whose curvature from s = 1 is 1.25"},
        BrokenCase{"duplicate_target.yaml", "targets[1].id", "duplicate id 3 (also targets[0])"},
        BrokenCase{"unknown_key.yaml", "targets[0].radius", "unknown key"},
        BrokenCase{"target_on_tape.yaml", "targets[0]", "overlaps the tape"},
        BrokenCase{"path_leaves_pool.yaml", "path.segments[0]", "leaves the pool at (5.3"},
        BrokenCase{"syntax_error.yaml", "", "YAML syntax error"}),
    [](const ::testing::TestParamInfo<BrokenCase>& i) {
      std::string n = i.param.file;
      n = n.substr(0, n.find('.'));
      return n;
    });

TEST(Scenario, ErrorsCarryTheLineOfTheOffendingValue) {
  const ScenarioError e = parse_error(kMinimal + "gaps:\n  - {label: A, s_start_m: 2.0, s_end_m: 1.0}\n");
  EXPECT_EQ(e.key(), "gaps[0].s_end_m");
  EXPECT_NE(std::string(e.what()).find("(line 11)"), std::string::npos) << e.what();
}

TEST(Scenario, UnknownAndMisTypedTopLevelKeys) {
  EXPECT_EQ(parse_error(kMinimal + "colour: {tape_bgr: [0, 0, 255]}\n").key(), "colour");
  EXPECT_EQ(parse_error(kMinimal + "colours: {tape_bgr: [300, 0, 0]}\n").key(), "colours.tape_bgr[0]");
  EXPECT_EQ(parse_error(kMinimal + "colours: {tape_bgr: red}\n").key(), "colours.tape_bgr");
  EXPECT_EQ(parse_error(kMinimal + "goal_s_m: 5.0\n").key(), "goal_s_m");  // beyond the 4 m path
  EXPECT_EQ(
      parse_error(kMinimal + "tags:\n  - {id: 587, s_m: 1, side: left, offset_m: 0.3, size_m: 0.1}\n").key(),
      "tags[0].id");  // tag36h11 has ids 0..586
  EXPECT_EQ(parse_error(kMinimal +
                        "targets:\n  - {id: 1, s_m: 1, side: up, offset_m: 0.3, radius_m: 0.05, slits: 2}\n")
                .key(),
            "targets[0].side");
  EXPECT_EQ(
      parse_error(kMinimal + "targets:\n  - {id: 1, x_m: 1, y_m: 1, s_m: 1, radius_m: 0.05, slits: 2}\n")
          .key(),
      "targets[0]");  // position given twice
  EXPECT_EQ(
      parse_error(kMinimal + "targets:\n  - {id: 1, x_m: 1, y_m: 1, radius_m: 0.05, slits: 2.5}\n").key(),
      "targets[0].slits");
  EXPECT_EQ(
      parse_error(kMinimal + "targets:\n  - {id: 1, x_m: 1, y_m: 1, radius_m: 0.05, slits: -1}\n").key(),
      "targets[0].slits");
  EXPECT_EQ(
      parse_error(kMinimal + "tags:\n  - {id: 1, s_m: 1, side: left, offset_m: 0.3, size_m: 0.1}\n"
                             "targets:\n  - {id: 1, s_m: 1.05, side: left, offset_m: 0.3, radius_m: 0.05, "
                             "slits: 2}\n")
          .key(),
      "targets[0]");  // on top of the tag
}

TEST(Scenario, DefaultsAndPositionForms) {
  const Scenario sc = parse(kMinimal +
                            "targets:\n  - {id: 4, x_m: 1.0, y_m: 2.0, radius_m: 0.05, slits: 0}\n"
                            "  - {id: 5, s_m: 2.0, side: right, offset_m: 0.4, radius_m: 0.05, slits: 6}\n");
  EXPECT_EQ(sc.name, "t");
  EXPECT_DOUBLE_EQ(sc.goal_s_m, 4.0);
  EXPECT_DOUBLE_EQ(sc.vehicle_start.x, 0.5);
  EXPECT_DOUBLE_EQ(sc.vehicle_start.y, 1.35);
  ASSERT_EQ(sc.targets.size(), 2u);
  EXPECT_DOUBLE_EQ(sc.targets[0].center.x, 1.0);
  EXPECT_DOUBLE_EQ(sc.targets[0].center.y, 2.0);
  EXPECT_NEAR(sc.targets[1].center.x, 2.5, 1e-12);  // right of a path heading +x is -y
  EXPECT_NEAR(sc.targets[1].center.y, 0.95, 1e-12);
  EXPECT_EQ(sc.colours.tape.r, 210);  // default colours
}

TEST(Scenario, UPathIsThePapersPath) {
  const Scenario sc = load_scenario(kDeploy + "u_path.yaml");
  EXPECT_EQ(sc.name, "u_path");
  EXPECT_EQ(sc.tag_family, "tag36h11");
  EXPECT_DOUBLE_EQ(sc.pool_x_m, 5.4);
  EXPECT_DOUBLE_EQ(sc.pool_y_m, 2.7);
  // Two 3.4 m straights, two 0.7 m quarter arcs, a 0.3 m straight between them.
  EXPECT_NEAR(sc.path.length(), 6.8 + 0.3 + 0.7 * kPi, 1e-9);
  EXPECT_GE(sc.goal_s_m / 0.23, 38.0);  // ~40 s at the paper's pace
  EXPECT_LE(sc.goal_s_m / 0.23, 44.0);
  ASSERT_EQ(sc.segments.size(), 5u);
  int arcs = 0;
  for (const auto& sg : sc.segments) {
    if (sg.curvature_1_m != 0.0) {
      ++arcs;
      EXPECT_NEAR(sg.curvature_1_m, -1.0 / 0.7, 1e-12);  // both curves turn right
    }
  }
  EXPECT_EQ(arcs, 2);
  // Starts near the bottom-right corner heading -x, ends near the top-right heading +x.
  EXPECT_GT(sc.path_start.x, 0.8 * sc.pool_x_m);
  EXPECT_LT(sc.path_start.y, 0.25 * sc.pool_y_m);
  EXPECT_NEAR(std::abs(sc.path_start.theta), kPi, 1e-12);
  const geometry::Pose2 end = sc.path.pose_at(sc.path.length());
  EXPECT_GT(end.x, 0.8 * sc.pool_x_m);
  EXPECT_GT(end.y, 0.75 * sc.pool_y_m);
  EXPECT_NEAR(end.theta, 0.0, 1e-9);

  ASSERT_EQ(sc.gaps.size(), 3u);
  const char* labels[] = {"A", "B", "C"};
  const std::size_t gap_segment[] = {0, 2, 4};  // B starts on the straight between the curves
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(sc.gaps[i].label, labels[i]);
    EXPECT_NEAR(sc.gaps[i].s_end_m - sc.gaps[i].s_start_m, 0.3, 1e-9);
    EXPECT_EQ(sc.path.segment_at(sc.gaps[i].s_start_m), gap_segment[i]);
  }

  // A tag at the start and at the end of each curve, 0.25 m to the left (outside the curves).
  ASSERT_EQ(sc.tags.size(), 4u);
  const double joints[] = {3.4, 3.4 + 0.35 * kPi, 3.7 + 0.35 * kPi, 3.7 + 0.7 * kPi};
  const double after[] = {-1.0 / 0.7, 0.0, -1.0 / 0.7, 0.0};
  for (std::size_t i = 0; i < 4; ++i) {
    const Tag& t = sc.tags[i];
    EXPECT_NEAR(t.s_m, joints[i], 1e-12);  // snapped onto the joint
    EXPECT_DOUBLE_EQ(t.curvature_after_1_m, after[i]) << "tag " << t.id;
    EXPECT_DOUBLE_EQ(t.size_m, 0.1);
    const Truth tr = sc.truth({t.center.x, t.center.y, sc.path.pose_at(t.s_m).theta});
    EXPECT_NEAR(tr.e2_m, -0.25, 1e-3) << "tag " << t.id;  // the path is to the tag's right
    EXPECT_EQ(sc.find_tag(t.id), &t);
  }
  EXPECT_EQ(sc.find_tag(99), nullptr);

  ASSERT_EQ(sc.targets.size(), 8u);
  for (const Target& t : sc.targets) {
    EXPECT_GE(t.slits, 2);
    EXPECT_LE(t.slits, 6);
    const double d = sc.path.project(t.center).distance_m;
    EXPECT_GE(d, 0.3 - 1e-9) << "target " << t.id;
    EXPECT_LE(d, 0.5) << "target " << t.id;
  }
}

TEST(Scenario, TestScenariosLoad) {
  const Scenario st = load_scenario(kDeploy + "straight.yaml");
  EXPECT_EQ(st.segments.size(), 1u);
  EXPECT_EQ(st.gaps.size(), 1u);
  const Scenario sc = load_scenario(kDeploy + "s_curve.yaml");
  ASSERT_EQ(sc.segments.size(), 4u);
  EXPECT_NEAR(sc.segments[1].curvature_1_m, 1.25, 1e-12);  // left, then right
  EXPECT_NEAR(sc.segments[2].curvature_1_m, -1.25, 1e-12);
  ASSERT_EQ(sc.tags.size(), 3u);
  EXPECT_DOUBLE_EQ(sc.tags[0].curvature_after_1_m, 1.25);
  EXPECT_DOUBLE_EQ(sc.tags[1].curvature_after_1_m, -1.25);
  EXPECT_DOUBLE_EQ(sc.tags[2].curvature_after_1_m, 0.0);
}

TEST(Scenario, ReversingScenariosStartAtTheEndAndTheirGoalIsTheStart) {
  // Issue 15: direction reverse. The deploy files are the forward paths, tags and targets.
  for (const char* pair : {"s_curve", "u_path"}) {
    const Scenario fw = load_scenario(kDeploy + pair + ".yaml");
    const Scenario rv = load_scenario(kDeploy + pair + "_reverse.yaml");
    EXPECT_FALSE(fw.reverse);
    EXPECT_TRUE(rv.reverse) << pair;
    EXPECT_EQ(rv.travel_sign(), -1.0);
    EXPECT_NEAR(rv.path.length(), fw.path.length(), 1e-12) << pair;
    ASSERT_EQ(rv.tags.size(), fw.tags.size());
    EXPECT_EQ(rv.targets.size(), fw.targets.size());
    EXPECT_EQ(rv.gaps.size(), fw.gaps.size());
    const geometry::Pose2 end = rv.path.pose_at(rv.path.length());
    EXPECT_NEAR(rv.vehicle_start.x, end.x, 1e-3) << pair;
    EXPECT_NEAR(rv.vehicle_start.y, end.y, 1e-3) << pair;
    EXPECT_NEAR(geometry::wrap_pi(rv.vehicle_start.theta - end.theta), 0.0, 1e-9) << pair;
    EXPECT_DOUBLE_EQ(rv.goal_s_m, 0.1);
    // Each tag's curvature in the direction of travel is the segment's before it.
    for (std::size_t i = 0; i < rv.tags.size(); ++i) {
      EXPECT_DOUBLE_EQ(rv.travel_curvature(rv.tags[i]), rv.tags[i].curvature_before_1_m);
      EXPECT_DOUBLE_EQ(fw.travel_curvature(fw.tags[i]), fw.tags[i].curvature_after_1_m);
    }
  }
  const Scenario sc = load_scenario(kDeploy + "s_curve_reverse.yaml");
  EXPECT_DOUBLE_EQ(sc.tags[0].curvature_before_1_m, 0.0);  // the first line
  EXPECT_DOUBLE_EQ(sc.tags[1].curvature_before_1_m, 1.25);
  EXPECT_DOUBLE_EQ(sc.tags[2].curvature_before_1_m, -1.25);

  // Defaults without vehicle_start and goal_s_m: the path's end, and s = 0.
  const Scenario d = parse(kMinimal + "direction: reverse\n");
  EXPECT_TRUE(d.reverse);
  EXPECT_NEAR(d.vehicle_start.x, 4.5, 1e-12);
  EXPECT_EQ(d.goal_s_m, 0.0);
  EXPECT_EQ(parse_error(kMinimal + "direction: sideways\n").key(), "direction");

  // The goal needs s at or below goal_s_m (and the vehicle near the goal point).
  TruthTracker tr;
  const geometry::Pose2 start = sc.vehicle_start;
  const auto at_start = tr.update(sc, start);
  ASSERT_TRUE(at_start.has_value());
  EXPECT_FALSE(tr.at_goal(sc, *at_start, start));
  std::optional<Truth> t;
  bool goal = false;
  double prev = at_start->s_m;
  for (double s = sc.path.length(); s >= 0.0 && !goal; s -= 0.005) {
    const geometry::Pose2 q = sc.path.pose_at(s);
    t = tr.update(sc, q);
    ASSERT_TRUE(t.has_value()) << s;
    EXPECT_LE(t->s_m, prev + 1e-9);
    prev = t->s_m;
    goal = tr.at_goal(sc, *t, q);
    if (goal) {
      EXPECT_NEAR(t->s_m, 0.1, 0.006);
    }
  }
  EXPECT_TRUE(goal);
  // The forward file's goal is not reached at the start of a reversing trial's path.
  const Scenario fw = load_scenario(kDeploy + "s_curve.yaml");
  TruthTracker tf;
  const auto near_start = tf.update(fw, fw.path.pose_at(0.05));
  ASSERT_TRUE(near_start.has_value());
  EXPECT_FALSE(tf.at_goal(fw, *near_start, fw.path.pose_at(0.05)));
}

TEST(Scenario, TruthOnKnownPoses) {
  const Scenario sc = load_scenario(kDeploy + "u_path.yaml");
  // First straight (y = 0.55, heading -x): the vehicle's left is -y. A vehicle 0.1 m below
  // the tape has the path on its right: e2 = -0.1. s = 4.9 - x.
  Truth t = sc.truth({3.1, 0.45, kPi});
  EXPECT_NEAR(t.s_m, 1.8, 1e-12);
  EXPECT_NEAR(t.e1_m, 0.0, 1e-12);
  EXPECT_NEAR(t.e2_m, -0.1, 1e-12);
  EXPECT_NEAR(t.e3_rad, 0.0, 1e-12);
  EXPECT_EQ(t.rho_1_m, 0.0);
  EXPECT_TRUE(t.in_gap);  // gap A is [1.6, 1.9)
  EXPECT_EQ(t.segment, 0u);
  EXPECT_FALSE(sc.truth({3.0, 0.45, kPi}).in_gap);  // s = 1.9: the gap's end
  // Turned 0.2 rad clockwise of the path: turn left to align, e3 = +0.2.
  t = sc.truth({2.0, 0.55, kPi - 0.2});
  EXPECT_NEAR(t.e2_m, 0.0, 1e-12);
  EXPECT_NEAR(t.e3_rad, 0.2, 1e-12);
  // Halfway round the first curve (centre (1.5, 1.25), radius 0.7), 0.1 m outside it,
  // heading along the path: outside a right turn is the path's left, so e2 = -0.1.
  const double a = -0.75 * kPi;
  t = sc.truth({1.5 + 0.8 * std::cos(a), 1.25 + 0.8 * std::sin(a), a - 0.5 * kPi});
  EXPECT_NEAR(t.s_m, 3.4 + 0.7 * 0.25 * kPi, 1e-9);
  EXPECT_NEAR(t.e2_m, -0.1, 1e-9);
  EXPECT_NEAR(t.e3_rad, 0.0, 1e-9);
  EXPECT_NEAR(t.rho_1_m, -1.0 / 0.7, 1e-12);
  EXPECT_EQ(t.segment, 1u);
  EXPECT_NEAR(t.ref.x, 1.5 + 0.7 * std::cos(a), 1e-9);
  // Last straight (y = 2.25, heading +x): 0.1 m below it the path is to the left.
  t = sc.truth({3.0, 2.15, 0.0});
  EXPECT_NEAR(t.s_m, 3.7 + 0.7 * kPi + 1.5, 1e-9);
  EXPECT_NEAR(t.e2_m, 0.1, 1e-12);
  EXPECT_EQ(t.segment, 4u);
  // Midway between the two long legs both are 0.85 m away: the hint keeps the leg.
  EXPECT_NEAR(sc.truth({3.0, 1.4, kPi}, 1.8).s_m, 1.9, 1e-9);
  EXPECT_NEAR(sc.truth({3.0, 1.4, 0.0}, 7.3).s_m, 3.7 + 0.7 * kPi + 1.5, 1e-9);
}

TEST(Scenario, TagCornersFollowTheCameraView) {
  // A vehicle heading along the tag's yaw sees it upright; its left is the image right.
  Tag t{1, 0.0, {1.0, 2.0}, 0.5 * kPi, 0.1, 0.0};  // yaw +y: forward +y, left -x
  const auto c = tag_corners_world(t);
  // p0 bitmap bottom-left: image left (vehicle right, +x) and image bottom (backward, -y).
  EXPECT_NEAR(c[0].x, 1.05, 1e-12);
  EXPECT_NEAR(c[0].y, 1.95, 1e-12);
  EXPECT_NEAR(c[1].x, 0.95, 1e-12);  // bottom-right
  EXPECT_NEAR(c[1].y, 1.95, 1e-12);
  EXPECT_NEAR(c[2].x, 0.95, 1e-12);  // top-right
  EXPECT_NEAR(c[2].y, 2.05, 1e-12);
  EXPECT_NEAR(c[3].x, 1.05, 1e-12);  // top-left
  EXPECT_NEAR(c[3].y, 2.05, 1e-12);
  const auto layout = tag_family_layout("tag36h11");
  ASSERT_TRUE(layout.has_value());
  EXPECT_DOUBLE_EQ(tag_printed_size_m(*layout, 0.1), 0.125);
  EXPECT_FALSE(tag_family_layout("tagCircle21h7").has_value());
}

TEST(Scenario, FindScenarioByNameOrPath) {
  ASSERT_EQ(setenv("COHELM_SOURCE_DIR", kSource.c_str(), 1), 0);
  const std::string p = find_scenario("u_path");
  EXPECT_TRUE(std::filesystem::equivalent(p, kDeploy + "u_path.yaml")) << p;
  EXPECT_TRUE(std::filesystem::equivalent(find_scenario("s_curve.yaml"), kDeploy + "s_curve.yaml"));
  EXPECT_EQ(find_scenario(kBroken + "unknown_key.yaml"), kBroken + "unknown_key.yaml");
  try {
    find_scenario("no_such_scenario");
    FAIL();
  } catch (const ScenarioError& e) {
    const std::string w = e.what();
    EXPECT_NE(w.find("no_such_scenario"), std::string::npos);
    EXPECT_NE(w.find(kDeploy + "no_such_scenario.yaml"), std::string::npos) << w;
  }
  EXPECT_THROW(load_scenario(kBroken + "does_not_exist.yaml"), ScenarioError);
}
