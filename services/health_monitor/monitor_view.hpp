#pragma once
// What nadc-monitor shows: a plain snapshot of every robot's and service's health, and its two
// renderings, the Prometheus text exposition (/metrics) and the JSON of /healthz. No DDS and
// no HTTP here, so both are unit-tested.
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "nadc/health/health_rules.hpp"

namespace nadc::monitor {

struct ServiceSnapshot {
  std::string name;  ///< "plant", "controller", "planner"
  HealthReport report;
  ServiceObservation observation;
  std::uint64_t deadline_missed{0};  ///< of this robot's instance
};

struct RobotSnapshot {
  std::uint32_t robot_id{0};
  HealthLevel level{HealthLevel::kOk};  ///< worst of the robot's rules and its services
  HealthReport report;                  ///< the robot's own rules
  RobotFigures figures;
  std::vector<ServiceSnapshot> services;
  std::uint64_t state_samples{0};
  std::uint64_t stale_intervals{0};
  double sample_rate_hz{0};        ///< RobotState arrivals (wall clock)
  double period_jitter_s{0};       ///< filtered std dev of their period
  double t_s{0};                   ///< newest sample time
  std::uint64_t owner_changes{0};  ///< changes of its commands' writer (OwnerChanges)
  std::string owner_writer;        ///< GUID (hex) of its commands' writer; empty: none yet
  /// The owning controller as it announces itself ("strength=100 host=h pid=1"); empty if
  /// its participant was not discovered (or is not a nadc-controller).
  std::string owner_controller;
  long owner_strength{-1};      ///< the owner's ownership strength; -1: unknown
  double since_last_data_s{0};  ///< [s] monitor clock since the newest sample of any topic
  double stale_after_s{0};      ///< [s] health.stale_after_s
};

/// The identity a nadc-controller announces in its participant's USER_DATA ("nadc.controller
/// strength=N host=H pid=P", controller_app.hpp) without its prefix: printable ASCII, quotes and
/// backslashes replaced by '?' (it becomes a Prometheus label), at most 160 characters; empty
/// when `user_data` is not a controller's. Remote bytes: anything may come.
std::string decodeControllerIdentity(std::string_view user_data);
/// The N of "strength=N" in an identity; -1 without one.
long identityStrength(const std::string& identity);

/// The robot's condition, from its level and the age of its data (core/health condition()).
inline Condition conditionOf(const RobotSnapshot& r) {
  return condition(r.level, r.since_last_data_s, r.stale_after_s);
}

struct MonitorSnapshot {
  std::vector<RobotSnapshot> robots;
  std::uint64_t dropped_samples{0};  ///< malformed or invalid samples refused
  double uptime_s{0};
};

/// "OK", "DEGRADED", "FAULT" → 0, 1, 2 (the value of nadc_health_state).
inline int levelValue(HealthLevel level) { return static_cast<int>(level); }

/// A human sentence for a reason, e.g. "nis_rate_high: 0.41 > 0.25".
std::string describe(const HealthReason& reason);

/// Prometheus text exposition format 0.0.4: every family with HELP and TYPE, per-robot series
/// labelled robot="N", per-service series labelled robot="N",service="S".
std::string prometheusText(const MonitorSnapshot& snapshot);

/// OK 0, WARN 1, ERROR 2, STALE 3 (the value of nadc_robot_condition).
inline int conditionValue(Condition c) { return static_cast<int>(c); }

/// True when there is at least one robot and every robot is OK, and none STALE (/healthz 200).
bool allOk(const MonitorSnapshot& snapshot);

/// The /healthz body: {"status": …, "condition": …, "robots": [{"robot", "state", "condition",
/// "k", "reasons", …}]}: "state" OK/DEGRADED/FAULT, "condition" OK/WARN/ERROR/STALE (the worst
/// robot's at the top; a STALE robot's reasons gain "no_data").
std::string healthJson(const MonitorSnapshot& snapshot);

}  // namespace nadc::monitor
