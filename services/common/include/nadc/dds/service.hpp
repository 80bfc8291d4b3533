#pragma once
// What every nadc service shares: the command-line options, logging setup, and a main() that
// maps SIGINT/SIGTERM to Service::stop() and reports errors with an exit code.
#include <CLI/CLI.hpp>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "nadc/scenario/scenario.hpp"

namespace nadc::dds {

struct ServiceOptions {
  std::string scenario_file;
  std::vector<std::string> overrides;
  std::uint32_t robot_id{1};
  std::string robots;  ///< --robots SET (robot_set.hpp); empty: the one robot of --robot-id
  int domain{0};
  std::string profile;
  std::string mode;  ///< empty: the scenario's timing.mode
  std::string log_level{"info"};
  int wait_readers{1};  ///< readers each writer waits for before the first sample (lockstep)

  /// Adds the common options; `with_robot_id` for the per-robot services.
  void addTo(CLI::App& app, bool with_robot_id, int default_wait_readers);
  /// The scenario after file, --set and --mode (throws ConfigError).
  Scenario loadScenario() const;
  /// The robots this process serves: --robots, else --robot-id (throws ConfigError).
  std::vector<std::uint32_t> robotIds() const;
};

/// A service: constructor sets up everything or throws; run() blocks until stop() or until
/// its work ends; stop() may be called from another thread at any time.
class Service {
 public:
  virtual ~Service() = default;
  virtual void run() = 0;
  virtual void stop() = 0;
};

/// Parses `cli`, sets up logging, blocks SIGINT/SIGTERM (a dedicated thread turns them into
/// stop()), builds the service with `make` and runs it. Exit codes: 0 clean, 2 bad
/// configuration, 1 any other error.
int serviceMain(int argc, char** argv, CLI::App& cli, const ServiceOptions& options,
                const std::string& name, const std::function<std::unique_ptr<Service>()>& make);

/// spdlog's default logger named after the service, on stderr, at `level`.
void setupLogging(const std::string& name, const std::string& level);

/// Monotonic time in nanoseconds (for send stamps and ages).
std::int64_t steadyNowNs();

}  // namespace nadc::dds
