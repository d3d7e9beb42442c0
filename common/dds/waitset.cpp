#include "common/dds/waitset.hpp"

#include "common/dds/error.hpp"

namespace cohelm::dds {

GuardCondition::GuardCondition(const Participant& pp)
    : e_(check(dds_create_guardcondition(pp.handle()), "dds_create_guardcondition")) {}

void GuardCondition::trigger() { dds_set_guardcondition(e_.handle(), true); }
void GuardCondition::reset() { dds_set_guardcondition(e_.handle(), false); }
bool GuardCondition::triggered() const {
  bool t = false;
  dds_read_guardcondition(e_.handle(), &t);
  return t;
}

WaitSet::WaitSet(const Participant& pp) : e_(check(dds_create_waitset(pp.handle()), "dds_create_waitset")) {}

void WaitSet::attach(dds_entity_t entity, dds_attach_t cookie) {
  check(dds_waitset_attach(e_.handle(), entity, cookie), "dds_waitset_attach");
  buf_.resize(buf_.size() + 1);
}

void WaitSet::detach(dds_entity_t entity) {
  check(dds_waitset_detach(e_.handle(), entity), "dds_waitset_detach");
  if (!buf_.empty()) buf_.pop_back();
}

std::vector<dds_attach_t> WaitSet::wait(std::chrono::nanoseconds timeout, dds_return_t* rc) {
  const dds_return_t n = dds_waitset_wait(e_.handle(), buf_.data(), buf_.size(), timeout.count());
  if (rc != nullptr) *rc = n;
  if (n <= 0) return {};
  const auto count = std::min(static_cast<std::size_t>(n), buf_.size());
  return {buf_.begin(), buf_.begin() + static_cast<std::ptrdiff_t>(count)};
}

}  // namespace cohelm::dds
