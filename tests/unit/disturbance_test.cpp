// Parameter changes during a run: payload (parallel-axis theorem), wheel friction fault, and
// their scheduling at the 10 s sampling instant.
#include "nadc/robot/disturbance.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "nadc/robot/plant.hpp"
#include "nadc/robot/robot_simulator.hpp"
#include "nadc/scenario/scenario.hpp"

namespace nadc {
namespace {

constexpr double kEps = std::numeric_limits<double>::epsilon();

TEST(Payload, parallel_axis_update_gives_the_paper_numbers) {
  // GIVEN the paper robot and its 15 kg payload 0.4 m ahead of P_o
  const RobotParams before = paperScenario().robot;
  // WHEN the payload is added
  const RobotParams after = withPayload(before, Payload{15.0, 0.4});
  // THEN m_c' = 45 kg, d' = (30·0.2 + 15·0.4)/45 = 12/45 m, and
  // I_c' = I_c + 30 (d' − 0.2)² + 15 (0.4 − d')² = 15.625 + 30·15/45·0.2² = 16.025 kg·m²
  // (a handful of roundings: 8 ε relative)
  EXPECT_EQ(after.m_c_kg, 45.0);
  const double d_new = (30 * 0.2 + 15 * 0.4) / 45;
  EXPECT_NEAR(after.d_m, d_new, 8 * kEps * d_new);
  EXPECT_NEAR(after.d_m, 12.0 / 45.0, 8 * kEps * d_new);
  const double I_new =
      15.625 + 30 * (d_new - 0.2) * (d_new - 0.2) + 15 * (0.4 - d_new) * (0.4 - d_new);
  EXPECT_NEAR(after.I_c_kgm2, I_new, 8 * kEps * I_new);
  EXPECT_NEAR(after.I_c_kgm2, 16.025, 8 * kEps * I_new);
  // AND nothing else changes
  EXPECT_EQ(after.b_m, before.b_m);
  EXPECT_EQ(after.r_m, before.r_m);
  EXPECT_EQ(after.m_w_kg, before.m_w_kg);
  EXPECT_EQ(after.I_w_kgm2, before.I_w_kgm2);
  EXPECT_EQ(after.I_m_kgm2, before.I_m_kgm2);
  EXPECT_EQ(after.friction, before.friction);
}

TEST(Payload, inertia_about_the_axle_midpoint_is_the_same_computed_two_ways) {
  // GIVEN several robots and payloads, including one behind P_o
  struct Case {
    RobotParams robot;
    Payload payload;
  };
  RobotParams offset_robot = paperScenario().robot;
  offset_robot.d_m = 0.05;
  offset_robot.m_c_kg = 12.0;
  offset_robot.I_c_kgm2 = 2.0;
  for (const Case& c :
       {Case{paperScenario().robot, Payload{15.0, 0.4}},
        Case{paperScenario().robot, Payload{3.0, -0.3}}, Case{offset_robot, Payload{40.0, 0.25}},
        Case{offset_robot, Payload{0.0, 1.0}}}) {
    // WHEN the payload is added by the parallel-axis update
    const RobotParams after = withPayload(c.robot, c.payload);
    // THEN the platform's inertia about P_o, I_c' + m_c' d'², equals the old one plus the
    // point mass's, I_c + m_c d² + m_p o² (mass and first moment are also conserved), to a
    // few roundings (16 ε relative: the update has ~8 operations, the check ~4)
    const double about_po_updated = after.I_c_kgm2 + after.m_c_kg * after.d_m * after.d_m;
    const double about_po_direct = c.robot.I_c_kgm2 + c.robot.m_c_kg * c.robot.d_m * c.robot.d_m +
                                   c.payload.mass_kg * c.payload.offset_m * c.payload.offset_m;
    EXPECT_NEAR(about_po_updated, about_po_direct, 16 * kEps * about_po_direct);
    EXPECT_NEAR(after.totalInertia() - c.robot.totalInertia(),
                c.payload.mass_kg * c.payload.offset_m * c.payload.offset_m,
                16 * kEps * about_po_direct);
    EXPECT_EQ(after.m_c_kg, c.robot.m_c_kg + c.payload.mass_kg);
    EXPECT_NEAR(after.m_c_kg * after.d_m,
                c.robot.m_c_kg * c.robot.d_m + c.payload.mass_kg * c.payload.offset_m,
                8 * kEps *
                    (c.robot.m_c_kg * std::abs(c.robot.d_m) +
                     c.payload.mass_kg * std::abs(c.payload.offset_m)));
  }
}

TEST(FrictionFault, multiplies_only_the_faulty_wheels_coefficient) {
  // GIVEN the paper robot (wheel coefficients 0.5 N·m·s)
  const RobotParams before = paperScenario().robot;
  // WHEN the right wheel, then the left wheel, gets a ×10 fault
  const RobotParams right = withFrictionFault(before, FrictionFault{Wheel::kRight, 10.0});
  const RobotParams left = withFrictionFault(before, FrictionFault{Wheel::kLeft, 10.0});
  // THEN F_c = diag[x, y, φ, θr, θl]: only θr (index 3), resp. θl (index 4), becomes 5
  EXPECT_EQ(right.friction, (std::array<double, 5>{2.0, 2.0, 5.0, 5.0, 0.5}));
  EXPECT_EQ(left.friction, (std::array<double, 5>{2.0, 2.0, 5.0, 0.5, 5.0}));
  EXPECT_EQ(right.m_c_kg, before.m_c_kg);
  // AND the reduced friction F̄ changes only in the faulty wheel's diagonal entry, by 4.5
  const Mat2 delta = RobotDynamics::from(right).friction - RobotDynamics::from(before).friction;
  // (the entry is (common + spin + F_r), so the difference carries ~2 roundings of ~5)
  EXPECT_NEAR(delta(0, 0), 4.5, 4 * kEps * 5.0);
  EXPECT_EQ(delta(0, 1), 0.0);
  EXPECT_EQ(delta(1, 0), 0.0);
  EXPECT_EQ(delta(1, 1), 0.0);
}

TEST(DisturbanceQueue, events_apply_from_the_first_interval_starting_at_their_time) {
  // GIVEN the paper schedule (payload and fault at 10 s) and T = 50 ms
  DisturbanceQueue queue = scheduledEvents(paperScenario().disturbances);
  ASSERT_EQ(queue.size(), 2u);
  // WHEN intervals are stepped
  RobotParams params = paperScenario().robot;
  // THEN 10 s / 0.05 s is step 200 despite the rounding of the division, and both events
  // apply there, in order, once
  EXPECT_EQ(firstStepAtOrAfter(10.0, 0.05), 200);
  EXPECT_EQ(firstStepAtOrAfter(10.01, 0.05), 201);
  EXPECT_EQ(firstStepAtOrAfter(0.0, 0.05), 0);
  EXPECT_FALSE(queue.applyDue(199, 0.05, params));
  EXPECT_EQ(params.m_c_kg, 30.0);
  EXPECT_TRUE(queue.applyDue(200, 0.05, params));
  EXPECT_EQ(params.m_c_kg, 45.0);
  EXPECT_EQ(params.friction[3], 5.0);
  EXPECT_EQ(queue.size(), 0u);
  EXPECT_FALSE(queue.applyDue(201, 0.05, params));
}

TEST(DisturbanceQueue, keeps_time_order_and_refuses_events_beyond_capacity) {
  // GIVEN an empty queue
  DisturbanceQueue queue;
  DisturbanceEvent late, early;
  late.kind = DisturbanceEvent::Kind::kFrictionFault;
  late.time_s = 2.0;
  late.fault = paperScenario().disturbances.fault;
  early.kind = DisturbanceEvent::Kind::kPayload;
  early.time_s = 1.0;
  early.payload = paperScenario().disturbances.payload;
  // WHEN it is filled out of order and beyond its capacity
  ASSERT_TRUE(queue.push(late));
  ASSERT_TRUE(queue.push(early));
  for (std::size_t i = 2; i < DisturbanceQueue::kCapacity; ++i) ASSERT_TRUE(queue.push(late));
  // THEN the extra push is refused and the earliest event comes out first
  EXPECT_FALSE(queue.push(late));
  EXPECT_EQ(queue.size(), DisturbanceQueue::kCapacity);
  RobotParams params = paperScenario().robot;
  EXPECT_TRUE(queue.applyDue(20, 0.05, params));  // t = 1 s: only the payload
  EXPECT_EQ(params.m_c_kg, 45.0);
  EXPECT_EQ(params.friction[3], 0.5);
  EXPECT_EQ(queue.size(), DisturbanceQueue::kCapacity - 1);
}

TEST(RobotSimulator, switches_parameters_at_step_200_with_a_continuous_state) {
  // GIVEN a noiseless simulator of the paper robot and schedule
  RobotSimulatorConfig config = simulatorConfig(paperScenario());
  config.noise.enabled = false;
  RobotSimulator robot(config, PlantState::Zero(), 1);
  const RobotParams nominal = config.params;
  const RobotParams disturbed =
      withFrictionFault(withPayload(nominal, paperScenario().disturbances.payload),
                        paperScenario().disturbances.fault);
  // WHEN 200 intervals are stepped under a constant torque
  for (int k = 0; k < 199; ++k) robot.advance({5.0, 5.0});
  const PlantState before_last = robot.state();
  robot.advance({5.0, 5.0});
  // THEN the interval [9.95, 10) s ran with the nominal robot
  EXPECT_EQ(robot.params().m_c_kg, 30.0);
  EXPECT_NEAR(robot.time_s(), 10.0, 1e-12);
  EXPECT_EQ(robot.state(), integrateInterval(nominal, RobotDynamics::from(nominal), before_last,
                                             {5.0, 5.0}, config.T_s, config.substep_s));
  // AND the sample at 10 s is the state itself (noise off)
  const PlantState at_switch = robot.state();
  const Measurement m = robot.sample();
  EXPECT_EQ(m.pose, poseOf(at_switch));
  EXPECT_EQ(m.nu_radps, wheelVelocityOf(at_switch));
  // AND the interval starting at 10 s continues from that state with payload and fault
  robot.advance({5.0, 5.0});
  EXPECT_EQ(robot.params().m_c_kg, 45.0);
  EXPECT_EQ(robot.params().friction[3], 5.0);
  EXPECT_EQ(robot.state(), integrateInterval(disturbed, RobotDynamics::from(disturbed), at_switch,
                                             {5.0, 5.0}, config.T_s, config.substep_s));
  // AND the applied torque is the saturated command
  EXPECT_EQ(robot.advance({80.0, -3.0}), Vec2(50.0, -3.0));
  EXPECT_EQ(robot.lastApplied(), Vec2(50.0, -3.0));
}

}  // namespace
}  // namespace nadc
