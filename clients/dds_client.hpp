#pragma once
// What the DDS client commands (echo, hz, topics, record, health, inject, plan) share: the
// --domain and --profile options, one participant from the XML profile, and Ctrl-C.
#include <CLI/CLI.hpp>
#include <chrono>
#include <memory>
#include <string>

#include "nadc/dds/participant.hpp"

namespace nadc::cli {

struct DdsClientOptions {
  int domain{0};
  std::string profile;

  void addTo(CLI::App& command);
  /// A participant created from the profile (loopback-only by default).
  std::unique_ptr<dds::Participant> participant(const std::string& name) const;
};

/// SIGINT/SIGTERM set a flag instead of killing the process (so files are closed properly).
void installInterruptHandler();
bool interrupted();
/// Sleeps up to `d`, returning early (false) when interrupted.
bool sleepUnlessInterrupted(std::chrono::milliseconds d);

}  // namespace nadc::cli
