// The monitor's renderings: /metrics is valid Prometheus text with every series per robot,
// /healthz JSON carries the state and the reasons.
#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <set>

#include "health_prometheus_text.hpp"
#include "monitor_view.hpp"

namespace nadc::monitor {
namespace {

MonitorSnapshot twoRobots() {
  MonitorSnapshot s;
  for (std::uint32_t id : {1u, 2u}) {
    RobotSnapshot r;
    r.robot_id = id;
    r.figures.k = 100 * id;
    r.figures.innovation_norm_Nm = 0.5 * id;
    r.figures.nis = 1.5;
    r.figures.p_trace = 8000;
    r.figures.p_diag_mean = 80;
    r.figures.tracking_error_norm = 0.01;
    r.figures.samples = 101;
    r.since_last_data_s = 0.05;  // fresh: the condition follows the level
    r.stale_after_s = 5.0;
    r.owner_writer = id == 1 ? "0a0b" : "0c0d";
    r.owner_controller = id == 1 ? "strength=100 host=edge pid=7" : "strength=50 host=c pid=9";
    r.owner_strength = identityStrength(r.owner_controller);
    for (const char* name : {"plant", "controller", "planner"}) {
      ServiceSnapshot svc;
      svc.name = name;
      svc.observation.alive_writers = 1;
      svc.deadline_missed = id;  // 1 per service for robot 1, 2 for robot 2
      r.services.push_back(svc);
    }
    s.robots.push_back(r);
  }
  s.robots[1].level = HealthLevel::kDegraded;
  s.robots[1].owner_changes = 2;
  s.robots[1].report.level = HealthLevel::kDegraded;
  s.robots[1].report.reasons.push_back({"innovation_high", HealthLevel::kDegraded, 7.25, 5.0});
  s.robots[1].figures.nis = std::nan("");
  return s;
}

TEST(MonitorView, metrics_are_valid_exposition_with_every_series_per_robot) {
  const auto families = test::parsePrometheusText(prometheusText(twoRobots()));
  const std::vector<std::string> required{"nadc_innovation_norm",
                                          "nadc_nis",
                                          "nadc_covariance_trace",
                                          "nadc_covariance_diag_mean",
                                          "nadc_tracking_error_norm",
                                          "nadc_torque_saturation_ratio",
                                          "nadc_deadline_missed_total",
                                          "nadc_health_state",
                                          "nadc_nis_sum_total",
                                          "nadc_diagnostics_samples_total",
                                          "nadc_robot_condition",
                                          "nadc_robot_data_age_seconds",
                                          "nadc_controller_owner_changes_total",
                                          "nadc_controller_owner",
                                          "nadc_controller_owner_strength"};
  for (const std::string& name : required) {
    ASSERT_TRUE(families.count(name)) << name;
    const test::PromFamily& f = families.at(name);
    EXPECT_FALSE(f.help.empty()) << name;
    EXPECT_EQ(f.type, name.ends_with("_total") ? "counter" : "gauge") << name;
    std::set<std::string> robots;
    for (const auto& sample : f.samples) robots.insert(sample.labels.at("robot"));
    EXPECT_EQ(robots, (std::set<std::string>{"1", "2"})) << name;
  }
  const auto value = [&](const std::string& name, const std::string& robot) {
    for (const auto& s : families.at(name).samples)
      if (s.labels.at("robot") == robot) return s.value;
    return -1.0;
  };
  EXPECT_EQ(value("nadc_health_state", "1"), 0);
  EXPECT_EQ(value("nadc_health_state", "2"), 1);
  EXPECT_EQ(value("nadc_robot_condition", "1"), 0);  // OK
  EXPECT_EQ(value("nadc_robot_condition", "2"), 1);  // WARN
  EXPECT_EQ(value("nadc_controller_owner_changes_total", "1"), 0);
  EXPECT_EQ(value("nadc_controller_owner_changes_total", "2"), 2);
  EXPECT_EQ(value("nadc_controller_owner_strength", "1"), 100);
  EXPECT_EQ(value("nadc_controller_owner_strength", "2"), 50);
  for (const auto& s : families.at("nadc_controller_owner").samples) {
    EXPECT_EQ(s.value, 1);
    EXPECT_EQ(s.labels.at("writer"), s.labels.at("robot") == "1" ? "0a0b" : "0c0d");
    EXPECT_EQ(s.labels.at("controller"), s.labels.at("robot") == "1"
                                             ? "strength=100 host=edge pid=7"
                                             : "strength=50 host=c pid=9");
  }
  EXPECT_EQ(value("nadc_innovation_norm", "2"), 1.0);
  EXPECT_TRUE(std::isnan(value("nadc_nis", "2")));
  EXPECT_EQ(value("nadc_deadline_missed_total", "2"), 6);  // 3 services × 2
  // per-service series carry both labels
  for (const auto& s : families.at("nadc_service_health_state").samples) {
    EXPECT_TRUE(s.labels.count("service"));
  }
  EXPECT_EQ(families.at("nadc_service_health_state").samples.size(), 6u);
}

TEST(MonitorView, healthz_names_each_robots_owner) {
  const auto body = nlohmann::json::parse(healthJson(twoRobots()));
  EXPECT_EQ(body["robots"][0]["owner"]["controller"], "strength=100 host=edge pid=7");
  EXPECT_EQ(body["robots"][1]["owner"]["strength"], 50);
  EXPECT_EQ(body["robots"][1]["owner"]["writer"], "0c0d");
}

TEST(MonitorView, a_controller_identity_is_decoded_from_untrusted_user_data) {
  EXPECT_EQ(decodeControllerIdentity("nadc.controller strength=50 host=c pid=9"),
            "strength=50 host=c pid=9");
  EXPECT_EQ(decodeControllerIdentity("nadc.plant 1-20 started=5"), "");  // not a controller
  EXPECT_EQ(decodeControllerIdentity(""), "");
  // Quotes, backslashes and control bytes cannot break out of a Prometheus label.
  EXPECT_EQ(decodeControllerIdentity(std::string_view("nadc.controller a\"b\\c\n\0d", 24)),
            "a?b?c??d");
  EXPECT_EQ(decodeControllerIdentity("nadc.controller " + std::string(500, 'x')).size(), 160u);
  EXPECT_EQ(identityStrength("strength=100 host=a pid=1"), 100);
  EXPECT_EQ(identityStrength("host=a pid=1"), -1);
  EXPECT_EQ(identityStrength("strength= host=a"), -1);
}

TEST(MonitorView, healthz_is_ok_only_when_every_robot_is_ok) {
  MonitorSnapshot s = twoRobots();
  EXPECT_FALSE(allOk(s));
  const auto body = nlohmann::json::parse(healthJson(s));
  EXPECT_EQ(body["status"], "DEGRADED");
  ASSERT_EQ(body["robots"].size(), 2u);
  EXPECT_EQ(body["robots"][0]["state"], "OK");
  EXPECT_EQ(body["robots"][1]["state"], "DEGRADED");
  EXPECT_EQ(body["condition"], "WARN");
  EXPECT_EQ(body["robots"][0]["condition"], "OK");
  EXPECT_EQ(body["robots"][1]["condition"], "WARN");
  const auto& reason = body["robots"][1]["reasons"][0];
  EXPECT_EQ(reason["code"], "innovation_high");
  EXPECT_EQ(reason["threshold"], 5.0);
  EXPECT_EQ(reason["detail"], "innovation_high: 7.25 > 5");
  EXPECT_EQ(describe({"innovation_high", HealthLevel::kDegraded, 3.0, 5.0}),
            "innovation_high: 3, was > 5, clearing");
  // a stopped service: no "0, was > 1, clearing" (value and threshold are writer counts)
  EXPECT_EQ(describe({"controller.service_gone", HealthLevel::kFault, 0, 1}),
            "controller.service_gone: no matched writer (it had one)");
  EXPECT_EQ(describe({"not_alive", HealthLevel::kFault, 0, 1}),
            "not_alive: no writer alive (liveliness lost)");
  EXPECT_EQ(describe({"stale_commands", HealthLevel::kDegraded, 12, 0}),
            "stale_commands (total 12)");

  s.robots[1].level = HealthLevel::kOk;
  EXPECT_TRUE(allOk(s));
  EXPECT_EQ(nlohmann::json::parse(healthJson(s))["status"], "OK");

  const MonitorSnapshot empty;
  EXPECT_FALSE(allOk(empty));  // nothing seen yet is not healthy
  EXPECT_EQ(nlohmann::json::parse(healthJson(empty))["reason"], "no robot seen yet");
}

TEST(MonitorView, a_stale_robot_is_not_ok_and_says_since_when) {
  // GIVEN robot 2 OK by its rules but silent for 7 s, stale after 5 s
  MonitorSnapshot s = twoRobots();
  RobotSnapshot& r = s.robots[1];
  r.level = HealthLevel::kOk;
  r.report = {};
  r.since_last_data_s = 7.0;
  r.stale_after_s = 5.0;
  ASSERT_EQ(conditionOf(r), Condition::kStale);
  // THEN /healthz is not OK, STALE at the top and for the robot, with the no_data reason
  EXPECT_FALSE(allOk(s));
  const auto body = nlohmann::json::parse(healthJson(s));
  EXPECT_EQ(body["status"], "OK");  // the rules' level is unchanged
  EXPECT_EQ(body["condition"], "STALE");
  EXPECT_EQ(body["robots"][1]["condition"], "STALE");
  EXPECT_EQ(body["robots"][1]["data_age_s"], 7.0);
  const auto& reason = body["robots"][1]["reasons"][0];
  EXPECT_EQ(reason["code"], "no_data");
  EXPECT_EQ(reason["level"], "STALE");
  EXPECT_EQ(reason["threshold"], 5.0);
  EXPECT_EQ(reason["detail"], "no_data: no sample for 7 s (stale after 5 s)");
  const auto families = test::parsePrometheusText(prometheusText(s));
  for (const auto& sample : families.at("nadc_robot_condition").samples)
    EXPECT_EQ(sample.value, sample.labels.at("robot") == "2" ? 3.0 : 0.0);
}

TEST(MonitorView, the_exposition_reader_rejects_a_sample_without_help_and_type) {
  EXPECT_THROW(test::parsePrometheusText("nadc_x{robot=\"1\"} 1\n"), std::runtime_error);
  EXPECT_THROW(test::parsePrometheusText("# HELP a b\n# TYPE a gauge\na{robot=\"1\"} x\n"),
               std::runtime_error);
  EXPECT_NO_THROW(test::parsePrometheusText("# HELP a b\n# TYPE a gauge\na{robot=\"1\"} 2.5\n"));
}

}  // namespace
}  // namespace nadc::monitor
