#include "nadc/dds/service.hpp"

#include <pthread.h>
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <fastdds/dds/log/Log.hpp>
#include <thread>

#include "nadc/common/scenario_file.hpp"
#include "nadc/dds/participant.hpp"

namespace nadc::dds {

void ServiceOptions::addTo(CLI::App& app, bool with_robot_id, int default_wait_readers) {
  wait_readers = default_wait_readers;
  app.add_option("--scenario", scenario_file, "scenario YAML file (default: the paper's)")
      ->check(CLI::ExistingFile);
  app.add_option("--set", overrides, "override one scenario key, e.g. --set controller.kd=0.3")
      ->type_name("KEY=VALUE");
  if (with_robot_id) {
    app.add_option("--robot-id", robot_id, "robot id (>= 1)")
        ->check(CLI::Range(1u, 1000000u))
        ->capture_default_str();
  }
  app.add_option("--domain", domain, "DDS domain id")
      ->check(CLI::Range(0, 232))
      ->capture_default_str();
  app.add_option("--profile", profile,
                 "Fast DDS XML profile file (default: deploy/profiles/localhost.xml)")
      ->check(CLI::ExistingFile);
  app.add_option("--mode", mode, "lockstep or realtime (default: the scenario's timing.mode)")
      ->check(CLI::IsMember({"lockstep", "realtime"}));
  app.add_option("--wait-readers", wait_readers,
                 "lockstep: matched readers each writer waits for before the first sample")
      ->check(CLI::Range(0, 1000))
      ->capture_default_str();
  app.add_option("--log-level", log_level, "trace, debug, info, warn, error, off")
      ->check(CLI::IsMember({"trace", "debug", "info", "warn", "error", "off"}))
      ->capture_default_str();
}

Scenario ServiceOptions::loadScenario() const {
  std::vector<std::string> all = overrides;
  if (!mode.empty()) all.push_back("timing.mode=" + mode);
  return nadc::loadScenario(scenario_file, all);
}

void setupLogging(const std::string& name, const std::string& level) {
  auto logger = spdlog::stderr_color_mt(name);
  logger->set_pattern("[%H:%M:%S.%e] [%n] [%^%l%$] %v");
  logger->set_level(spdlog::level::from_str(level));
  spdlog::set_default_logger(logger);
}

std::int64_t steadyNowNs() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

int serviceMain(int argc, char** argv, CLI::App& cli, const ServiceOptions& options,
                const std::string& name, const std::function<std::unique_ptr<Service>()>& make) {
  try {
    cli.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return cli.exit(e);
  }
  setupLogging(name, options.log_level);

  // Block the stop signals in every thread (DDS threads inherit the mask); one thread waits
  // for them with sigwait and calls stop() outside signal context.
  sigset_t stop_signals;
  sigemptyset(&stop_signals);
  sigaddset(&stop_signals, SIGINT);
  sigaddset(&stop_signals, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &stop_signals, nullptr);

  std::unique_ptr<Service> service;
  try {
    service = make();
  } catch (const ConfigError& e) {
    spdlog::error("configuration: {}", e.what());
    return 2;
  } catch (const std::exception& e) {
    spdlog::error("start-up failed: {}", e.what());
    return 1;
  }

  std::atomic<bool> finished{false};
  std::thread signal_thread([&] {
    int sig = 0;
    while (sigwait(&stop_signals, &sig) == 0) {
      if (finished.load()) return;
      spdlog::info("signal {}: stopping", sig);
      service->stop();
    }
  });

  int code = 0;
  try {
    service->run();
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    code = 1;
  }
  finished.store(true);
  pthread_kill(signal_thread.native_handle(), SIGTERM);  // wake the sigwait thread
  signal_thread.join();
  service.reset();  // deletes every DDS entity (and with them their shared-memory segments)
  spdlog::info("exit {}", code);
  // Under load Fast DDS 2.9's static teardown after main() was seen to hang for seconds
  // (a child SIGKILLed after logging "exit 0"). Everything this process owns in DDS is
  // deleted above, so stop Fast DDS's log thread, flush ours, and leave without running
  // static destructors.
  eprosima::fastdds::dds::Log::KillThread();
  spdlog::shutdown();
  std::fflush(nullptr);
  std::_Exit(code);
}

}  // namespace nadc::dds
