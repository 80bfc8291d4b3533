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

/// The topic of message type Msg on `participant` (type registered through SafeTypeSupport).
template <class Msg>
fdds::Topic* topicOf(Participant& participant, const std::string& name) {
  return participant.topic(name, fdds::TypeSupport(new typename TypeOf<Msg>::type()));
}

/// Takes every sample as it arrives and calls `on_sample` for the valid ones. (Deadline misses
/// and liveliness changes are the monitor's: services/health_monitor/watch_listener.hpp.)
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

  void on_sample_rejected(fdds::DataReader* reader,
                          const fdds::SampleRejectedStatus& status) override {
    logRejectedSamples(reader, status);
  }

 private:
  std::function<void(const Msg&, const fdds::SampleInfo&)> on_sample_;
  Msg sample_;
};

}  // namespace nadc::dds
