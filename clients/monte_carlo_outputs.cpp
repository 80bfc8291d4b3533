#include "monte_carlo_outputs.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "fig4_plot.hpp"
#include "nadc/record/statistics.hpp"

namespace nadc::cli {
namespace {

namespace fs = std::filesystem;

/// A number for a table: 4 significant digits, "-" for NaN.
std::string cell(double v) {
  if (std::isnan(v)) return "-";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4g", v);
  return buf;
}
/// A number for a CSV: round-trip precision, empty for NaN (a missing value to gnuplot too).
std::string csv(double v) {
  if (std::isnan(v)) return "";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

std::vector<double> figureValues(const MonteCarloStudy& study, std::size_t configuration,
                                 const RunFigureField& field) {
  std::vector<double> v;
  for (const MonteCarloRun& run : study.runs) v.push_back(run.figures[configuration].*field.member);
  return v;
}

/// Paired differences configuration − first, over the runs where both are finite.
std::vector<double> pairedDifferences(const MonteCarloStudy& study, std::size_t configuration,
                                      const RunFigureField& field) {
  std::vector<double> d;
  for (const MonteCarloRun& run : study.runs) {
    const double a = run.figures[0].*field.member, b = run.figures[configuration].*field.member;
    if (std::isfinite(a) && std::isfinite(b)) d.push_back(b - a);
  }
  return d;
}

std::string interval(const Estimate& e) {
  return cell(e.value) + " [" + cell(e.lower) + ", " + cell(e.upper) + "]";
}

void writeFile(const fs::path& path, const std::string& text) {
  std::ofstream out(path);
  if (!(out << text) || !out.flush()) throw std::runtime_error("cannot write " + path.string());
}

std::string runsCsv(const MonteCarloStudy& study) {
  std::ostringstream out;
  out << "run,seed";
  for (const KeyDistribution& d : study.vary) out << ',' << d.key;
  for (const MonteCarloConfiguration& c : study.configurations)
    for (const RunFigureField& f : kRunFigureFields) out << ',' << c.label << '.' << f.name;
  out << '\n';
  for (const MonteCarloRun& run : study.runs) {
    out << run.index << ',' << run.seed;
    for (const std::string& v : run.drawn) out << ',' << v;
    for (const RunFigures& figures : run.figures)
      for (const RunFigureField& f : kRunFigureFields) out << ',' << csv(figures.*f.member);
    out << '\n';
  }
  return out.str();
}

std::string summaryCsv(const MonteCarloStudy& study) {
  std::ostringstream out;
  out << "configuration,figure,unit,n,mean,mean_ci_lower,mean_ci_upper,median,median_ci_lower,"
         "median_ci_upper\n";
  for (std::size_t c = 0; c < study.configurations.size(); ++c)
    for (const RunFigureField& f : kRunFigureFields) {
      const std::vector<double> v = finiteValues(figureValues(study, c, f));
      const Estimate mean = meanWithInterval(v), med = medianWithInterval(v);
      out << study.configurations[c].label << ',' << f.name << ',' << f.unit << ',' << v.size()
          << ',' << csv(mean.value) << ',' << csv(mean.lower) << ',' << csv(mean.upper) << ','
          << csv(med.value) << ',' << csv(med.lower) << ',' << csv(med.upper) << '\n';
    }
  return out.str();
}

std::string pairedCsv(const MonteCarloStudy& study) {
  std::ostringstream out;
  out << "configuration,baseline,figure,unit,n,zeros,mean_difference,mean_ci_lower,mean_ci_upper,"
         "median_difference,w_plus,z,p_exact,p_normal\n";
  for (std::size_t c = 1; c < study.configurations.size(); ++c)
    for (const RunFigureField& f : kRunFigureFields) {
      const std::vector<double> d = pairedDifferences(study, c, f);
      const Estimate mean = meanWithInterval(d);
      const SignedRankTest w = wilcoxonSignedRank(d);
      out << study.configurations[c].label << ',' << study.configurations[0].label << ',' << f.name
          << ',' << f.unit << ',' << d.size() << ',' << w.zeros << ',' << csv(mean.value) << ','
          << csv(mean.lower) << ',' << csv(mean.upper) << ',' << csv(median(d)) << ','
          << csv(w.w_plus) << ',' << csv(w.z) << ',' << csv(w.p_exact) << ',' << csv(w.p_normal)
          << '\n';
    }
  return out.str();
}

/// One box per configuration for each figure but `recovered` (a 0/1 value: its mean is the
/// summary's recovered fraction) and those without a value.
std::string boxplotScript(const MonteCarloStudy& study, const fs::path& runs_csv,
                          const fs::path& png) {
  std::ostringstream gp;
  const std::size_t configurations = study.configurations.size();
  gp << "set terminal pngcairo size 1500,900 font 'sans,9' noenhanced\n"
     << "set output " << gnuplotQuoted(png.string()) << "\n"
     << "set datafile separator ','\nset datafile columnheaders\nset grid ytics\n"
     << "set style data boxplot\nset style boxplot outliers pointtype 7\nset pointsize 0.5\n"
     << "set style fill solid 0.3 border -1\nset boxwidth 0.5\nunset key\n"
     << "set xrange [0.5:" << configurations + 0.5 << "]\nset xtics rotate by -20 (";
  for (std::size_t c = 0; c < configurations; ++c)
    gp << (c ? ", " : "") << gnuplotQuoted(study.configurations[c].label) << ' ' << c + 1;
  gp << ")\nset multiplot layout 2,3 title "
     << gnuplotQuoted("nadc mc: " + std::to_string(study.runs.size()) + " runs, base seed " +
                      std::to_string(study.base_seed))
     << "\n";
  const std::size_t first_figure_column = 3 + study.vary.size();  // 1-based: run, seed, vary…
  for (std::size_t f = 0; f < kRunFigureFields.size(); ++f) {
    const RunFigureField& field = kRunFigureFields[f];
    if (field.name == "recovered") continue;
    bool any = false;  // gnuplot fails on a plot without a point (e.g. a run ending before 40 s)
    for (std::size_t c = 0; c < configurations; ++c)
      any = any || !finiteValues(figureValues(study, c, field)).empty();
    if (!any) continue;
    gp << "set title " << gnuplotQuoted(std::string(field.name)) << "\nset ylabel "
       << gnuplotQuoted(std::string(field.unit)) << "\nplot ";
    for (std::size_t c = 0; c < configurations; ++c)
      gp << (c ? ", " : "") << gnuplotQuoted(runs_csv.string()) << " using (" << c + 1
         << "):" << first_figure_column + c * kRunFigureFields.size() + f;
    gp << "\n";
  }
  gp << "unset multiplot\n";
  return gp.str();
}

}  // namespace

void printMonteCarloSummary(std::ostream& out, const MonteCarloStudy& study) {
  out << study.runs.size() << " runs, base seed " << study.base_seed
      << "; varied:" << (study.vary.empty() ? " nothing" : "") << '\n';
  for (const KeyDistribution& d : study.vary) out << "  " << d.key << " = " << d.text << '\n';
  char line[256];
  std::snprintf(line, sizeof line, "\n%-25s %-24s %4s  %-30s %-30s\n", "figure", "configuration",
                "n", "mean [95 % CI]", "median [95 % CI]");
  out << line;
  for (const RunFigureField& f : kRunFigureFields)
    for (std::size_t c = 0; c < study.configurations.size(); ++c) {
      const std::vector<double> v = finiteValues(figureValues(study, c, f));
      std::snprintf(line, sizeof line, "%-25s %-24s %4zu  %-30s %-30s\n",
                    (std::string(f.name) + " [" + std::string(f.unit) + "]").c_str(),
                    study.configurations[c].label.c_str(), v.size(),
                    interval(meanWithInterval(v)).c_str(), interval(medianWithInterval(v)).c_str());
      out << line;
    }
  if (study.configurations.size() < 2) return;
  out << "\npaired differences (configuration - " << study.configurations[0].label
      << "), Wilcoxon signed-rank two-sided p (zero differences dropped):\n";
  std::snprintf(line, sizeof line, "%-25s %-24s %4s  %-30s %-11s %-10s %-10s\n", "figure",
                "configuration", "n", "mean difference [95 % CI]", "median", "p exact", "p normal");
  out << line;
  for (const RunFigureField& f : kRunFigureFields)
    for (std::size_t c = 1; c < study.configurations.size(); ++c) {
      const std::vector<double> d = pairedDifferences(study, c, f);
      const SignedRankTest w = wilcoxonSignedRank(d);
      std::snprintf(line, sizeof line, "%-25s %-24s %4zu  %-30s %-11s %-10s %-10s\n",
                    std::string(f.name).c_str(), study.configurations[c].label.c_str(), d.size(),
                    interval(meanWithInterval(d)).c_str(), cell(median(d)).c_str(),
                    cell(w.p_exact).c_str(), cell(w.p_normal).c_str());
      out << line;
    }
}

void writeMonteCarloOutputs(const std::string& dir, const MonteCarloStudy& study) {
  const fs::path folder(dir);
  writeFile(folder / "runs.csv", runsCsv(study));
  writeFile(folder / "summary.csv", summaryCsv(study));
  if (study.configurations.size() > 1) writeFile(folder / "paired.csv", pairedCsv(study));
  std::ostringstream summary;
  printMonteCarloSummary(summary, study);
  writeFile(folder / "summary.txt", summary.str());
  const fs::path png = folder / "boxplots.png";
  try {
    runGnuplot(folder / "boxplots.gnuplot", boxplotScript(study, folder / "runs.csv", png));
  } catch (...) {
    std::error_code ignored;
    fs::remove(png, ignored);  // no blank or partial figure
    throw;
  }
}

}  // namespace nadc::cli
