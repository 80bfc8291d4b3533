#include "fig4_plot.hpp"

#include <sys/wait.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string_view>
#include <vector>

namespace nadc::cli {
namespace {

// One panel: `curves` are "FILE using … title …" clauses, joined by commas.
void panel(std::ostream& gp, const std::string& title, const std::string& xlabel,
           const std::string& ylabel, const std::vector<std::string>& curves,
           const std::string& extra = "") {
  gp << "set title " << gnuplotQuoted(title) << "\nset xlabel " << gnuplotQuoted(xlabel)
     << "\nset ylabel " << gnuplotQuoted(ylabel) << "\n"
     << extra << "plot ";
  for (std::size_t i = 0; i < curves.size(); ++i) gp << (i ? ", " : "") << curves[i];
  gp << "\nunset logscale y\n";
}

// The columns the Fig. 4 and estimator panels read.
constexpr std::array<std::string_view, 18> kPlottedColumns{
    "t",     "x",   "y",       "x_r",     "y_r",     "err_norm",    "tau_r",   "tau_l", "v",
    "omega", "v_r", "omega_r", "innov_r", "innov_l", "p_diag_mean", "p_trace", "nis",   "k"};

std::vector<std::string> splitCsv(const std::string& line) {
  std::vector<std::string> fields;
  std::string field;
  std::istringstream in(line);
  while (std::getline(in, field, ',')) fields.push_back(field);
  if (!line.empty() && line.back() == ',') fields.emplace_back();
  return fields;
}

bool parseNumber(const std::string& text, double& v) {
  const char* begin = text.c_str();
  char* end = nullptr;
  v = std::strtod(begin, &end);
  return end != begin && *end == '\0';
}

}  // namespace

TraceFileInfo checkTraceCsv(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::invalid_argument(path + ": cannot be read");
  const auto bad = [&](long line, const std::string& what) {
    return std::invalid_argument(path + ":" + std::to_string(line) + ": " + what +
                                 " (not a trace CSV of nadc sim/up/record)");
  };
  std::string line;
  if (!std::getline(in, line)) throw bad(1, "empty file");
  if (!line.empty() && line.back() == '\r') line.pop_back();
  const std::vector<std::string> header = splitCsv(line);
  std::map<std::string, std::size_t> column;
  for (std::size_t i = 0; i < header.size(); ++i) column[header[i]] = i;
  for (std::string_view name : kPlottedColumns)
    if (!column.count(std::string(name)))
      throw bad(1, "no column '" + std::string(name) + "' in the header");
  TraceFileInfo info;
  const std::size_t innov_r = column["innov_r"], innov_l = column["innov_l"],
                    p_trace = column["p_trace"];
  double first_p_trace = 0;
  long number = 1;
  while (std::getline(in, line)) {
    ++number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty()) continue;
    const std::vector<std::string> fields = splitCsv(line);
    if (fields.size() != header.size())
      throw bad(number, std::to_string(fields.size()) + " fields, the header has " +
                            std::to_string(header.size()));
    std::vector<double> v(fields.size());
    for (std::size_t i = 0; i < fields.size(); ++i)
      if (!parseNumber(fields[i], v[i]))
        throw bad(number, "'" + fields[i] + "' in column " + header[i] + " is not a number");
    if (info.rows == 0) first_p_trace = v[p_trace];
    // NaN: a row without its diagnostics (decimated or lost) tells nothing either way.
    const auto differs = [](double x, double from) { return std::isfinite(x) && x != from; };
    if (!std::isfinite(first_p_trace)) first_p_trace = v[p_trace];
    info.adaptive = info.adaptive || differs(v[innov_r], 0) || differs(v[innov_l], 0) ||
                    differs(v[p_trace], first_p_trace);
    ++info.rows;
  }
  if (info.rows < 2)
    throw bad(number, std::to_string(info.rows) + " data row(s): a plot needs at least 2");
  return info;
}

std::string gnuplotQuoted(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += (c == '\'') ? std::string("''") : std::string(1, c);
  return q + "'";
}

void runGnuplot(const std::filesystem::path& script, const std::string& text) {
  {
    std::ofstream out(script);
    if (!out) throw std::runtime_error("cannot write " + script.string());
    out << text;
  }
  const std::string command = "gnuplot " + gnuplotQuoted(script.string()) + " 2>&1";
  FILE* pipe = popen(command.c_str(), "r");
  if (!pipe) throw std::runtime_error("cannot start gnuplot (install gnuplot-nox)");
  std::string output;
  char buf[512];
  while (fgets(buf, sizeof buf, pipe)) output += buf;
  const int status = pclose(pipe);
  if (status != 0 || !WIFEXITED(status) || WEXITSTATUS(status) != 0)
    throw std::runtime_error("gnuplot failed on " + script.string() + ": " + output);
}

void plotFig4(const std::string& adaptive_csv, const std::string& nonadaptive_csv,
              const std::string& png_path, const std::string& title) {
  if (!adaptive_csv.empty()) checkTraceCsv(adaptive_csv);
  if (!nonadaptive_csv.empty()) checkTraceCsv(nonadaptive_csv);
  const std::string a = adaptive_csv.empty() ? "" : gnuplotQuoted(adaptive_csv);
  const std::string n = nonadaptive_csv.empty() ? "" : gnuplotQuoted(nonadaptive_csv);
  const std::string main = a.empty() ? n : a;  // the run whose torques etc. are shown
  const std::string main_name = a.empty() ? "non-adaptive" : "adaptive";
  std::ostringstream gp;
  gp << "set terminal pngcairo size 1600,1500 font 'sans,10'\n"
     << "set output " << gnuplotQuoted(png_path) << "\n"
     << "set datafile separator ','\nset datafile columnheaders\nset grid\n"
     << "set key top right\n"
     << "set multiplot layout 3,2 title " << gnuplotQuoted(title) << "\n";

  std::vector<std::string> err;
  if (!a.empty()) err.push_back(a + " using 't':'err_norm' with lines lw 1.5 title 'adaptive'");
  if (!n.empty()) err.push_back(n + " using 't':'err_norm' with lines lw 1.5 title 'non-adaptive'");
  panel(gp, "(a) tracking error ||p_r - p||", "t [s]", "error", err, "set logscale y\n");

  std::vector<std::string> path{
      main +
      " using (column('t') <= 60 ? column('x_r') : NaN):'y_r' with lines dt 2 lw 2 "
      "title 'reference'"};
  if (!a.empty())
    path.push_back(
        a + " using (column('t') <= 60 ? column('x') : NaN):'y' with lines title 'adaptive'");
  if (!n.empty())
    path.push_back(
        n + " using (column('t') <= 60 ? column('x') : NaN):'y' with lines title 'non-adaptive'");
  panel(gp, "(b) path, first 60 s", "x [m]", "y [m]", path, "set size ratio -1\n");
  gp << "set size noratio\n";

  panel(gp, "(c) wheel torques (" + main_name + ")", "t [s]", "torque [N m]",
        {main + " using 't':'tau_r' with lines title 'tau_r'",
         main + " using 't':'tau_l' with lines title 'tau_l'"});
  panel(gp, "(d) velocities (" + main_name + ")", "t [s]", "v [m/s], omega [rad/s]",
        {main + " using 't':'v' with lines title 'v'",
         main + " using 't':'omega' with lines title 'omega'",
         main + " using 't':'v_r' with lines dt 2 title 'v_r'",
         main + " using 't':'omega_r' with lines dt 2 title 'omega_r'"});
  if (!a.empty()) {
    panel(gp, "(e) innovations (adaptive)", "t [s]", "i_k [N m]",
          {a + " using 't':'innov_r' with lines title 'i_r'",
           a + " using 't':'innov_l' with lines title 'i_l'"});
    panel(gp, "(f) mean of diag(P_k) (adaptive)", "t [s]", "mean diag(P)",
          {a + " using 't':'p_diag_mean' with lines lw 1.5 title 'mean diag(P)'"},
          "set logscale y\n");
  }
  gp << "unset multiplot\n";

  const std::filesystem::path script =
      std::filesystem::path(png_path).replace_extension(".gnuplot");
  try {
    runGnuplot(script, gp.str());
  } catch (...) {
    std::error_code ignored;
    std::filesystem::remove(png_path, ignored);  // no blank or partial figure
    throw;
  }
}

}  // namespace nadc::cli
