#include "fleet_outputs.hpp"

#include <algorithm>
#include <atomic>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <sstream>
#include <stdexcept>
#include <thread>
#include <vector>

#include "fig4_plot.hpp"
#include "nadc/record/metrics.hpp"
#include "nadc/record/statistics.hpp"

namespace nadc::cli {

namespace {

namespace fs = std::filesystem;

std::string robotDir(const std::string& dir, std::uint32_t id) {
  return (fs::path(dir) / ("robot_" + std::to_string(id))).string();
}

/// The controllers that ran, in name order (every robot ran the same ones).
std::vector<std::string> controllersOf(const FleetTraces& fleet) {
  std::vector<std::string> names;
  if (fleet.empty()) return names;
  for (const auto& [name, rows] : fleet.begin()->second) names.push_back(name);
  return names;
}

std::map<std::uint32_t, RunMetrics> metricsOf(const FleetTraces& fleet, const std::string& name,
                                              const Scenario& scenario) {
  std::map<std::uint32_t, RunMetrics> out;
  for (const auto& [id, runs] : fleet) {
    const auto it = runs.find(name);
    if (it != runs.end())
      out[id] = computeMetrics(it->second, scenario.timing.duration_s, scenario.disturbances);
  }
  return out;
}

void writeFleetCsv(const std::string& path, const FleetTraces& fleet, const Scenario& scenario) {
  std::ofstream out(path);
  out << "robot_id,controller,window,t_begin_s,t_end_s,rms_m,max_m,samples,"
         "saturation_fraction,nis_mean\n";
  char line[512];
  for (const std::string& name : controllersOf(fleet)) {
    for (const auto& [id, m] : metricsOf(fleet, name, scenario)) {
      for (const ErrorWindow& w : m.windows) {
        std::snprintf(line, sizeof line, "%u,%s,%s,%.17g,%.17g,%.17g,%.17g,%ld,%.17g,%.17g\n", id,
                      name.c_str(), w.name.c_str(), w.t_begin_s, w.t_end_s, w.rms_m, w.max_m,
                      w.samples, m.saturation_fraction, m.nis_mean);
        out << line;
      }
    }
  }
  if (!out) throw std::runtime_error("cannot write " + path);
}

/// t, then per controller: median, 95th percentile and max of err_norm over the robots.
void writeErrorDistribution(const std::string& path, const FleetTraces& fleet) {
  const std::vector<std::string> names = controllersOf(fleet);
  std::ofstream out(path);
  out << "t";
  for (const std::string& n : names) out << ',' << n << "_median," << n << "_p95," << n << "_max";
  out << '\n';
  const std::vector<TraceRow>& first = fleet.begin()->second.begin()->second;
  std::vector<double> errors;
  char field[64];
  for (std::size_t k = 0; k < first.size(); ++k) {
    std::snprintf(field, sizeof field, "%.17g", first[k].t);
    out << field;
    for (const std::string& n : names) {
      errors.clear();
      for (const auto& [id, runs] : fleet) {
        const std::vector<TraceRow>& rows = runs.at(n);
        if (k < rows.size()) errors.push_back(rows[k].err_norm);
      }
      const double median = nearestRankQuantile(errors, 0.5),
                   p95 = nearestRankQuantile(errors, 0.95);
      std::snprintf(field, sizeof field, ",%.9g,%.9g,%.9g", median, p95,
                    *std::max_element(errors.begin(), errors.end()));
      out << field;
    }
    out << '\n';
  }
  if (!out) throw std::runtime_error("cannot write " + path);
}

void plotFleet(const std::string& dir, const FleetTraces& fleet) {
  const std::vector<std::string> names = controllersOf(fleet);
  const std::string error_csv = gnuplotQuoted((fs::path(dir) / "fleet_error.csv").string());
  std::ostringstream gp;
  gp << "set terminal pngcairo size 1400,600 noenhanced\nset datafile separator ','\n"
     << "set output " << gnuplotQuoted((fs::path(dir) / "fleet.png").string()) << '\n'
     << "set multiplot layout 1,2 title 'nadc fleet: " << fleet.size() << " robots'\n"
     << "set key top right\nset grid\nset logscale y\n"
     << "set title 'tracking error over the robots'\nset xlabel 't [s]'\n"
     << "set ylabel '|p_r - p| [m]'\nplot ";
  // Column c of fleet_error.csv, floored at 1 µm for the log scale.
  const auto floored = [&](int c) {
    std::ostringstream clause;
    clause << error_csv << " skip 1 using 1:($" << c << " > 1e-6 ? $" << c << " : 1e-6)";
    return clause.str();
  };
  int column = 2;
  for (std::size_t i = 0; i < names.size(); ++i, column += 3) {
    gp << (i ? ", " : "") << floored(column) << " with lines lw 2 title "
       << gnuplotQuoted(names[i] + " median") << ", " << floored(column + 1) << " with lines title "
       << gnuplotQuoted(names[i] + " 95th percentile") << ", " << floored(column + 2)
       << " with lines dt 2 title " << gnuplotQuoted(names[i] + " worst robot");
  }
  // Every robot's path (the first controller's run) and its reference, on one map.
  gp << "\nunset logscale y\nset title 'every robot (solid) and its reference (dashed)'\n"
     << "set xlabel 'x [m]'\nset ylabel 'y [m]'\nset size ratio -1\nunset key\nplot ";
  bool first = true;
  for (const auto& [id, runs] : fleet) {
    const std::string trace =
        gnuplotQuoted((fs::path(robotDir(dir, id)) / ("trace_" + names.front() + ".csv")).string());
    const std::uint32_t color = id % 8 + 1;
    gp << (first ? "" : ", ") << trace << " skip 1 using 3:4 with lines lc " << color << ", "
       << trace << " skip 1 using 10:11 with lines dt 2 lc " << color;
    first = false;
  }
  gp << "\nunset multiplot\n";
  runGnuplot(fs::path(dir) / "fleet.gp", gp.str());
}

}  // namespace

void printFleetSummary(std::ostream& out, const FleetTraces& fleet, const Scenario& scenario) {
  char line[256];
  std::snprintf(line, sizeof line, "fleet of %zu robots: RMS tracking error per window\n",
                fleet.size());
  out << line;
  for (const std::string& name : controllersOf(fleet)) {
    std::vector<std::string> windows;  // in time order
    std::map<std::string, std::vector<std::pair<double, std::uint32_t>>> by_window;
    for (const auto& [id, m] : metricsOf(fleet, name, scenario)) {
      for (const ErrorWindow& w : m.windows) {
        auto& values = by_window[w.name];
        if (values.empty()) windows.push_back(w.name);
        values.emplace_back(w.rms_m, id);
      }
    }
    for (const std::string& window : windows) {
      const auto& values = by_window[window];
      std::vector<double> rms;
      for (const auto& [v, id] : values) rms.push_back(v);
      const auto worst = *std::max_element(values.begin(), values.end());
      std::snprintf(line, sizeof line,
                    "  %-12s %-14s s: median %.5f m, 95th percentile %.5f m, worst %.5f m "
                    "(robot %u)\n",
                    name.c_str(), window.c_str(), nearestRankQuantile(rms, 0.5),
                    nearestRankQuantile(rms, 0.95), worst.first, worst.second);
      out << line;
    }
  }
}

namespace {

/// Every robot's own outputs, on one worker per hardware thread: each robot's figure is a
/// gnuplot process of about 0.2 s, which for 100 robots took 3 times as long as the run. The
/// first failure is rethrown once every worker stopped.
void writeRobotOutputs(const std::string& dir, const FleetTraces& fleet, const Scenario& scenario,
                       bool figures) {
  std::vector<const FleetTraces::value_type*> robots;
  for (const auto& robot : fleet) robots.push_back(&robot);
  std::atomic<std::size_t> next{0};
  std::mutex failure_mutex;
  std::exception_ptr failure;
  const auto work = [&] {
    for (std::size_t i = next++; i < robots.size(); i = next++) {
      try {
        writeRunOutputs(robotDir(dir, robots[i]->first), robots[i]->second, scenario, figures);
      } catch (...) {
        std::lock_guard lock(failure_mutex);
        if (!failure) failure = std::current_exception();
        next = robots.size();
      }
    }
  };
  const std::size_t workers =
      std::clamp<std::size_t>(std::thread::hardware_concurrency(), 1, robots.size());
  {
    std::vector<std::jthread> pool;
    for (std::size_t w = 1; w < workers; ++w) pool.emplace_back(work);
    work();
  }
  if (failure) std::rethrow_exception(failure);
}

}  // namespace

void writeFleetOutputs(const std::string& dir, const FleetTraces& fleet, const Scenario& scenario,
                       bool robot_figures) {
  if (fleet.empty()) throw std::runtime_error("no robot in the fleet");
  writeRobotOutputs(dir, fleet, scenario, robot_figures);
  writeFleetCsv((fs::path(dir) / "fleet.csv").string(), fleet, scenario);
  writeErrorDistribution((fs::path(dir) / "fleet_error.csv").string(), fleet);
  plotFleet(dir, fleet);
}

void writeOutputs(std::ostream& out, const std::string& dir, const FleetTraces& fleet,
                  const Scenario& scenario, bool robot_figures) {
  if (fleet.size() == 1) {
    writeRunOutputs(dir, fleet.begin()->second, scenario, robot_figures);
    out << "wrote traces, metrics.json" << (robot_figures ? " and fig4.png" : "") << " to " << dir
        << '\n';
    return;
  }
  writeFleetOutputs(dir, fleet, scenario, robot_figures);
  out << "wrote robot_<id>/ (traces, metrics.json" << (robot_figures ? ", fig4.png" : "")
      << "), fleet.csv and fleet.png to " << dir << '\n';
}

}  // namespace nadc::cli
