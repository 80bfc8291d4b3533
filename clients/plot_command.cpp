// `nadc plot DIR`: the Fig. 4 panels, and the estimator panels (innovations, NIS against the
// χ²(2) 99 % bound, trace and mean of diag(P)) per run, as PNG from the traces in DIR.
#include <sys/wait.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <stdexcept>
#include <utility>
#include <vector>

#include "commands.hpp"
#include "fig4_plot.hpp"
#include "nadc/health/health_rules.hpp"

namespace nadc::cli {

namespace {

namespace fs = std::filesystem;

/// Innovations, NIS with the χ²(2) 99 % bound, trace(P) and mean diag(P) of one trace.
void plotEstimator(const fs::path& csv, const fs::path& png, const std::string& title) {
  const std::string f = gnuplotQuoted(csv.string());
  std::string gp;
  gp += "set terminal pngcairo size 1400,1000 font 'sans,10'\nset output " +
        gnuplotQuoted(png.string()) +
        "\nset datafile separator ','\nset datafile columnheaders\nset grid\nset key top right\n"
        "set multiplot layout 2,2 title " +
        gnuplotQuoted(title) + "\nset xlabel 't [s]'\n";
  gp += "set title 'innovations i_k'\nset ylabel 'N m'\nplot " + f +
        " using 't':'innov_r' with lines title 'i_r', " + f +
        " using 't':'innov_l' with lines title 'i_l'\n";
  gp +=
      "set title 'NIS and the chi2(2) 99 % bound'\nset ylabel 'NIS'\nset logscale y\nset format y "
      "'%g'\nplot " +
      f + " using 't':(column('nis') > 0 ? column('nis') : NaN) with dots title 'NIS', " +
      std::to_string(kChiSquare2Dof99) +
      " with lines lw 2 dt 2 title '9.21'\nunset logscale y\nset format y '%g'\n";
  gp += "set title 'trace(P)'\nset ylabel 'trace(P)'\nplot " + f +
        " using 't':'p_trace' with lines lw 1.5 title 'trace(P)'\n";
  gp += "set title 'mean of diag(P)'\nset ylabel 'mean diag(P)'\nplot " + f +
        " using 't':'p_diag_mean' with lines lw 1.5 title 'mean diag(P)'\n";
  gp += "unset multiplot\n";
  runGnuplot(fs::path(png).replace_extension(".gnuplot"), gp);
}

/// The PNGs of the traces directly in `d` (none if it holds no trace).
std::vector<fs::path> plotDirectory(const fs::path& d) {
  const std::string dir = d.string();
  std::vector<fs::path> written;
  const fs::path adaptive = d / "trace_adaptive.csv", nonadaptive = d / "trace_nonadaptive.csv";
  const bool has_a = fs::is_regular_file(adaptive), has_n = fs::is_regular_file(nonadaptive);
  // Every trace is checked before any figure is drawn: a bad file leaves no figure behind.
  if (has_a) checkTraceCsv(adaptive.string());
  if (has_n) checkTraceCsv(nonadaptive.string());
  std::vector<std::pair<fs::path, TraceFileInfo>> recordings;
  for (const auto& entry : fs::directory_iterator(d)) {
    const std::string name = entry.path().filename().string();
    if (name.rfind("trace_robot", 0) != 0 || entry.path().extension() != ".csv") continue;
    recordings.emplace_back(entry.path(), checkTraceCsv(entry.path().string()));
  }
  std::sort(recordings.begin(), recordings.end(),
            [](const auto& x, const auto& y) { return x.first < y.first; });
  if (has_a || has_n) {
    std::cerr << "plotting Fig. 4 of " << dir << " …\n";
    plotFig4(has_a ? adaptive.string() : "", has_n ? nonadaptive.string() : "",
             (d / "fig4.png").string(), "nadc: " + d.filename().string());
    written.push_back(d / "fig4.png");
    if (has_a) {
      plotEstimator(adaptive, d / "estimator_adaptive.png", "estimator (adaptive)");
      written.push_back(d / "estimator_adaptive.png");
    }
  }
  for (const auto& [path, info] : recordings) {
    const std::string name = path.filename().string();
    const std::string robot = name.substr(11, name.size() - 11 - 4);  // "trace_robot<N>.csv"
    // A recording does not name its controller: the trace tells (innovations, trace(P)).
    const char* kind = info.adaptive ? "adaptive" : "non-adaptive";
    std::cerr << "plotting robot " << robot << " (" << kind << ") …\n";
    const fs::path fig = d / ("fig4_robot" + robot + ".png");
    plotFig4(info.adaptive ? path.string() : "", info.adaptive ? "" : path.string(), fig.string(),
             "nadc: robot " + robot + " (" + kind + ")");
    written.push_back(fig);
    if (!info.adaptive) continue;  // no estimator ran: nothing to show
    const fs::path est = d / ("estimator_robot" + robot + ".png");
    plotEstimator(path, est, "estimator, robot " + robot);
    written.push_back(est);
  }
  return written;
}

int runPlot(const std::string& dir) {
  if (!fs::is_directory(dir)) throw std::invalid_argument("no such directory: " + dir);
  std::vector<fs::path> written = plotDirectory(dir);
  if (written.empty()) {  // `nadc up --robots N` writes one directory per robot
    std::vector<fs::path> subdirs;
    for (const auto& entry : fs::directory_iterator(dir))
      if (entry.is_directory()) subdirs.push_back(entry.path());
    std::sort(subdirs.begin(), subdirs.end());
    for (const fs::path& sub : subdirs) {
      for (fs::path& p : plotDirectory(sub)) written.push_back(std::move(p));
    }
  }
  if (written.empty()) {
    throw std::invalid_argument("no trace in " + dir +
                                " (expected trace_adaptive.csv, trace_nonadaptive.csv or "
                                "trace_robot<N>.csv from `nadc sim`, `nadc up` or `nadc record`)");
  }
  for (const fs::path& p : written) std::cout << "wrote " << p.string() << '\n';
  return 0;
}

}  // namespace

void addPlotCommand(CLI::App& app, Action& action) {
  auto dir = std::make_shared<std::string>();
  CLI::App* c = app.add_subcommand(
      "plot", "Fig. 4 and estimator panels (PNG) of a recorded or simulated run");
  c->add_option("dir", *dir, "directory with trace_*.csv")->required();
  c->footer("Example: nadc sim --out run1/ && nadc plot run1/");
  c->callback([dir, &action] { action = [dir] { return runPlot(*dir); }; });
}

}  // namespace nadc::cli
