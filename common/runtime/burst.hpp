// Logging a fault once per burst: every occurrence of an event is counted, but only the
// first after a quiet time is reported, so a stream of bad samples gives one log line, not
// one per sample. Not thread-safe (one owner, usually a node's I/O thread). A key's first
// occurrence allocates its map entry; later ones do not.
#pragma once

#include <cstdint>
#include <map>

namespace cohelm::runtime {

template <class Key>
class BurstLimiter {
 public:
  /// quiet_s: a burst ends after this long without the event, s.
  explicit BurstLimiter(double quiet_s) : quiet_s_(quiet_s) {}

  /// Counts the event at time now_s (monotonic s); true when it starts a burst (log it).
  bool first_of_burst(const Key& key, double now_s) {
    auto [it, inserted] = seen_.try_emplace(key, Seen{now_s, 0});
    const bool starts = inserted || now_s - it->second.last_s > quiet_s_;
    it->second.last_s = now_s;
    ++it->second.count;
    return starts;
  }

  /// How often the event happened.
  std::uint64_t count(const Key& key) const {
    const auto it = seen_.find(key);
    return it == seen_.end() ? 0 : it->second.count;
  }

 private:
  struct Seen {
    double last_s;
    std::uint64_t count;
  };
  double quiet_s_;
  std::map<Key, Seen> seen_;
};

}  // namespace cohelm::runtime
