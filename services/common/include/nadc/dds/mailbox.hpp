#pragma once
// A bounded FIFO between DDS listeners and one control loop, for topics where every sample
// matters in lockstep (references one step ahead, states of several robots). Listeners only
// validate and push; the loop pops. When full, the oldest sample is dropped and counted.
#include <chrono>
#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <deque>
#include <mutex>
#include <vector>

namespace nadc::dds {

template <class T>
class Mailbox {
 public:
  explicit Mailbox(std::size_t capacity = 4096) : capacity_(capacity) {}

  /// `notify` false: the loop is woken by a later notify() (a listener that pushes a batch's
  /// samples wakes it once, to all of them).
  void push(const T& value, bool notify = true) {
    {
      std::lock_guard lock(mutex_);
      if (queue_.size() >= capacity_) {
        queue_.pop_front();
        ++overflowed_;
      }
      queue_.push_back(value);
    }
    if (notify) changed_.notify_all();
  }

  void notify() { changed_.notify_all(); }

  /// Moves every queued sample into `out` (cleared first); waits until there is one, the
  /// deadline passes or interrupt() is called.
  void drain(std::vector<T>& out, std::chrono::steady_clock::time_point deadline) {
    out.clear();
    std::unique_lock lock(mutex_);
    changed_.wait_until(lock, deadline, [&] { return interrupted_ || !queue_.empty(); });
    out.assign(queue_.begin(), queue_.end());
    queue_.clear();
  }

  void interrupt() {
    {
      std::lock_guard lock(mutex_);
      interrupted_ = true;
    }
    changed_.notify_all();
  }

  std::uint64_t overflowed() const {
    std::lock_guard lock(mutex_);
    return overflowed_;
  }

 private:
  mutable std::mutex mutex_;
  std::condition_variable changed_;
  std::deque<T> queue_;
  std::size_t capacity_;
  std::uint64_t overflowed_{0};
  bool interrupted_{false};
};

}  // namespace nadc::dds
