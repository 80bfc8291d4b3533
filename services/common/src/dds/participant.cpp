#include "nadc/dds/participant.hpp"

#include <spdlog/spdlog.h>
#include <unistd.h>

#include <array>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <filesystem>
#include <mutex>
#include <thread>

#include "nadc/dds/safe_type_support.hpp"
#include "nadc/dds/shard_filter.hpp"

namespace nadc::dds {

namespace fs = std::filesystem;

std::atomic<std::uint64_t>& malformedSampleCount() {
  static std::atomic<std::uint64_t> count{0};
  return count;
}

namespace {

fs::path executableDir() {
  std::array<char, 4096> buf{};
  const ssize_t n = ::readlink("/proc/self/exe", buf.data(), buf.size() - 1);
  if (n <= 0) return fs::current_path();
  return fs::path(std::string(buf.data(), static_cast<std::size_t>(n))).parent_path();
}

void loadProfilesOnce(const std::string& file) {
  static std::mutex mutex;
  static std::string loaded;
  std::lock_guard lock(mutex);
  if (loaded == file) return;
  if (!loaded.empty()) throw DdsError("a different profile file is already loaded: " + loaded);
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  if (factory->load_XML_profiles_file(file) != ReturnCode_t::RETCODE_OK) {
    throw DdsError("cannot load Fast DDS profiles from " + file);
  }
  loaded = file;
}

}  // namespace

std::string participantName(const std::string& role) { return "nadc " + role; }

std::string resolveProfileFile(const std::string& requested) {
  if (!requested.empty()) {
    if (!fs::is_regular_file(requested)) throw DdsError("profile file not found: " + requested);
    return requested;
  }
  const fs::path exe = executableDir();
  const std::array<fs::path, 4> candidates{
      exe / "../share/nadc/profiles/localhost.xml", exe / "../../deploy/profiles/localhost.xml",
      exe / "../deploy/profiles/localhost.xml",
      fs::path(NADC_SOURCE_DIR) / "deploy/profiles/localhost.xml"};
  for (const fs::path& p : candidates) {
    if (fs::is_regular_file(p)) return fs::weakly_canonical(p).string();
  }
  throw DdsError("no profile file given and deploy/profiles/localhost.xml not found");
}

Participant::Participant(const std::string& profile_file, int domain, const std::string& name,
                         fdds::DomainParticipantListener* listener, const std::string& user_data) {
  loadProfilesOnce(profile_file);
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  fdds::DomainParticipantQos qos;
  if (factory->get_participant_qos_from_profile(kParticipantProfile, qos) !=
      ReturnCode_t::RETCODE_OK) {
    throw DdsError("no participant profile " + std::string(kParticipantProfile) + " in " +
                   profile_file);
  }
  // Announced in discovery: `nadc topics` and command clients tell e.g. a recorder by it.
  qos.name(participantName(name));
  if (!user_data.empty()) qos.user_data().data_vec().assign(user_data.begin(), user_data.end());
  // The listener from the start: discovery callbacks begin as soon as the participant exists.
  participant_ = factory->create_participant(static_cast<fdds::DomainId_t>(domain), qos, listener,
                                             fdds::StatusMask::none());
  if (participant_ == nullptr) {
    throw DdsError("cannot create participant '" + name + "' from profile " + kParticipantProfile +
                   " of " + profile_file);
  }
  // Every participant knows the shard filter class: its writers then filter for shards.
  registerShardFilter(participant_);
  publisher_ = participant_->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
  subscriber_ = participant_->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
  if (publisher_ == nullptr || subscriber_ == nullptr) {
    participant_->delete_contained_entities();
    factory->delete_participant(participant_);
    throw DdsError("cannot create publisher/subscriber for " + name);
  }
}

Participant::~Participant() {
  if (participant_ == nullptr) return;
  stopAsserting();
  participant_->set_listener(nullptr);
  // Readers first: once they are gone no listener callback can write a new sample.
  subscriber_->delete_contained_entities();
  // Fast DDS 2.9.1 stall on shutdown (fixed upstream by eProsima/Fast-DDS PR #4076, "Fix data
  // race on writer destruction while sending heartbeat", not on 2.9): ~StatefulWriter's
  // deinit() releases every change still in the writer's history without the writer's mutex,
  // setting its sequence number to 0, while the event thread's periodic heartbeat walks the
  // same history in StatefulWriter::add_gaps_for_holes_in_history_ and never reaches the end
  // of a range whose changes went to 0: that thread spins, the deleting thread waits for it,
  // the process never exits. Lockstep writers keep the whole run in a transient-local history
  // and heartbeat every 20 ms, so about every other `nadc up` hit it. Workaround: empty each
  // writer's history through DataWriter::clear_history (which removes the changes under the
  // writer's mutex, as the heartbeat expects) before any writer is deleted: deinit() then has
  // nothing to release.
  for (fdds::DataWriter* w : writers_) {
    std::size_t removed = 0;
    w->clear_history(&removed);
  }
  writers_.clear();
  participant_->delete_contained_entities();
  fdds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
}

fdds::Topic* Participant::topic(const std::string& name, fdds::TypeSupport type) {
  if (auto it = topics_.find(name); it != topics_.end()) return it->second;
  const std::string type_name = type.get_type_name();
  if (participant_->find_type(type_name).empty() &&
      type.register_type(participant_) != ReturnCode_t::RETCODE_OK) {
    throw DdsError("cannot register type " + type_name);
  }
  fdds::Topic* t = participant_->create_topic(name, type_name, fdds::TOPIC_QOS_DEFAULT);
  if (t == nullptr) throw DdsError("cannot create topic " + name);
  topics_[name] = t;
  return t;
}

fdds::DataWriter* Participant::writer(fdds::Topic* t, const std::string& profile,
                                      fdds::DataWriterListener* listener,
                                      const fdds::StatusMask& mask) {
  return adopt(publisher_->create_datawriter_with_profile(t, profile, listener, mask), t, profile);
}

fdds::DataWriter* Participant::writer(fdds::Topic* t, const std::string& profile,
                                      std::int32_t ownership_strength) {
  fdds::DataWriterQos qos;
  if (publisher_->get_datawriter_qos_from_profile(profile, qos) != ReturnCode_t::RETCODE_OK) {
    throw DdsError("no writer profile " + profile + " for " + t->get_name());
  }
  qos.ownership_strength().value = static_cast<std::uint32_t>(ownership_strength);
  return adopt(publisher_->create_datawriter(t, qos), t, profile);
}

fdds::DataWriter* Participant::adopt(fdds::DataWriter* w, fdds::Topic* t,
                                     const std::string& profile) {
  if (w == nullptr) {
    throw DdsError("cannot create writer of " + t->get_name() + " from profile " + profile);
  }
  writers_.push_back(w);
  if (w->get_qos().liveliness().kind == fdds::MANUAL_BY_TOPIC_LIVELINESS_QOS) assertLiveliness(w);
  return w;
}

void Participant::assertLiveliness(fdds::DataWriter* w) {
  const auto& liveliness = w->get_qos().liveliness();
  const auto period = std::chrono::nanoseconds(liveliness.announcement_period.to_ns());
  if (period <= std::chrono::nanoseconds::zero() ||
      period >= std::chrono::nanoseconds(liveliness.lease_duration.to_ns())) {
    throw DdsError("writer of " + w->get_topic()->get_name() +
                   ": MANUAL_BY_TOPIC liveliness needs 0 < announcement_period < lease_duration");
  }
  std::lock_guard lock(asserted_mutex_);
  asserted_.push_back(w);
  if (assert_period_ == std::chrono::nanoseconds::zero() || period < assert_period_)
    assert_period_ = period;
  if (asserter_.joinable()) return;
  asserter_ = std::thread([this] {
    std::unique_lock held(asserted_mutex_);
    while (!asserted_wake_.wait_for(held, assert_period_, [this] { return asserting_stops_; })) {
      for (fdds::DataWriter* writer : asserted_) writer->assert_liveliness();
    }
  });
}

void Participant::stopAsserting() {
  {
    std::lock_guard lock(asserted_mutex_);
    asserting_stops_ = true;
  }
  asserted_wake_.notify_all();
  if (asserter_.joinable()) asserter_.join();
}

fdds::DataReader* Participant::reader(fdds::TopicDescription* t, const std::string& profile,
                                      fdds::DataReaderListener* listener,
                                      const fdds::StatusMask& mask) {
  fdds::DataReader* r = subscriber_->create_datareader_with_profile(t, profile, listener, mask);
  if (r == nullptr) {
    throw DdsError("cannot create reader of " + t->get_name() + " from profile " + profile);
  }
  return r;
}

void requireInstances(fdds::DataWriter* writer, const std::string& profile, std::size_t robots) {
  const std::int32_t limit = writer->get_qos().resource_limits().max_instances;
  if (limit > 0 && robots > static_cast<std::size_t>(limit)) {
    throw DdsError(std::to_string(robots) +
                   " robots exceed max_instances = " + std::to_string(limit) + " of the " +
                   writer->get_topic()->get_name() + " writer (profile " + profile +
                   "): serve fewer robots per process or " + "raise the limit in the profile");
  }
}

void logRejectedSamples(fdds::DataReader* reader, const fdds::SampleRejectedStatus& status) {
  static std::mutex mutex;
  static std::map<fdds::DataReader*, std::chrono::steady_clock::time_point> last;
  const auto now = std::chrono::steady_clock::now();
  {
    std::lock_guard lock(mutex);
    auto [it, first] = last.try_emplace(reader, now);
    if (!first && now - it->second < std::chrono::seconds(1)) return;
    it->second = now;
  }
  const auto& limits = reader->get_qos().resource_limits();
  std::string limit = "a resource limit";
  switch (status.last_reason) {
    case fdds::REJECTED_BY_INSTANCES_LIMIT:
      limit = "max_instances = " + std::to_string(limits.max_instances);
      break;
    case fdds::REJECTED_BY_SAMPLES_LIMIT:
      limit = "max_samples = " + std::to_string(limits.max_samples);
      break;
    case fdds::REJECTED_BY_SAMPLES_PER_INSTANCE_LIMIT:
      limit = "max_samples_per_instance = " + std::to_string(limits.max_samples_per_instance);
      break;
    default:
      break;
  }
  spdlog::error(
      "{} reader rejected {} sample(s) so far: {} reached (the profile's resource "
      "limits are smaller than this fleet)",
      reader->get_topicdescription()->get_name(), status.total_count, limit);
}

namespace {

template <class Count>
bool waitUntil(Count count_now, int count, std::chrono::milliseconds timeout,
               const std::function<bool()>& keep_waiting) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (count_now() < count) {
    if (!keep_waiting() || std::chrono::steady_clock::now() > deadline) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  return true;
}

}  // namespace

int matchedReaders(fdds::DataWriter* writer) {
  fdds::PublicationMatchedStatus s;
  writer->get_publication_matched_status(s);
  return s.current_count;
}

bool waitForReaders(fdds::DataWriter* writer, int count, std::chrono::milliseconds timeout,
                    const std::function<bool()>& keep_waiting) {
  return waitUntil([writer] { return matchedReaders(writer); }, count, timeout, keep_waiting);
}

bool waitForReaders(std::initializer_list<fdds::DataWriter*> writers, int count,
                    std::chrono::milliseconds timeout, const std::function<bool()>& keep_waiting) {
  return waitUntil(
      [writers] {
        int n = 0;
        for (fdds::DataWriter* w : writers) n += w != nullptr ? matchedReaders(w) : 0;
        return n;
      },
      count, timeout, keep_waiting);
}

bool waitForWriters(fdds::DataReader* reader, int count, std::chrono::milliseconds timeout,
                    const std::function<bool()>& keep_waiting) {
  return waitUntil(
      [reader] {
        fdds::SubscriptionMatchedStatus s;
        reader->get_subscription_matched_status(s);
        return s.current_count;
      },
      count, timeout, keep_waiting);
}

QosProfiles qosProfiles(bool realtime) {
  QosProfiles q;
  if (realtime) {
    q.control_writer = "realtime_control_writer";
    q.control_reader = "realtime_control_reader";
    q.torque_writer = "realtime_torque_writer";
    q.torque_reader = "realtime_torque_reader";
    q.reference_writer = "realtime_reference_writer";
    q.reference_reader = "realtime_reference_reader";
    q.stream_writer = "realtime_writer";
    q.stream_reader = "realtime_reader";
    q.observer_reader = "realtime_observer_reader";
    q.control_observer_reader = "realtime_control_observer_reader";
    q.torque_observer_reader = "realtime_torque_observer_reader";
  } else {
    q.control_writer = q.reference_writer = q.stream_writer = "lockstep_writer";
    q.control_reader = q.reference_reader = q.stream_reader = "lockstep_reader";
    q.torque_writer = "lockstep_writer";  // SHARED: localhost.xml, the realtime torque profiles
    q.torque_reader = "lockstep_reader";
    q.observer_reader = q.control_observer_reader = q.torque_observer_reader = "lockstep_reader";
    q.batched = true;
    q.batch_writer = "lockstep_batch_writer";
    q.batch_reader = "lockstep_batch_reader";
  }
  return q;
}

}  // namespace nadc::dds
