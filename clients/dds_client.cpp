#include "dds_client.hpp"

#include <fastdds/rtps/common/InstanceHandle.h>
#include <sys/time.h>
#include <unistd.h>

#include <csignal>
#include <cstring>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <sstream>
#include <thread>

namespace nadc::cli {

namespace fdds = eprosima::fastdds::dds;
namespace rtps = eprosima::fastrtps::rtps;

namespace {

volatile std::sig_atomic_t g_stop_signal = 0;

/// Async-signal-safe: write(2) of a C string.
void say(const char* text) {
  const ssize_t ignored = ::write(STDERR_FILENO, text, std::strlen(text));
  (void)ignored;
}

extern "C" void onGraceOver(int) {
  say("nadc: still busy 0.8 s after the stop signal (blocked in DDS); exiting now\n");
  ::_exit(128 + (g_stop_signal != 0 ? static_cast<int>(g_stop_signal) : SIGTERM));
}

extern "C" void onStopSignal(int sig) {
  if (g_stop_signal != 0) {  // a second signal: no more patience
    say("nadc: second stop signal; exiting now\n");
    ::_exit(128 + sig);
  }
  g_stop_signal = sig;
  // onGraceOver unless we exit first (setitimer: a syscall, safe here like alarm()).
  itimerval grace{};
  grace.it_value.tv_sec = static_cast<time_t>(kStopGrace.count() / 1000);
  grace.it_value.tv_usec = static_cast<suseconds_t>((kStopGrace.count() % 1000) * 1000);
  ::setitimer(ITIMER_REAL, &grace, nullptr);
}

}  // namespace

void DdsClientOptions::addTo(CLI::App& command) {
  command.add_option("--domain", domain, "DDS domain id of the running system")
      ->check(CLI::Range(0, 232))
      ->capture_default_str();
  command
      .add_option("--profile", profile,
                  "Fast DDS XML profile file (default: deploy/profiles/localhost.xml)")
      ->check(CLI::ExistingFile);
}

std::unique_ptr<dds::Participant> DdsClientOptions::participant(
    const std::string& name, fdds::DomainParticipantListener* listener) const {
  return std::make_unique<dds::Participant>(dds::resolveProfileFile(profile), domain, name,
                                            listener);
}

void installInterruptHandler() {
  struct sigaction stop {};
  stop.sa_handler = onStopSignal;
  sigemptyset(&stop.sa_mask);
  sigaction(SIGINT, &stop, nullptr);
  sigaction(SIGTERM, &stop, nullptr);
  struct sigaction grace {};
  grace.sa_handler = onGraceOver;
  sigemptyset(&grace.sa_mask);
  sigaction(SIGALRM, &grace, nullptr);
}

bool interrupted() { return g_stop_signal != 0; }

int interruptSignal() { return static_cast<int>(g_stop_signal); }

std::string interruptSignalName() {
  const int sig = interruptSignal();
  if (sig == SIGTERM) return "SIGTERM";
  if (sig == SIGINT) return "SIGINT";
  return "signal " + std::to_string(sig);
}

bool sleepUnlessInterrupted(std::chrono::milliseconds d) {
  const auto end = std::chrono::steady_clock::now() + d;
  while (std::chrono::steady_clock::now() < end) {
    if (interrupted()) return false;
    std::this_thread::sleep_for(std::min(d, std::chrono::milliseconds(20)));
  }
  return !interrupted();
}

std::chrono::milliseconds remaining(std::chrono::steady_clock::time_point deadline) {
  const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
      deadline - std::chrono::steady_clock::now());
  return std::max(left, std::chrono::milliseconds(0));
}

CommandAudience::CommandAudience(std::string topic_name) : topic_name_(std::move(topic_name)) {}

fdds::DataWriter* CommandAudience::makeWriter(dds::Participant& participant, fdds::Topic* topic) {
  {
    std::lock_guard lock(mutex_);
    own_prefix_ = participant.get()->guid().guidPrefix;
  }
  writer_ =
      participant.writer(topic, "command_writer", this, fdds::StatusMask::publication_matched());
  const fdds::DomainParticipantQos qos = participant.get()->get_qos();
  const double period_s =
      qos.wire_protocol().builtin.discovery_config.leaseDuration_announcementperiod.to_ns() * 1e-9;
  discovery_window_end_ = std::chrono::steady_clock::now() +
                          std::chrono::milliseconds(static_cast<long>(1500 * period_s));
  return writer_;
}

void CommandAudience::on_participant_discovery(fdds::DomainParticipant*,
                                               rtps::ParticipantDiscoveryInfo&& info) {
  std::lock_guard lock(mutex_);
  const rtps::GuidPrefix_t prefix = info.info.m_guid.guidPrefix;
  using S = rtps::ParticipantDiscoveryInfo;
  if (info.status == S::DISCOVERED_PARTICIPANT &&
      info.info.m_participantName.to_string() == dds::participantName("record")) {
    recorders_.insert(prefix);
  } else if (info.status == S::REMOVED_PARTICIPANT || info.status == S::DROPPED_PARTICIPANT) {
    recorders_.erase(prefix);
    std::erase_if(announced_, [&](const rtps::GUID_t& g) { return g.guidPrefix == prefix; });
  }
}

void CommandAudience::on_subscriber_discovery(fdds::DomainParticipant*,
                                              rtps::ReaderDiscoveryInfo&& info) {
  std::lock_guard lock(mutex_);
  if (info.info.topicName().to_string() != topic_name_) return;
  const rtps::GUID_t guid = info.info.guid();
  if (guid.guidPrefix == own_prefix_) return;
  if (info.status == rtps::ReaderDiscoveryInfo::REMOVED_READER) {
    announced_.erase(guid);
  } else {
    announced_.insert(guid);
  }
}

void CommandAudience::on_publication_matched(fdds::DataWriter*,
                                             const fdds::PublicationMatchedStatus& s) {
  std::lock_guard lock(mutex_);
  const rtps::GUID_t guid = rtps::iHandle2GUID(s.last_subscription_handle);
  if (s.current_count_change > 0) matched_.insert(guid);
  if (s.current_count_change < 0) matched_.erase(guid);
}

bool CommandAudience::complete(int min_readers) const {
  if (static_cast<int>(matched_.size()) < min_readers) return false;
  for (const rtps::GUID_t& g : announced_) {
    if (!matched_.count(g)) return false;
  }
  for (const rtps::GuidPrefix_t& recorder : recorders_) {
    bool found = false;
    for (const rtps::GUID_t& g : matched_) found = found || g.guidPrefix == recorder;
    if (!found) return false;
  }
  return true;
}

bool CommandAudience::waitForAudience(int min_readers,
                                      std::chrono::steady_clock::time_point deadline) {
  for (;;) {
    {
      std::lock_guard lock(mutex_);
      if (complete(min_readers)) return true;
    }
    if (std::chrono::steady_clock::now() > deadline || interrupted()) return false;
    sleepUnlessInterrupted(std::chrono::milliseconds(5));
  }
}

bool CommandAudience::deliver(const void* sample, std::chrono::steady_clock::time_point deadline) {
  if (!writer_->write(const_cast<void*>(sample))) return false;
  const auto window_end = std::min(discovery_window_end_, deadline);
  // In slices, so that a signal is seen within one slice.
  for (;;) {
    const auto slice = std::min(remaining(deadline), std::chrono::milliseconds(50));
    const eprosima::fastrtps::Duration_t wait(0,
                                              static_cast<std::uint32_t>(slice.count() * 1000000));
    const bool acked = writer_->wait_for_acknowledgments(wait) == ReturnCode_t::RETCODE_OK;
    const auto now = std::chrono::steady_clock::now();
    bool audience_complete = false;
    {
      std::lock_guard lock(mutex_);
      audience_complete = complete(0);
    }
    if (acked && audience_complete && now >= window_end) return true;
    if (interrupted() || now >= deadline) return false;
    // Acknowledged by everyone known: wait_for_acknowledgments returns at once, so sleep.
    if (acked) sleepUnlessInterrupted(std::chrono::milliseconds(20));
  }
}

std::string CommandAudience::describe() const {
  std::lock_guard lock(mutex_);
  int recorders_matched = 0;
  for (const rtps::GuidPrefix_t& recorder : recorders_) {
    bool found = false;
    for (const rtps::GUID_t& g : matched_) found = found || g.guidPrefix == recorder;
    recorders_matched += found ? 1 : 0;
  }
  std::ostringstream s;
  s << matched_.size() << " matched of " << announced_.size() << " announced " << topic_name_
    << " readers; recorders: " << recorders_.size() << " known, " << recorders_matched
    << " matched";
  return s.str();
}

int CommandAudience::matched() const {
  std::lock_guard lock(mutex_);
  return static_cast<int>(matched_.size());
}

}  // namespace nadc::cli
