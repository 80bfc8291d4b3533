#include "dds_client.hpp"

#include <csignal>
#include <thread>

namespace nadc::cli {

namespace {
volatile std::sig_atomic_t g_stop = 0;
extern "C" void onStopSignal(int) { g_stop = 1; }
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

std::unique_ptr<dds::Participant> DdsClientOptions::participant(const std::string& name) const {
  return std::make_unique<dds::Participant>(dds::resolveProfileFile(profile), domain, name);
}

void installInterruptHandler() {
  std::signal(SIGINT, onStopSignal);
  std::signal(SIGTERM, onStopSignal);
}

bool interrupted() { return g_stop != 0; }

bool sleepUnlessInterrupted(std::chrono::milliseconds d) {
  const auto end = std::chrono::steady_clock::now() + d;
  while (std::chrono::steady_clock::now() < end) {
    if (interrupted()) return false;
    std::this_thread::sleep_for(std::min(d, std::chrono::milliseconds(20)));
  }
  return !interrupted();
}

}  // namespace nadc::cli
