#include "common/dds/participant.hpp"

#include <cstdlib>
#include <memory>
#include <stdexcept>
#include <string>

#include "common/dds/error.hpp"

namespace cohelm::dds {

dds_domainid_t resolve_domain(std::optional<int> cli_domain) {
  long d = -1;
  if (cli_domain) {
    d = *cli_domain;
  } else if (const char* env = std::getenv("COHELM_DOMAIN"); env != nullptr && *env != '\0') {
    char* end = nullptr;
    d = std::strtol(env, &end, 10);
    if (end == env || *end != '\0')
      throw std::invalid_argument("COHELM_DOMAIN is not an integer: " + std::string(env));
  } else {
    return DDS_DOMAIN_DEFAULT;
  }
  // 232 is the highest domain id whose RTPS ports fit in 16 bits with the default mapping.
  if (d < 0 || d > 232)
    throw std::invalid_argument("DDS domain id out of range [0, 232]: " + std::to_string(d));
  return static_cast<dds_domainid_t>(d);
}

Participant::Participant(dds_domainid_t domain, const SecurityOptions& security,
                         const std::string& entity_name)
    : domain_(domain), security_(security) {
  std::unique_ptr<dds_qos_t, void (*)(dds_qos_t*)> qos(nullptr, dds_delete_qos);
  if (!entity_name.empty()) {
    qos.reset(dds_create_qos());
    dds_qset_entity_name(qos.get(), entity_name.c_str());
  }
  if (!security_.enabled()) {
    e_ = Entity(check(dds_create_participant(domain, qos.get(), nullptr), "dds_create_participant"));
    return;
  }
  domain_e_ = Entity(create_secure_domain(domain, security_));
  const dds_domainid_t id = domain == DDS_DOMAIN_DEFAULT ? 0 : domain;
  const dds_entity_t pp = dds_create_participant(id, qos.get(), nullptr);
  if (pp < 0) {
    // The plugins validate the identity (certificate chain, dates, key) and the signed
    // governance and permissions here; Cyclone logs the precise reason.
    const SecurityFiles f = security_files(security_);
    throw SecurityError(describe_rc("dds_create_participant", pp) + ": the security plugins rejected role " +
                        security_.role + " (identity " + f.identity_cert + ", permissions " + f.permissions +
                        ", governance " + f.governance + ", CAs " + f.identity_ca + " and " +
                        f.permissions_ca + "): expired, not signed by these CAs, or subject not granted");
  }
  e_ = Entity(pp);
}

dds_entity_t Participant::check_access(dds_entity_t rc, const char* what, const std::string& topic) const {
  if (rc == DDS_RETCODE_NOT_ALLOWED_BY_SECURITY) {
    throw SecurityError(std::string(what) + " on topic " + topic +
                        ": not allowed by the permissions of role " + security_.role + " (" +
                        security_files(security_).permissions + ")");
  }
  return check(rc, what);
}

}  // namespace cohelm::dds
