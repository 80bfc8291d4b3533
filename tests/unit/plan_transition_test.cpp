// Plans that do not jump: a new plan joins from where the reference is (ActivePlan, the
// quintic join of plan_transition.hpp), within its speed, acceleration and turn-rate limits,
// in the robot's own area (fleet offset); invalid plans are refused by validatePlan.
#include "nadc/reference/plan_transition.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <ostream>
#include <string>
#include <variant>

#include "nadc/reference/active_plan.hpp"
#include "nadc/reference/plan_spec.hpp"
#include "nadc/scenario/scenario.hpp"

namespace nadc {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kT_s = 0.05;     // timing.T_s of the paper scenario (a switch is at k·T)
constexpr double kStep_s = 1e-3;  // dense sampling of the join

PlanSpec readmeCircle() {
  PlanSpec s;
  s.kind = PlanKind::kCircle;
  s.radius_m = 2.0;
  s.speed_mps = 0.8;
  return s;
}
PlanSpec readmeWaypoints() {
  PlanSpec s;
  s.kind = PlanKind::kWaypoints;
  s.speed_mps = 0.5;
  s.waypoints_m = {{0, 0}, {2, 0}, {2, 2}, {0, 2}};
  return s;
}
PlanSpec line() {
  PlanSpec s;
  s.kind = PlanKind::kLine;
  s.speed_mps = 1.0;
  return s;
}
PlanSpec figureEight() {
  PlanSpec s;
  s.kind = PlanKind::kFigureEight;
  s.speed_mps = 0.8;
  s.amplitude_x_m = 2.0;
  s.amplitude_y_m = 3.0;
  return s;
}

PlanCurve curveOf(const PlanSpec& spec, Eigen::Vector2d offset = Eigen::Vector2d::Zero()) {
  std::string why;
  auto c = makePlanCurve(spec, offset, why);
  EXPECT_TRUE(c.has_value()) << why;
  return c ? *c : PlanCurve{TrajectoryConfig{}};
}

TrajectoryConfig scenarioCurve(std::uint32_t robot) {
  return trajectoryForRobot(paperScenario(), robot);
}

JoinLimits limitsOf(const PlanSpec& s) { return {s.speed_mps, s.accel_mps2, kJoinTurnRate_radps}; }

ActivePlan join(const ActivePlan& previous, double switch_s, std::uint32_t id, const PlanSpec& spec,
                Eigen::Vector2d offset = Eigen::Vector2d::Zero()) {
  std::string why;
  auto plan =
      ActivePlan::joined(previous, switch_s, id, curveOf(spec, offset), limitsOf(spec), why);
  EXPECT_TRUE(plan.has_value()) << why;
  return plan ? *plan : previous;
}

// Left and right limits at a boundary t_b: samples at t_b − δ and t_b + δ. A smooth reference
// changes by at most (its derivative bound)·2δ there; a jump shows as much more.
void expectContinuousAt(const ActivePlan& plan, double t_b, const std::string& where) {
  constexpr double kDelta = 1e-6;
  const ReferencePoint l = plan.at(t_b - kDelta), r = plan.at(t_b + kDelta);
  // Bounds: |ṗ| ≤ 10 m/s, |v̇| ≤ 10 m/s², |φ̇| ≤ 10 rad/s, |ω̇| ≤ 100 rad/s² (the validation's
  // extremes) times 2δ, plus the join's end-state error: v̇ by a ±1 ms central difference is off
  // by ≤ h²/6·|v⃛| ≈ 1e-6 m/s² here, so ω = (v⃗ × a⃗)/v² by ≤ 1e-6/v (v ≥ 0.05 m/s below).
  EXPECT_NEAR((l.pose.head<2>() - r.pose.head<2>()).norm(), 0.0, 10 * 2 * kDelta) << where;
  EXPECT_NEAR(l.pose(2), r.pose(2), 10 * 2 * kDelta) << where << " (φ_r unwrapped)";
  EXPECT_NEAR(l.v_mps, r.v_mps, 10 * 2 * kDelta) << where;
  EXPECT_NEAR(l.omega_radps, r.omega_radps, 100 * 2 * kDelta + 1e-6 / 0.05) << where;
}

// Over the whole join, sampled every kStep_s: |v| ≤ v_max, |a| ≤ a_max (a⃗ from a central
// difference of v⃗, error ≤ h²/6·|jerk'| ≪ 1e-4 m/s²), |Δφ| ≤ ω_max·h (no 2π jump).
void expectWithinLimits(const ActivePlan& plan, const JoinLimits& limits,
                        const std::string& where) {
  const double t0 = plan.start_s(), D = plan.joinDuration_s();
  ASSERT_GT(D, 0.0) << where;
  const auto velocity = [&](double t) {
    const ReferencePoint r = plan.at(t);
    return Eigen::Vector2d{r.v_mps * std::cos(r.pose(2)), r.v_mps * std::sin(r.pose(2))};
  };
  double peak_v = 0, peak_a = 0;
  for (double t = t0 + kStep_s; t < t0 + D - kStep_s; t += kStep_s) {
    const ReferencePoint r = plan.at(t), next = plan.at(t + kStep_s);
    peak_v = std::max(peak_v, r.v_mps);
    const Eigen::Vector2d a = (velocity(t + kStep_s) - velocity(t - kStep_s)) / (2 * kStep_s);
    peak_a = std::max(peak_a, a.norm());
    ASSERT_LE(std::abs(next.pose(2) - r.pose(2)), limits.turn_rate_radps * kStep_s * 1.01 + 1e-9)
        << where << " t = " << t;
    ASSERT_LE(std::abs(r.omega_radps), limits.turn_rate_radps * (1 + 1e-6))
        << where << " t = " << t;
  }
  EXPECT_LE(peak_v, limits.speed_mps * (1 + 1e-6)) << where;
  EXPECT_LE(peak_a, limits.accel_mps2 * (1 + 1e-6) + 1e-4) << where;
}

struct Case {
  const char* name;
  PlanSpec spec;
};
void PrintTo(const Case& c, std::ostream* os) { *os << c.name; }

class JoinEachKind : public ::testing::TestWithParam<Case> {};

TEST_P(JoinEachKind, ContinuousAndWithinLimitsFromTheScenarioFigureEight) {
  const PlanSpec spec = GetParam().spec;
  const ActivePlan plan0(scenarioCurve(1));
  // Switch times spread over the figure-eight (peak speed 1.2 m/s at t = 0, turning at the ends).
  for (const long k : {200L, 731L, 1517L, 2290L}) {
    const double t_s = static_cast<double>(k) * kT_s;
    const ActivePlan plan = join(plan0, t_s, 1, spec);
    const std::string where = std::string(GetParam().name) + " at t = " + std::to_string(t_s);
    // Positive control: the old planner's switch, the new curve from its start, jumps.
    const ReferencePoint old_switch = sampleCurve(curveOf(spec), 0.0);
    EXPECT_GT((old_switch.pose.head<2>() - plan0.at(t_s).pose.head<2>()).norm() +
                  std::abs(old_switch.v_mps - plan0.at(t_s).v_mps),
              10 * 2 * 1e-6)
        << where << ": the control would not show a jump";
    expectContinuousAt(plan, t_s, where + " (join start)");
    expectContinuousAt(plan, t_s + plan.joinDuration_s(), where + " (join end)");
    // The limits a join can keep: the plan's own, its speed limit raised to the old plan's
    // (the scenario's peak speed), its acceleration and turn-rate limits to those of the two
    // ends (the old reference at the switch, the new curve at the join's end).
    JoinLimits limits = limitsOf(spec);
    const MotionState from = motionOf([&](double t) { return plan0.at(t); }, t_s);
    limits.speed_mps = std::max(limits.speed_mps, scenarioCurve(1).speed_mps);
    const double t_end = t_s + plan.joinDuration_s();
    const MotionState to = motionOf([&](double t) { return plan.at(t); }, t_end + 2e-3);
    limits.accel_mps2 = std::max({limits.accel_mps2, from.a_mps2.norm(), to.a_mps2.norm()});
    limits.turn_rate_radps = std::max({limits.turn_rate_radps, std::abs(plan0.at(t_s).omega_radps),
                                       std::abs(plan.at(t_end).omega_radps)});
    expectWithinLimits(plan, limits, where);
    // After the join the reference is the new curve, time-shifted and with φ_r + 2πn.
    const PlanCurve curve = curveOf(spec);
    for (const double later_s : {0.5, 3.0}) {
      const ReferencePoint r = plan.at(t_s + plan.joinDuration_s() + later_s);
      const ReferencePoint c = sampleCurve(curve, plan.joinCurveTime_s() + later_s);
      EXPECT_NEAR((c.pose.head<2>() - r.pose.head<2>()).norm(), 0.0, 1e-9) << where;
      const double turns = (r.pose(2) - c.pose(2)) / (2 * kPi);
      EXPECT_NEAR(turns, std::round(turns), 1e-9) << where << ": φ_r off by not 2πn";
      EXPECT_NEAR(r.v_mps, c.v_mps, 1e-12) << where;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Kinds, JoinEachKind,
                         ::testing::Values(Case{"circle", readmeCircle()},
                                           Case{"waypoints", readmeWaypoints()},
                                           Case{"line", line()}, Case{"figure8", figureEight()}),
                         [](const auto& param_info) { return std::string(param_info.param.name); });

TEST(PlanTransition, APlanDuringAJoinJoinsFromTheJoin) {
  const ActivePlan plan0(scenarioCurve(1));
  const ActivePlan first = join(plan0, 5.0, 1, readmeCircle());
  const double mid = 5.0 + 0.5 * first.joinDuration_s();
  const ActivePlan second = join(first, mid, 2, line());
  expectContinuousAt(second, mid, "second plan's start, inside the first join");
  expectContinuousAt(second, mid + second.joinDuration_s(), "second plan's join end");
}

// The waypoint plans of tests/integration: `nadc-test-probe send waypoints` (inject_changes_run)
// and `nadc plan waypoints --points "0,0;2,0;2,2" --speed 0.5` (clients_system_test), both
// accel 0.5 m/s². The client accepts them (validatePlan), so the planner must join them.
PlanSpec integrationWaypoints() {
  PlanSpec s;
  s.kind = PlanKind::kWaypoints;
  s.speed_mps = 0.5;
  s.accel_mps2 = 0.5;
  s.waypoints_m = {{0, 0}, {2, 0}, {2, 2}};
  return s;
}

// A join of `plan` at t_s keeps the continuity of p_r, φ_r, v_r, ω_r at both ends and the
// limits it can keep (its own, raised to the previous reference's at the switch).
void expectJoinedWell(const ActivePlan& previous, const ActivePlan& plan, double t_s,
                      const PlanSpec& spec, const std::string& where) {
  expectContinuousAt(plan, t_s, where + " (join start)");
  expectContinuousAt(plan, t_s + plan.joinDuration_s(), where + " (join end)");
  JoinLimits limits = limitsOf(spec);
  const MotionState from = motionOf([&](double t) { return previous.at(t); }, t_s);
  limits.speed_mps = std::max(limits.speed_mps, previous.speedLimit_mps());
  const double t_end = t_s + plan.joinDuration_s();
  const MotionState to = motionOf([&](double t) { return plan.at(t); }, t_end + 2e-3);
  limits.accel_mps2 = std::max({limits.accel_mps2, from.a_mps2.norm(), to.a_mps2.norm()});
  limits.turn_rate_radps = std::max({limits.turn_rate_radps, std::abs(previous.at(t_s).omega_radps),
                                     std::abs(plan.at(t_end).omega_radps)});
  expectWithinLimits(plan, limits, where);
}

TEST(PlanTransition, TheIntegrationWaypointPlansAreJoinedWhereverTheReferenceIs) {
  const PlanSpec spec = integrationWaypoints();
  ASSERT_EQ(validatePlan(spec), "");
  // inject_changes_run: sent ~6 s into the scenario's figure-eight; clients_system_test: after
  // `nadc plan circle --radius 2 --speed 0.8`. Every switch k·T over a figure-eight period
  // (2π/a = 2π·√(3² + 8²)/1.2 ≈ 44.7 s) and 20 s of circle.
  const ActivePlan plan0(scenarioCurve(1));
  for (long k = 0; k < 900; k += 7) {
    const double t_s = static_cast<double>(k) * kT_s;
    std::string why;
    const auto plan = ActivePlan::joined(plan0, t_s, 1, curveOf(spec), limitsOf(spec), why);
    ASSERT_TRUE(plan.has_value()) << "figure-eight at t = " << t_s << ": " << why;
  }
  const ActivePlan circle = join(plan0, 20.0, 1, readmeCircle());
  for (long k = 401; k < 800; k += 7) {
    const double t_s = static_cast<double>(k) * kT_s;
    std::string why;
    const auto plan = ActivePlan::joined(circle, t_s, 2, curveOf(spec), limitsOf(spec), why);
    ASSERT_TRUE(plan.has_value()) << "circle at t = " << t_s << ": " << why;
  }
  // The refused case: the reference at rest, here at the end of the first waypoint plan (its
  // last waypoint (2, 2), heading +y), and the same path sent again (a plan from rest: the
  // old search required v > 1e-3 v_max at every inner sample and refused every join from rest).
  const ActivePlan first = join(plan0, 6.0, 1, spec);
  const double t_rest = 6.0 + first.joinDuration_s() + first.joinCurveTime_s() +
                        std::get<WaypointTrajectory>(curveOf(spec)).duration_s() + 1.0;
  ASSERT_EQ(first.at(t_rest).v_mps, 0.0) << "the first plan has not ended at rest";
  const ActivePlan again = join(first, t_rest, 2, spec);
  ASSERT_GT(again.joinDuration_s(), 0.0);
  expectJoinedWell(first, again, t_rest, spec, "waypoints from rest at (2, 2)");
  // And from a moving reference heading away from the path (a circle joined far off): the
  // stop-and-turn fallback brakes, turns, drives to the start, turns.
  PlanSpec far = readmeCircle();
  far.origin_x_m = 8.0;
  const ActivePlan away = join(plan0, 10.0, 1, far);
  for (const double t_s : {30.0, 33.05, 36.1}) {
    const ActivePlan plan = join(away, t_s, 2, spec);
    expectJoinedWell(away, plan, t_s, spec,
                     "waypoints from the far circle at " + std::to_string(t_s));
  }
}

TEST(PlanTransition, TheFleetOffsetKeepsRobotTwoInItsOwnArea) {
  const Scenario scenario = paperScenario();
  const TrajectoryConfig own = trajectoryForRobot(scenario, 2);
  const Eigen::Vector2d offset{own.origin_x_m - scenario.trajectory.origin_x_m,
                               own.origin_y_m - scenario.trajectory.origin_y_m};
  ASSERT_GT(offset.norm(), 0.0) << "the default scenario has no fleet spacing";
  // The curve is translated by exactly the offset.
  const PlanCurve moved = curveOf(line(), offset), plain = curveOf(line());
  for (const double t : {0.0, 1.5, 7.0}) {
    const Eigen::Vector2d d =
        sampleCurve(moved, t).pose.head<2>() - sampleCurve(plain, t).pose.head<2>();
    EXPECT_NEAR((d - offset).norm(), 0.0, 1e-12) << "t = " << t;
  }
  // Robot 2 on its figure-eight, `plan line --robot 2`: join and 20 s of line stay nearer its
  // own area than robot 1's (the half-way line between the two origins).
  const ActivePlan plan0(own);
  const ActivePlan plan = join(plan0, 12.0, 1, line(), offset);
  const Eigen::Vector2d mine{own.origin_x_m, own.origin_y_m};
  const Eigen::Vector2d other{scenario.trajectory.origin_x_m, scenario.trajectory.origin_y_m};
  for (double t = 12.0; t < 12.0 + plan.joinDuration_s() + 20.0; t += kT_s) {
    const Eigen::Vector2d p = plan.at(t).pose.head<2>();
    ASSERT_LT((p - mine).dot(other - mine), 0.5 * (other - mine).squaredNorm())
        << "robot 2 crossed into robot 1's area at t = " << t;
  }
}

TEST(PlanValidation, TheReadmeExamplesAreValid) {
  EXPECT_EQ(validatePlan(readmeCircle()), "");
  EXPECT_EQ(validatePlan(readmeWaypoints()), "");
  EXPECT_EQ(validatePlan(line()), "");
  EXPECT_EQ(validatePlan(figureEight()), "");
}

TEST(PlanValidation, RefusesWhatThePlannerCannotFollowWithTheReason) {
  const auto expectRefused = [](PlanSpec s, const std::string& reason_part) {
    const std::string why = validatePlan(s);
    EXPECT_NE(why.find(reason_part), std::string::npos)
        << "expected a reason with '" << reason_part << "', got '" << why << "'";
  };
  PlanSpec s = readmeWaypoints();
  s.waypoints_m = {{1, 1}, {1, 1}};
  expectRefused(s, "at least 2 distinct points");
  s.waypoints_m = {{1, 1}};
  expectRefused(s, "at least 2 distinct points");
  s.waypoints_m = {{0, 0}, {std::nan(""), 1}};
  expectRefused(s, "point 2");
  s = readmeCircle();
  s.radius_m = 0;
  expectRefused(s, "radius 0 m");
  s.radius_m = -2;
  expectRefused(s, "radius -2 m");
  s = readmeCircle();
  s.radius_m = 0.2;  // v²/R = 3.2 m/s² > 0.5 m/s²
  expectRefused(s, "centripetal acceleration");
  s = line();
  s.speed_mps = 0;
  expectRefused(s, "speed 0 m/s");
  s.speed_mps = -1;
  expectRefused(s, "speed -1 m/s");
  s.speed_mps = 1e6;
  expectRefused(s, "speed 1e+06 m/s");
  s.speed_mps = std::numeric_limits<double>::infinity();
  expectRefused(s, "speed inf m/s");
  s = line();
  s.heading_rad = std::nan("");
  expectRefused(s, "heading");
  s.heading_rad = 0;
  s.origin_x_m = std::numeric_limits<double>::infinity();
  expectRefused(s, "origin");
  s = figureEight();
  s.amplitude_x_m = 1e9;
  expectRefused(s, "amplitudes");
  s.amplitude_x_m = 0;
  expectRefused(s, "amplitudes");
  s = figureEight();
  s.accel_mps2 = 0;
  expectRefused(s, "acceleration limit 0");
}

}  // namespace
}  // namespace nadc
