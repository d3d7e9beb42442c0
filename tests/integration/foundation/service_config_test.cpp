// Every service's deploy/config/<name>.yaml lists exactly the keys the service describes,
// and a malformed file, an unknown key, a wrong type or an out-of-range value makes the
// real service exit with status 2 and a message naming the file and the key.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <fstream>
#include <set>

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

const std::vector<std::string> kServices{"recorder", "control",        "vehicle_io",
                                         "vision",   "haptic_console", "trial"};

std::string tmp_file(const std::string& name, const std::string& text) {
  const fs::path p = fs::temp_directory_path() / name;
  std::ofstream(p) << text;
  return p.string();
}

}  // namespace

TEST(ServiceConfig, DeployFilesListEveryDescribedKey) {
  int checked = 0;
  for (const std::string& svc : kServices) {
    if (!fs::exists(bin(svc))) continue;
    SCOPED_TRACE(svc);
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
  EXPECT_GE(checked, 1);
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
