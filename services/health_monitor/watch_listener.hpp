#pragma once
// A reader listener for the monitor: hands every valid sample to a callback (which only boxes
// it) and keeps what DDS says about the topic's writers: matched and alive writers, liveliness
// losses, and DEADLINE misses per robot (the instance's key).
#include <algorithm>
#include <atomic>
#include <cstdint>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <functional>
#include <map>
#include <mutex>
#include <utility>

#include "nadc/dds/types.hpp"

namespace nadc::monitor {

namespace fdds = eprosima::fastdds::dds;

struct WriterStatus {
  int matched{0};
  int alive{0};
  bool ever_matched{false};
  std::uint64_t liveliness_lost{0};
  std::map<std::uint32_t, std::uint64_t> deadline_missed;  ///< robot id → misses
};

template <class Msg>
class WatchListener : public fdds::DataReaderListener {
 public:
  /// on_sample gets each valid sample and the GUID of its writer (SampleInfo's
  /// publication_handle); `batched`: the reader is of the lockstep batch topic (types.hpp), so
  /// on_sample gets each sample of a batch; `on_taken`: once after each take.
  explicit WatchListener(std::function<void(const Msg&, const fdds::InstanceHandle_t&)> on_sample,
                         bool batched = false, std::function<void()> on_taken = {})
      : on_sample_(std::move(on_sample)), batched_(batched), on_taken_(std::move(on_taken)) {}

  void on_data_available(fdds::DataReader* reader) override {
    dds::takeEach(reader, batched_, sample_, batch_, [this](const Msg& m, const auto& info) {
      if (!batched_) {  // a batch's instance is its writer's, not a robot's
        std::lock_guard lock(mutex_);
        robot_of_instance_[info.instance_handle] = m.robot_id();
      }
      on_sample_(m, info.publication_handle);
    });
    if (on_taken_) on_taken_();
  }
  void on_requested_deadline_missed(fdds::DataReader* reader,
                                    const fdds::RequestedDeadlineMissedStatus& s) override {
    // Fast DDS 2.9's get_key_value() is unsupported (RETCODE_UNSUPPORTED), so the robot of
    // an instance is remembered from its samples; a deadline can only be missed on an
    // instance that has had samples.
    Msg key;
    std::lock_guard lock(mutex_);
    std::uint32_t robot = 0;
    if (const auto it = robot_of_instance_.find(s.last_instance_handle);
        it != robot_of_instance_.end()) {
      robot = it->second;
    } else if (reader->get_key_value(&key, s.last_instance_handle) == ReturnCode_t::RETCODE_OK) {
      robot = key.robot_id();
    }
    status_.deadline_missed[robot] += std::max<std::uint64_t>(1, s.total_count_change);
  }
  void on_liveliness_changed(fdds::DataReader*, const fdds::LivelinessChangedStatus& s) override {
    std::lock_guard lock(mutex_);
    status_.alive = s.alive_count;
    if (s.not_alive_count_change > 0) {
      status_.liveliness_lost += static_cast<std::uint64_t>(s.not_alive_count_change);
    }
  }
  void on_subscription_matched(fdds::DataReader*,
                               const fdds::SubscriptionMatchedStatus& s) override {
    std::lock_guard lock(mutex_);
    status_.matched = s.current_count;
    if (s.current_count > 0) status_.ever_matched = true;
    // A writer without a liveliness lease never reports on_liveliness_changed before it is
    // matched; count matched writers as alive until DDS says otherwise.
    if (s.current_count_change > 0) status_.alive += s.current_count_change;
    if (status_.alive > status_.matched) status_.alive = status_.matched;
  }

  WriterStatus status() const {
    std::lock_guard lock(mutex_);
    return status_;
  }

 private:
  std::function<void(const Msg&, const fdds::InstanceHandle_t&)> on_sample_;
  bool batched_;
  std::function<void()> on_taken_;
  Msg sample_;
  typename dds::BatchOf<Msg>::type batch_;
  mutable std::mutex mutex_;
  WriterStatus status_;
  std::map<fdds::InstanceHandle_t, std::uint32_t> robot_of_instance_;
};

}  // namespace nadc::monitor
