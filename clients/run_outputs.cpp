#include "run_outputs.hpp"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "fig4_plot.hpp"
#include "nadc/base/format_number.hpp"
#include "nadc/common/metrics_json.hpp"
#include "nadc/common/scenario_file.hpp"
#include "nadc/common/trace_csv.hpp"
#include "nadc/mujoco/plant_engine_factory.hpp"
#include "nadc/record/run_figures.hpp"
#include "nadc/scenario/scenario_keys.hpp"

namespace nadc::cli {

namespace {

/// "after the disturbance, [40,180] s: non-adaptive / adaptive RMS = 11.5x" for every window
/// after a disturbance where both runs have samples and the adaptive error is not zero.
void printRatios(std::ostream& out, const std::map<std::string, RunMetrics>& metrics) {
  const auto a = metrics.find("adaptive"), n = metrics.find("nonadaptive");
  if (a == metrics.end() || n == metrics.end()) return;
  char line[256];
  for (const ErrorWindow& wa : a->second.windows) {
    if (wa.role != WindowRole::kAfter && wa.role != WindowRole::kSettled) continue;
    for (const ErrorWindow& wn : n->second.windows) {
      if (wn.name != wa.name || wn.samples == 0 || wa.samples == 0 || !(wa.rms_m > 0)) continue;
      std::snprintf(line, sizeof line, "  %s, %s s: non-adaptive / adaptive RMS = %.1fx\n",
                    windowRoleLabel(wa.role), wa.name.c_str(), wn.rms_m / wa.rms_m);
      out << line;
    }
  }
}

}  // namespace

void printResults(std::ostream& out, const TracesByController& traces,
                  const DisturbanceSchedule& disturbances, double duration_s) {
  char line[256];
  std::map<std::string, RunMetrics> metrics;
  for (const auto& [name, trace] : traces)
    metrics[name] = computeMetrics(trace, duration_s, disturbances);
  if (metrics.empty()) return;
  const RunMetrics& first = metrics.begin()->second;
  out << "\nTracking error ||p_r - p|| (RMS / max, m and rad combined)";
  if (first.disturbance_s)
    out << ", first disturbance at t = " << formatNumber(*first.disturbance_s) << " s";
  else
    out << ", no scheduled disturbance";
  out << ":\n";
  std::snprintf(line, sizeof line, "  %-12s", "window [s]");
  out << line;
  for (const auto& [name, _] : traces) {
    std::snprintf(line, sizeof line, " %24s", name.c_str());
    out << line;
  }
  out << '\n';
  // Every window that any run has samples in, in time order (the runs have the same windows;
  // a run cut short may lack the later ones: "-" there).
  std::vector<ErrorWindow> rows;
  for (const auto& [name, m] : metrics)
    for (const ErrorWindow& w : m.windows)
      if (std::none_of(rows.begin(), rows.end(),
                       [&](const ErrorWindow& r) { return r.name == w.name; }))
        rows.push_back(w);
  std::sort(rows.begin(), rows.end(),
            [](const ErrorWindow& x, const ErrorWindow& y) { return x.t_begin_s < y.t_begin_s; });
  for (const ErrorWindow& row : rows) {
    std::snprintf(line, sizeof line, "  %-12s", row.name.c_str());
    out << line;
    for (const auto& [name, m] : metrics) {
      const auto w = std::find_if(m.windows.begin(), m.windows.end(),
                                  [&](const ErrorWindow& x) { return x.name == row.name; });
      if (w == m.windows.end())
        std::snprintf(line, sizeof line, " %24s", "-");
      else
        std::snprintf(line, sizeof line, "   %10.5f / %9.5f", w->rms_m, w->max_m);
      out << line;
    }
    out << "   " << windowRoleLabel(row.role) << '\n';
  }
  printRatios(out, metrics);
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

void printResults(std::ostream& out, const TracesByController& traces, const Scenario& scenario) {
  printResults(out, traces, scenario.disturbances, scenario.timing.duration_s);
}

void printHealthTimeline(std::ostream& out, const std::string& controller,
                         const HealthTimeline& timeline, const Scenario& scenario) {
  out << "\nHealth of robot 1 (" << controller << "), as nadc-monitor's rules see it";
  char line[160];
  const auto t_d = firstDisturbanceS(scenario.disturbances, scenario.timing.duration_s);
  const RunFigures figures = computeRunFigures(timeline.trace, t_d);
  if (t_d && figures.recovered > 0) {
    std::snprintf(line, sizeof line,
                  " (tracking error back within 1.5x its pre-fault level at t = %.2f s)",
                  *t_d + figures.recovery_time_s);
    out << line;
  }
  out << ":\n";
  for (const HealthTransition& t : timeline.transitions) {
    std::snprintf(line, sizeof line, "  t = %8.2f s  %-8s", t.t_s, healthLevelName(t.level));
    out << line;
    for (std::size_t i = 0; i < t.reasons.size(); ++i) out << (i ? ", " : " ") << t.reasons[i];
    out << '\n';
  }
}

void writeRunOutputs(const std::string& dir, const TracesByController& traces,
                     const Scenario& scenario, bool figure) {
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
    json["runs"][name] =
        metricsToJson(computeMetrics(trace, scenario.timing.duration_s, scenario.disturbances));
  }
  {
    std::ofstream out(std::filesystem::path(dir) / "metrics.json");
    out << json.dump(2) << '\n';
    if (!out) throw std::runtime_error("cannot write metrics.json in " + dir);
  }
  mujoco::writePlantModel(scenario, dir);  // robot.xml, for MuJoCo's viewer
  if (!figure) return;
  plotFig4(adaptive_csv, nonadaptive_csv, (std::filesystem::path(dir) / "fig4.png").string(),
           "nadc: neuro-adaptive vs non-adaptive dynamic control (Bugeja and Fabri 2006, Fig. 4)");
}

}  // namespace nadc::cli
