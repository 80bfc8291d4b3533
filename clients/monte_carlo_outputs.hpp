#pragma once
// What nadc mc leaves: runs.csv (a row per run: its seed, drawn values and every figure of
// every configuration), summary.csv and paired.csv, summary.txt (also printed) and boxplots.png.
#include <ostream>
#include <string>
#include <vector>

#include "monte_carlo_runner.hpp"

namespace nadc::cli {

struct MonteCarloStudy {
  std::vector<MonteCarloConfiguration> configurations;
  std::vector<KeyDistribution> vary;
  std::uint64_t base_seed{1};
  std::vector<MonteCarloRun> runs;
};

/// The summary: per configuration and figure the mean and median with their 95 % intervals;
/// per configuration after the first, the paired differences against the first (mean with its
/// 95 % interval, median, Wilcoxon signed-rank two-sided p).
void printMonteCarloSummary(std::ostream& out, const MonteCarloStudy& study);
/// Writes runs.csv, summary.csv, paired.csv, summary.txt and boxplots.png into dir; throws on
/// failure (gnuplot missing: std::runtime_error).
void writeMonteCarloOutputs(const std::string& dir, const MonteCarloStudy& study);

}  // namespace nadc::cli
