// Hot paths are heap-free: a control step and a plant step allocate nothing (house rule
// "Step functions: no exceptions, no allocation, no logging").
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <limits>
#include <memory>
#include <vector>

#include "allocation_counter.hpp"
#include "nadc/control/dynamic_controller.hpp"
#include "nadc/health/command_gate.hpp"
#include "nadc/robot/robot_simulator.hpp"
#include "nadc/scenario/scenario.hpp"

namespace nadc {
namespace {

using test::AllocationCounts;
using test::AllocationGuard;

/// Inputs of a realistic run (the first 15 s of the paper scenario, across the disturbance),
/// recorded before any counting starts.
std::vector<ControllerInput> recordedInputs(ControllerKind kind) {
  const Scenario scenario = paperScenario();
  const DynamicController controller(controllerConfig(scenario, kind));
  auto state = std::make_unique<ControllerState>();
  controller.initialise(*state, weightSeed(scenario, 1));
  RobotSimulator robot(simulatorConfig(scenario), initialPlantState(scenario, 1),
                       noiseSeed(scenario, 1));
  const TrajectoryConfig trajectory = trajectoryForRobot(scenario, 1);
  std::vector<ControllerInput> inputs;
  for (long k = 0; k < 300; ++k) {
    const Measurement m = robot.sample();
    const ControllerInput in{m.pose, m.nu_radps, robot.lastApplied(),
                             sampleTrajectory(trajectory, k * scenario.timing.T_s),
                             sampleTrajectory(trajectory, (k + 1) * scenario.timing.T_s)};
    inputs.push_back(in);
    robot.advance(controller.step(*state, in).tau_Nm);
  }
  return inputs;
}

void expectControlStepsDoNotAllocate(ControllerKind kind, CovarianceForm form,
                                     bool estimator_options = false,
                                     ControlLaw law = ControlLaw::kCertaintyEquivalence) {
  // GIVEN a constructed, initialised controller and recorded inputs
  const std::vector<ControllerInput> inputs = recordedInputs(kind);
  Scenario scenario = paperScenario();
  scenario.kalman.form = form;
  scenario.law = law;
  if (estimator_options) {  // every option of the update at once
    scenario.kalman.q_weights = 1e-4;
    scenario.kalman.forgetting = 0.999;
    scenario.kalman.adaptive_r = true;
    scenario.kalman.gate_nis = 13.8;
    scenario.kalman.reset_after_rejections = 5;
  }
  const DynamicController controller(controllerConfig(scenario, kind));
  auto state = std::make_unique<ControllerState>();
  controller.initialise(*state, weightSeed(scenario, 1));
  std::vector<ControllerOutput> outputs(inputs.size());
  AllocationCounts counts;
  {
    // WHEN every step of the run, the start-up step included, is taken under the guard
    const AllocationGuard guard;
    for (std::size_t k = 0; k < inputs.size(); ++k) outputs[k] = controller.step(*state, inputs[k]);
    counts = guard.counts();
  }
  // THEN nothing was allocated or freed
  EXPECT_EQ(counts.operator_new, 0);
  EXPECT_EQ(counts.malloc, 0);
  EXPECT_EQ(counts.frees, 0);
  EXPECT_EQ(state->steps, inputs.size());
  if (kind == ControllerKind::kAdaptive && !estimator_options) {
    EXPECT_EQ(state->kalman.updates, inputs.size() - 1);
  }
}

TEST(Allocation, counter_sees_operator_new_and_malloc) {
  // GIVEN the counting allocator
  AllocationCounts counts;
  {
    const AllocationGuard guard;
    // WHEN a std::vector and an Eigen dynamic matrix are allocated
    auto vector = std::make_unique<std::vector<double>>(100);
    Eigen::MatrixXd matrix = Eigen::MatrixXd::Ones(20, 20);
    EXPECT_EQ(matrix.sum(), 400.0);
    vector.reset();
    counts = guard.counts();
  }
  // THEN operator new is counted, and, where malloc is interposed (glibc without
  // sanitizers), Eigen's aligned_malloc (which calls std::malloc) too
  EXPECT_GE(counts.operator_new, 2);
  if (test::countsMalloc()) {
    EXPECT_GE(counts.malloc, 1);
  }
  EXPECT_GE(counts.frees, 2);
}

TEST(Allocation, adaptive_control_step_does_not_allocate) {
  expectControlStepsDoNotAllocate(ControllerKind::kAdaptive, CovarianceForm::kStandard);
}

TEST(Allocation, adaptive_control_step_with_joseph_form_does_not_allocate) {
  expectControlStepsDoNotAllocate(ControllerKind::kAdaptive, CovarianceForm::kJoseph);
}

TEST(Allocation, adaptive_control_step_with_every_estimator_option_does_not_allocate) {
  expectControlStepsDoNotAllocate(ControllerKind::kAdaptive, CovarianceForm::kJoseph, true);
}

TEST(Allocation, cautious_control_step_does_not_allocate) {
  expectControlStepsDoNotAllocate(ControllerKind::kAdaptive, CovarianceForm::kStandard, false,
                                  ControlLaw::kCautious);
}

TEST(Allocation, cautious_control_step_with_every_estimator_option_does_not_allocate) {
  expectControlStepsDoNotAllocate(ControllerKind::kAdaptive, CovarianceForm::kJoseph, true,
                                  ControlLaw::kCautious);
}

TEST(Allocation, non_adaptive_control_step_does_not_allocate) {
  expectControlStepsDoNotAllocate(ControllerKind::kNonAdaptive, CovarianceForm::kStandard);
}

TEST(Allocation, rejected_input_does_not_allocate) {
  // GIVEN an adaptive controller and a non-finite input
  const Scenario scenario = paperScenario();
  const DynamicController controller(controllerConfig(scenario, ControllerKind::kAdaptive));
  auto state = std::make_unique<ControllerState>();
  controller.initialise(*state, 1);
  ControllerInput bad;
  bad.pose(0) = std::numeric_limits<double>::quiet_NaN();
  AllocationCounts counts;
  {
    // WHEN it is stepped
    const AllocationGuard guard;
    const ControllerOutput out = controller.step(*state, bad);
    counts = guard.counts();
    EXPECT_EQ(out.status, StepStatus::kRejectedInput);
  }
  // THEN nothing was allocated
  EXPECT_EQ(counts.allocations(), 0);
}

TEST(Allocation, plant_advance_and_sample_do_not_allocate) {
  // GIVEN the paper robot simulator (noise on, payload and fault due at step 200) and an
  // injected extra event
  const Scenario scenario = paperScenario();
  RobotSimulator robot(simulatorConfig(scenario), initialPlantState(scenario, 1),
                       noiseSeed(scenario, 1));
  DisturbanceEvent extra;
  extra.kind = DisturbanceEvent::Kind::kFrictionFault;
  extra.time_s = 12.0;
  extra.fault = scenario.disturbances.fault;  // the paper's factor 10
  extra.fault.wheel = Wheel::kLeft;
  AllocationCounts counts;
  Measurement last;
  {
    // WHEN 300 intervals are sampled and advanced under the guard (across both switches)
    const AllocationGuard guard;
    ASSERT_TRUE(robot.inject(extra));
    for (int k = 0; k < 300; ++k) {
      last = robot.sample();
      robot.advance({30.0 + 0.01 * k, 60.0 - 0.1 * k});
    }
    counts = guard.counts();
  }
  // THEN nothing was allocated, and the disturbances did happen
  EXPECT_EQ(counts.allocations(), 0);
  EXPECT_EQ(counts.frees, 0);
  EXPECT_EQ(robot.params().m_c_kg, 45.0);
  EXPECT_EQ(robot.params().friction[4], 5.0);
  EXPECT_TRUE(last.pose.allFinite());
}

TEST(Allocation, command_gate_update_does_not_allocate) {
  // GIVEN the paper scenario's command gate
  const Scenario scenario = paperScenario();
  CommandGate gate(commandGateConfig(scenario));
  const double T = scenario.timing.T_s;
  AllocationCounts counts;
  GateOutput last;
  {
    // WHEN 300 intervals pass under the guard: on-time answers, then a silence long enough to
    // brake, then answers again (every level but the E-stop), then a non-finite torque (E-stop)
    const AllocationGuard guard;
    for (std::int64_t k = 0; k < 300; ++k) {
      const double t = static_cast<double>(k) * T;
      gate.sampled(k, t, 1000 + k);
      const GateCommand answer{k, 1000 + k, Vec2{1.0, -1.0}};
      const bool silent = k >= 100 && k < 120;
      last = gate.update(t + 0.01, silent ? nullptr : &answer);
    }
    const GateCommand bad{300, 1300, Vec2{std::numeric_limits<double>::quiet_NaN(), 0.0}};
    gate.sampled(300, 300 * T, 1300);
    last = gate.update(300 * T + 0.01, &bad);
    counts = guard.counts();
  }
  // THEN nothing was allocated, the silence braked and the NaN latched the E-stop
  EXPECT_EQ(counts.allocations(), 0);
  EXPECT_EQ(counts.frees, 0);
  EXPECT_GT(gate.counters().stale_intervals, 0u);
  EXPECT_EQ(gate.level(), GateLevel::kEstop);
  EXPECT_EQ(last.tau_Nm, Vec2::Zero());
}

}  // namespace
}  // namespace nadc
