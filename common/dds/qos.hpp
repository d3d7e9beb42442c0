// The three QoS profiles of DESIGN.md section 3, defined here and nowhere else.
//   sensor : best effort, keep last 1, volatile
//   command: reliable, keep last 1, volatile, deadline, automatic liveliness with a lease
//   latched: reliable, keep last 1, transient local
#pragma once

#include <dds/dds.h>

#include <memory>

#include "common/dds/qos_config.hpp"

namespace cohelm::dds {

/// Owner of a dds_qos_t.
using Qos = std::unique_ptr<dds_qos_t, void (*)(dds_qos_t*)>;

/// The QoS of a profile, for both readers and writers.
Qos make_qos(Profile p, const QosConfig& cfg);

/// A reader QoS of a profile that asks for no deadline and no liveliness lease, so it
/// matches any writer of that profile (used by tools that only listen, e.g. cohelm-topic).
/// depth > 1 keeps that many samples per reader (a recorder that drains in bursts).
Qos make_listener_qos(Profile p, const QosConfig& cfg, int32_t depth = 1);

/// Seconds -> dds_duration_t (ns), saturating; non-positive or non-finite -> infinity.
dds_duration_t to_duration(double seconds);

}  // namespace cohelm::dds
