#pragma once
// The generated topic types, each registered through SafeTypeSupport, and a listener that
// takes every valid sample and hands it to a callback (which validates and boxes it; it
// never runs control code).
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <functional>
#include <utility>

#include "diagnosticsPubSubTypes.h"
#include "disturbancePubSubTypes.h"
#include "health_statusPubSubTypes.h"
#include "nadc/dds/participant.hpp"
#include "nadc/dds/safe_type_support.hpp"
#include "plan_requestPubSubTypes.h"
#include "referencePubSubTypes.h"
#include "robot_statePubSubTypes.h"
#include "wheel_torquePubSubTypes.h"

namespace nadc::dds {

template <class Msg>
struct TypeOf;
template <>
struct TypeOf<msg::RobotState> {
  using type = SafeTypeSupport<msg::RobotStatePubSubType>;
};
template <>
struct TypeOf<msg::Reference> {
  using type = SafeTypeSupport<msg::ReferencePubSubType>;
};
template <>
struct TypeOf<msg::WheelTorque> {
  using type = SafeTypeSupport<msg::WheelTorquePubSubType>;
};
template <>
struct TypeOf<msg::EstimatorDiagnostics> {
  using type = SafeTypeSupport<msg::EstimatorDiagnosticsPubSubType>;
};
template <>
struct TypeOf<msg::HealthStatus> {
  using type = SafeTypeSupport<msg::HealthStatusPubSubType>;
};
template <>
struct TypeOf<msg::Disturbance> {
  using type = SafeTypeSupport<msg::DisturbancePubSubType>;
};
template <>
struct TypeOf<msg::PlanRequest> {
  using type = SafeTypeSupport<msg::PlanRequestPubSubType>;
};

/// The topic of message type Msg on `participant` (type registered through SafeTypeSupport).
template <class Msg>
fdds::Topic* topicOf(Participant& participant, const std::string& name) {
  return participant.topic(name, fdds::TypeSupport(new typename TypeOf<Msg>::type()));
}

/// Takes every sample as it arrives and calls `on_sample` for the valid ones; counts
/// deadline misses and liveliness changes of the matched writers.
template <class Msg>
class TakeListener : public fdds::DataReaderListener {
 public:
  explicit TakeListener(std::function<void(const Msg&, const fdds::SampleInfo&)> on_sample)
      : on_sample_(std::move(on_sample)) {}

  void on_data_available(fdds::DataReader* reader) override {
    fdds::SampleInfo info;
    while (reader->take_next_sample(&sample_, &info) == ReturnCode_t::RETCODE_OK) {
      if (info.valid_data) on_sample_(sample_, info);
    }
  }
  void on_requested_deadline_missed(fdds::DataReader*,
                                    const fdds::RequestedDeadlineMissedStatus& s) override {
    deadline_missed_.store(static_cast<std::uint64_t>(s.total_count), std::memory_order_relaxed);
  }
  void on_liveliness_changed(fdds::DataReader*, const fdds::LivelinessChangedStatus& s) override {
    if (s.not_alive_count_change > 0) {
      liveliness_lost_.fetch_add(static_cast<std::uint64_t>(s.not_alive_count_change),
                                 std::memory_order_relaxed);
    }
  }
  void on_subscription_matched(fdds::DataReader*,
                               const fdds::SubscriptionMatchedStatus& s) override {
    matched_.store(s.current_count, std::memory_order_relaxed);
  }

  std::uint64_t deadlineMissed() const { return deadline_missed_.load(); }
  std::uint64_t livelinessLost() const { return liveliness_lost_.load(); }
  int matched() const { return matched_.load(); }

 private:
  std::function<void(const Msg&, const fdds::SampleInfo&)> on_sample_;
  Msg sample_;
  std::atomic<std::uint64_t> deadline_missed_{0};
  std::atomic<std::uint64_t> liveliness_lost_{0};
  std::atomic<int> matched_{0};
};

}  // namespace nadc::dds
