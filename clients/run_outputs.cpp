#include "run_outputs.hpp"

#include <cstdio>
#include <filesystem>
#include <fstream>

#include "fig4_plot.hpp"
#include "nadc/common/metrics_json.hpp"
#include "nadc/common/scenario_file.hpp"
#include "nadc/common/trace_csv.hpp"
#include "nadc/scenario/scenario_keys.hpp"

namespace nadc::cli {

void printResults(std::ostream& out, const TracesByController& traces, double duration_s) {
  char line[256];
  out << "\nTracking error ||p_r - p|| (RMS / max, m and rad combined):\n";
  std::snprintf(line, sizeof line, "  %-12s", "window [s]");
  out << line;
  for (const auto& [name, _] : traces) {
    std::snprintf(line, sizeof line, " %24s", name.c_str());
    out << line;
  }
  out << '\n';
  std::map<std::string, RunMetrics> metrics;
  for (const auto& [name, trace] : traces) metrics[name] = computeMetrics(trace, duration_s);
  const auto& first = metrics.begin()->second;
  for (std::size_t w = 0; w < first.windows.size(); ++w) {
    std::snprintf(line, sizeof line, "  %-12s", first.windows[w].name.c_str());
    out << line;
    for (const auto& [name, m] : metrics) {
      std::snprintf(line, sizeof line, "   %10.5f / %9.5f", m.windows[w].rms_m, m.windows[w].max_m);
      out << line;
    }
    out << '\n';
  }
  if (metrics.count("adaptive") && metrics.count("nonadaptive")) {
    const double a = metrics["adaptive"].windows.back().rms_m;
    const double n = metrics["nonadaptive"].windows.back().rms_m;
    std::snprintf(line, sizeof line,
                  "  after the disturbance, %s: non-adaptive / adaptive RMS = %.1fx\n",
                  first.windows.back().name.c_str(), a > 0 ? n / a : 0.0);
    out << line;
  }
  for (const auto& [name, m] : metrics) {
    std::snprintf(line, sizeof line, "  %-12s saturated samples %.1f %%", name.c_str(),
                  100.0 * m.saturation_fraction);
    out << line;
    if (name == "adaptive") {
      std::snprintf(
          line, sizeof line,
          ", innovation norm mean %.3g N m (max %.3g), NIS mean %.3g, mean diag(P) %.3g -> %.3g",
          m.innovation_norm_mean_Nm, m.innovation_norm_max_Nm, m.nis_mean, m.p_diag_mean_first,
          m.p_diag_mean_last);
      out << line;
    }
    out << '\n';
  }
}

void writeRunOutputs(const std::string& dir, const TracesByController& traces,
                     const Scenario& scenario) {
  std::filesystem::create_directories(dir);
  nlohmann::json json;
  json["scenario"] = nlohmann::json::object();
  for (const auto& key : scenarioKeys())
    json["scenario"][key.name] = *getScenarioValue(scenario, key.name);
  std::string adaptive_csv, nonadaptive_csv;
  for (const auto& [name, trace] : traces) {
    const std::string path = (std::filesystem::path(dir) / ("trace_" + name + ".csv")).string();
    writeTraceCsv(path, trace);
    (name == "adaptive" ? adaptive_csv : nonadaptive_csv) = path;
    json["runs"][name] = metricsToJson(computeMetrics(trace, scenario.timing.duration_s));
  }
  {
    std::ofstream out(std::filesystem::path(dir) / "metrics.json");
    out << json.dump(2) << '\n';
    if (!out) throw std::runtime_error("cannot write metrics.json in " + dir);
  }
  plotFig4(adaptive_csv, nonadaptive_csv, (std::filesystem::path(dir) / "fig4.png").string(),
           "nadc: neuro-adaptive vs non-adaptive dynamic control (Bugeja and Fabri 2006, Fig. 4)");
}

}  // namespace nadc::cli
