// A domain participant, and the rule that picks the domain id.
#pragma once

#include <optional>

#include <string>

#include "common/dds/entity.hpp"
#include "common/dds/security.hpp"

namespace cohelm::dds {

/// The domain id: the --domain value when given, else $COHELM_DOMAIN, else Cyclone's
/// default (which itself honours $CYCLONEDDS_URI). Throws std::invalid_argument when
/// $COHELM_DOMAIN is not an integer in [0, 232].
dds_domainid_t resolve_domain(std::optional<int> cli_domain);

/// Owns a participant. Topics, readers, writers and conditions made from it must not
/// outlive it (deleting it deletes them). With security enabled it is created in a domain
/// configured from $CYCLONEDDS_URI plus the role's security files (the first secured
/// participant of a domain in a process sets that domain's configuration); failures throw
/// SecurityError naming the file.
class Participant {
 public:
  /// entity_name (non-empty): the participant's ENTITY_NAME QoS, which discovery carries to
  /// every other participant (the runtime names each service's participant "cohelm/<service>",
  /// so that e.g. the console can tell that a recorder is on the bus).
  explicit Participant(dds_domainid_t domain, const SecurityOptions& security = {},
                       const std::string& entity_name = {});
  dds_entity_t handle() const { return e_.handle(); }
  dds_domainid_t domain() const { return domain_; }
  const SecurityOptions& security() const { return security_; }

  /// Returns rc when not negative; throws SecurityError naming topic and the permissions
  /// file when the permissions forbid it (DDS_RETCODE_NOT_ALLOWED_BY_SECURITY), DdsError
  /// naming `what` otherwise. For dds_create_topic/reader/writer.
  dds_entity_t check_access(dds_entity_t rc, const char* what, const std::string& topic) const;

 private:
  dds_domainid_t domain_;
  SecurityOptions security_;
  Entity domain_e_;  // the explicitly created domain, when this participant created it
  Entity e_;
};

}  // namespace cohelm::dds
