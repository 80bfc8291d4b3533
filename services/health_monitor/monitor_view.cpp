#include "monitor_view.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <nlohmann/json.hpp>

namespace nadc::monitor {

namespace {

/// Prometheus sample values: Go-style floats, with NaN and ±Inf spelled as the format wants.
std::string number(double v) {
  if (std::isnan(v)) return "NaN";
  if (std::isinf(v)) return v > 0 ? "+Inf" : "-Inf";
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

std::string number(std::uint64_t v) { return std::to_string(v); }

struct Family {
  const char* name;
  const char* type;  ///< "gauge" or "counter"
  const char* help;
};

void header(std::string& out, const Family& f) {
  out += "# HELP ";
  out += f.name;
  out += ' ';
  out += f.help;
  out += "\n# TYPE ";
  out += f.name;
  out += ' ';
  out += f.type;
  out += '\n';
}

void sample(std::string& out, const char* name, const std::string& labels,
            const std::string& value) {
  out += name;
  out += '{';
  out += labels;
  out += "} ";
  out += value;
  out += '\n';
}

std::string robotLabel(std::uint32_t id) { return "robot=\"" + std::to_string(id) + "\""; }

using RobotValue = std::function<std::string(const RobotSnapshot&)>;
using ServiceValue = std::function<std::string(const ServiceSnapshot&)>;

}  // namespace

std::string decodeControllerIdentity(std::string_view user_data) {
  static constexpr std::string_view kPrefix = "nadc.controller ";
  if (user_data.substr(0, kPrefix.size()) != kPrefix) return {};
  std::string out;
  for (const char c : user_data.substr(kPrefix.size(), 160)) {
    const bool printable = c >= 0x20 && c < 0x7f && c != '"' && c != '\\';
    out += printable ? c : '?';
  }
  return out;
}

long identityStrength(const std::string& identity) {
  static constexpr std::string_view kKey = "strength=";
  const std::size_t at = identity.find(kKey);
  if (at == std::string::npos) return -1;
  const char* begin = identity.c_str() + at + kKey.size();
  char* end = nullptr;
  const long value = std::strtol(begin, &end, 10);
  return end == begin ? -1 : value;
}

std::string describe(const HealthReason& r) {
  char buf[160];
  const auto endsWith = [&](const char* suffix) {
    const std::string t(suffix);
    return r.code.size() >= t.size() && r.code.compare(r.code.size() - t.size(), t.size(), t) == 0;
  };
  // Writer counts (value: writers, threshold: the one needed) are not a level that clears.
  if (endsWith("service_gone")) {
    std::snprintf(buf, sizeof buf, "%s: no matched writer (it had one)", r.code.c_str());
  } else if (endsWith("not_alive")) {
    std::snprintf(buf, sizeof buf, "%s: no writer alive (liveliness lost)", r.code.c_str());
  } else if (r.threshold == 0 && r.code != "estimator_non_finite") {
    std::snprintf(buf, sizeof buf, "%s (total %.0f)", r.code.c_str(), r.value);
  } else if (r.value > r.threshold || !std::isfinite(r.value)) {
    std::snprintf(buf, sizeof buf, "%s: %.4g > %.4g", r.code.c_str(), r.value, r.threshold);
  } else {  // fired above the threshold, now below it but not yet cleared (hysteresis, hold)
    std::snprintf(buf, sizeof buf, "%s: %.4g, was > %.4g, clearing", r.code.c_str(), r.value,
                  r.threshold);
  }
  return buf;
}

std::string prometheusText(const MonitorSnapshot& s) {
  std::string out;
  out.reserve(4096 + 2048 * s.robots.size());
  const auto robots = [&](const Family& f, const RobotValue& value) {
    header(out, f);
    for (const RobotSnapshot& r : s.robots) sample(out, f.name, robotLabel(r.robot_id), value(r));
  };
  const auto services = [&](const Family& f, const ServiceValue& value) {
    header(out, f);
    for (const RobotSnapshot& r : s.robots)
      for (const ServiceSnapshot& svc : r.services)
        sample(out, f.name, robotLabel(r.robot_id) + ",service=\"" + svc.name + "\"", value(svc));
  };
  robots({"nadc_health_state", "gauge", "Health of the robot: 0 OK, 1 DEGRADED, 2 FAULT."},
         [](const RobotSnapshot& r) { return std::to_string(levelValue(r.level)); });
  robots({"nadc_robot_condition", "gauge",
          "Condition of the robot (ROS diagnostics convention): 0 OK, 1 WARN, 2 ERROR, 3 STALE "
          "(no data for health.stale_after_s)."},
         [](const RobotSnapshot& r) { return std::to_string(conditionValue(conditionOf(r))); });
  robots({"nadc_controller_owner_changes_total", "counter",
          "Times the robot's commands (WheelTorque) came from another writer than the previous "
          "command's: a restarted controller, or another controller taking over."},
         [](const RobotSnapshot& r) { return number(r.owner_changes); });
  header(out, {"nadc_controller_owner", "gauge",
               "The controller whose commands the robot applies (WheelTorque is EXCLUSIVE: the "
               "strongest alive writer): 1 for its writer GUID and identity, one series per "
               "robot."});
  for (const RobotSnapshot& r : s.robots) {
    if (r.owner_writer.empty()) continue;
    sample(out, "nadc_controller_owner",
           robotLabel(r.robot_id) + ",writer=\"" + r.owner_writer + "\",controller=\"" +
               (r.owner_controller.empty() ? "unknown" : r.owner_controller) + "\"",
           "1");
  }
  robots({"nadc_controller_owner_strength", "gauge",
          "Ownership strength of the robot's owning controller (100 primary, 50 standby; -1 "
          "unknown)."},
         [](const RobotSnapshot& r) { return std::to_string(r.owner_strength); });
  robots({"nadc_robot_data_age_seconds", "gauge",
          "Seconds since the newest sample of the robot (any topic) reached the monitor."},
         [](const RobotSnapshot& r) { return number(r.since_last_data_s); });
  robots({"nadc_innovation_norm", "gauge", "Norm of the newest Kalman innovation i_k [N m]."},
         [](const RobotSnapshot& r) { return number(r.figures.innovation_norm_Nm); });
  robots({"nadc_innovation_norm_filtered", "gauge",
          "Low-pass filtered innovation norm (health.innovation_window_s) [N m]."},
         [](const RobotSnapshot& r) { return number(r.figures.innovation_norm_filtered_Nm); });
  robots({"nadc_nis", "gauge", "Newest normalised innovation squared (chi2, 2 dof)."},
         [](const RobotSnapshot& r) { return number(r.figures.nis); });
  robots({"nadc_nis_mean", "gauge", "Mean NIS since the monitor started (2 if consistent)."},
         [](const RobotSnapshot& r) { return number(r.figures.nis_mean); });
  robots({"nadc_nis_sum_total", "counter",
          "Sum of the NIS of every sample: rate(nadc_nis_sum_total[w]) / "
          "rate(nadc_diagnostics_samples_total[w]) is the mean NIS over the window w."},
         [](const RobotSnapshot& r) { return number(r.figures.nis_sum); });
  robots({"nadc_nis_exceedance_rate", "gauge",
          "Filtered fraction of samples with NIS above health.nis_bound (0.01 if consistent)."},
         [](const RobotSnapshot& r) { return number(r.figures.nis_exceedance_rate); });
  robots({"nadc_nis_exceedances_total", "counter", "Samples with NIS above health.nis_bound."},
         [](const RobotSnapshot& r) { return number(r.figures.nis_exceedances); });
  robots({"nadc_covariance_trace", "gauge", "Trace of the weight covariance P."},
         [](const RobotSnapshot& r) { return number(r.figures.p_trace); });
  robots({"nadc_covariance_trace_trend", "gauge", "Filtered rate of change of trace(P) [1/s]."},
         [](const RobotSnapshot& r) { return number(r.figures.p_trace_trend_per_s); });
  robots({"nadc_covariance_diag_mean", "gauge", "Mean of diag(P)."},
         [](const RobotSnapshot& r) { return number(r.figures.p_diag_mean); });
  robots({"nadc_tracking_error_norm", "gauge", "Norm of the tracking error e_k (m and rad)."},
         [](const RobotSnapshot& r) { return number(r.figures.tracking_error_norm); });
  robots({"nadc_torque_saturation_ratio", "gauge",
          "Filtered fraction of steps with a saturated wheel torque."},
         [](const RobotSnapshot& r) { return number(r.figures.saturation_ratio); });
  robots({"nadc_saturated_steps_total", "counter", "Steps with a saturated wheel torque."},
         [](const RobotSnapshot& r) { return number(r.figures.saturated_samples); });
  robots({"nadc_diagnostics_samples_total", "counter", "EstimatorDiagnostics samples received."},
         [](const RobotSnapshot& r) { return number(r.figures.samples); });
  robots({"nadc_state_samples_total", "counter",
          "RobotState samples received (a repeated state, same k, counted once)."},
         [](const RobotSnapshot& r) { return number(r.state_samples); });
  robots({"nadc_sample_rate_hz", "gauge", "Filtered RobotState arrival rate [Hz]."},
         [](const RobotSnapshot& r) { return number(r.sample_rate_hz); });
  robots({"nadc_period_jitter_seconds", "gauge",
          "Filtered standard deviation of the RobotState arrival period [s]."},
         [](const RobotSnapshot& r) { return number(r.period_jitter_s); });
  robots({"nadc_stale_intervals_total", "counter",
          "Plant intervals run with zero torque because no fresh command arrived."},
         [](const RobotSnapshot& r) { return number(r.stale_intervals); });
  robots({"nadc_kalman_resets_total", "counter", "Estimator covariance resets."},
         [](const RobotSnapshot& r) { return number(r.figures.kalman_resets); });
  robots({"nadc_deadline_missed_total", "counter",
          "DDS DEADLINE misses of the robot's RobotState, Reference and WheelTorque instances."},
         [](const RobotSnapshot& r) {
           std::uint64_t total = 0;
           for (const ServiceSnapshot& svc : r.services) total += svc.deadline_missed;
           return number(total);
         });
  services({"nadc_service_health_state", "gauge",
            "Health of a service as seen for the robot: 0 OK, 1 DEGRADED, 2 FAULT."},
           [](const ServiceSnapshot& v) { return std::to_string(levelValue(v.report.level)); });
  services({"nadc_service_deadline_missed_total", "counter",
            "DDS DEADLINE misses of the service's instance for the robot."},
           [](const ServiceSnapshot& v) { return number(v.deadline_missed); });
  services({"nadc_service_liveliness_lost_total", "counter",
            "Times a writer of the service's topic stopped being alive."},
           [](const ServiceSnapshot& v) { return number(v.observation.liveliness_lost); });
  services({"nadc_service_alive_writers", "gauge", "Alive writers of the service's topic."},
           [](const ServiceSnapshot& v) { return std::to_string(v.observation.alive_writers); });
  header(out, {"nadc_dropped_samples_total", "counter",
               "Malformed or invalid samples the monitor refused."});
  out += "nadc_dropped_samples_total " + number(s.dropped_samples) + "\n";
  header(out, {"nadc_monitor_uptime_seconds", "gauge", "Seconds since the monitor started."});
  out += "nadc_monitor_uptime_seconds " + number(s.uptime_s) + "\n";
  return out;
}

bool allOk(const MonitorSnapshot& s) {
  if (s.robots.empty()) return false;
  for (const RobotSnapshot& r : s.robots)
    if (conditionOf(r) != Condition::kOk) return false;  // OK: level OK and data fresh
  return true;
}

namespace {

nlohmann::json reasonsJson(const std::vector<HealthReason>& reasons) {
  nlohmann::json a = nlohmann::json::array();
  for (const HealthReason& r : reasons) {
    a.push_back({{"code", r.code},
                 {"level", healthLevelName(r.level)},
                 {"value", std::isfinite(r.value) ? nlohmann::json(r.value) : nlohmann::json()},
                 {"threshold", r.threshold},
                 {"detail", describe(r)}});
  }
  return a;
}

}  // namespace

std::string healthJson(const MonitorSnapshot& s) {
  HealthLevel worst = s.robots.empty() ? HealthLevel::kFault : HealthLevel::kOk;
  Condition worst_condition = s.robots.empty() ? Condition::kError : Condition::kOk;
  nlohmann::json robots = nlohmann::json::array();
  for (const RobotSnapshot& r : s.robots) {
    worst = worse(worst, r.level);
    const Condition robot_condition = conditionOf(r);
    worst_condition = std::max(worst_condition, robot_condition);
    nlohmann::json services = nlohmann::json::object();
    nlohmann::json reasons = reasonsJson(r.report.reasons);
    if (robot_condition == Condition::kStale) {
      char detail[128];
      std::snprintf(detail, sizeof detail, "no_data: no sample for %.3g s (stale after %.3g s)",
                    r.since_last_data_s, r.stale_after_s);
      reasons.push_back({{"code", "no_data"},
                         {"level", conditionName(Condition::kStale)},
                         {"value", r.since_last_data_s},
                         {"threshold", r.stale_after_s},
                         {"detail", detail}});
    }
    for (const ServiceSnapshot& svc : r.services) {
      services[svc.name] = {{"state", healthLevelName(svc.report.level)},
                            {"reasons", reasonsJson(svc.report.reasons)},
                            {"alive_writers", svc.observation.alive_writers},
                            {"deadline_missed", svc.deadline_missed}};
      for (nlohmann::json& reason : reasonsJson(svc.report.reasons)) {
        reason["code"] = svc.name + "." + reason["code"].get<std::string>();
        reasons.push_back(reason);
      }
    }
    robots.push_back({{"robot", r.robot_id},
                      {"state", healthLevelName(r.level)},
                      {"condition", conditionName(robot_condition)},
                      {"data_age_s", r.since_last_data_s},
                      {"owner_changes", r.owner_changes},
                      {"owner",
                       {{"writer", r.owner_writer},
                        {"controller", r.owner_controller},
                        {"strength", r.owner_strength}}},
                      {"k", r.figures.k},
                      {"t_s", r.t_s},
                      {"reasons", reasons},
                      {"services", services},
                      {"innovation_norm_Nm", r.figures.innovation_norm_Nm},
                      {"nis_exceedance_rate", r.figures.nis_exceedance_rate},
                      {"tracking_error_norm", r.figures.tracking_error_norm}});
  }
  nlohmann::json body = {{"status", healthLevelName(worst)},
                         {"condition", conditionName(worst_condition)},
                         {"robots", robots}};
  if (s.robots.empty()) body["reason"] = "no robot seen yet";
  return body.dump();
}

}  // namespace nadc::monitor
