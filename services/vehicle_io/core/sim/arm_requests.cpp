#include "services/vehicle_io/core/sim/arm_requests.hpp"

namespace cohelm::vehicle_io::sim {

ArmAction ArmRequests::on_sample(const ArmSample& s) {
  ++tick_;
  Seen* slot = nullptr;
  Seen* oldest = &seen_[0];
  for (Seen& e : seen_) {
    if (e.used != 0 && e.writer == s.writer) slot = &e;
    if (e.used < oldest->used) oldest = &e;
  }
  if (slot == nullptr) {  // a writer not seen (or forgotten): its count is the baseline
    *oldest = Seen{s.writer, s.count, tick_};
    return ArmAction::kNone;
  }
  slot->used = tick_;
  if (s.count == slot->count) return ArmAction::kNone;
  slot->count = s.count;
  switch (static_cast<ArmRequest>(s.request)) {
    case ArmRequest::kDisarm:
      ++disarms_;
      return ArmAction::kDisarm;
    case ArmRequest::kArm:
      if (!s.device_ok) {
        ++refused_;
        return ArmAction::kRefused;
      }
      ++arms_;
      return ArmAction::kArm;
    case ArmRequest::kNone:
      break;
  }
  return ArmAction::kNone;  // NONE or a value this build does not know
}

}  // namespace cohelm::vehicle_io::sim
