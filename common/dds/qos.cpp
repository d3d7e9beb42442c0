#include "common/dds/qos.hpp"

#include <cmath>

namespace cohelm::dds {

dds_duration_t to_duration(double seconds) {
  if (!std::isfinite(seconds) || seconds <= 0.0) return DDS_INFINITY;
  const double ns = seconds * 1e9;
  if (ns >= 9.2e18) return DDS_INFINITY;
  return static_cast<dds_duration_t>(ns);
}

namespace {

Qos new_qos() { return Qos(dds_create_qos(), &dds_delete_qos); }

void common(dds_qos_t* q, Profile p, const QosConfig& cfg) {
  dds_qset_history(q, DDS_HISTORY_KEEP_LAST, 1);
  switch (p) {
    case Profile::Sensor:
      dds_qset_reliability(q, DDS_RELIABILITY_BEST_EFFORT, 0);
      dds_qset_durability(q, DDS_DURABILITY_VOLATILE);
      break;
    case Profile::Command:
      dds_qset_reliability(q, DDS_RELIABILITY_RELIABLE, to_duration(cfg.reliable_max_blocking_s));
      dds_qset_durability(q, DDS_DURABILITY_VOLATILE);
      break;
    case Profile::Latched:
      dds_qset_reliability(q, DDS_RELIABILITY_RELIABLE, to_duration(cfg.reliable_max_blocking_s));
      dds_qset_durability(q, DDS_DURABILITY_TRANSIENT_LOCAL);
      break;
  }
}

}  // namespace

Qos make_qos(Profile p, const QosConfig& cfg) {
  Qos q = new_qos();
  common(q.get(), p, cfg);
  if (p == Profile::Command) {
    dds_qset_deadline(q.get(), to_duration(cfg.command_deadline_s));
    dds_qset_liveliness(q.get(), DDS_LIVELINESS_AUTOMATIC, to_duration(cfg.command_lease_s));
  }
  return q;
}

Qos make_listener_qos(Profile p, const QosConfig& cfg, int32_t depth) {
  Qos q = new_qos();
  common(q.get(), p, cfg);
  dds_qset_history(q.get(), DDS_HISTORY_KEEP_LAST, depth);
  // No deadline and no lease requested: a reader that asks for nothing matches writers
  // that offer something.
  return q;
}

}  // namespace cohelm::dds
