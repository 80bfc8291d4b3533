#pragma once
// A single-slot "latest value" box between a DDS listener (producer) and a control loop
// (consumer): listeners only validate and put; the loop takes the newest value and decides
// what to do with its age. A waiting consumer is woken by put() or by interrupt().
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <optional>

namespace nadc::dds {

template <class T>
class LatestValue {
 public:
  using Clock = std::chrono::steady_clock;

  struct Stamped {
    T value;
    Clock::time_point received;
    std::uint64_t sequence;  ///< 1 for the first put, increasing
  };

  void put(const T& value) {
    {
      std::lock_guard lock(mutex_);
      slot_ = Stamped{value, Clock::now(), ++sequence_};
    }
    changed_.notify_all();
  }

  /// The newest value, if any (left in the box).
  std::optional<Stamped> peek() const {
    std::lock_guard lock(mutex_);
    return slot_;
  }

  /// Waits until `accept(value)` holds for the newest value, the deadline passes or
  /// interrupt() is called; returns the value when accepted.
  template <class Predicate>
  std::optional<Stamped> waitFor(Predicate accept, Clock::time_point deadline) {
    std::unique_lock lock(mutex_);
    changed_.wait_until(lock, deadline,
                        [&] { return interrupted_ || (slot_ && accept(slot_->value)); });
    if (slot_ && accept(slot_->value)) return slot_;
    return std::nullopt;
  }

  void interrupt() {
    {
      std::lock_guard lock(mutex_);
      interrupted_ = true;
    }
    changed_.notify_all();
  }

 private:
  mutable std::mutex mutex_;
  std::condition_variable changed_;
  std::optional<Stamped> slot_;
  std::uint64_t sequence_{0};
  bool interrupted_{false};
};

}  // namespace nadc::dds
