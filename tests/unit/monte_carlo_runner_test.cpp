// nadc mc's runner: the same numbers for any number of threads, and for a run alone.
#include "monte_carlo_runner.hpp"

#include <gtest/gtest.h>

#include <bit>
#include <cstdint>

namespace nadc::cli {
namespace {

/// Bit patterns, so that NaN figures compare equal to themselves.
std::vector<std::uint64_t> bits(const std::vector<MonteCarloRun>& runs) {
  std::vector<std::uint64_t> out;
  for (const MonteCarloRun& run : runs) {
    out.push_back(run.seed);
    for (const RunFigures& f : run.figures)
      for (const RunFigureField& field : kRunFigureFields)
        out.push_back(std::bit_cast<std::uint64_t>(f.*field.member));
  }
  return out;
}

TEST(MonteCarloRunner, results_are_the_same_for_any_job_count_and_for_a_run_alone) {
  // GIVEN two configurations of a 20 s run (fault at 8-12 s) and 5 runs
  Scenario s;
  s.timing.duration_s = 20;
  const std::vector<MonteCarloConfiguration> configurations{
      {"paper_adaptive", "paper", s, ControllerKind::kAdaptive},
      {"paper_nonadaptive", "paper", s, ControllerKind::kNonAdaptive}};
  const std::vector<KeyDistribution> vary{
      parseVaryAssignment("disturbance.fault_time_s=uniform(8, 12)"),
      parseVaryAssignment("disturbance.fault_factor=uniform(2, 20)")};
  const std::vector<std::size_t> all{0, 1, 2, 3, 4};
  // WHEN run on 1 and on 3 threads, and run 3 alone
  const auto one = runMonteCarlo(configurations, vary, 5, all, 1);
  const auto three = runMonteCarlo(configurations, vary, 5, all, 3);
  const auto alone = runMonteCarlo(configurations, vary, 5, {3}, 2);
  // THEN every figure is the same bits
  EXPECT_EQ(bits(one), bits(three));
  EXPECT_EQ(bits(alone), bits({one[3]}));
  EXPECT_EQ(one[3].drawn, alone[0].drawn);
  EXPECT_EQ(one[3].index, 3u);
  // and the runs differ from each other (the draws and seeds act)
  EXPECT_NE(one[0].figures[0].rms_after_m, one[1].figures[0].rms_after_m);
}

TEST(MonteCarloRunner, a_failing_run_is_rethrown) {
  Scenario s;
  s.timing.duration_s = 1;
  const std::vector<MonteCarloConfiguration> configurations{
      {"a", "a", s, ControllerKind::kAdaptive}};
  const std::vector<KeyDistribution> vary{
      parseVaryAssignment("disturbance.fault_factor=normal(0, 1)")};
  std::vector<std::size_t> runs(40);
  for (std::size_t i = 0; i < runs.size(); ++i) runs[i] = i;
  EXPECT_THROW(runMonteCarlo(configurations, vary, 1, runs, 2), std::invalid_argument);
}

}  // namespace
}  // namespace nadc::cli
