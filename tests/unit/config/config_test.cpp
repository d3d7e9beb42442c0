#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <fstream>

#include "common/config/config.hpp"
#include "common/dds/qos.hpp"
#include "common/dds/topics.hpp"

using namespace cohelm::config;

namespace {

struct Demo {
  double gain{1.5};
  int count{3};
  bool enabled{true};
  std::string mode{"cc"};
  cohelm::dds::QosConfig qos;
};

void describe(Binder& b, Demo& d) {
  b.num("law.gain", d.gain, 0.0, 10.0, "1/m", "a gain");
  b.integer("law.count", d.count, 1, 5, "1", "a count");
  b.flag("enabled", d.enabled, "a switch");
  b.text("mode", d.mode, "a mode", {"mc", "cc"});
  cohelm::dds::describe(b, d.qos);
}

std::string write_tmp(const std::string& name, const std::string& text) {
  const auto p = std::filesystem::temp_directory_path() / ("cohelm_config_test_" + name + ".yaml");
  std::ofstream(p) << text;
  return p.string();
}

// Expects load to throw a ConfigError whose message contains every needle.
void expect_rejected(const std::string& yaml, const std::vector<std::string>& sets,
                     const std::vector<std::string>& needles, const std::string& name) {
  const std::string path = write_tmp(name, yaml);
  try {
    (void)load<Demo>(path, sets, describe);
    ADD_FAILURE() << "accepted: " << yaml;
  } catch (const ConfigError& e) {
    for (const auto& n : needles)
      EXPECT_NE(std::string(e.what()).find(n), std::string::npos) << e.what() << " lacks " << n;
  }
}

}  // namespace

TEST(Config, DefaultsFileAndOverridesApplyInOrder) {
  const std::string path = write_tmp("ok", "law:\n  gain: 2.5\n  count: 4\nmode: mc\n");
  Demo d = load<Demo>(path, {"law.gain=3.25", "enabled=false", "dds.command_deadline_s=0.2"}, describe);
  EXPECT_DOUBLE_EQ(d.gain, 3.25);
  EXPECT_EQ(d.count, 4);
  EXPECT_FALSE(d.enabled);
  EXPECT_EQ(d.mode, "mc");
  EXPECT_DOUBLE_EQ(d.qos.command_deadline_s, 0.2);
  EXPECT_DOUBLE_EQ(d.qos.command_lease_s, 0.5);
}

TEST(Config, EveryFailureModeNamesFileAndKey) {
  expect_rejected("law:\n  gian: 2\n", {}, {"unknown key", "law.gian", "cohelm_config_test_unknown"},
                  "unknown");
  expect_rejected("law:\n  gain: fast\n", {}, {"law.gain", "not a number"}, "type");
  expect_rejected("law:\n  gain: 11\n", {}, {"law.gain", "out of range"}, "range");
  expect_rejected("law:\n  gain: .nan\n", {}, {"law.gain"}, "nan");
  expect_rejected("law:\n  count: 2.5\n", {}, {"law.count", "not an integer"}, "int");
  expect_rejected("enabled: yes please\n", {}, {"enabled"}, "bool");
  expect_rejected("mode: auto\n", {}, {"mode", "not allowed"}, "enum");
  expect_rejected("law: [1, 2\n", {}, {"malformed YAML"}, "malformed");
  expect_rejected("law:\n  gain: [1, 2]\n", {}, {"law.gain", "expected a number"}, "seq");
  expect_rejected("", {"law.gain=-1"}, {"--set", "law.gain", "out of range"}, "set_range");
  expect_rejected("", {"nope=1"}, {"--set", "nope", "unknown key"}, "set_unknown");
  expect_rejected("", {"law.gain"}, {"expected key=value"}, "set_form");
  EXPECT_THROW(load<Demo>("/nonexistent/cohelm.yaml", {}, describe), ConfigError);
}

TEST(Config, DocumentedYamlRoundTripsToTheDefaults) {
  Demo d{};
  Binder b;
  describe(b, d);
  const std::string text = documented_yaml(b, "demo");
  EXPECT_NE(text.find("gain: 1.5  # [0, 10] 1/m; a gain"), std::string::npos) << text;
  Demo back = load<Demo>(write_tmp("doc", text), {}, describe);
  EXPECT_DOUBLE_EQ(back.gain, 1.5);
  EXPECT_EQ(back.count, 3);
  EXPECT_EQ(back.mode, "cc");
  EXPECT_NE(markdown_table(b).find("| `law.gain` | 1.5 | [0, 10] | 1/m | a gain |"), std::string::npos);
}

TEST(Config, TopicNamesAreOverridable) {
  cohelm::dds::topics::Names n;
  Binder b;
  cohelm::dds::topics::describe(b, n);
  apply_overrides(b, {"topics.control_command=robot1/control/command"});
  EXPECT_EQ(n.control_command, "robot1/control/command");
  EXPECT_EQ(n.vehicle_state, "vehicle/state");
}
