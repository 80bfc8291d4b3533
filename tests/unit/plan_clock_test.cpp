// The plan's clock after a stop (PlanClock): reference j is the plan at j·T, exactly, until the
// plant brakes; then at the plan time nearest the robot, never backwards; a new run: j·T again.
#include "nadc/reference/plan_clock.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "nadc/scenario/scenario.hpp"

namespace nadc {
namespace {

constexpr double T = 0.05;

ActivePlan paperPlan() { return ActivePlan(trajectoryForRobot(paperScenario(), 1)); }

Vec2 positionAt(const ActivePlan& plan, double t_s) { return plan.at(t_s).pose.head<2>(); }

TEST(PlanClock, is_exactly_k_times_T_while_the_robot_is_driven) {
  const ActivePlan plan = paperPlan();
  PlanClock clock;
  for (long k = 0; k < 400; ++k) {
    // Far from the plan, but driven: the clock does not move.
    clock.onState(k, 0, Vec2(100.0, -100.0), plan, T);
    EXPECT_EQ(clock.time_s(k, T), static_cast<double>(k) * T) << "k = " << k;
  }
  EXPECT_EQ(clock.rejoins(), 0u);
}

TEST(PlanClock, a_braked_robot_rejoins_where_it_is_on_its_plan_and_the_clock_runs_on_from_there) {
  const ActivePlan plan = paperPlan();
  PlanClock clock;
  const long k_stop = 200;  // driven on the plan up to here
  for (long k = 0; k <= k_stop; ++k) clock.onState(k, 0, positionAt(plan, k * T), plan, T);
  // Braked for 80 steps (4 s); the robot coasts 0.4 s of its plan further, then rests there.
  const double rest_s = (k_stop + 8) * T;
  std::uint64_t braked = 0;
  long k = k_stop + 1;
  for (; k <= k_stop + 80; ++k) {
    const double coast_s = std::min(rest_s, (k_stop + 0.1 * (k - k_stop)) * T);
    clock.onState(k, ++braked, positionAt(plan, coast_s), plan, T);
  }
  // The clock is where the robot is (the plan sampled every T: rest_s is a sample), not 4 s on.
  EXPECT_NEAR(clock.time_s(k - 1, T), rest_s, 1e-9);
  EXPECT_EQ(clock.rejoins(), 80u);
  // Driven again: the clock runs at the run's pace from there.
  clock.onState(k, braked, positionAt(plan, rest_s), plan, T);
  EXPECT_NEAR(clock.time_s(k + 10, T), rest_s + 11 * T, 1e-9);
  EXPECT_NEAR(clock.offset_s(), 80 * T - 8 * T, 1e-9);
}

TEST(PlanClock, never_goes_back_before_where_the_braking_began) {
  const ActivePlan plan = paperPlan();
  PlanClock clock;
  for (long k = 0; k <= 300; ++k) clock.onState(k, 0, positionAt(plan, k * T), plan, T);
  // Braked with the robot reported at the plan's start (an earlier point of the figure-eight):
  // the search starts where the braking began, so the clock does not jump back to it.
  clock.onState(301, 1, positionAt(plan, 0.0), plan, T);
  EXPECT_GE(clock.time_s(301, T), 299 * T - 1e-9);
  clock.onState(302, 2, positionAt(plan, 0.0), plan, T);
  EXPECT_GE(clock.time_s(302, T), clock.time_s(301, T) - 1e-9);  // never behind the last
}

TEST(PlanClock, a_new_plant_run_starts_at_k_times_T_again) {
  const ActivePlan plan = paperPlan();
  PlanClock clock;
  for (long k = 0; k <= 50; ++k)
    clock.onState(k, static_cast<std::uint64_t>(k), Vec2(0, 0), plan, T);
  EXPECT_NE(clock.time_s(50, T), 50 * T);
  clock.reset();
  EXPECT_EQ(clock.time_s(7, T), 7 * T);
  EXPECT_EQ(clock.rejoins(), 0u);
}

TEST(NearestPlanTime, finds_the_sample_nearest_a_point_of_the_plan) {
  const ActivePlan plan = paperPlan();
  EXPECT_NEAR(nearestPlanTime_s(plan, positionAt(plan, 3.0), 1.0, 6.0, T), 3.0, 1e-9);
  // 5 cm beside the plan at t = 4 s (along the normal of its heading): still t = 4 s.
  const Pose p = plan.at(4.0).pose;
  const Vec2 beside = p.head<2>() + 0.05 * Vec2(-std::sin(p(2)), std::cos(p(2)));
  EXPECT_NEAR(nearestPlanTime_s(plan, beside, 1.0, 6.0, T), 4.0, 1e-9);
  // Only the window is searched: a point of the plan before it gives a time inside it.
  const double t = nearestPlanTime_s(plan, positionAt(plan, 0.5), 1.0, 6.0, T);
  EXPECT_GE(t, 1.0);
  EXPECT_LE(t, 6.0 + 1e-9);
}

}  // namespace
}  // namespace nadc
