// Reads a Prometheus text exposition on stdin and checks it: valid format, every nadc series
// present for each robot given. Used by the dds tests against a live nadc-monitor.
//   curl -s 127.0.0.1:9464/metrics | health_metrics_check 1 2
#include <iostream>
#include <iterator>
#include <set>
#include <string>

#include "health_prometheus_text.hpp"

int main(int argc, char** argv) {
  const std::string text((std::istreambuf_iterator<char>(std::cin)),
                         std::istreambuf_iterator<char>());
  std::map<std::string, nadc::test::PromFamily> families;
  try {
    families = nadc::test::parsePrometheusText(text);
  } catch (const std::exception& e) {
    std::cerr << "invalid exposition: " << e.what() << '\n';
    return 1;
  }
  const char* required[] = {"nadc_innovation_norm",       "nadc_nis",
                            "nadc_covariance_trace",      "nadc_covariance_diag_mean",
                            "nadc_tracking_error_norm",   "nadc_torque_saturation_ratio",
                            "nadc_deadline_missed_total", "nadc_health_state",
                            "nadc_robot_condition",       "nadc_controller_owner_changes_total"};
  int errors = 0;
  std::size_t samples = 0;
  for (const char* name : required) {
    const auto it = families.find(name);
    if (it == families.end()) {
      std::cerr << "missing family " << name << '\n';
      ++errors;
      continue;
    }
    std::set<std::string> robots;
    for (const auto& s : it->second.samples) {
      if (s.labels.count("robot")) robots.insert(s.labels.at("robot"));
      ++samples;
    }
    for (int i = 1; i < argc; ++i) {
      if (!robots.count(argv[i])) {
        std::cerr << name << ": no series for robot " << argv[i] << '\n';
        ++errors;
      }
    }
  }
  for (const auto& [name, f] : families) {
    for (const auto& s : f.samples) {
      if (s.labels.count("robot")) {
        std::cout << name << " robot=" << s.labels.at("robot");
        if (s.labels.count("service")) std::cout << " service=" << s.labels.at("service");
        std::cout << ' ' << s.value << '\n';
      }
    }
  }
  std::cerr << (errors ? "FAILED" : "ok") << ": " << families.size() << " families, " << samples
            << " required samples\n";
  return errors ? 1 : 0;
}
