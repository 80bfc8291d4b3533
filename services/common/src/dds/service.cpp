#include "nadc/dds/service.hpp"

#include <pthread.h>
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/sinks/stdout_sinks.h>
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <fastdds/dds/log/Log.hpp>
#include <iostream>
#include <memory>
#include <mutex>
#include <thread>

#include "nadc/common/scenario_file.hpp"
#include "nadc/dds/participant.hpp"
#include "nadc/scenario/robot_set.hpp"

namespace nadc::dds {

void ServiceOptions::addTo(CLI::App& app, bool with_robot_id, int default_wait_readers) {
  wait_readers = default_wait_readers;
  app.add_option("--scenario", scenario_file, kScenarioOptionHelp)->check(CLI::ExistingFile);
  app.add_option("--set", overrides, "override one scenario key, e.g. --set controller.kd=0.3")
      ->type_name("KEY=VALUE");
  if (with_robot_id) {
    auto* one = app.add_option("--robot-id", robot_id, "robot id (>= 1)")
                    ->check(CLI::Range(1u, kMaxRobotId))
                    ->capture_default_str();
    app.add_option("--robots", robots,
                   "the robots this process serves, e.g. 1-200 or 1,3,10-12 (instead of "
                   "--robot-id); at most the max_instances of the profile's writers")
        ->type_name("SET")
        ->excludes(one);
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

std::vector<std::uint32_t> ServiceOptions::robotIds() const {
  if (robots.empty()) return {robot_id};
  std::string why;
  // The profile's max_instances is the real limit (checked when the writers exist); this one
  // only bounds what a typo could allocate.
  auto ids = parseRobotSet(robots, kMaxRobotId, why);
  if (!ids) throw ConfigError("--robots: " + why);
  return *ids;
}

namespace {

/// Fast DDS's own log lines, on stderr like ours, coloured only when `color`.
class FastDdsLogLines : public eprosima::fastdds::dds::LogConsumer {
 public:
  explicit FastDdsLogLines(bool color) : color_(color) {}
  void Consume(const eprosima::fastdds::dds::Log::Entry& entry) override {
    print_timestamp(std::cerr, entry, color_);
    print_header(std::cerr, entry, color_);
    print_message(std::cerr, entry, color_);
    print_context(std::cerr, entry, color_);
    print_new_line(std::cerr, color_);
  }

 private:
  bool color_;
};

}  // namespace

void setupLogging(const std::string& name, const std::string& level) {
  // Colour only on a terminal: `nadc up` and containers send stderr to files and pipes.
  const bool color = ::isatty(STDERR_FILENO) != 0;
  auto logger = color ? spdlog::stderr_color_mt(name) : spdlog::stderr_logger_mt(name);
  logger->set_pattern(color ? "[%H:%M:%S.%e] [%n] [%^%l%$] %v" : "[%H:%M:%S.%e] [%n] [%l] %v");
  logger->set_level(spdlog::level::from_str(level));
  spdlog::set_default_logger(logger);
  eprosima::fastdds::dds::Log::ClearConsumers();
  eprosima::fastdds::dds::Log::RegisterConsumer(std::make_unique<FastDdsLogLines>(color));
}

std::int64_t steadyNowNs() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

namespace {

/// Ends the process with `code` (logging why) if the DDS teardown takes longer than
/// kTeardownLimit: measured teardowns take 2-30 ms (README of tests/integration/shutdown_stats.sh).
class TeardownWatchdog {
 public:
  static constexpr std::chrono::milliseconds kTeardownLimit{2000};

  TeardownWatchdog(const std::string& name, int code)
      : thread_([this, name, code] {
          std::unique_lock lock(mutex_);
          if (wake_.wait_for(lock, kTeardownLimit, [this] { return done_; })) return;
          std::cerr << "[" << name << "] DDS teardown did not finish within "
                    << kTeardownLimit.count() << " ms (a Fast DDS shutdown stall); exit " << code
                    << " without it" << std::endl;
          std::_Exit(code);
        }) {}
  ~TeardownWatchdog() { done(); }
  TeardownWatchdog(const TeardownWatchdog&) = delete;
  TeardownWatchdog& operator=(const TeardownWatchdog&) = delete;

  void done() {
    {
      std::lock_guard lock(mutex_);
      done_ = true;
    }
    wake_.notify_all();
    if (thread_.joinable()) thread_.join();
  }

 private:
  std::mutex mutex_;
  std::condition_variable wake_;
  bool done_{false};
  std::thread thread_;
};

}  // namespace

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
  } catch (const ConfigError& e) {  // found once running, e.g. a robot another process has
    spdlog::error("configuration: {}", e.what());
    code = 2;
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    code = 1;
  }
  finished.store(true);
  pthread_kill(signal_thread.native_handle(), SIGTERM);  // wake the sigwait thread
  signal_thread.join();
  // What a clean stop must do (the controller's checkpoint) is done in run(). The teardown
  // has a bound: Participant works around the Fast DDS 2.9.1 writer-deletion stall (PR
  // #4076, participant.cpp); should another one appear, the service says so and leaves with
  // its code instead of hanging until `nadc up` SIGKILLs it with its log cut off.
  TeardownWatchdog watchdog(name, code);
  service.reset();  // deletes every DDS entity (and with them their shared-memory segments)
  watchdog.done();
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
