// Access control and set-up errors of DDS Security with real processes: a valid identity
// whose permissions do not grant control/command cannot create that writer, a service run
// under a role that lacks one of its topics, and a service whose security files are
// missing, each exit 2 naming the topic or the file, before anything is published.
#include <gtest/gtest.h>

#include <filesystem>

#include "tests/integration/security/sec_util.hpp"

using namespace cohelm;
using namespace cohelm::sec_test;
using cohelm::testing::bin;

namespace {

bool has(const std::string& out, const std::string& what) { return out.find(what) != std::string::npos; }

}  // namespace

TEST(SecurityAccess, ValidIdentityWithoutTheGrantCannotCreateTheCommandWriter) {
  const Material& m = material();
  for (const std::string role :
       {"cohelm-topic", "vision", "recorder", "haptic_console", "vehicle_io", "trial"}) {
    const auto [rc, out] = cohelm::testing::run(
        "pub-as-" + role, {bin("cohelm-topic"), "pub", "control/command", "--json", R"({"v_xi_m_s": 0.2})"},
        std::chrono::seconds(30), as_role(m.good, role));
    EXPECT_EQ(rc, 2) << role << ": " << out;
    EXPECT_TRUE(has(out, "control/command")) << out;
    EXPECT_TRUE(has(out, "not allowed by the permissions of role " + role)) << out;
    EXPECT_TRUE(has(out, m.good + "/" + role + "/permissions.p7s")) << out;
  }
  // The same identity may do what it is granted: cohelm-topic reads vehicle/state (nobody
  // publishes it here, so echo times out with 1 rather than being refused with 2).
  const auto [rc, out] =
      cohelm::testing::run("echo-as-cohelm-topic",
                           {bin("cohelm-topic"), "echo", "vehicle/state", "--count", "1", "--timeout", "1"},
                           std::chrono::seconds(30), as_role(m.good, "cohelm-topic"));
  EXPECT_EQ(rc, 1) << out;
}

TEST(SecurityAccess, ServiceUnderARoleWithoutItsTopicsExitsTwoNamingTheTopic) {
  const Material& m = material();
  // control publishes control/command; the vision role may not.
  cohelm::testing::Process control("control-as-vision", {bin("control")}, as_role(m.good, "vision"));
  const auto rc = control.wait_exit(std::chrono::seconds(30));
  ASSERT_TRUE(rc.has_value()) << "control kept running with permissions that forbid its topics";
  EXPECT_EQ(*rc, 2);
  const std::string out = control.output();
  EXPECT_TRUE(has(out, "not allowed by the permissions of role vision")) << out;
  EXPECT_TRUE(has(out, "on topic ")) << out;
  EXPECT_FALSE(has(out, "] ready")) << out;
}

TEST(SecurityAccess, MissingOrUnreadableSecurityFilesExitTwoNamingTheFile) {
  const Material& m = material();
  {
    cohelm::testing::Process p("no-dir", {bin("vehicle_io"), "--security", m.root + "/nowhere"});
    const auto rc = p.wait_exit(std::chrono::seconds(30));
    ASSERT_TRUE(rc.has_value());
    EXPECT_EQ(*rc, 2);
    EXPECT_TRUE(has(p.output(), m.root + "/nowhere")) << p.output();
  }
  // A copy of the material for this machine without vehicle_io's private key.
  const std::string partial = m.root + "/partial";
  ASSERT_EQ(security_sh({"export", m.good, partial, "vehicle_io", "vision"}).first, 0);
  std::filesystem::remove(partial + "/vehicle_io/key.pem");
  {
    cohelm::testing::Process p("no-key", {bin("vehicle_io"), "--security", partial});
    const auto rc = p.wait_exit(std::chrono::seconds(30));
    ASSERT_TRUE(rc.has_value());
    EXPECT_EQ(*rc, 2);
    EXPECT_TRUE(has(p.output(), partial + "/vehicle_io/key.pem")) << p.output();
  }
  // A role that was not exported to this machine.
  {
    cohelm::testing::Process p("no-role", {bin("control"), "--security", partial});
    const auto rc = p.wait_exit(std::chrono::seconds(30));
    ASSERT_TRUE(rc.has_value());
    EXPECT_EQ(*rc, 2);
    EXPECT_TRUE(has(p.output(), partial + "/control")) << p.output();
  }
  // The exported material (no CA keys) is enough for its roles.
  EXPECT_FALSE(std::filesystem::exists(partial + "/ca/identity_ca.key"));
  cohelm::testing::Process vis("vision-exported", {bin("vision"), "--security", partial});
  EXPECT_TRUE(vis.wait_ready(std::chrono::seconds(30))) << vis.output();
  EXPECT_EQ(vis.stop(), 0);
}

TEST(SecurityAccess, PrivateKeysAreOwnerOnly) {
  const Material& m = material();
  namespace fs = std::filesystem;
  for (const std::string f : {"/ca/identity_ca.key", "/ca/permissions_ca.key", "/control/key.pem",
                              "/vehicle_io/key.pem", "/cohelm-topic/key.pem"}) {
    const auto p = fs::status(m.good + f).permissions();
    EXPECT_EQ(p & (fs::perms::group_all | fs::perms::others_all), fs::perms::none) << f;
  }
  EXPECT_EQ(fs::status(m.good + "/ca").permissions() & fs::perms::others_all, fs::perms::none);
}
