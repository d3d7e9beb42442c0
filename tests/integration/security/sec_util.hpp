// Shared by the DDS Security integration tests: the material made once per test process
// by the real tools/security.sh (a good CA, a rogue CA with the same subject names, an
// expired identity of the good CA), the environment that runs a child as a role, and a
// secured observer participant. Header-only; each test binary is one process.
#pragma once

#include <gtest/gtest.h>
#include <stdlib.h>

#include <filesystem>
#include <string>
#include <vector>

#include "common/dds/participant.hpp"
#include "tests/integration/harness.hpp"

namespace cohelm::sec_test {

struct Material {
  std::string root;     ///< temporary directory holding all below
  std::string good;     ///< `security init`
  std::string rogue;    ///< another `security init`: same role names, another CA
  std::string expired;  ///< good's CA, role control with a certificate that ended in 2021
};

inline std::pair<int, std::string> security_sh(const std::vector<std::string>& args) {
  std::vector<std::string> argv{"/bin/bash", testing::source_dir() + "/tools/security.sh"};
  argv.insert(argv.end(), args.begin(), args.end());
  return testing::run("security.sh", argv, std::chrono::seconds(60));
}

/// Made on first use, removed when the process ends.
inline const Material& material() {
  static const Material m = [] {
    char tmpl[] = "/tmp/cohelm-security-it-XXXXXX";
    Material x;
    x.root = mkdtemp(tmpl);
    x.good = x.root + "/good";
    x.rogue = x.root + "/rogue";
    x.expired = x.root + "/expired";
    for (const auto& args :
         std::vector<std::vector<std::string>>{{"init", x.good},
                                               {"init", x.rogue},
                                               {"issue", x.good, "control", "--out", x.expired, "--start",
                                                "20200101000000Z", "--end", "20210101000000Z"}}) {
      const auto [rc, out] = security_sh(args);
      if (rc != 0) ADD_FAILURE() << "security.sh failed: " << out;
    }
    std::atexit([] { std::filesystem::remove_all(material().root); });
    return x;
  }();
  return m;
}

/// KEY=VALUE lines that make a child run secured as `role` from `dir`.
inline std::vector<std::string> as_role(const std::string& dir, const std::string& role) {
  return {"COHELM_SECURITY_DIR=" + dir, "COHELM_SECURITY_ROLE=" + role};
}

/// This process's participant: secured as the recorder (it subscribes to every topic).
inline dds::Participant observer() {
  return dds::Participant(dds::resolve_domain(std::nullopt),
                          dds::SecurityOptions{material().good, "recorder"});
}

}  // namespace cohelm::sec_test
