// A domain participant, and the rule that picks the domain id.
#pragma once

#include <optional>

#include "common/dds/entity.hpp"

namespace cohelm::dds {

/// The domain id: the --domain value when given, else $COHELM_DOMAIN, else Cyclone's
/// default (which itself honours $CYCLONEDDS_URI). Throws std::invalid_argument when
/// $COHELM_DOMAIN is not an integer in [0, 232].
dds_domainid_t resolve_domain(std::optional<int> cli_domain);

/// Owns a participant. Topics, readers, writers and conditions made from it must not
/// outlive it (deleting it deletes them).
class Participant {
 public:
  explicit Participant(dds_domainid_t domain);
  dds_entity_t handle() const { return e_.handle(); }
  dds_domainid_t domain() const { return domain_; }

 private:
  dds_domainid_t domain_;
  Entity e_;
};

}  // namespace cohelm::dds
