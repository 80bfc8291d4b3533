// `nadc health`: a live terminal view of every robot's health (HealthStatus from nadc-monitor)
// and estimator (EstimatorDiagnostics), refreshed in place until Ctrl-C. Each robot's condition
// is the monitor's (/healthz): its level as OK / WARN / ERROR, or STALE when no HealthStatus
// of the robot came for --stale-after seconds (the monitor publishes each robot every second:
// a STALE robot's monitor, or the robot itself, is gone, and its last level is history).
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <map>
#include <mutex>
#include <optional>

#include "commands.hpp"
#include "dds_client.hpp"
#include "nadc/dds/conversions.hpp"
#include "nadc/dds/types.hpp"
#include "nadc/scenario/scenario.hpp"

namespace nadc::cli {

namespace {

struct HealthOptions {
  DdsClientOptions dds;
  double interval_s{0.5};
  bool once{false};
  double wait_s{10.0};
  double stale_after_s{paperScenario().health.stale_after_s};
};

struct RobotView {
  std::map<std::string, msg::HealthStatus> status;          ///< service → newest
  std::chrono::steady_clock::time_point system_received{};  ///< of the newest "system" status
  std::optional<msg::EstimatorDiagnostics> diag;
  double p_trace_prev{NAN};
  std::chrono::steady_clock::time_point p_prev_time{};
  double p_trend_per_s{0};
};

const char* levelName(msg::HealthLevel l) {
  return l == msg::HEALTH_OK ? "OK" : l == msg::HEALTH_DEGRADED ? "DEGRADED" : "FAULT";
}

/// A number in `format`, or "-" when there is none (no diagnostics, or a stopped controller).
std::string cell(const char* format, std::optional<double> v) {
  if (!v || !std::isfinite(*v)) return "-";
  char buf[64];
  std::snprintf(buf, sizeof buf, format, *v);
  return buf;
}

/// Whether the monitor reports the robot's controller gone or not alive (stopped, killed).
bool controllerStopped(const RobotView& r) {
  const auto c = r.status.find("controller");
  if (c == r.status.end()) return false;
  for (const auto& reason : c->second.reasons()) {
    const std::string code = reason.code().to_string();
    if (code == "service_gone" || code == "not_alive") return true;
  }
  return false;
}

/// The robot's condition (health_rules.hpp "condition") from its newest "system" HealthStatus
/// and that sample's age; "?" before the first one.
std::string conditionOf(const RobotView& r, double stale_after_s,
                        std::chrono::steady_clock::time_point now) {
  const auto sys = r.status.find("system");
  if (sys == r.status.end()) return "?";
  const double age_s = std::chrono::duration<double>(now - r.system_received).count();
  // An unknown level (a newer monitor's) is no verdict this build can map: ERROR.
  const HealthLevel level = dds::toCore(sys->second.level()).value_or(HealthLevel::kFault);
  return conditionName(condition(level, age_s, stale_after_s));
}

std::string renderHealthTable(const std::map<std::uint32_t, RobotView>& robots, bool color,
                              double stale_after_s) {
  const auto now = std::chrono::steady_clock::now();
  const auto paint = [&](msg::HealthLevel l) {
    if (!color) return std::string(levelName(l));
    const char* c = l == msg::HEALTH_OK         ? "\033[32m"
                    : l == msg::HEALTH_DEGRADED ? "\033[33m"
                                                : "\033[31m";
    return std::string(c) + levelName(l) + "\033[0m";
  };
  std::string out;
  char line[512];
  std::snprintf(line, sizeof line, "%-6s %-9s %-9s %8s %11s %9s %10s %12s %11s %9s\n", "robot",
                "state", "condition", "k", "innov[N m]", "NIS", "trace(P)", "P trend[/s]", "err",
                "deadline");
  out += line;
  for (const auto& [id, r] : robots) {
    const auto sys = r.status.find("system");
    const std::string state = sys == r.status.end() ? "?" : paint(sys->second.level());
    const int pad =
        static_cast<int>(state.size()) -
        static_cast<int>(std::strlen(sys == r.status.end() ? "?" : levelName(sys->second.level())));
    // A stopped controller's last diagnostics are history, not its state: none is shown.
    const bool stopped = controllerStopped(r);
    std::optional<double> innov, nis, ptrace, err, trend;
    std::string k = stopped ? "stopped" : "-";
    if (r.diag && !stopped) {
      innov = std::hypot(r.diag->innovation_Nm()[0], r.diag->innovation_Nm()[1]);
      nis = r.diag->nis();
      ptrace = r.diag->p_trace();
      const auto& e = r.diag->tracking_error();
      err = std::sqrt(e[0] * e[0] + e[1] * e[1] + e[2] * e[2]);
      k = std::to_string(r.diag->k());
      trend = r.p_trend_per_s;
    }
    const unsigned long long deadline = sys == r.status.end() ? 0 : sys->second.deadline_missed();
    std::snprintf(line, sizeof line, "%-6u %-*s %-9s %8s %11s %9s %10s %12s %11s %9llu\n", id,
                  9 + pad, state.c_str(), conditionOf(r, stale_after_s, now).c_str(), k.c_str(),
                  cell("%.3f", innov).c_str(), cell("%.3g", nis).c_str(),
                  cell("%.1f", ptrace).c_str(), cell("%.4g", trend).c_str(),
                  cell("%.4f", err).c_str(), deadline);
    out += line;
    if (sys != r.status.end()) {
      for (const auto& reason : sys->second.reasons())
        out += "         - " + reason.detail().to_string() + "\n";
    }
  }
  if (robots.empty()) out += "(no robot yet: is nadc-monitor running on this domain?)\n";
  return out;
}

int runHealth(const HealthOptions& o) {
  installInterruptHandler();
  std::mutex mutex;
  std::map<std::uint32_t, RobotView> robots;
  auto participant = o.dds.participant("health");
  dds::TakeListener<msg::HealthStatus> health([&](const msg::HealthStatus& h, const auto&) {
    std::lock_guard lock(mutex);
    RobotView& r = robots[h.robot_id()];
    const std::string service = h.service().to_string();
    r.status[service] = h;
    if (service == "system") r.system_received = std::chrono::steady_clock::now();
  });
  dds::TakeListener<msg::EstimatorDiagnostics> diag(
      [&](const msg::EstimatorDiagnostics& d, const auto&) {
        std::lock_guard lock(mutex);
        RobotView& r = robots[d.robot_id()];
        const auto now = std::chrono::steady_clock::now();
        const double dt = std::chrono::duration<double>(now - r.p_prev_time).count();
        if (std::isnan(r.p_trace_prev)) {
          r.p_trace_prev = d.p_trace();
          r.p_prev_time = now;
        } else if (dt >= 1.0) {  // trend over at least a second of wall time
          r.p_trend_per_s = (d.p_trace() - r.p_trace_prev) / dt;
          r.p_trace_prev = d.p_trace();
          r.p_prev_time = now;
        }
        r.diag = d;
      });
  auto& p = *participant;
  p.reader(dds::topicOf<msg::HealthStatus>(p, dds::topic::kHealth), "command_reader", &health);
  p.reader(dds::topicOf<msg::EstimatorDiagnostics>(p, dds::topic::kDiagnostics), "realtime_reader",
           &diag);
  const bool tty = ::isatty(STDOUT_FILENO) != 0 && !o.once;
  if (o.once) {
    // Wait for the monitor's durable HealthStatus (and a diagnostics sample if any).
    const auto deadline = std::chrono::steady_clock::now() +
                          std::chrono::milliseconds(static_cast<long>(o.wait_s * 1000));
    for (;;) {
      {
        std::lock_guard lock(mutex);
        bool ready = !robots.empty();
        for (const auto& [id, r] : robots) ready = ready && r.status.count("system") && r.diag;
        if (ready) break;
      }
      if (std::chrono::steady_clock::now() > deadline || interrupted()) break;
      sleepUnlessInterrupted(std::chrono::milliseconds(50));
    }
    std::string text;
    bool have_status = false;
    {
      std::lock_guard lock(mutex);
      text = renderHealthTable(robots, false, o.stale_after_s);
      for (const auto& [id, r] : robots) have_status = have_status || r.status.count("system");
    }
    participant.reset();
    std::cout << text;
    if (!have_status) {
      std::cerr << "nadc health: no HealthStatus on domain " << o.dds.domain << " within "
                << o.wait_s << " s (is nadc-monitor running?)\n";
      return 1;
    }
    return 0;
  }
  if (tty) std::cout << "\033[?25l";  // hide the cursor while refreshing
  while (!interrupted()) {
    std::string text;
    {
      std::lock_guard lock(mutex);
      text = renderHealthTable(robots, tty, o.stale_after_s);
    }
    if (tty) {
      std::cout << "\033[H\033[2J"
                << "nadc health  (domain " << o.dds.domain << ", Ctrl-C to quit)\n\n";
    }
    std::cout << text << (tty ? "" : "\n") << std::flush;
    sleepUnlessInterrupted(std::chrono::milliseconds(static_cast<long>(o.interval_s * 1000)));
  }
  if (tty) std::cout << "\033[?25h";
  participant.reset();
  return 0;
}

}  // namespace

void addHealthCommand(CLI::App& app, Action& action) {
  auto o = std::make_shared<HealthOptions>();
  CLI::App* c = app.add_subcommand("health", "Live health of every robot (from nadc-monitor)");
  c->add_option("--interval", o->interval_s, "seconds between refreshes")
      ->check(CLI::Range(0.05, 3600.0))
      ->capture_default_str();
  c->add_flag("--once", o->once, "print one table (after the first HealthStatus) and exit");
  c->add_option("--wait", o->wait_s, "--once: seconds to wait for the monitor")
      ->check(CLI::Range(0.1, 3600.0))
      ->capture_default_str();
  c->add_option("--stale-after", o->stale_after_s,
                "seconds without a robot's HealthStatus after which it is STALE (the key "
                "health.stale_after_s)")
      ->check(CLI::Range(0.1, 86400.0))
      ->capture_default_str();
  o->dds.addTo(*c);
  c->footer("Example: nadc health --domain 7");
  c->callback([o, &action] { action = [o] { return runHealth(*o); }; });
}

}  // namespace nadc::cli
