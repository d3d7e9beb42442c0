// Every service's deploy/config/<name>.yaml lists exactly the keys the service describes,
// and a malformed file, an unknown key, a wrong type or an out-of-range value makes the
// real service exit with status 2 and a message naming the file and the key.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "tests/integration/harness.hpp"

using cohelm::testing::bin;
using cohelm::testing::run;
using cohelm::testing::source_dir;
namespace fs = std::filesystem;

namespace {

void keys_of(const YAML::Node& n, const std::string& prefix, std::set<std::string>& out) {
  if (n.IsMap()) {
    for (auto it = n.begin(); it != n.end(); ++it)
      keys_of(it->second,
              prefix.empty() ? it->first.as<std::string>() : prefix + "." + it->first.as<std::string>(), out);
  } else {
    out.insert(prefix);
  }
}

const std::vector<std::string> kServices{"recorder",       "control", "vehicle_io",   "vision",
                                         "haptic_console", "trial",   "camera_source"};

std::string tmp_file(const std::string& name, const std::string& text) {
  const fs::path p = fs::temp_directory_path() / name;
  std::ofstream(p) << text;
  return p.string();
}

}  // namespace

TEST(ServiceConfig, DeployFilesListEveryDescribedKey) {
  int checked = 0;
  for (const std::string& svc : kServices) {
    SCOPED_TRACE(svc);
    // Every service is built with the suite: a missing binary is a failure, not a skip.
    ASSERT_TRUE(fs::exists(bin(svc))) << bin(svc) << " is missing";
    auto [rc, printed] = run(svc + " --print-config", {bin(svc), "--print-config"});
    ASSERT_EQ(rc, 0) << printed;
    std::set<std::string> described, deployed;
    keys_of(YAML::Load(printed), "", described);
    const fs::path file = fs::path(source_dir()) / "deploy" / "config" / (svc + ".yaml");
    ASSERT_TRUE(fs::exists(file)) << file;
    keys_of(YAML::LoadFile(file.string()), "", deployed);
    EXPECT_EQ(described, deployed);
    ++checked;
  }
  EXPECT_EQ(checked, static_cast<int>(kServices.size()));
}

TEST(ServiceConfig, RejectedConfigsExitWithStatus2NamingTheKey) {
  struct Case {
    std::string name, yaml;
    std::vector<std::string> needles;
  };
  const std::vector<Case> cases{
      {"malformed", "record:\n  flush_period_s: [0.5\n", {"malformed YAML", "malformed"}},
      {"unknown", "record:\n  flush_every: 0.5\n", {"record.flush_every", "unknown key"}},
      {"type", "record:\n  flush_period_s: often\n", {"record.flush_period_s", "not a number"}},
      {"range", "record:\n  flush_period_s: 5\n", {"record.flush_period_s", "out of range"}},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    const std::string path = tmp_file("cohelm_cfg_" + c.name + ".yaml", c.yaml);
    auto [rc, out] =
        run("recorder " + c.name, {bin("recorder"), "--config", path, "--out", "/tmp/cohelm_unused"});
    EXPECT_EQ(rc, 2) << out;
    for (const auto& n : c.needles) EXPECT_NE(out.find(n), std::string::npos) << out;
    EXPECT_NE(out.find(path), std::string::npos) << "the message names the file: " << out;
  }
  auto [rc, out] = run("recorder --set", {bin("recorder"), "--set", "record.camera_every_n=-3"});
  EXPECT_EQ(rc, 2);
  EXPECT_NE(out.find("record.camera_every_n"), std::string::npos) << out;
}

// The study refuses to run when the console's stick map and control's (stick_map.* in
// each file) differ: the operator would aim the stick at
// one yaw rate and the vehicle would turn at another. Each of the four parameters alone.
TEST(ServiceConfig, TrialRefusesMismatchedStickMaps) {
  const fs::path deployed = fs::path(source_dir()) / "deploy" / "config" / "haptic_console.yaml";
  struct Case {
    const char* key;
    double value;  // in range for haptic_console, but not control's value
  };
  for (const Case& c : {Case{"omega_max_rad_s", 0.6}, Case{"phi_max_rad", 0.3},
                        Case{"phi_deadband_rad", 0.03}, Case{"rounding", 0.25}}) {
    SCOPED_TRACE(c.key);
    YAML::Node hc = YAML::LoadFile(deployed.string());
    ASSERT_TRUE(hc["stick_map"][c.key].IsDefined());
    hc["stick_map"][c.key] = c.value;
    std::stringstream ss;
    ss << hc;
    const std::string path = tmp_file(std::string("cohelm_stickmap_") + c.key + ".yaml", ss.str());
    const std::string out_dir = (fs::temp_directory_path() / "cohelm_stickmap_run").string();
    auto [rc, out] = run("trial experiment (mismatched " + std::string(c.key) + ")",
                         {bin("trial"), "experiment", "--participants", "1", "--scenario", "straight",
                          "--out", out_dir, "--set", "services.haptic_console_config=" + path});
    EXPECT_EQ(rc, 2) << out;
    EXPECT_NE(out.find("different stick maps"), std::string::npos) << out;
  }
  // The deployed file itself is accepted (the check is not simply always failing): the
  // same command with the unmodified copy gets past the check and runs a trial.
  std::stringstream ss;
  ss << YAML::LoadFile(deployed.string());
  const std::string same = tmp_file("cohelm_stickmap_same.yaml", ss.str());
  const std::string out_dir = (fs::temp_directory_path() / "cohelm_stickmap_ok").string();
  auto [rc, out] = run("trial experiment (same maps)",
                       {bin("trial"), "experiment", "--participants", "1", "--scenario", "straight", "--out",
                        out_dir, "--set", "services.haptic_console_config=" + same, "--set",
                        "experiment.vision_in_loop=false", "--set", "experiment.threads=1"});
  EXPECT_EQ(rc, 0) << out;
  EXPECT_EQ(out.find("different stick maps"), std::string::npos) << out;
  fs::remove_all(out_dir);
}
