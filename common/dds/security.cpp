#include "common/dds/security.hpp"

#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <string>

#include "common/dds/error.hpp"

namespace cohelm::dds {

namespace fs = std::filesystem;

SecurityOptions resolve_security(const std::optional<std::string>& cli_dir, const std::string& default_role) {
  SecurityOptions o;
  if (cli_dir) {
    o.dir = *cli_dir;
  } else if (const char* env = std::getenv("COHELM_SECURITY_DIR"); env != nullptr) {
    o.dir = env;
  }
  const char* role = std::getenv("COHELM_SECURITY_ROLE");
  o.role = (role != nullptr && *role != '\0') ? std::string(role) : default_role;
  return o;
}

SecurityFiles security_files(const SecurityOptions& opt) {
  std::error_code ec;
  fs::path dir = fs::absolute(opt.dir, ec);
  if (ec) dir = opt.dir;
  dir = dir.lexically_normal();
  const fs::path role = dir / opt.role;
  SecurityFiles f;
  f.identity_ca = (dir / "ca" / "identity_ca.pem").string();
  f.permissions_ca = (dir / "ca" / "permissions_ca.pem").string();
  f.governance = (dir / "governance.p7s").string();
  f.identity_cert = (role / "cert.pem").string();
  f.private_key = (role / "key.pem").string();
  f.permissions = (role / "permissions.p7s").string();
  return f;
}

void check_files(const SecurityOptions& opt, const SecurityFiles& f) {
  std::error_code ec;
  if (!fs::is_directory(opt.dir, ec))
    throw SecurityError("security directory " + opt.dir +
                        ": not a directory (made by `cohelm security init DIR`)");
  const fs::path role_dir = fs::path(opt.dir) / opt.role;
  if (!fs::is_directory(role_dir, ec)) {
    std::string roles;
    for (const auto& e : fs::directory_iterator(opt.dir, ec)) {
      if (e.is_directory(ec) && e.path().filename() != "ca")
        roles.append(" ").append(e.path().filename().string());
    }
    throw SecurityError("security role " + opt.role + ": " + role_dir.string() +
                        " does not exist (roles there:" + (roles.empty() ? " none" : roles) + ")");
  }
  for (const std::string* p :
       {&f.identity_ca, &f.permissions_ca, &f.governance, &f.identity_cert, &f.private_key, &f.permissions}) {
    if (!fs::is_regular_file(*p, ec) || ::access(p->c_str(), R_OK) != 0)
      throw SecurityError("security file " + *p + ": missing or not readable");
  }
}

std::string security_xml(const SecurityFiles& f) {
  // Built by appending: GCC 12 warns falsely (-Wrestrict) on literal + std::string here.
  std::string x;
  auto element = [&x](const char* tag, const std::string& path) {
    x.append("<").append(tag).append(">file:").append(path).append("</").append(tag).append(">");
  };
  x.append("<CycloneDDS xmlns=\"https://cdds.io/config\"><Domain Id=\"any\"><Security><Authentication>");
  x.append("<Library path=\"dds_security_auth\" initFunction=\"init_authentication\" ");
  x.append("finalizeFunction=\"finalize_authentication\"/>");
  element("IdentityCA", f.identity_ca);
  element("IdentityCertificate", f.identity_cert);
  element("PrivateKey", f.private_key);
  x.append(
      "</Authentication><Cryptographic><Library path=\"dds_security_crypto\" initFunction=\"init_crypto\" ");
  x.append("finalizeFunction=\"finalize_crypto\"/></Cryptographic><AccessControl>");
  x.append("<Library path=\"dds_security_ac\" initFunction=\"init_access_control\" ");
  x.append("finalizeFunction=\"finalize_access_control\"/>");
  element("PermissionsCA", f.permissions_ca);
  element("Governance", f.governance);
  element("Permissions", f.permissions);
  x.append("</AccessControl></Security></Domain></CycloneDDS>");
  return x;
}

std::string compose_config(const std::string& base, const std::string& fragment) {
  std::string b = base;
  while (!b.empty() && (b.back() == ' ' || b.back() == ',' || b.back() == '\n')) b.pop_back();
  return b.empty() ? fragment : b + "," + fragment;
}

dds_entity_t create_secure_domain(dds_domainid_t domain, const SecurityOptions& opt) {
  const SecurityFiles f = security_files(opt);
  check_files(opt, f);
  const char* uri = std::getenv("CYCLONEDDS_URI");
  const std::string cfg = compose_config(uri != nullptr ? uri : "", security_xml(f));
  // dds_create_domain takes no DDS_DOMAIN_DEFAULT: the default domain is 0.
  const dds_domainid_t id = domain == DDS_DOMAIN_DEFAULT ? 0 : domain;
  const dds_entity_t d = dds_create_domain(id, cfg.c_str());
  if (d == DDS_RETCODE_PRECONDITION_NOT_MET) return 0;  // created earlier in this process
  if (d < 0)
    throw SecurityError(describe_rc("dds_create_domain with the security configuration", d) +
                        " (CYCLONEDDS_URI=" + (uri != nullptr ? uri : "") + ")");
  return d;
}

}  // namespace cohelm::dds
