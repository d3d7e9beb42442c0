// A time-stamped delay line with zero-order hold: push samples in time order, read the
// newest one stamped at or before a query time. Samples older than the hold horizon
// (the largest delay the owner will ask for) are dropped. Value type; not thread-safe.
#pragma once

#include <deque>
#include <optional>
#include <utility>

namespace cohelm::haptic_console {

template <typename T>
class DelayLine {
 public:
  /// horizon_s: samples older than (newest stamp - horizon_s) are kept only while they are
  /// still the answer to a query at that age; > 0, s.
  explicit DelayLine(double horizon_s) : horizon_s_(horizon_s) {}

  /// Appends a sample; stamps must not decrease (a decreasing stamp clears the line first).
  void push(double t_s, T value) {
    if (!items_.empty() && t_s < items_.back().first) items_.clear();
    items_.emplace_back(t_s, std::move(value));
    // Keep the newest sample at or before the horizon so a query there still has an answer.
    const double cut = t_s - horizon_s_;
    while (items_.size() >= 2 && items_[1].first <= cut) items_.pop_front();
  }

  /// The newest sample stamped <= t_s, or nothing if all samples are newer.
  std::optional<T> at(double t_s) const {
    for (auto it = items_.rbegin(); it != items_.rend(); ++it) {
      if (it->first <= t_s) return it->second;
    }
    return std::nullopt;
  }

  std::size_t size() const { return items_.size(); }
  void clear() { items_.clear(); }

 private:
  double horizon_s_;
  std::deque<std::pair<double, T>> items_;
};

}  // namespace cohelm::haptic_console
