// The pilot's arming requests (operator/input's arm_request and arm_request_count) as the
// vehicle acts on them: once per new request. Pure; a value type, not thread-safe.
//
// - Each writer (its DDS publication handle) is tracked by its own count: its first sample
//   only sets the baseline, so a vehicle_io that starts (or a console it discovers) while a
//   request is on the bus does not act on an old request behind the pilot's back.
// - A change of the count is a new request, also when it repeats the last one (ARM, ARM).
// - DISARM is always acted on (disarming is never blocked). ARM is refused while the
//   writer's input device is not ok (an unplugged pad cannot have asked).
#pragma once

#include <array>
#include <cstdint>

namespace cohelm::vehicle_io::sim {

/// Mirrors cohelm::input::ArmRequest of idl/input.idl (same order; the node pins it).
enum class ArmRequest : std::uint8_t { kNone = 0, kArm = 1, kDisarm = 2 };

enum class ArmAction : std::uint8_t {
  kNone,     ///< nothing new
  kArm,      ///< arm now
  kDisarm,   ///< disarm now
  kRefused,  ///< a new ARM request refused (device not ok)
};

struct ArmSample {
  std::uint64_t writer{0};  ///< the sample's publication handle
  int request{0};           ///< ArmRequest's value as received (unknown values are ignored)
  std::uint32_t count{0};   ///< arm_request_count
  bool device_ok{false};
};

class ArmRequests {
 public:
  /// What to do about this sample.
  ArmAction on_sample(const ArmSample& s);

  std::uint32_t arms() const { return arms_; }
  std::uint32_t disarms() const { return disarms_; }
  std::uint32_t refused() const { return refused_; }

 private:
  struct Seen {
    std::uint64_t writer{0};
    std::uint32_t count{0};
    std::uint64_t used{0};  // for replacing the least recently used
  };
  std::array<Seen, 8> seen_{};
  std::uint64_t tick_{0};
  std::uint32_t arms_{0};
  std::uint32_t disarms_{0};
  std::uint32_t refused_{0};
};

}  // namespace cohelm::vehicle_io::sim
