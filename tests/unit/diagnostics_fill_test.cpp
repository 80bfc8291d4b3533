// The controller's EstimatorDiagnostics: filled from the step's output and state, into a message
// the controller keeps per pending robot, with no allocation once that message has held one.
#include <gtest/gtest.h>

#include <memory>

#include "allocation_counter.hpp"
#include "nadc/control/dynamic_controller.hpp"
#include "nadc/dds/conversions.hpp"
#include "nadc/robot/robot_simulator.hpp"
#include "nadc/scenario/scenario.hpp"

namespace nadc {
namespace {

TEST(DiagnosticsFill, refills_a_kept_message_exactly_and_without_allocating) {
  // GIVEN two steps of the adaptive controller on the paper scenario
  const Scenario scenario = paperScenario();
  const DynamicController controller(controllerConfig(scenario, ControllerKind::kAdaptive));
  auto state = std::make_unique<ControllerState>();
  controller.initialise(*state, weightSeed(scenario, 1));
  RobotSimulator robot(simulatorConfig(scenario), initialPlantState(scenario, 1),
                       noiseSeed(scenario, 1));
  const TrajectoryConfig trajectory = trajectoryForRobot(scenario, 1);
  const auto step = [&](long k) {
    const Measurement m = robot.sample();
    const ControllerOutput out =
        controller.step(*state, {m.pose, m.nu_radps, robot.lastApplied(),
                                 sampleTrajectory(trajectory, k * scenario.timing.T_s),
                                 sampleTrajectory(trajectory, (k + 1) * scenario.timing.T_s)});
    robot.advance(out.tau_Nm);
    return out;
  };
  msg::EstimatorDiagnostics d;
  dds::fillDiagnostics(1, 0, step(0), *state, d);  // the message's first fill allocates diag(P)
  const ControllerOutput second = step(1);
  // WHEN the kept message is filled again, under the counting allocator
  test::AllocationCounts counts;
  {
    const test::AllocationGuard guard;
    dds::fillDiagnostics(7, 1, second, *state, d);
    counts = guard.counts();
  }
  // THEN nothing was allocated, and the message holds step 1 exactly
  EXPECT_EQ(counts.allocations(), 0);
  EXPECT_EQ(counts.frees, 0);
  EXPECT_EQ(d.robot_id(), 7u);
  EXPECT_EQ(d.k(), 1);
  EXPECT_EQ(d.nis(), second.nis);
  EXPECT_EQ(d.tau_Nm()[0], second.tau_Nm(0));
  EXPECT_EQ(d.tau_Nm()[1], second.tau_Nm(1));
  ASSERT_EQ(d.p_diag().size(), static_cast<std::size_t>(kNumWeights));
  for (int i = 0; i < kNumWeights; ++i)
    EXPECT_EQ(d.p_diag()[static_cast<std::size_t>(i)], state->kalman.P(i, i)) << "P(" << i << ")";
  EXPECT_EQ(d.rejected_inputs(), state->rejected);
}

}  // namespace
}  // namespace nadc
