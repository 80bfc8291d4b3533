#pragma once
// One DDS participant created from the XML profile file (never from hand-made QoS), with
// helpers that create topics, writers and readers from named profiles. The destructor deletes
// the readers, empties every writer's history (the Fast DDS 2.9.1 shutdown stall, see
// participant.cpp), then deletes every other contained entity and the participant.
//
// Liveliness: the control profiles use MANUAL_BY_TOPIC, because Fast DDS 2.9.1 tracks AUTOMATIC
// (and MANUAL_BY_PARTICIPANT) liveliness per kind, not per remote participant: a WLP message or
// a sample from any alive participant asserts every AUTOMATIC writer the reading participant
// knows, so a killed or stopped writer stays "alive" while any other one lives (Fast DDS
// issue #4373, fixed by PR #4501 on the 2.6, 2.10, 2.12 and 2.13 branches, not on 2.9). The
// participant asserts each of its MANUAL_BY_TOPIC writers every announcement_period of its profile,
// from its own thread: a writer is alive while its process runs, whether or not it has data.
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <functional>
#include <initializer_list>
#include <map>
#include <mutex>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

namespace nadc::dds {

namespace fdds = eprosima::fastdds::dds;

/// A DDS setup problem (profile missing, entity refused): the message says which.
class DdsError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// The profile file to use: `requested` if not empty, else deploy/profiles/localhost.xml
/// searched relative to the executable (../share/nadc/profiles, ../../deploy/profiles, …)
/// and to the source tree. Throws DdsError if none exists.
std::string resolveProfileFile(const std::string& requested);

/// The participant name announced in discovery for a role ("record", "controller", …).
std::string participantName(const std::string& role);

/// The participant profile every nadc participant is created from.
inline constexpr const char* kParticipantProfile = "nadc_participant";

/// Topic names.
namespace topic {
inline constexpr const char* kRobotState = "nadc/RobotState";
inline constexpr const char* kReference = "nadc/Reference";
inline constexpr const char* kWheelTorque = "nadc/WheelTorque";
inline constexpr const char* kDiagnostics = "nadc/EstimatorDiagnostics";
inline constexpr const char* kHealth = "nadc/HealthStatus";
inline constexpr const char* kDisturbance = "nadc/Disturbance";
inline constexpr const char* kPlanRequest = "nadc/PlanRequest";
inline constexpr const char* kGateRequest = "nadc/GateRequest";
inline constexpr const char* kGateStatus = "nadc/GateStatus";
}  // namespace topic

class Participant {
 public:
  /// Loads `profile_file` (once per process) and creates the participant from
  /// kParticipantProfile on `domain`, announced as participantName(name), with `listener`
  /// (discovery callbacks only: StatusMask::none()) from its creation on, with `user_data` in
  /// its USER_DATA QoS (what other participants see of it on discovery). Throws DdsError.
  Participant(const std::string& profile_file, int domain, const std::string& name,
              fdds::DomainParticipantListener* listener = nullptr,
              const std::string& user_data = {});
  ~Participant();
  Participant(const Participant&) = delete;
  Participant& operator=(const Participant&) = delete;

  /// Registers `type` (once per name) and creates (or returns) the topic.
  fdds::Topic* topic(const std::string& name, fdds::TypeSupport type);
  fdds::DataWriter* writer(fdds::Topic* topic, const std::string& profile,
                           fdds::DataWriterListener* listener = nullptr,
                           const fdds::StatusMask& mask = fdds::StatusMask::all());
  /// A writer with the profile's QoS but the ownership strength `ownership_strength` (of an
  /// EXCLUSIVE topic: the hot standby, see the torque profiles of localhost.xml).
  fdds::DataWriter* writer(fdds::Topic* topic, const std::string& profile,
                           std::int32_t ownership_strength);
  /// A reader of a topic or of a content-filtered topic (shard_filter.hpp).
  fdds::DataReader* reader(fdds::TopicDescription* topic, const std::string& profile,
                           fdds::DataReaderListener* listener,
                           const fdds::StatusMask& mask = fdds::StatusMask::all());

  fdds::DomainParticipant* get() const { return participant_; }

 private:
  fdds::DataWriter* adopt(fdds::DataWriter* writer, fdds::Topic* topic, const std::string& profile);
  void assertLiveliness(fdds::DataWriter* writer);
  void stopAsserting();

  fdds::DomainParticipant* participant_{nullptr};
  fdds::Publisher* publisher_{nullptr};
  fdds::Subscriber* subscriber_{nullptr};
  std::map<std::string, fdds::Topic*> topics_;
  std::vector<fdds::DataWriter*> writers_;  ///< every writer, for the history clear on teardown
  std::mutex asserted_mutex_;
  std::condition_variable asserted_wake_;
  bool asserting_stops_{false};
  std::vector<fdds::DataWriter*> asserted_;  ///< MANUAL_BY_TOPIC writers
  std::chrono::nanoseconds assert_period_{0};
  std::thread asserter_;
};

/// Throws DdsError when a writer made from `profile` cannot hold one instance per robot of a
/// fleet of `robots` (its max_instances), naming the limit.
void requireInstances(fdds::DataWriter* writer, const std::string& profile, std::size_t robots);

/// Logs (at most once a second per reader) that `reader` rejected samples at a resource limit,
/// naming the limit and its value: silent loss would look like a dead writer.
void logRejectedSamples(fdds::DataReader* reader, const fdds::SampleRejectedStatus& status);

/// The readers a writer is matched with now.
int matchedReaders(fdds::DataWriter* writer);
/// Waits until `writer` has at least `count` matched readers (true), `timeout` passes or
/// `keep_waiting()` turns false (false).
bool waitForReaders(fdds::DataWriter* writer, int count, std::chrono::milliseconds timeout,
                    const std::function<bool()>& keep_waiting);
/// Same for the readers of several writers together (nullptr: none).
bool waitForReaders(std::initializer_list<fdds::DataWriter*> writers, int count,
                    std::chrono::milliseconds timeout, const std::function<bool()>& keep_waiting);
/// Same for a reader's matched writers.
bool waitForWriters(fdds::DataReader* reader, int count, std::chrono::milliseconds timeout,
                    const std::function<bool()>& keep_waiting);

/// The QoS profile names of a timing mode: control topics (RobotState; WheelTorque the same,
/// with EXCLUSIVE ownership in realtime), references (late readers get the last few, realtime
/// too), other streaming topics, and commands.
struct QosProfiles {
  std::string control_writer, control_reader, torque_writer, torque_reader, reference_writer,
      reference_reader, stream_writer, stream_reader;
  /// Readers of a process that keeps no robot running (the monitor, a recorder): best effort
  /// in realtime, where a slow observer's repairs would cost the control loop; reliable in
  /// lockstep. RobotState's and WheelTorque's with the control readers' deadline and liveliness.
  std::string observer_reader, control_observer_reader, torque_observer_reader;
  std::string command_writer{"command_writer"}, command_reader{"command_reader"};
  /// Lockstep: the per-step topics travel as batches (batching.hpp), with these profiles; the
  /// per-robot topics keep the profiles above for their own readers. Realtime: not batched.
  bool batched{false};
  std::string batch_writer, batch_reader;
};
QosProfiles qosProfiles(bool realtime);

}  // namespace nadc::dds
