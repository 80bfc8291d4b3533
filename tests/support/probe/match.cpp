// nadc-test-probe match (probe.hpp): one DDS participant created, like every nadc participant,
// from the "nadc_participant" profile of a given Fast DDS XML file; it publishes or subscribes
// one nadc topic for a while and reports what it observed, so a security test asserts a
// concrete observation (participant refused, writer refused, no match, nothing received, or
// success).
//
// Exit codes (one per observation):
//   0  success: the writer matched >= --min-matched readers; the reader matched
//      >= --min-matched writers and received >= --min-received samples
//   2  bad usage
//   3  the participant was refused (e.g. invalid certificate or permissions)
//   4  the writer or reader was refused (access control denied the topic)
//   5  created, but fewer than --min-matched remote endpoints matched within --duration-s
//   6  matched, but fewer than --min-received samples arrived
//   7  more than --max-matched remote endpoints matched (someone was let in)
//   8  no match because of incompatible QoS (the case proves nothing about security)
// It prints one line "nadc-test-probe: key=value ..." with the counts behind the verdict.
#include <fastrtps/config.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <string>
#include <thread>

#include "nadc/dds/types.hpp"
#include "probe.hpp"

namespace nadc::probe {
namespace {

namespace fdds = eprosima::fastdds::dds;
namespace rtps = eprosima::fastrtps::rtps;

enum MatchExit : int {
  kSuccess = 0,
  kParticipantRefused = 3,
  kEntityRefused = 4,
  kNoMatch = 5,
  kTooFewSamples = 6,
  kTooManyMatched = 7,
  kIncompatibleQos = 8,
};

/// Counts what the participant learns about remote participants. The status mask given at
/// creation is none(), so no data_on_readers event is ever taken from the readers.
class ParticipantCounts : public fdds::DomainParticipantListener {
 public:
  void on_participant_discovery(fdds::DomainParticipant*,
                                rtps::ParticipantDiscoveryInfo&& info) override {
    if (info.status == rtps::ParticipantDiscoveryInfo::DISCOVERED_PARTICIPANT) ++discovered;
  }
#if HAVE_SECURITY
  void onParticipantAuthentication(fdds::DomainParticipant*,
                                   rtps::ParticipantAuthenticationInfo&& info) override {
    if (info.status == rtps::ParticipantAuthenticationInfo::AUTHORIZED_PARTICIPANT) {
      ++authorized;
    } else {
      ++unauthorized;
    }
  }
#endif
  std::atomic<int> discovered{0};
  std::atomic<int> authorized{0};
  std::atomic<int> unauthorized{0};
};

struct Observation {
  const char* participant{"refused"};
  const char* entity{"none"};
  int matched{0};  ///< remote endpoints matched so far (cumulative)
  long received{0};
  long written{0};
  /// Remote endpoints discovered but not matched for QoS reasons: a refusal only counts when
  /// this stays 0 (and the positive control, same QoS, matches).
  std::atomic<int> incompatible_qos{0};
};

/// The writer or reader profile the nadc services use for `topic` (participant.hpp).
std::string serviceQos(const MatchOptions& o) {
  namespace topic = nadc::dds::topic;
  const nadc::dds::QosProfiles q = nadc::dds::qosProfiles(o.realtime);
  if (o.topic == topic::kWheelTorque) return o.publish ? q.torque_writer : q.torque_reader;
  if (o.topic == topic::kRobotState) return o.publish ? q.control_writer : q.control_reader;
  if (o.topic == topic::kReference) return o.publish ? q.reference_writer : q.reference_reader;
  if (o.topic == topic::kDisturbance || o.topic == topic::kPlanRequest ||
      o.topic == topic::kGateRequest || o.topic == topic::kGateStatus) {
    return o.publish ? q.command_writer : q.command_reader;
  }
  return o.publish ? q.stream_writer : q.stream_reader;
}

class WriterCounts : public fdds::DataWriterListener {
 public:
  explicit WriterCounts(Observation& seen) : seen_(seen) {}
  void on_offered_incompatible_qos(fdds::DataWriter*,
                                   const fdds::OfferedIncompatibleQosStatus&) override {
    seen_.incompatible_qos.fetch_add(1);
  }

 private:
  Observation& seen_;
};

template <class Msg>
class ReaderCounts : public nadc::dds::TakeListener<Msg> {
 public:
  ReaderCounts(Observation& seen, std::atomic<long>& received)
      : nadc::dds::TakeListener<Msg>(
            [&received](const Msg&, const fdds::SampleInfo&) { received.fetch_add(1); }),
        seen_(seen) {}
  void on_requested_incompatible_qos(fdds::DataReader*,
                                     const fdds::RequestedIncompatibleQosStatus&) override {
    seen_.incompatible_qos.fetch_add(1);
  }

 private:
  Observation& seen_;
};

void report(const Common& c, const MatchOptions& o, const Observation& seen,
            const ParticipantCounts& counts, int code) {
  std::printf(
      "nadc-test-probe: profile=%s topic=%s role=%s participant=%s entity=%s matched=%d "
      "received=%ld written=%ld incompatible_qos=%d discovered=%d authorized=%d unauthorized=%d "
      "qos=%s exit=%d\n",
      c.profile.c_str(), o.topic.c_str(), o.publish ? "publish" : "subscribe", seen.participant,
      seen.entity, seen.matched, seen.received, seen.written, seen.incompatible_qos.load(),
      counts.discovered.load(), counts.authorized.load(), counts.unauthorized.load(),
      (o.qos.empty() ? serviceQos(o) : o.qos).c_str(), code);
  std::fflush(stdout);
}

int verdict(const MatchOptions& o, const Observation& seen) {
  if (seen.incompatible_qos.load() > 0 && seen.matched < o.min_matched) return kIncompatibleQos;
  if (o.max_matched >= 0 && seen.matched > o.max_matched) return kTooManyMatched;
  if (seen.matched < o.min_matched) return kNoMatch;
  if (o.subscribe && seen.received < o.min_received) return kTooFewSamples;
  return kSuccess;
}

template <class Msg>
int runOn(const MatchOptions& o, fdds::DomainParticipant* participant, Observation& seen) {
  fdds::TypeSupport type(new typename nadc::dds::TypeOf<Msg>::type());
  if (type.register_type(participant) != ReturnCode_t::RETCODE_OK) return kEntityRefused;
  fdds::Topic* topic =
      participant->create_topic(o.topic, type.get_type_name(), fdds::TOPIC_QOS_DEFAULT);
  if (topic == nullptr) return kEntityRefused;
  const auto deadline = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                           std::chrono::duration<double>(o.duration_s));

  if (o.publish) {
    fdds::Publisher* publisher = participant->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
    WriterCounts listener(seen);
    fdds::DataWriterQos qos;
    fdds::DataWriter* writer = nullptr;
    if (publisher != nullptr &&
        publisher->get_datawriter_qos_from_profile(o.qos.empty() ? serviceQos(o) : o.qos, qos) ==
            ReturnCode_t::RETCODE_OK) {
      // WheelTorque is EXCLUSIVE: the strength decides whether its samples reach a reader.
      if (o.topic == nadc::dds::topic::kWheelTorque)
        qos.ownership_strength().value = static_cast<std::uint32_t>(o.torque_strength);
      writer = publisher->create_datawriter(topic, qos, &listener,
                                            fdds::StatusMask::offered_incompatible_qos());
    }
    if (writer == nullptr) {
      seen.entity = "refused";
      return kEntityRefused;
    }
    seen.entity = "created";
    Msg sample;
    sample.robot_id(o.robot_id);
    // A publisher keeps writing for the whole duration so that its peer can count samples.
    while (Clock::now() < deadline) {
      fdds::PublicationMatchedStatus status;
      writer->get_publication_matched_status(status);
      seen.matched = std::max(seen.matched, status.total_count);
      if (status.current_count > 0 && writer->write(&sample)) ++seen.written;
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    writer->set_listener(nullptr);
    return verdict(o, seen);
  }

  std::atomic<long> received{0};
  ReaderCounts<Msg> listener(seen, received);
  fdds::Subscriber* subscriber = participant->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
  fdds::DataReader* reader = subscriber == nullptr
                                 ? nullptr
                                 : subscriber->create_datareader_with_profile(
                                       topic, o.qos.empty() ? serviceQos(o) : o.qos, &listener);
  if (reader == nullptr) {
    seen.entity = "refused";
    return kEntityRefused;
  }
  seen.entity = "created";
  // A subscriber stops as soon as it has seen enough; a refusal needs the whole duration.
  while (Clock::now() < deadline) {
    fdds::SubscriptionMatchedStatus status;
    reader->get_subscription_matched_status(status);
    seen.matched = std::max(seen.matched, status.total_count);
    seen.received = received.load();
    if (!o.full_duration && seen.matched >= o.min_matched && seen.received >= o.min_received) {
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  reader->set_listener(nullptr);
  seen.received = received.load();
  return verdict(o, seen);
}

int runProbe(const MatchOptions& o, fdds::DomainParticipant* participant, Observation& seen) {
  namespace topic = nadc::dds::topic;
  namespace msg = nadc::msg;
  if (o.topic == topic::kRobotState) return runOn<msg::RobotState>(o, participant, seen);
  if (o.topic == topic::kReference) return runOn<msg::Reference>(o, participant, seen);
  if (o.topic == topic::kWheelTorque) return runOn<msg::WheelTorque>(o, participant, seen);
  if (o.topic == topic::kDiagnostics) {
    return runOn<msg::EstimatorDiagnostics>(o, participant, seen);
  }
  if (o.topic == topic::kHealth) return runOn<msg::HealthStatus>(o, participant, seen);
  if (o.topic == topic::kDisturbance) return runOn<msg::Disturbance>(o, participant, seen);
  return runOn<msg::PlanRequest>(o, participant, seen);
}

}  // namespace

int match(const Common& c, const MatchOptions& options) {
  MatchOptions o = options;
  o.torque_strength = c.torque_strength;
  ParticipantCounts counts;
  Observation seen;
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  if (factory->load_XML_profiles_file(c.profile) != ReturnCode_t::RETCODE_OK) {
    std::fprintf(stderr, "nadc-test-probe: cannot load %s\n", c.profile.c_str());
    return kUsage;
  }
  fdds::DomainParticipant* participant = factory->create_participant_with_profile(
      static_cast<fdds::DomainId_t>(c.domain), nadc::dds::kParticipantProfile, &counts,
      fdds::StatusMask::none());
  if (participant == nullptr) {
    report(c, o, seen, counts, kParticipantRefused);
    return kParticipantRefused;
  }
  seen.participant = "created";
  const int code = runProbe(o, participant, seen);
  report(c, o, seen, counts, code);
  participant->set_listener(nullptr);
  participant->delete_contained_entities();
  factory->delete_participant(participant);
  return code;
}

}  // namespace nadc::probe
