// The core under floating-point traps: FE_INVALID, FE_DIVBYZERO and FE_OVERFLOW raise
// SIGFPE, so a NaN or Inf made inside the core fails the test at its source, and bad inputs
// must be refused before any arithmetic touches them.
#include <fenv.h>
#include <gtest/gtest.h>

#include <limits>
#include <memory>

#include "nadc/control/dynamic_controller.hpp"
#include "nadc/scenario/scenario.hpp"
#include "nadc/scenario/simulation.hpp"

namespace nadc {
namespace {

class FloatingPointTraps : public ::testing::Test {
 protected:
  void SetUp() override {
    feclearexcept(FE_ALL_EXCEPT);
    feenableexcept(FE_INVALID | FE_DIVBYZERO | FE_OVERFLOW);
  }
  void TearDown() override { fedisableexcept(FE_ALL_EXCEPT); }
};

TEST_F(FloatingPointTraps, the_paper_scenario_runs_without_a_trap) {
  Scenario s = paperScenario();
  s.timing.duration_s = 60;  // past the disturbance and the estimator's recovery
  for (ControllerKind kind : {ControllerKind::kAdaptive, ControllerKind::kNonAdaptive}) {
    const auto trace = simulate(s, kind);
    EXPECT_EQ(trace.size(), 1201u);
  }
}

TEST_F(FloatingPointTraps, joseph_form_gating_resets_and_projection_run_without_a_trap) {
  Scenario s = paperScenario();
  s.timing.duration_s = 60;
  s.kalman.form = CovarianceForm::kJoseph;
  s.kalman.gate_nis = 13.8;
  s.kalman.reset_after_rejections = 5;
  s.kalman.variance_floor = 1e-6;
  s.kalman.variance_ceiling = 1e4;
  s.project_gain = true;
  const auto trace = simulate(s, ControllerKind::kAdaptive);
  EXPECT_EQ(trace.size(), 1201u);
}

TEST_F(FloatingPointTraps, a_degenerate_initial_gain_does_not_trap_or_stall) {
  // ĝ1 = ĝ2 makes Ĝ singular; with the projection on the loop must still track.
  Scenario s = paperScenario();
  s.timing.duration_s = 20;
  s.init.fixed_gain = true;
  s.init.g1_0 = 0.5;
  s.init.g2_0 = 0.5;
  s.project_gain = true;
  const auto trace = simulate(s, ControllerKind::kAdaptive);
  // The robot starts 0.3 m off; after 10 s it must be on the reference (paper-level error).
  EXPECT_LT(trace.at(190).err_norm, 0.02);
}

TEST_F(FloatingPointTraps, non_finite_and_absurd_inputs_are_refused_with_the_state_unchanged) {
  const Scenario s = paperScenario();
  const DynamicController controller(controllerConfig(s, ControllerKind::kAdaptive));
  auto state = std::make_unique<ControllerState>();
  controller.initialise(*state, 1);
  ControllerInput good;
  good.pose << -0.2, 0.2, 1.1;
  good.ref_now.pose << 0, 0, 1.2;
  good.ref_next.pose << 0.01, 0.03, 1.2;
  good.ref_now.v_mps = good.ref_next.v_mps = 1.2;
  const ControllerOutput first = controller.step(*state, good);
  ASSERT_EQ(first.status, StepStatus::kOk);

  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<ControllerInput> bad(7, good);
  bad[0].pose(0) = nan;
  bad[1].nu_radps(1) = inf;
  bad[2].tau_applied_Nm(0) = -inf;
  bad[3].ref_next.v_mps = nan;
  bad[4].ref_now.pose(2) = inf;
  bad[5].nu_radps(0) = 1e9;  // absurd wheel speed
  bad[6].pose(1) = 1e12;     // absurd position
  const auto weights_before = state->kalman.w;
  const auto steps_before = state->steps;
  for (const ControllerInput& in : bad) {
    const ControllerOutput out = controller.step(*state, in);
    EXPECT_EQ(out.status, StepStatus::kRejectedInput);
    EXPECT_TRUE(out.tau_Nm.allFinite());
    EXPECT_EQ(out.tau_Nm, first.tau_Nm);  // the last good command
  }
  EXPECT_EQ(state->kalman.w, weights_before);
  EXPECT_EQ(state->steps, steps_before);
  EXPECT_EQ(state->rejected, bad.size());
}

}  // namespace
}  // namespace nadc
