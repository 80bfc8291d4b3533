// `nadc topics`: the topics of the running system, their types and their publishers
// (discovered through DDS built-in discovery; processes named from the GUID's process id).
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <fstream>
#include <iostream>
#include <map>
#include <mutex>
#include <set>
#include <sstream>

#include "commands.hpp"
#include "dds_client.hpp"

namespace nadc::cli {

namespace {

namespace rtps = eprosima::fastrtps::rtps;

struct TopicsOptions {
  DdsClientOptions dds;
  double wait_s{2.0};
};

struct Endpoints {
  std::string type;
  std::map<std::string, std::set<std::string>> writers;  ///< participant → writer GUIDs
  std::set<std::string> readers;
};

/// "nadc-plant (pid 123)" from the process id a participant announces (Fast DDS's
/// fastdds.physical_data.process property), named from /proc when it runs on this host.
std::string processName(const std::string& pid) {
  if (pid.empty()) return "? (process not announced)";
  std::ifstream comm("/proc/" + pid + "/comm");
  std::string name;
  if (!std::getline(comm, name) || name.empty()) name = "?";
  return name + " (pid " + pid + ")";
}

std::string guidText(const rtps::GUID_t& g) {
  std::ostringstream s;
  s << g;
  return s.str();
}

class Discovery : public eprosima::fastdds::dds::DomainParticipantListener {
 public:
  void on_participant_discovery(eprosima::fastdds::dds::DomainParticipant*,
                                rtps::ParticipantDiscoveryInfo&& info) override {
    std::lock_guard lock(mutex_);
    std::ostringstream prefix;
    prefix << info.info.m_guid.guidPrefix;
    for (auto it = info.info.m_properties.begin(); it != info.info.m_properties.end(); ++it) {
      if (it->first() == eprosima::fastdds::dds::parameter_policy_physical_data_process) {
        pids_[prefix.str()] = it->second();
      }
    }
  }
  void on_publisher_discovery(eprosima::fastdds::dds::DomainParticipant*,
                              rtps::WriterDiscoveryInfo&& info) override {
    std::lock_guard lock(mutex_);
    Endpoints& e = topics_[info.info.topicName().to_string()];
    e.type = info.info.typeName().to_string();
    // Keyed by participant (GUID prefix), named at print time: the participant's own
    // announcement may arrive after its writers'.
    std::ostringstream prefix;
    prefix << info.info.guid().guidPrefix;
    const std::string process = prefix.str();
    if (info.status == rtps::WriterDiscoveryInfo::DISCOVERED_WRITER) {
      e.writers[process].insert(guidText(info.info.guid()));
    } else if (info.status == rtps::WriterDiscoveryInfo::REMOVED_WRITER) {
      e.writers[process].erase(guidText(info.info.guid()));
      if (e.writers[process].empty()) e.writers.erase(process);
    }
  }
  void on_subscriber_discovery(eprosima::fastdds::dds::DomainParticipant*,
                               rtps::ReaderDiscoveryInfo&& info) override {
    std::lock_guard lock(mutex_);
    Endpoints& e = topics_[info.info.topicName().to_string()];
    if (e.type.empty()) e.type = info.info.typeName().to_string();
    const std::string guid = guidText(info.info.guid());
    if (info.status == rtps::ReaderDiscoveryInfo::DISCOVERED_READER) e.readers.insert(guid);
    if (info.status == rtps::ReaderDiscoveryInfo::REMOVED_READER) e.readers.erase(guid);
  }
  std::map<std::string, Endpoints> topics() const {
    std::lock_guard lock(mutex_);
    return topics_;
  }
  std::string processOf(const std::string& prefix) const {
    std::lock_guard lock(mutex_);
    const auto it = pids_.find(prefix);
    return processName(it == pids_.end() ? std::string() : it->second);
  }

 private:
  mutable std::mutex mutex_;
  std::map<std::string, Endpoints> topics_;
  std::map<std::string, std::string> pids_;  ///< GUID prefix → announced process id
};

int runTopics(const TopicsOptions& o) {
  installInterruptHandler();
  Discovery discovery;
  // The listener from the participant's creation on (discovery callbacks only): set after it,
  // a participant discovered in between was never named ("? (process not announced)", a
  // clients_system_test failure here).
  auto participant = o.dds.participant("topics", &discovery);
  std::cerr << "discovering for " << o.wait_s << " s on domain " << o.dds.domain << " …\n";
  sleepUnlessInterrupted(std::chrono::milliseconds(static_cast<long>(o.wait_s * 1000)));
  const auto topics = discovery.topics();
  if (topics.empty()) {
    participant.reset();
    std::cerr << "nadc topics: nothing on domain " << o.dds.domain
              << " (is the system running there?)\n";
    return 1;
  }
  for (const auto& [name, e] : topics) {
    std::cout << name << "  [" << e.type << "]  " << e.readers.size() << " subscriber"
              << (e.readers.size() == 1 ? "" : "s") << '\n';
    if (e.writers.empty()) std::cout << "    publishers: none\n";
    for (const auto& [prefix, guids] : e.writers) {
      std::cout << "    publisher: " << discovery.processOf(prefix);
      if (guids.size() > 1) std::cout << " x" << guids.size();
      std::cout << '\n';
    }
  }
  participant.reset();
  return 0;
}

}  // namespace

void addTopicsCommand(CLI::App& app, Action& action) {
  auto o = std::make_shared<TopicsOptions>();
  CLI::App* c = app.add_subcommand("topics", "Topics, types and publishers of the running system");
  c->add_option("--wait", o->wait_s, "seconds of discovery")
      ->check(CLI::Range(0.1, 600.0))
      ->capture_default_str();
  o->dds.addTo(*c);
  c->footer("Example: nadc topics --domain 7");
  c->callback([o, &action] { action = [o] { return runTopics(*o); }; });
}

}  // namespace nadc::cli
