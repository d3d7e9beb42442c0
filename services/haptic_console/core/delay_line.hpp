// A time-stamped delay line with zero-order hold: push samples in time order, read the
// newest one stamped at or before a query time. Samples older than the hold horizon
// (the largest delay the owner will ask for) are dropped. A ring of fixed capacity, so
// pushing and reading never allocate (it runs in the 1 kHz haptic loop). Value type; not
// thread-safe.
#pragma once

#include <cstddef>
#include <utility>
#include <vector>

namespace cohelm::haptic_console {

template <typename T>
class DelayLine {
 public:
  /// horizon_s: samples older than (newest stamp - horizon_s) are kept only while they are
  /// still the answer to a query at that age; > 0, s. capacity: the most samples held
  /// (at least horizon x push rate + 2); when full, the oldest goes first.
  DelayLine(double horizon_s, std::size_t capacity)
      : horizon_s_(horizon_s), ring_(capacity < 2 ? 2 : capacity) {}

  /// Appends a sample; stamps must not decrease (a decreasing stamp clears the line first).
  void push(double t_s, const T& value) {
    if (n_ > 0 && t_s < slot(n_ - 1).first) n_ = 0;
    if (n_ == ring_.size()) drop_front();
    ring_[(head_ + n_) % ring_.size()] = {t_s, value};
    ++n_;
    // Keep the newest sample at or before the horizon so a query there still has an answer.
    const double cut = t_s - horizon_s_;
    while (n_ >= 2 && slot(1).first <= cut) drop_front();
  }

  /// The newest sample stamped <= t_s, or nullptr if all samples are newer. The pointer is
  /// valid until the next push or clear.
  const T* at(double t_s) const {
    for (std::size_t k = n_; k-- > 0;) {
      if (slot(k).first <= t_s) return &slot(k).second;
    }
    return nullptr;
  }

  std::size_t size() const { return n_; }
  void clear() { n_ = 0; }

 private:
  const std::pair<double, T>& slot(std::size_t k) const { return ring_[(head_ + k) % ring_.size()]; }
  void drop_front() {
    head_ = (head_ + 1) % ring_.size();
    --n_;
  }

  double horizon_s_;
  std::vector<std::pair<double, T>> ring_;
  std::size_t head_{0};
  std::size_t n_{0};
};

}  // namespace cohelm::haptic_console
