// Exchange between the 1 kHz haptic loop and the threads around it (DDS, SDL device) with
// no lock, no allocation and no system call on either side, so that neither side can make
// the other wait.
//
//   Latest<T>    one writer thread, one reader thread: the reader sees the newest value
//                written (a triple buffer; intermediate values may be skipped).
//   SpscRing<T>  one producer, one consumer, a bounded FIFO of events (none skipped until
//                it is full; a push to a full ring fails and is counted).
//   Handoff<T>   one producer hands whole objects (built with allocation on its thread) to
//                one consumer, which hands the replaced object back for deletion on the
//                producer's thread.
#pragma once

#include <array>
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <type_traits>

namespace cohelm::haptic_console {

/// The newest value of T from one writer thread to one reader thread. T must be trivially
/// copyable so that a copy never allocates. write() and read() are wait-free.
template <class T>
class Latest {
  static_assert(std::is_trivially_copyable_v<T>, "Latest<T> copies T on the real-time side");

 public:
  /// Writer thread only.
  void write(const T& v) {
    slots_[back_] = v;
    // Publish the written slot as the middle one and take the old middle as the next back.
    back_ = static_cast<std::uint8_t>(
        middle_.exchange(static_cast<std::uint8_t>(back_ | kFresh), std::memory_order_acq_rel) & kIndex);
  }

  /// Reader thread only. Makes the newest written value current; false when nothing was
  /// written since the last call (the current value stays).
  bool read() {
    if ((middle_.load(std::memory_order_acquire) & kFresh) == 0) return false;
    front_ = static_cast<std::uint8_t>(middle_.exchange(front_, std::memory_order_acq_rel) & kIndex);
    return true;
  }

  /// Reader thread only: the current value (T{} before the first write arrives).
  const T& current() const { return slots_[front_]; }

 private:
  static constexpr std::uint8_t kIndex = 0x3;
  static constexpr std::uint8_t kFresh = 0x4;
  std::array<T, 3> slots_{};
  std::uint8_t front_{0};                // reader's slot
  std::atomic<std::uint8_t> middle_{1};  // last published slot | kFresh when unread
  std::uint8_t back_{2};                 // writer's slot
};

/// A bounded single-producer single-consumer FIFO of trivially copyable events.
template <class T, std::size_t N>
class SpscRing {
  static_assert(std::is_trivially_copyable_v<T>);
  static_assert(N >= 2 && (N & (N - 1)) == 0, "capacity must be a power of two");

 public:
  /// Producer only. false (and counted in dropped()) when the ring is full.
  bool push(const T& v) {
    const std::size_t head = head_.load(std::memory_order_relaxed);
    if (head - tail_.load(std::memory_order_acquire) >= N) {
      dropped_.fetch_add(1, std::memory_order_relaxed);
      return false;
    }
    items_[head & (N - 1)] = v;
    head_.store(head + 1, std::memory_order_release);
    return true;
  }

  /// Consumer only. false when empty.
  bool pop(T& out) {
    const std::size_t tail = tail_.load(std::memory_order_relaxed);
    if (tail == head_.load(std::memory_order_acquire)) return false;
    out = items_[tail & (N - 1)];
    tail_.store(tail + 1, std::memory_order_release);
    return true;
  }

  /// Events lost to a full ring. Any thread.
  std::uint64_t dropped() const { return dropped_.load(std::memory_order_relaxed); }

 private:
  std::array<T, N> items_{};
  std::atomic<std::size_t> head_{0};
  std::atomic<std::size_t> tail_{0};
  std::atomic<std::uint64_t> dropped_{0};
};

/// Hands heap objects from a producer thread (which may allocate) to a consumer thread
/// (which must not free), and the replaced ones back. Ownership: an offered object belongs
/// to the Handoff until take() returns it; the consumer's replaced object belongs to the
/// Handoff until collect() deletes it on the producer's thread.
template <class T>
class Handoff {
 public:
  Handoff() = default;
  Handoff(const Handoff&) = delete;
  Handoff& operator=(const Handoff&) = delete;
  ~Handoff() {
    delete inbox_.load();
    delete trash_.load();
  }

  /// Producer: offers an object; an earlier offer the consumer has not taken is deleted
  /// (it was never seen by the consumer).
  void offer(std::unique_ptr<T> p) { delete inbox_.exchange(p.release(), std::memory_order_acq_rel); }

  /// Producer: deletes what the consumer handed back.
  void collect() { delete trash_.exchange(nullptr, std::memory_order_acq_rel); }

  /// Consumer: when an offer is waiting and the last replaced object has been collected,
  /// returns the new object and takes `current` (may be null) for deletion; else null
  /// (the offer waits for the next call). Never frees, never allocates.
  T* take(T* current) {
    if (trash_.load(std::memory_order_acquire) != nullptr) return nullptr;
    T* next = inbox_.exchange(nullptr, std::memory_order_acq_rel);
    if (next == nullptr) return nullptr;
    trash_.store(current, std::memory_order_release);
    return next;
  }

 private:
  std::atomic<T*> inbox_{nullptr};
  std::atomic<T*> trash_{nullptr};
};

}  // namespace cohelm::haptic_console
