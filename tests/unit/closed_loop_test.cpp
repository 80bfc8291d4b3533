// The closed loop of the paper scenario (nadc::simulate): the paper's qualitative result
// (Fig. 4(a)) as numbers, and determinism.
#include <gtest/gtest.h>

#include <cstring>
#include <string>

#include "nadc/record/metrics.hpp"
#include "nadc/scenario/simulation.hpp"

namespace nadc {
namespace {

const ErrorWindow& window(const RunMetrics& metrics, const std::string& name) {
  for (const ErrorWindow& w : metrics.windows)
    if (w.name == name) return w;
  ADD_FAILURE() << "no window " << name;
  return metrics.windows.front();
}

/// Bitwise equality of two traces (NaN-safe, and -0 ≠ +0: "bit-identical" means bits).
bool bitIdentical(const std::vector<TraceRow>& a, const std::vector<TraceRow>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    const auto va = traceValues(a[i]), vb = traceValues(b[i]);
    if (std::memcmp(va.data(), vb.data(), sizeof(double) * va.size()) != 0) return false;
  }
  return true;
}

TEST(ClosedLoop, adaptive_law_recovers_after_the_disturbance_where_the_non_adaptive_one_does_not) {
  // GIVEN the paper scenario (180 s, payload and right-wheel fault at 10 s, noise on)
  const Scenario scenario = paperScenario();
  // WHEN both laws are run
  const std::vector<TraceRow> adaptive = simulate(scenario, ControllerKind::kAdaptive);
  const std::vector<TraceRow> fixed = simulate(scenario, ControllerKind::kNonAdaptive);
  ASSERT_EQ(adaptive.size(), 3601u);
  ASSERT_EQ(fixed.size(), 3601u);
  const RunMetrics a = computeMetrics(adaptive, scenario.timing.duration_s, scenario.disturbances);
  const RunMetrics n = computeMetrics(fixed, scenario.timing.duration_s, scenario.disturbances);
  const ErrorWindow& a_late = window(a, "[40,180]");
  const ErrorWindow& n_late = window(n, "[40,180]");
  // THEN over [40, 180] s, after the adaptive law has relearnt the robot, its RMS tracking
  // error is at least 5× smaller than that of (32), which keeps the pre-fault model
  EXPECT_EQ(a_late.samples, 2801);
  EXPECT_LT(5 * a_late.rms_m, n_late.rms_m)
      << "adaptive " << a_late.rms_m << " m, non-adaptive " << n_late.rms_m << " m";
  // AND the adaptive error is back below the 1 cm that both laws achieve before the
  // disturbance (Fig. 4(a): "recovers to its earlier level")
  EXPECT_LT(a_late.rms_m, 0.01) << a_late.rms_m;
}

TEST(ClosedLoop, both_laws_track_closely_before_the_disturbance) {
  // GIVEN the paper scenario, cut at 12 s (the loop is causal: the first 12 s of the 180 s
  // run are these)
  Scenario scenario = paperScenario();
  scenario.timing.duration_s = 12.0;
  for (const ControllerKind kind : {ControllerKind::kAdaptive, ControllerKind::kNonAdaptive}) {
    // WHEN run
    const std::vector<TraceRow> trace = simulate(scenario, kind);
    const RunMetrics m = computeMetrics(trace, scenario.timing.duration_s, scenario.disturbances);
    const ErrorWindow& settled = window(m, "[5,10)");
    // THEN both have converged from the 0.3 m/0.1 rad start: RMS error over [5, 10) s below
    // 1 cm (the start error is ‖(0.2, 0.2, 0.1)‖ = 0.3)
    const char* name = kind == ControllerKind::kAdaptive ? "adaptive" : "non-adaptive";
    EXPECT_EQ(settled.samples, 100) << name;
    EXPECT_LT(settled.rms_m, 0.01) << name << ": " << settled.rms_m;
    EXPECT_NEAR(trace.front().err_norm, 0.3, 1e-12) << name;
    // AND the trace starts at the TRUE initial state at t = 0 and is sampled every T
    EXPECT_EQ(trace.front().k, 0);
    EXPECT_EQ(trace.front().t, 0.0);
    EXPECT_EQ(trace.back().k, 240);
    EXPECT_EQ(trace.back().t, 240 * 0.05);
  }
}

TEST(ClosedLoop, same_seed_gives_bit_identical_traces_and_another_seed_differs) {
  // GIVEN the paper scenario with noise, 15 s (across the disturbance), seeds 1, 1 and 2
  Scenario scenario = paperScenario();
  scenario.timing.duration_s = 15.0;
  Scenario other = scenario;
  other.seed = 2;
  // WHEN the adaptive law is run three times
  const std::vector<TraceRow> first = simulate(scenario, ControllerKind::kAdaptive);
  const std::vector<TraceRow> second = simulate(scenario, ControllerKind::kAdaptive);
  const std::vector<TraceRow> third = simulate(other, ControllerKind::kAdaptive);
  // THEN the two runs with seed 1 agree bit for bit, and seed 2 gives a different run
  EXPECT_TRUE(bitIdentical(first, second));
  EXPECT_FALSE(bitIdentical(first, third));
  // (the initial state is the same, only the noise and ŵ_0 differ)
  EXPECT_EQ(first.front().x, third.front().x);
}

TEST(ClosedLoop, deterministic_mode_does_not_depend_on_the_seed) {
  // GIVEN deterministic mode (no noise, ŵ1 = ŵ2 = 0, Ĝ_0 = I) with seeds 1 and 99
  Scenario scenario = paperScenario();
  scenario.deterministic = true;
  scenario.timing.duration_s = 12.0;
  Scenario other = scenario;
  other.seed = 99;
  // WHEN both are run
  // THEN the traces are bit-identical: nothing random is left
  EXPECT_TRUE(bitIdentical(simulate(scenario, ControllerKind::kAdaptive),
                           simulate(other, ControllerKind::kAdaptive)));
}

}  // namespace
}  // namespace nadc
