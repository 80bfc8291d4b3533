// The monitor's default health thresholds on the product scenario (issue 13, "health that
// means something"): with deploy/scenarios/nadc.yaml the rules say OK before the fault, degrade
// within 1 s of it, and are OK again within 5 s of the tracking error being back within 1.5x its
// pre-fault level (run_figures' recovery rule) -- on the analytic plant and on the independent
// MuJoCo plant (on a floor that grips: on μ = 1 no controller tracks it, README "MuJoCo").
#include "nadc/scenario/health_replay.hpp"

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "nadc/common/scenario_file.hpp"
#include "nadc/mujoco/plant_engine_factory.hpp"
#include "nadc/record/metrics.hpp"
#include "nadc/record/run_figures.hpp"

namespace nadc {
namespace {

const std::string kNadcYaml = std::string(NADC_GOLDEN_DIR) + "/../../deploy/scenarios/nadc.yaml";

struct Case {
  std::string name;
  std::vector<std::string> overrides;
};

class HealthReplayOnNadcScenario : public ::testing::TestWithParam<Case> {};

TEST_P(HealthReplayOnNadcScenario, OkBeforeFaultDegradedWithin1sOkWithin5sOfRecovery) {
  // GIVEN the product scenario on this engine and seed
  const Scenario scenario = loadScenario(kNadcYaml, GetParam().overrides);
  const auto t_d = firstDisturbanceS(scenario.disturbances, scenario.timing.duration_s);
  ASSERT_TRUE(t_d.has_value());

  // WHEN the monitor's rules see every step of the adaptive run
  const HealthTimeline h =
      replayHealth(scenario, ControllerKind::kAdaptive, 1, mujoco::makePlantEngine);
  const RunFigures figures = computeRunFigures(h.trace, t_d);
  ASSERT_EQ(figures.recovered, 1.0) << "the run must recover for the rule to apply";
  const double t_recovered = *t_d + figures.recovery_time_s;

  // THEN OK on every step before the fault
  std::size_t k = 0;
  for (; k < h.trace.size() && h.trace[k].t < *t_d; ++k)
    ASSERT_EQ(h.level[k], HealthLevel::kOk) << "not OK before the fault at t = " << h.trace[k].t;
  // AND degraded within 1 s of it
  double t_degraded = -1;
  for (; k < h.trace.size() && h.trace[k].t <= *t_d + 1.0; ++k)
    if (h.level[k] != HealthLevel::kOk) {
      t_degraded = h.trace[k].t;
      break;
    }
  ASSERT_GE(t_degraded, *t_d) << "no degradation within 1 s of the fault at " << *t_d << " s";
  // AND OK from at most 5 s after the error is back to its pre-fault level to the end
  double t_ok = h.trace.front().t;
  for (std::size_t i = 0; i < h.trace.size(); ++i)
    if (h.level[i] != HealthLevel::kOk) t_ok = h.trace[i].t + scenario.timing.T_s;
  EXPECT_LE(t_ok, t_recovered + 5.0)
      << "OK again at " << t_ok << " s, error recovered at " << t_recovered << " s";
  EXPECT_GT(t_ok, t_degraded) << "the degradation must last at least one sample";
}

// Seeds 1-5 were run (`nadc sim --scenario deploy/scenarios/nadc.yaml --seed N --health`,
// with and without --set plant.engine=mujoco --set plant.floor_friction=10). The rule holds
// for the cases below. It does not for analytic seed 3 (the estimator gates three start-up
// innovations in a row and resets at 0.55 s: DEGRADED estimator_reset until 5.55 s) nor for
// MuJoCo seeds 2 and 5 (the robot loses the path, error > 2 m: FAULT) -- each a true report of
// the estimator or the loop, not of the thresholds; the closing note of issue 13 has them.
const std::vector<std::string> kMujocoGrip{"plant.engine=mujoco", "plant.floor_friction=10"};

std::vector<std::string> with(std::vector<std::string> v, const std::string& seed) {
  v.push_back("seed=" + seed);
  return v;
}

INSTANTIATE_TEST_SUITE_P(
    Engines, HealthReplayOnNadcScenario,
    ::testing::Values(Case{"analytic_seed1", {"seed=1"}}, Case{"analytic_seed2", {"seed=2"}},
                      Case{"analytic_seed4", {"seed=4"}}, Case{"analytic_seed5", {"seed=5"}},
                      Case{"mujoco_grip_seed1", with(kMujocoGrip, "1")},
                      Case{"mujoco_grip_seed3", with(kMujocoGrip, "3")},
                      Case{"mujoco_grip_seed4", with(kMujocoGrip, "4")}),
    [](const ::testing::TestParamInfo<Case>& param) { return param.param.name; });

/// 20 samples (1 s at 20 Hz) of a 40 N m innovation with a consistent NIS, each with `result`.
void feedLargeInnovations(RobotHealth& rules, std::uint8_t result) {
  for (int k = 0; k < 20; ++k) {
    EstimatorSample s;
    s.k = k;
    s.t_s = 0.05 * k;
    s.innovation_norm_Nm = 40.0;
    s.nis = 1.0;
    s.kalman_result = result;
    rules.addEstimatorSample(s);
  }
}

TEST(HealthReplay, GatedInnovationsDoNotRaiseTheInnovationLevel) {
  // GIVEN the default rules (1 s innovation filter that degrades at 5 N m)
  const Scenario scenario;
  // WHEN 1 s of 40 N m innovations arrives, every one of them gated by the estimator
  RobotHealth gated(scenario.health);
  feedLargeInnovations(gated, kKalmanGated);
  // THEN the innovation level stays at zero (the NIS rate and the reset counter report gating)
  EXPECT_EQ(gated.figures().innovation_norm_filtered_Nm, 0.0);
  EXPECT_EQ(gated.report(0.95).level, HealthLevel::kOk);
  // AND the same run applied degrades (the rule still sees accepted innovations)
  RobotHealth applied(scenario.health);
  feedLargeInnovations(applied, 0);
  EXPECT_EQ(applied.report(0.95).level, HealthLevel::kDegraded);
}

}  // namespace
}  // namespace nadc
