#include "common/dds/participant.hpp"

#include <cstdlib>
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

Participant::Participant(dds_domainid_t domain)
    : domain_(domain),
      e_(check(dds_create_participant(domain, nullptr, nullptr), "dds_create_participant")) {}

}  // namespace cohelm::dds
