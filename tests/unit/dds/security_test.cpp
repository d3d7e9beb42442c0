// The pure parts of common/dds/security: which files a role loads, the Cyclone security
// fragment, the composition with the deploy XML, and the errors that name the file.
#include "common/dds/security.hpp"

#include <gtest/gtest.h>
#include <stdlib.h>

#include <filesystem>
#include <fstream>

using namespace cohelm::dds;
namespace fs = std::filesystem;

namespace {

struct TempDir {
  fs::path p;
  TempDir() {
    char tmpl[] = "/tmp/cohelm-sec-unit-XXXXXX";
    p = mkdtemp(tmpl);
  }
  ~TempDir() { fs::remove_all(p); }
  void touch(const std::string& rel) {
    fs::create_directories((p / rel).parent_path());
    std::ofstream(p / rel) << "x";
  }
};

std::string error_of(const SecurityOptions& o) {
  try {
    check_files(o, security_files(o));
  } catch (const SecurityError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(Security, FilesOfARole) {
  const SecurityFiles f = security_files({"/etc/cohelm/sec/", "control"});
  EXPECT_EQ(f.identity_ca, "/etc/cohelm/sec/ca/identity_ca.pem");
  EXPECT_EQ(f.permissions_ca, "/etc/cohelm/sec/ca/permissions_ca.pem");
  EXPECT_EQ(f.governance, "/etc/cohelm/sec/governance.p7s");
  EXPECT_EQ(f.identity_cert, "/etc/cohelm/sec/control/cert.pem");
  EXPECT_EQ(f.private_key, "/etc/cohelm/sec/control/key.pem");
  EXPECT_EQ(f.permissions, "/etc/cohelm/sec/control/permissions.p7s");
}

TEST(Security, RelativeDirectoryBecomesAbsolute) {
  const SecurityFiles f = security_files({"sec", "vision"});
  EXPECT_EQ(f.identity_cert, (fs::current_path() / "sec" / "vision" / "cert.pem").string());
}

TEST(Security, FragmentLoadsTheThreePluginsWithFileUris) {
  const std::string x = security_xml(security_files({"/s", "trial"}));
  for (const char* part :
       {"<Library path=\"dds_security_auth\" initFunction=\"init_authentication\"",
        "<Library path=\"dds_security_crypto\" initFunction=\"init_crypto\"",
        "<Library path=\"dds_security_ac\" initFunction=\"init_access_control\"",
        "<IdentityCA>file:/s/ca/identity_ca.pem</IdentityCA>",
        "<IdentityCertificate>file:/s/trial/cert.pem</IdentityCertificate>",
        "<PrivateKey>file:/s/trial/key.pem", "<PermissionsCA>file:/s/ca/permissions_ca.pem",
        "<Governance>file:/s/governance.p7s", "<Permissions>file:/s/trial/permissions.p7s",
        "<Domain Id=\"any\">"}) {
    EXPECT_NE(x.find(part), std::string::npos) << part;
  }
  EXPECT_EQ(x.find(','), std::string::npos) << "a comma would split the configuration list";
}

TEST(Security, ComposedAfterTheDeployConfiguration) {
  EXPECT_EQ(compose_config("file:///a/loopback.xml", "<X/>"), "file:///a/loopback.xml,<X/>");
  EXPECT_EQ(compose_config("file:///a.xml, ", "<X/>"), "file:///a.xml,<X/>");
  EXPECT_EQ(compose_config("", "<X/>"), "<X/>");
}

TEST(Security, ResolvePrefersTheCommandLineAndTheRoleOverride) {
  ::setenv("COHELM_SECURITY_DIR", "/env/dir", 1);
  ::unsetenv("COHELM_SECURITY_ROLE");
  EXPECT_EQ(resolve_security(std::nullopt, "vision").dir, "/env/dir");
  EXPECT_EQ(resolve_security(std::string("/cli"), "vision").dir, "/cli");
  EXPECT_EQ(resolve_security(std::nullopt, "vision").role, "vision");
  ::setenv("COHELM_SECURITY_ROLE", "control", 1);
  EXPECT_EQ(resolve_security(std::nullopt, "cohelm-topic").role, "control");
  ::unsetenv("COHELM_SECURITY_DIR");
  ::unsetenv("COHELM_SECURITY_ROLE");
  EXPECT_FALSE(resolve_security(std::nullopt, "vision").enabled());
}

TEST(Security, MissingMaterialIsNamed) {
  TempDir d;
  EXPECT_NE(error_of({(d.p / "nope").string(), "control"}).find("not a directory"), std::string::npos);
  d.touch("vision/cert.pem");
  const std::string no_role = error_of({d.p.string(), "control"});
  EXPECT_NE(no_role.find((d.p / "control").string()), std::string::npos) << no_role;
  EXPECT_NE(no_role.find("vision"), std::string::npos) << no_role;
  for (const char* f : {"ca/identity_ca.pem", "ca/permissions_ca.pem", "governance.p7s", "control/cert.pem",
                        "control/key.pem"})
    d.touch(f);
  const std::string no_perm = error_of({d.p.string(), "control"});
  EXPECT_NE(no_perm.find((d.p / "control" / "permissions.p7s").string()), std::string::npos) << no_perm;
  d.touch("control/permissions.p7s");
  EXPECT_EQ(error_of({d.p.string(), "control"}), "");
}
