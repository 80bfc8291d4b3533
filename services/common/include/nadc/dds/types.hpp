#pragma once
// The generated topic types, each registered through SafeTypeSupport, and a listener that
// takes every valid sample and hands it to a callback (which validates and boxes it; it
// never runs control code).
#include <cstddef>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <functional>
#include <string>
#include <type_traits>
#include <utility>

#include "diagnosticsPubSubTypes.h"
#include "disturbancePubSubTypes.h"
#include "gate_requestPubSubTypes.h"
#include "gate_statusPubSubTypes.h"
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
template <>
struct TypeOf<msg::GateRequest> {
  using type = SafeTypeSupport<msg::GateRequestPubSubType>;
};
template <>
struct TypeOf<msg::GateStatus> {
  using type = SafeTypeSupport<msg::GateStatusPubSubType>;
};

/// The batch type of a per-step message type (idl/*.idl: …Batch, bounded by …_BATCH_MAX);
/// NoBatch for the other types, which are never batched.
struct NoBatch {};
template <class Msg>
struct BatchOf {
  using type = NoBatch;
  static constexpr std::size_t kMax = 0;
};
template <>
struct BatchOf<msg::RobotState> {
  using type = msg::RobotStateBatch;
  static constexpr std::size_t kMax = msg::ROBOT_STATE_BATCH_MAX;
};
template <>
struct BatchOf<msg::Reference> {
  using type = msg::ReferenceBatch;
  static constexpr std::size_t kMax = msg::REFERENCE_BATCH_MAX;
};
template <>
struct BatchOf<msg::WheelTorque> {
  using type = msg::WheelTorqueBatch;
  static constexpr std::size_t kMax = msg::WHEEL_TORQUE_BATCH_MAX;
};
template <>
struct BatchOf<msg::EstimatorDiagnostics> {
  using type = msg::EstimatorDiagnosticsBatch;
  static constexpr std::size_t kMax = msg::DIAGNOSTICS_BATCH_MAX;
};

template <>
struct TypeOf<msg::RobotStateBatch> {
  using type = SafeTypeSupport<msg::RobotStateBatchPubSubType>;
};
template <>
struct TypeOf<msg::ReferenceBatch> {
  using type = SafeTypeSupport<msg::ReferenceBatchPubSubType>;
};
template <>
struct TypeOf<msg::WheelTorqueBatch> {
  using type = SafeTypeSupport<msg::WheelTorqueBatchPubSubType>;
};
template <>
struct TypeOf<msg::EstimatorDiagnosticsBatch> {
  using type = SafeTypeSupport<msg::EstimatorDiagnosticsBatchPubSubType>;
};

/// The topic of message type Msg on `participant` (type registered through SafeTypeSupport).
template <class Msg>
fdds::Topic* topicOf(Participant& participant, const std::string& name) {
  return participant.topic(name, fdds::TypeSupport(new typename TypeOf<Msg>::type()));
}

/// The batch topic of topic `name` (batching.hpp): "nadc/RobotState" → "nadc/RobotStateBatch".
inline std::string batchTopicName(const std::string& name) { return name + "Batch"; }

/// The topic samples of Msg are read from: `name` (realtime), or its batch topic (lockstep,
/// `batched`: then the reader's listener is a batched TakeListener).
template <class Msg>
fdds::Topic* sampleTopicOf(Participant& participant, const std::string& name, bool batched) {
  if (!batched) return topicOf<Msg>(participant, name);
  return topicOf<typename BatchOf<Msg>::type>(participant, batchTopicName(name));
}

/// The observers' log topic of topic `name` (batching.hpp): "nadc/RobotState" →
/// "nadc/RobotStateLog".
inline std::string logTopicName(const std::string& name) { return name + "Log"; }

/// The topic an observer (the monitor, a recorder) reads samples of Msg from: `name`
/// (realtime), or its log topic (lockstep, `batched`: of BatchOf<Msg>).
template <class Msg>
fdds::Topic* observerTopicOf(Participant& participant, const std::string& name, bool batched) {
  if (!batched) return topicOf<Msg>(participant, name);
  return topicOf<typename BatchOf<Msg>::type>(participant, logTopicName(name));
}

/// Takes every sample of `reader` (of Msg; `batched`: of BatchOf<Msg>, unpacked) and calls
/// `f(sample, info)` for each valid one; a batch's samples share its SampleInfo.
template <class Msg, class F>
void takeEach(fdds::DataReader* reader, bool batched, Msg& single,
              typename BatchOf<Msg>::type& batch, F&& f) {
  fdds::SampleInfo info;
  if (!batched) {
    while (reader->take_next_sample(&single, &info) == ReturnCode_t::RETCODE_OK) {
      if (info.valid_data) f(single, info);
    }
    return;
  }
  if constexpr (!std::is_same_v<typename BatchOf<Msg>::type, NoBatch>) {
    while (reader->take_next_sample(&batch, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      for (const Msg& m : batch.samples()) f(m, info);
    }
  }
}

/// Takes every sample as it arrives and calls `on_sample` for the valid ones, then `on_taken`
/// once for what one wake took (e.g. a Mailbox filled with push(…, false) notifies there, so
/// its loop wakes to a whole batch, not to its first sample). (Deadline misses and liveliness
/// changes are the monitor's: services/health_monitor/watch_listener.hpp.)
template <class Msg>
class TakeListener : public fdds::DataReaderListener {
 public:
  /// `batched`: the reader is of BatchOf<Msg> (sampleTopicOf).
  explicit TakeListener(std::function<void(const Msg&, const fdds::SampleInfo&)> on_sample,
                        bool batched = false, std::function<void()> on_taken = {})
      : on_sample_(std::move(on_sample)), batched_(batched), on_taken_(std::move(on_taken)) {}

  void on_data_available(fdds::DataReader* reader) override {
    takeEach(reader, batched_, sample_, batch_, on_sample_);
    if (on_taken_) on_taken_();
  }

  void on_sample_rejected(fdds::DataReader* reader,
                          const fdds::SampleRejectedStatus& status) override {
    logRejectedSamples(reader, status);
  }

 private:
  std::function<void(const Msg&, const fdds::SampleInfo&)> on_sample_;
  bool batched_;
  std::function<void()> on_taken_;
  Msg sample_;
  typename BatchOf<Msg>::type batch_;
};

}  // namespace nadc::dds
