// Waitsets and guard conditions. A waitset blocks one thread until an attached condition
// triggers or the timeout passes; it is how service loops wait, instead of sleep-polling.
#pragma once

#include <chrono>
#include <vector>

#include "common/dds/entity.hpp"
#include "common/dds/participant.hpp"

namespace cohelm::dds {

/// A condition another thread can trigger (e.g. the shutdown signal). Thread-safe.
class GuardCondition {
 public:
  explicit GuardCondition(const Participant& pp);
  void trigger();
  void reset();
  bool triggered() const;
  dds_entity_t handle() const { return e_.handle(); }

 private:
  Entity e_;
};

class WaitSet {
 public:
  explicit WaitSet(const Participant& pp);
  /// Attaches an entity or condition; `cookie` is what wait() reports when it triggers.
  void attach(dds_entity_t entity, dds_attach_t cookie);
  void detach(dds_entity_t entity);
  /// Waits up to `timeout` and returns the cookies of the triggered conditions (empty on
  /// timeout). Never throws; an error is returned as an empty list with *rc < 0.
  std::vector<dds_attach_t> wait(std::chrono::nanoseconds timeout, dds_return_t* rc = nullptr);

 private:
  Entity e_;
  std::vector<dds_attach_t> buf_;
};

}  // namespace cohelm::dds
