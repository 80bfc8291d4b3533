// `nadc up`: the whole system over loopback DDS — plant, controller, planner, monitor as four
// child processes for any number of robots, every topic recorded, the same outputs as `nadc sim`.
#include <signal.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <csignal>
#include <filesystem>
#include <iostream>
#include <optional>
#include <thread>
#include <vector>

#include "child_processes.hpp"
#include "commands.hpp"
#include "fleet_outputs.hpp"
#include "nadc/common/scenario_file.hpp"
#include "nadc/record/statistics.hpp"
#include "nadc/scenario/robot_set.hpp"
#include "run_outputs.hpp"
#include "run_recorder.hpp"
#include "scenario_options.hpp"

namespace nadc::cli {

namespace {

volatile std::sig_atomic_t g_interrupted = 0;
extern "C" void onInterrupt(int) { g_interrupted = 1; }

struct UpOptions {
  ScenarioOptions scenario;
  std::string mode{"lockstep"};
  int robots{1};
  int controllers{1};   ///< controller shards
  int threads{1};       ///< each controller's --threads
  bool standby{false};  ///< a hot standby beside each controller (README "Hot standby")
  int domain{0};
  std::string profile;
  bool quiet{false};
};

std::string formatDouble(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

/// The scenario arguments every service gets (so all of them load the same scenario).
std::vector<std::string> scenarioArgs(const UpOptions& o) {
  std::vector<std::string> a;
  if (!o.scenario.scenario_file.empty())
    a.insert(a.end(), {"--scenario", o.scenario.scenario_file});
  for (const std::string& s : o.scenario.overrides) a.insert(a.end(), {"--set", s});
  if (o.scenario.seed) a.insert(a.end(), {"--set", "seed=" + std::to_string(*o.scenario.seed)});
  if (o.scenario.duration_s) {
    a.insert(a.end(), {"--set", "timing.duration_s=" + formatDouble(*o.scenario.duration_s)});
  }
  if (o.scenario.deterministic) a.insert(a.end(), {"--set", "deterministic=true"});
  a.insert(a.end(), {"--mode", o.mode, "--domain", std::to_string(o.domain)});
  if (!o.profile.empty()) a.insert(a.end(), {"--profile", o.profile});
  return a;
}

struct RunResult {
  std::map<std::uint32_t, std::vector<TraceRow>> traces;
  double wall_s{0};
  LatencyStats latency;
};

/// One system run with one controller kind; throws std::runtime_error when a service fails.
RunResult runSystem(const UpOptions& o, const Scenario& scenario, ControllerKind kind,
                    const std::string& log_dir) {
  const bool realtime = o.mode == "realtime";
  std::vector<std::uint32_t> ids;
  for (int i = 1; i <= o.robots; ++i) ids.push_back(static_cast<std::uint32_t>(i));
  const std::string profile = dds::resolveProfileFile(o.profile);
  // Before the services: it sees all.
  RunRecorder recorder(profile, o.domain, realtime, ids, scenario.diagnostics.every_n_steps);

  const std::string bin = executableDirectory();
  const std::vector<std::string> common = scenarioArgs(o);
  const auto logFile = [&](const std::string& name) {
    return log_dir.empty() ? std::string() : log_dir + "/" + name + ".log";
  };
  const std::string log_level = log_dir.empty() ? "warn" : "info";
  const auto spec = [&](const std::string& name, const std::string& exe,
                        std::vector<std::string> extra) {
    ChildSpec s{name, bin + "/" + exe, common, logFile(name)};
    s.args.insert(s.args.end(), extra.begin(), extra.end());
    s.args.insert(s.args.end(), {"--log-level", log_level});
    return s;
  };
  ChildProcesses children;
  // One process per role, whatever the number of robots: nadc-plant simulates them all,
  // nadc-planner plans for them all, the controller and the monitor serve every robot they see.
  // Readers each writer waits for before step 0 (lockstep QoS is transient-local, so these
  // waits only make the start clean, nothing depends on them): RobotState: the controllers,
  // planner, monitor, recorder; Reference: the controllers, monitor, recorder; WheelTorque
  // besides the plant: monitor, recorder; diagnostics: monitor, recorder.
  const std::string robots = "1-" + std::to_string(o.robots);
  children.start(spec("nadc-monitor", "nadc-monitor", {}));
  const int controller_processes = o.controllers * (o.standby ? 2 : 1);
  for (int i = 0; i < controller_processes; ++i) {
    const int shard = i % o.controllers;
    const bool standby = i >= o.controllers;
    std::vector<std::string> args{
        "--controller", controllerName(kind),     "--wait-readers", "2", "--torque-observers", "2",
        "--threads",    std::to_string(o.threads)};
    std::string name = standby ? "nadc-controller-standby" : "nadc-controller";
    if (o.controllers > 1) {
      args.insert(args.end(),
                  {"--shard", std::to_string(shard) + "/" + std::to_string(o.controllers)});
      name += "-shard" + std::to_string(shard);
    }
    if (standby) args.emplace_back("--standby");
    children.start(spec(name, "nadc-controller", args));
  }
  const std::string reference_readers = std::to_string(controller_processes + 2);
  const std::string state_readers = std::to_string(controller_processes + 3);
  children.start(spec("nadc-planner", "nadc-planner",
                      {"--robots", robots, "--wait-readers", reference_readers}));
  children.start(
      spec("nadc-plant", "nadc-plant", {"--robots", robots, "--wait-readers", state_readers}));

  const long n = scenario.steps();
  const auto start = std::chrono::steady_clock::now();
  // Lockstep ends when every row is recorded; realtime after the duration plus a margin. The
  // margin: start-up, and 5 ms per robot-step (lockstep runs take well under 1 ms each).
  const double limit_s = (realtime ? scenario.timing.duration_s : 0.0) + 60.0 +
                         0.005 * static_cast<double>(n) * static_cast<double>(o.robots);
  auto last_print = start;
  // Realtime: once every plant is done, what has not arrived 1 s later is reported missing.
  // The recorder reads realtime topics best effort: a plant is done when its last state came,
  // or when no state has come for 2 s (a realtime plant sends one every period until its end).
  std::optional<std::chrono::steady_clock::time_point> plants_done;
  while (!recorder.complete(n)) {
    if (realtime && !plants_done && (recorder.plantsDone(n) || recorder.stateSilenceS() > 2.0)) {
      plants_done = std::chrono::steady_clock::now();
    }
    if (plants_done && std::chrono::steady_clock::now() - *plants_done > std::chrono::seconds(1)) {
      break;
    }
    if (g_interrupted) throw std::runtime_error("interrupted; services stopped");
    if (auto ended = children.reapEnded()) {
      const auto others = children.stopAll();
      throw std::runtime_error("a service ended before the run was complete: " + *ended);
    }
    const auto now = std::chrono::steady_clock::now();
    if (std::chrono::duration<double>(now - start).count() > limit_s) {
      throw std::runtime_error("the run did not complete within " + formatDouble(limit_s) +
                               " s (services stopped)");
    }
    if (!o.quiet && now - last_print > std::chrono::milliseconds(500)) {
      last_print = now;
      for (const auto& [id, p] : recorder.progress()) {
        std::printf("  [%s] robot %u  t = %7.2f s  |e| = %.4f  |i| = %.3f N·m%s\n",
                    controllerName(kind), id, p.t_s, p.tracking_error, p.innovation_norm_Nm,
                    p.stale_intervals ? "  (stale commands!)" : "");
      }
      std::fflush(stdout);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(realtime ? 50 : 2));
  }
  RunResult result;
  result.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const auto bad = children.stopAll();
  for (const std::string& b : bad) std::cerr << "nadc up: warning: " << b << '\n';
  for (std::uint32_t id : ids) {
    long missing = 0;
    result.traces[id] = recorder.trace(id, scenario, n, missing);
    if (missing > 0) std::cerr << "nadc up: robot " << id << ": " << missing << " rows missing\n";
  }
  for (const auto& [id, p] : recorder.progress()) {
    if (p.stale_intervals || p.late_commands) {
      std::cout << "robot " << id << ": " << p.stale_intervals << " stale intervals, "
                << p.late_commands << " late commands\n";
    }
  }
  result.latency = recorder.latency();
  return result;
}

}  // namespace

void addUpCommand(CLI::App& app, Action& action) {
  auto o = std::make_shared<UpOptions>();
  CLI::App* c = app.add_subcommand(
      "up", "Run the whole system: plant, controller, planner, monitor over loopback DDS");
  c->footer(
      "Example: nadc up --controller both --out results/\n"
      "Run DDS only where loopback is the only network, e.g. under "
      "tests/support/netns_run.sh.");
  o->scenario.addTo(*c);
  c->add_option("--mode", o->mode, "lockstep (bit-exact, as fast as possible) or realtime")
      ->check(CLI::IsMember({"lockstep", "realtime"}))
      ->capture_default_str();
  c->add_option("--robots", o->robots,
                "number of robots (ids 1..N), simulated by one plant process and planned by one "
                "planner process")
      ->check(CLI::Range(1, 1000))
      ->capture_default_str();
  c->add_option("--controllers", o->controllers,
                "controller shards: controller I serves the robots with robot_id mod K = I")
      ->check(CLI::Range(1, static_cast<int>(kMaxShards)))
      ->capture_default_str();
  c->add_option("--threads", o->threads,
                "each controller steps its robots on K threads (nadc-controller --threads)")
      ->type_name("K")
      ->check(CLI::Range(1, 64))
      ->capture_default_str();
  c->add_flag("--standby", o->standby,
              "a hot standby beside each controller (nadc-controller --standby): the plant "
              "applies the primary's commands while it is alive, the standby's after")
      ->capture_default_str();
  c->add_option("--domain", o->domain, "DDS domain id")
      ->check(CLI::Range(0, 232))
      ->capture_default_str();
  c->add_option("--profile", o->profile, "Fast DDS XML profile (default: localhost.xml)")
      ->check(CLI::ExistingFile);
  c->add_flag("--quiet", o->quiet, "no live progress");
  c->callback([o, &action] {
    action = [o] {
      Scenario scenario = o->scenario.load();
      applyScenarioOverride(scenario, "timing.mode=" + o->mode);
      if (o->standby && scenario.timing.mode != TimingMode::kRealtime) {
        throw ConfigError(
            "--standby needs --mode realtime: in lockstep the plant waits for each step's command "
            "whoever sends it (WheelTorque is SHARED there), so a standby has nothing to stand by "
            "for");
      }
      std::signal(SIGINT, onInterrupt);
      std::signal(SIGTERM, onInterrupt);
      if (!o->quiet) std::cout << "scenario " << o->scenario.sourceName() << '\n';
      std::string log_dir;
      if (!o->scenario.out_dir.empty()) {
        log_dir = o->scenario.out_dir + "/logs";
        std::filesystem::create_directories(log_dir);
      }
      FleetTraces by_robot;
      const std::vector<ControllerKind> kinds = o->scenario.controllers();
      for (std::size_t i = 0; i < kinds.size(); ++i) {
        const ControllerKind kind = kinds[i];
        if (kinds.size() > 1 && !o->quiet) {
          // One controller service runs one law: each law gets a system of its own, one after
          // the other (same scenario, same seed), so a realtime `both` takes twice the time.
          std::cout << "run " << i + 1 << " of " << kinds.size() << ": starting the whole system ("
                    << o->robots << " robot(s)) with the " << controllerName(kind) << " controller"
                    << (i > 0 ? " (the previous system was stopped)" : "") << '\n'
                    << std::flush;
        }
        RunResult r = runSystem(*o, scenario, kind, log_dir);
        // The robots run side by side: the simulated time per wall second is that of one robot.
        std::cout << "ran " << scenario.timing.duration_s << " s x " << o->robots
                  << " robot(s) with the " << controllerName(kind) << " controller over DDS ("
                  << o->mode << ") in " << r.wall_s << " s wall ("
                  << scenario.timing.duration_s / r.wall_s << "x real time)\n";
        if (!r.latency.round_trip_us.empty()) {
          std::cout << "state -> torque round trip: p50 "
                    << nearestRankQuantile(r.latency.round_trip_us, 0.5) << " us, p99 "
                    << nearestRankQuantile(r.latency.round_trip_us, 0.99) << " us ("
                    << r.latency.round_trip_us.size() << " samples)\n";
        }
        for (auto& [id, rows] : r.traces) by_robot[id][controllerName(kind)] = std::move(rows);
      }
      if (o->robots == 1) {
        printResults(std::cout, by_robot.begin()->second, scenario);
      } else {
        // A few robots: each one's table; a fleet: the distribution over its robots.
        if (o->robots <= 10) {
          for (const auto& [id, traces] : by_robot) {
            std::cout << "robot " << id << ":\n";
            printResults(std::cout, traces, scenario);
          }
        }
        printFleetSummary(std::cout, by_robot, scenario);
      }
      if (!o->scenario.out_dir.empty())
        writeOutputs(std::cout, o->scenario.out_dir, by_robot, scenario, o->scenario.robot_figures);
      return g_interrupted ? 130 : 0;
    };
  });
}

}  // namespace nadc::cli
