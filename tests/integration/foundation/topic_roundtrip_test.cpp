// Every IDL type published by `cohelm-topic pub` in one process arrives field for field
// in `cohelm-topic echo --json` in another; and a late-joining reader of a latched topic
// gets the last sample.
#include <gtest/gtest.h>

#include <optional>
#include <type_traits>

#include "common/dds/json.hpp"
#include "common/dds/topics.hpp"
#include "common/dds/typed.hpp"
#include "tests/integration/harness.hpp"

using namespace cohelm;
using cohelm::testing::bin;
using cohelm::testing::Process;

namespace {

// Fills every field with a value distinct from its neighbours and from zero, so that a
// field lost, swapped or truncated on the way shows up in the comparison.
struct Filler {
  int n{1};
  template <class F>
  void operator()(const char*, F& f) {
    if constexpr (std::is_same_v<F, bool>) {
      f = (n++ % 2) == 1;
    } else if constexpr (dds::ReflectedEnum<F>) {
      f = static_cast<F>(msgs::EnumInfo<F>::names.size() - 1);
      ++n;
    } else if constexpr (std::is_floating_point_v<F>) {
      f = static_cast<F>(n++) + static_cast<F>(0.25);
    } else if constexpr (std::is_integral_v<F>) {
      f = static_cast<F>(n++);
    } else if constexpr (std::is_array_v<F>) {
      std::snprintf(f, std::extent_v<F>, "s%d", n++);
    } else if constexpr (dds::DdsSequence<F>) {
      using El = std::remove_pointer_t<decltype(f._buffer)>;
      f._buffer = static_cast<El*>(dds_alloc(2 * sizeof(El)));
      std::memset(static_cast<void*>(f._buffer), 0, 2 * sizeof(El));
      f._length = f._maximum = 2;
      f._release = true;
      for (int i = 0; i < 2; ++i) (*this)("", f._buffer[i]);
    } else {
      msgs::Reflect<F>::fields(f, *this);
    }
  }
};

template <class T>
nlohmann::ordered_json sample_json() {
  dds::Owned<T> s;
  Filler fill;
  msgs::Reflect<T>::fields(s.get(), fill);
  return dds::to_json(s.get());
}

nlohmann::ordered_json sample_for(std::string_view type_name) {
  nlohmann::ordered_json out;
#define COHELM_SAMPLE(T) \
  if (msgs::Reflect<T>::type_name == type_name) out = sample_json<T>();
  COHELM_FOR_EACH_TOPIC_TYPE(COHELM_SAMPLE)
#undef COHELM_SAMPLE
  return out;
}

}  // namespace

TEST(TopicTool, EveryTypeArrivesFieldForField) {
  std::size_t n = 0;
  const dds::topics::Info* all = dds::topics::all(n);
  ASSERT_EQ(n,
            12u);  // DESIGN.md section 3, plus camera/feedback (the tether issue), camera/status (issue 11)
  for (std::size_t i = 0; i < n; ++i) {
    const std::string topic(all[i].name);
    SCOPED_TRACE(topic);
    const nlohmann::ordered_json expected = sample_for(all[i].type_name);
    ASSERT_FALSE(expected.is_null()) << "no reflected type " << all[i].type_name;
    Process echo("echo " + topic,
                 {bin("cohelm-topic"), "echo", topic, "--json", "--count", "1", "--timeout", "20"});
    // Three identical samples: the sensor profile is best effort.
    Process pub("pub " + topic, {bin("cohelm-topic"), "pub", topic, "--json", expected.dump(), "--count", "3",
                                 "--rate", "20", "--wait-match", "10", "--linger", "1"});
    auto rc = echo.wait_exit(std::chrono::seconds(25));
    ASSERT_TRUE(rc.has_value()) << "echo did not finish";
    EXPECT_EQ(*rc, 0);
    EXPECT_EQ(pub.stop(), 0);
    echo.stop();
    nlohmann::ordered_json got;
    for (const std::string& line : echo.lines()) {
      if (!line.empty() && line[0] == '{') got = nlohmann::ordered_json::parse(line);
    }
    EXPECT_EQ(got, expected) << "sent " << expected.dump() << "\ngot  " << got.dump();
  }
}

// The test above checks every type but builds both sides through the same field
// reflection, so a field named after its neighbour on both sides would pass. Here one
// side is C code that names each field (compiled against the idlc types, no reflection)
// and the other is JSON written out in the test.
namespace {
// Writes a C sample on topic until `cohelm-topic echo --json` prints one; returns what it printed.
template <class T>
nlohmann::ordered_json echo_of(const std::string& topic, const T& sample, dds::Profile profile) {
  dds::Participant pp(dds::resolve_domain(std::nullopt));
  dds::Writer<T> w(pp, topic, profile, dds::QosConfig{});
  Process echo("echo typed " + topic,
               {bin("cohelm-topic"), "echo", topic, "--json", "--count", "1", "--timeout", "20"});
  // Written until the echo got one (it may join after the first writes).
  std::optional<int> rc;
  for (int i = 0; i < 200 && !rc; ++i) {
    w.write(sample);
    rc = echo.wait_exit(std::chrono::milliseconds(100));
  }
  EXPECT_TRUE(rc.has_value()) << "echo did not finish";
  EXPECT_EQ(rc.value_or(-1), 0);
  nlohmann::ordered_json got;
  for (const std::string& line : echo.lines())
    if (!line.empty() && line[0] == '{') got = nlohmann::ordered_json::parse(line);
  return got;
}
}  // namespace

TEST(TopicTool, TypedSampleEchoesAsLiteralJson) {
  cohelm_control_VelocityCommand c{};
  c.stamp_ns = 1234567890123;
  c.seq = 42;
  c.v_xi_m_s = 0.25;
  c.v_eta_m_s = -0.125;
  c.omega_rad_s = 0.375;
  c.depth_m = 1.5;
  c.mode = cohelm_control_MODE_CC;
  c.frame_stamp_ns = 555;
  c.frame_seq = 6;
  const auto cmd = echo_of(std::string(dds::topics::kControlCommand), c, dds::Profile::Command);
  EXPECT_EQ(cmd, nlohmann::ordered_json::parse(
                     R"({"stamp_ns": 1234567890123, "seq": 42, "v_xi_m_s": 0.25, "v_eta_m_s": -0.125,
                         "omega_rad_s": 0.375, "depth_m": 1.5, "mode": "MODE_CC", "frame_stamp_ns": 555,
                         "frame_seq": 6})"))
      << cmd.dump();

  cohelm_input_OperatorInput op{};
  op.stamp_ns = 987654321;
  op.seq = 7;
  op.stick_x = 0.5;
  op.phi_y_rad = -0.0625;
  op.speed_m_s = 0.1875;
  op.assist_off = true;
  op.mode_request = cohelm_input_MODE_REQUEST_MC;
  op.device_ok = false;
  op.hand_force_n = 2.75;
  op.arm_request = cohelm_input_ARM_REQUEST_ARM;  // the pad's fields (issue 20)
  op.arm_request_count = 3;
  op.marker_count = 2;
  op.speed_gain = 0.5;
  const auto in = echo_of(std::string(dds::topics::kOperatorInput), op, dds::Profile::Command);
  EXPECT_EQ(in, nlohmann::ordered_json::parse(
                    R"({"stamp_ns": 987654321, "seq": 7, "stick_x": 0.5, "phi_y_rad": -0.0625,
                        "speed_m_s": 0.1875, "assist_off": true, "mode_request": "MODE_REQUEST_MC",
                        "device_ok": false, "hand_force_n": 2.75, "arm_request": "ARM_REQUEST_ARM",
                        "arm_request_count": 3, "marker_count": 2, "speed_gain": 0.5})"))
      << in.dump();
}

TEST(TopicTool, LiteralJsonArrivesAsTypedSample) {
  dds::Participant pp(dds::resolve_domain(std::nullopt));
  dds::Reader<cohelm_perception_PathObservation> r(pp, std::string(dds::topics::kVisionPath),
                                                   dds::Profile::Command, dds::QosConfig{});
  Process pub("pub literal", {bin("cohelm-topic"), "pub", "vision/path", "--json",
                              R"({"stamp_ns": 111, "frame_stamp_ns": 222, "frame_seq": 3, "valid": true,
                   "status": "OBS_LOW_CONFIDENCE", "e2_m": 0.0125, "e3_rad": -0.5, "rho_1_m": 2.25,
                   "rho_from_tag": true, "confidence": 0.75, "last_tag_id": 17, "tag_ids": [5, 9],
                   "latency_ms": 4.5})",
                              "--count", "50", "--rate", "10", "--wait-match", "10"});
  dds::Owned<cohelm_perception_PathObservation> s;
  bool got = false;
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(20);
  while (!got && std::chrono::steady_clock::now() < until) {
    r.wait(std::chrono::milliseconds(200));
    got = r.take_latest(s);
  }
  pub.stop();
  ASSERT_TRUE(got) << "no sample";
  const cohelm_perception_PathObservation& o = s.get();
  EXPECT_EQ(o.stamp_ns, 111);
  EXPECT_EQ(o.frame_stamp_ns, 222);
  EXPECT_EQ(o.frame_seq, 3u);
  EXPECT_TRUE(o.valid);
  EXPECT_EQ(o.status, cohelm_perception_OBS_LOW_CONFIDENCE);
  EXPECT_EQ(o.e2_m, 0.0125);
  EXPECT_EQ(o.e3_rad, -0.5);
  EXPECT_EQ(o.rho_1_m, 2.25);
  EXPECT_TRUE(o.rho_from_tag);
  EXPECT_EQ(o.confidence, 0.75);
  EXPECT_EQ(o.last_tag_id, 17);
  ASSERT_EQ(o.tag_ids._length, 2u);
  EXPECT_EQ(o.tag_ids._buffer[0], 5);
  EXPECT_EQ(o.tag_ids._buffer[1], 9);
  EXPECT_EQ(o.latency_ms, 4.5);
}

TEST(TopicTool, LateJoinerOfLatchedTopicGetsLastSample) {
  nlohmann::ordered_json first = sample_for("cohelm::mission::PathMap");
  nlohmann::ordered_json last = first;
  first["name"] = "first";
  last["name"] = "last";
  // Two samples on a keep-last-1 transient-local topic, then the writer stays.
  Process pub1("pub first", {bin("cohelm-topic"), "pub", "mission/path", "--json", first.dump(),
                             "--wait-match", "0", "--linger", "0.2"});
  ASSERT_EQ(pub1.wait_exit(std::chrono::seconds(10)).value_or(-1), 0);
  Process pub("pub last", {bin("cohelm-topic"), "pub", "mission/path", "--json", last.dump(), "--wait-match",
                           "0", "--linger", "30"});
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));
  auto [rc, out] = cohelm::testing::run("late echo", {bin("cohelm-topic"), "echo", "mission/path", "--json",
                                                      "--count", "1", "--timeout", "10"});
  EXPECT_EQ(rc, 0) << out;
  nlohmann::ordered_json got;
  std::stringstream ss(out);
  for (std::string line; std::getline(ss, line);)
    if (!line.empty() && line[0] == '{') got = nlohmann::ordered_json::parse(line);
  EXPECT_EQ(got.value("name", ""), "last");
  EXPECT_EQ(got, last);
}

TEST(TopicTool, BadJsonIsRejectedWithTheField) {
  auto [rc, out] = cohelm::testing::run("pub bad", {bin("cohelm-topic"), "pub", "control/command", "--json",
                                                    R"({"v_xi_m_s": "fast"})", "--wait-match", "0"});
  EXPECT_EQ(rc, 2);
  EXPECT_NE(out.find("v_xi_m_s"), std::string::npos) << out;
  auto [rc2, out2] = cohelm::testing::run("pub unknown", {bin("cohelm-topic"), "pub", "control/command",
                                                          "--json", R"({"speed": 1})", "--wait-match", "0"});
  EXPECT_EQ(rc2, 2);
  EXPECT_NE(out2.find("speed"), std::string::npos) << out2;
}

TEST(TopicTool, ListShowsTopicsOfOtherProcesses) {
  Process pub("pub", {bin("cohelm-topic"), "pub", "vehicle/state", "--rate", "20", "--wait-match", "0"});
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  auto [rc, out] = cohelm::testing::run("list", {bin("cohelm-topic"), "list", "--duration", "2"});
  EXPECT_EQ(rc, 0);
  EXPECT_NE(out.find("vehicle/state"), std::string::npos) << out;
  EXPECT_NE(out.find("cohelm::vehicle::VehicleState"), std::string::npos) << out;
}
