// nadc mc's core: distributions of scenario keys, seeded draws, and the figures of a run.
#include "nadc/scenario/monte_carlo.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <stdexcept>
#include <string>

#include "nadc/record/run_figures.hpp"
#include "nadc/scenario/scenario_keys.hpp"

namespace nadc {
namespace {

std::string errorOf(const std::string& key, const std::string& distribution) {
  try {
    parseKeyDistribution(key, distribution);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(MonteCarlo, bad_distributions_are_refused_naming_the_key_and_the_fault) {
  EXPECT_NE(errorOf("disturbance.nope", "uniform(1, 2)").find("unknown key 'disturbance.nope'"),
            std::string::npos);
  EXPECT_NE(errorOf("disturbance.fault_factor", "gamma(1, 2)").find("unknown distribution 'gamma'"),
            std::string::npos);
  EXPECT_NE(errorOf("disturbance.fault_factor", "uniform(2)").find("uniform takes 2 numbers"),
            std::string::npos);
  EXPECT_NE(errorOf("disturbance.fault_factor", "uniform(3, 2)").find("a < b"), std::string::npos);
  EXPECT_NE(errorOf("disturbance.fault_factor", "uniform(x, 2)").find("'x' is not a finite"),
            std::string::npos);
  EXPECT_NE(errorOf("disturbance.fault_factor", "normal(1, 0)").find("sigma > 0"),
            std::string::npos);
  EXPECT_NE(errorOf("disturbance.fault_wheel", "uniform(0, 1)").find("needs a number key"),
            std::string::npos);
  EXPECT_NE(errorOf("disturbance.fault_wheel", "choice(right, middle)").find("middle"),
            std::string::npos);
  EXPECT_NE(errorOf("disturbance.fault_factor", "uniform(1, 2").find("NAME(ARGUMENTS)"),
            std::string::npos);
  EXPECT_NE(errorOf("disturbance.fault_time_s", "same(disturbance.fault_wheel)").find("is one of"),
            std::string::npos);
  EXPECT_THROW(parseVaryAssignment("uniform(1,2)"), std::invalid_argument);
}

TEST(MonteCarlo, run_i_draws_the_same_whatever_else_runs) {
  // GIVEN the default scenario and a few distributions
  const std::vector<KeyDistribution> vary{
      parseVaryAssignment("disturbance.fault_time_s=uniform(10, 40)"),
      parseVaryAssignment("disturbance.payload_time_s=same(disturbance.fault_time_s)"),
      parseVaryAssignment("disturbance.fault_wheel=choice(right, left)"),
      parseVaryAssignment("disturbance.payload_mass_kg=normal(15, 5, 5, 25)"),
      parseVaryAssignment("controller.kd=const(0.3)")};
  const Scenario base;
  std::set<std::string> wheels;
  double sum = 0;
  constexpr int kRuns = 2000;
  for (int i = 0; i < kRuns; ++i) {
    std::vector<std::string> drawn, again;
    const Scenario s = drawScenario(base, vary, 7, static_cast<std::size_t>(i), &drawn);
    // THEN run i is a function of (base seed, i) only
    const Scenario t = drawScenario(base, vary, 7, static_cast<std::size_t>(i), &again);
    ASSERT_EQ(drawn, again);
    EXPECT_EQ(s.seed, t.seed);
    EXPECT_EQ(s.seed, monteCarloRunSeed(7, static_cast<std::size_t>(i)));
    // and each value follows its distribution
    EXPECT_GE(s.disturbances.fault_time_s, 10);
    EXPECT_LT(s.disturbances.fault_time_s, 40);
    EXPECT_EQ(s.disturbances.payload_time_s, s.disturbances.fault_time_s);
    EXPECT_GE(s.disturbances.payload.mass_kg, 5);
    EXPECT_LE(s.disturbances.payload.mass_kg, 25);
    EXPECT_EQ(s.kd, 0.3);
    wheels.insert(drawn[2]);
    sum += (s.disturbances.fault_time_s - 10) / 30;
  }
  EXPECT_EQ(wheels, (std::set<std::string>{"left", "right"}));
  // U(0, 1) has mean 1/2 and variance 1/12: 4 standard errors of the mean of 2000.
  EXPECT_NEAR(sum / kRuns, 0.5, 4 * std::sqrt(1.0 / 12 / kRuns));
  // Another base seed draws other values.
  std::vector<std::string> a, b;
  drawScenario(base, vary, 7, 0, &a);
  drawScenario(base, vary, 8, 0, &b);
  EXPECT_NE(a[0], b[0]);
}

TEST(MonteCarlo, a_draw_outside_a_keys_range_names_the_run_and_the_key) {
  // GIVEN a factor N(0, 1): half of the draws are negative, which the key refuses
  const std::vector<KeyDistribution> vary{
      parseVaryAssignment("disturbance.fault_factor=normal(0, 1)")};
  std::string message;
  for (std::size_t i = 0; i < 20 && message.empty(); ++i) {
    try {
      drawScenario(Scenario{}, vary, 1, i);
    } catch (const std::invalid_argument& e) {
      message = e.what();
    }
  }
  EXPECT_NE(message.find("run "), std::string::npos);
  EXPECT_NE(message.find("disturbance.fault_factor = -"), std::string::npos);
}

/// A trace of 180 s at T = 0.05 s with err(t) given.
template <typename Error>
std::vector<TraceRow> syntheticTrace(Error err) {
  std::vector<TraceRow> trace;
  for (long k = 0; k <= 3600; ++k) {
    TraceRow r;
    r.k = k;
    r.t = static_cast<double>(k) * 0.05;
    r.err_norm = err(r.t);
    r.nis = r.t >= 60 ? 3.0 : 100.0;
    trace.push_back(r);
  }
  return trace;
}

TEST(MonteCarlo, run_figures_follow_their_definitions) {
  // GIVEN an error of 1 mm, 10 mm over [10, 20) s, 1 mm again; the change at 10 s
  const auto trace =
      syntheticTrace([](double t) { return t >= 10 - 1e-9 && t < 20 - 1e-9 ? 0.01 : 0.001; });
  const RunFigures f = computeRunFigures(trace, 10.0);
  EXPECT_NEAR(f.rms_settled_m, 0.001, 1e-15);
  EXPECT_DOUBLE_EQ(f.peak_after_m, 0.01);
  // [10, 40): 200 samples at 10 mm, 400 at 1 mm
  EXPECT_NEAR(f.rms_after_m, std::sqrt((200 * 1e-4 + 400 * 1e-6) / 600), 1e-15);
  // THEN recovered when the 5 s window (100 samples) holds at most one 10 mm sample
  // (rms² ≤ (1.5 mm)² ⇔ m ≤ 1.26): the window ending at 24.90 s, the last such one at 19.95 s
  EXPECT_EQ(f.recovered, 1.0);
  EXPECT_NEAR(f.recovery_time_s, 14.90, 1e-9);
  EXPECT_DOUBLE_EQ(f.nis_mean, 3.0);
  EXPECT_DOUBLE_EQ(f.saturation_fraction, 0.0);
}

TEST(MonteCarlo, a_run_that_never_settles_is_censored_at_its_end) {
  const auto trace = syntheticTrace([](double t) { return t < 10 - 1e-9 ? 0.001 : 0.002; });
  const RunFigures f = computeRunFigures(trace, 10.0);
  EXPECT_EQ(f.recovered, 0.0);
  EXPECT_NEAR(f.recovery_time_s, 170.0, 1e-9);
  // Without a change the figures about it are NaN.
  const RunFigures none = computeRunFigures(trace, std::nullopt);
  EXPECT_TRUE(std::isnan(none.recovery_time_s));
  EXPECT_TRUE(std::isnan(none.peak_after_m));
}

}  // namespace
}  // namespace nadc
