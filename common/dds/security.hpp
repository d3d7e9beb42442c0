// DDS Security (authentication, access control, encryption) for a participant: where a
// role's files are, the Cyclone configuration that loads them, and the error that makes a
// service exit 2 naming the file or topic. The material is made by `./cohelm security init`
// (tools/security.sh, layout described there). Pure functions except check_files and
// resolve_security (file system, environment); thread-safe.
#pragma once

#include <dds/dds.h>

#include <optional>
#include <stdexcept>
#include <string>

namespace cohelm::dds {

/// Which security material a participant uses. An empty dir means plain DDS.
struct SecurityOptions {
  std::string dir;   ///< made by `cohelm security init`
  std::string role;  ///< a role directory under dir (vehicle_io, control, ..., cohelm-topic)
  bool enabled() const { return !dir.empty(); }
};

/// The absolute paths a secured participant loads.
struct SecurityFiles {
  std::string identity_ca;     ///< ca/identity_ca.pem
  std::string identity_cert;   ///< ROLE/cert.pem
  std::string private_key;     ///< ROLE/key.pem
  std::string permissions_ca;  ///< ca/permissions_ca.pem
  std::string governance;      ///< governance.p7s
  std::string permissions;     ///< ROLE/permissions.p7s
};

/// A security set-up failure (missing or unreadable file, rejected identity, a topic the
/// permissions forbid). Services exit 2 with its message.
class SecurityError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// dir: the --security value when given, else $COHELM_SECURITY_DIR (empty: plain).
/// role: $COHELM_SECURITY_ROLE when set (tools and tests acting as another role), else
/// default_role.
SecurityOptions resolve_security(const std::optional<std::string>& cli_dir, const std::string& default_role);

/// The files of a role under dir (made absolute against the current directory).
SecurityFiles security_files(const SecurityOptions& opt);

/// Throws SecurityError naming the first file that is not a readable regular file, and
/// when the role directory is missing, the roles that exist.
void check_files(const SecurityOptions& opt, const SecurityFiles& f);

/// The <CycloneDDS><Domain><Security> fragment loading the three plugins with these files.
std::string security_xml(const SecurityFiles& f);

/// A Cyclone configuration string (comma-separated file URIs and XML fragments, as in
/// $CYCLONEDDS_URI): base (the deploy XML in use, may be empty) followed by fragment.
std::string compose_config(const std::string& base, const std::string& fragment);

/// Creates the domain `domain` with the deploy configuration of $CYCLONEDDS_URI plus the
/// security section. Returns the domain entity, or 0 when this process already created the
/// domain (then the existing configuration applies). Throws SecurityError on failure.
dds_entity_t create_secure_domain(dds_domainid_t domain, const SecurityOptions& opt);

}  // namespace cohelm::dds
