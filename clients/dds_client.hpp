#pragma once
// What the DDS client commands (echo, hz, topics, record, health, inject, plan) share: the
// --domain and --profile options, one participant from the XML profile, Ctrl-C/SIGTERM, and
// the delivery of a command sample to every reader of its topic.
#include <fastdds/rtps/common/Guid.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <map>
#include <memory>
#include <mutex>
#include <set>
#include <string>

#include "nadc/dds/participant.hpp"

namespace nadc::cli {

struct DdsClientOptions {
  int domain{0};
  std::string profile;

  void addTo(CLI::App& command);
  /// A participant created from the profile (loopback-only by default), announced as
  /// dds::participantName(name), with `listener` for its discovery callbacks.
  std::unique_ptr<dds::Participant> participant(
      const std::string& name,
      eprosima::fastdds::dds::DomainParticipantListener* listener = nullptr) const;
};

/// SIGINT/SIGTERM set a flag instead of killing the process (so files are closed properly).
/// A command that is still running kStopGrace after the first signal (blocked in a DDS call),
/// or a second signal, ends the process at once with a message: every client is gone within
/// 1 s of a stop signal (kStopGrace leaves 200 ms for the exit itself).
void installInterruptHandler();
inline constexpr std::chrono::milliseconds kStopGrace{800};
bool interrupted();
/// The signal that interrupted (0 if none).
int interruptSignal();
/// "SIGTERM" / "SIGINT" / "signal N" for interruptSignal().
std::string interruptSignalName();
/// Sleeps up to `d`, returning early (false) when interrupted.
bool sleepUnlessInterrupted(std::chrono::milliseconds d);
/// Time left until `deadline` (zero when past), in milliseconds.
std::chrono::milliseconds remaining(std::chrono::steady_clock::time_point deadline);

/// The readers of one command topic (Disturbance, PlanRequest) and a writer that reaches all
/// of them. A command's writer leaves with its process, so it must not write before the
/// readers that have to get the sample matched, nor leave before they acknowledged it:
/// - discovery announces every reader of the topic (participant listener); a recorder
///   (`nadc record`, a participant named dds::participantName("record")) is known as soon as
///   its participant is, before its readers are;
/// - waitForAudience() waits until at least `min_readers` readers are matched and every
///   announced reader and every known recorder's reader is matched;
/// - deliver() writes and waits until every matched reader acknowledged (the writer is
///   transient-local, so a reader that matches while we wait gets the sample too), and keeps
///   listening until one discovery announcement period (plus half of one) has passed since
///   the writer was made: every live participant announces itself at least once per period,
///   so a recorder whose answer to our announcement came late (a loaded machine) is found
///   and served too (seen in CI: a recorder missed a PlanRequest written 0.3 s after start).
/// Create it before the participant (it is the participant's listener) and destroy the
/// participant first.
/// (A DomainParticipantListener is a DataWriterListener too: the writer's listener is this.)
class CommandAudience : public eprosima::fastdds::dds::DomainParticipantListener {
 public:
  explicit CommandAudience(std::string topic_name);

  /// The writer of the topic on `participant`, with this as its listener (command_writer).
  eprosima::fastdds::dds::DataWriter* makeWriter(dds::Participant& participant,
                                                 eprosima::fastdds::dds::Topic* topic);
  /// True once the audience is complete; false at `deadline` or on a signal.
  bool waitForAudience(int min_readers, std::chrono::steady_clock::time_point deadline);
  /// write() then wait for every matched reader's acknowledgment and for the discovery
  /// window (or `deadline`, if that comes first), then for the complete audience's
  /// acknowledgment; false if that is not reached by `deadline` or on a signal.
  bool deliver(const void* sample, std::chrono::steady_clock::time_point deadline);
  /// "2 matched of 3 announced readers; recorders: 1 known, 0 matched" for messages.
  std::string describe() const;
  int matched() const;

  void on_participant_discovery(eprosima::fastdds::dds::DomainParticipant* participant,
                                eprosima::fastrtps::rtps::ParticipantDiscoveryInfo&& info) override;
  void on_subscriber_discovery(eprosima::fastdds::dds::DomainParticipant* participant,
                               eprosima::fastrtps::rtps::ReaderDiscoveryInfo&& info) override;
  void on_publication_matched(eprosima::fastdds::dds::DataWriter* writer,
                              const eprosima::fastdds::dds::PublicationMatchedStatus& s) override;

 private:
  bool complete(int min_readers) const;  ///< mutex_ held

  std::string topic_name_;
  eprosima::fastdds::dds::DataWriter* writer_{nullptr};
  eprosima::fastrtps::rtps::GuidPrefix_t own_prefix_;
  std::chrono::steady_clock::time_point discovery_window_end_;  ///< see deliver()
  mutable std::mutex mutex_;
  std::set<eprosima::fastrtps::rtps::GUID_t> announced_;  ///< remote readers of the topic
  std::set<eprosima::fastrtps::rtps::GUID_t> matched_;
  std::set<eprosima::fastrtps::rtps::GuidPrefix_t> recorders_;  ///< alive recorder participants
};

}  // namespace nadc::cli
