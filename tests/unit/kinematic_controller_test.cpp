// Kanayama kinematic tracking controller (29)–(31).
#include "nadc/control/kinematic_controller.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>

#include "nadc/base/angle.hpp"
#include "nadc/base/random.hpp"
#include "nadc/reference/trajectory.hpp"
#include "nadc/robot/robot_model.hpp"
#include "nadc/scenario/scenario.hpp"

namespace nadc {
namespace {

constexpr double kEps = std::numeric_limits<double>::epsilon();
constexpr double kPi = std::numbers::pi;

/// Exact motion of a unicycle under constant (v, ω) for h seconds: the chord of the arc,
/// of length v h sinc(ωh/2), along the mid-arc heading φ + ωh/2 (no cancellation as ω → 0).
Pose moveUnicycle(const Pose& p, double v, double omega, double h) {
  const double half_turn = 0.5 * omega * h;
  // sinc by its series where sin(x)/x would lose digits (the series' next term is x⁴/120)
  const double sinc = std::abs(half_turn) < 1e-4 ? 1.0 - half_turn * half_turn / 6.0
                                                 : std::sin(half_turn) / half_turn;
  const double chord = v * h * sinc, heading = p(2) + half_turn;
  return {p(0) + chord * std::cos(heading), p(1) + chord * std::sin(heading), p(2) + omega * h};
}

/// Runs the sampled-data kinematic loop: at t_k, ν^c from (29)–(31); the robot moves with
/// the v, ω of that ν^c (bodyVelocity) held over [t_k, t_k + T). Returns e at the end.
Vec3 trackKinematically(const TrajectoryConfig& trajectory, const Pose& start, double duration_s) {
  const RobotParams robot = paperScenario().robot;
  const KinematicGains gains = paperScenario().kinematic;
  const double T = 0.05;
  Pose p = start;
  const long steps = std::lround(duration_s / T);
  for (long k = 0; k < steps; ++k) {
    const ReferencePoint ref = sampleTrajectory(trajectory, k * T);
    const Vec2 nu_c = kinematicCommand(gains, robot.r_m, robot.b_m, ref, p);
    const Vec2 body = bodyVelocity(robot, nu_c);
    p = moveUnicycle(p, body(0), body(1), T);
  }
  return trackingError(sampleTrajectory(trajectory, steps * T).pose, p);
}

TEST(TrackingError, is_the_pose_error_in_the_robot_frame) {
  // GIVEN a robot heading +y (φ = π/2) and references ahead of it and to its left
  const Pose pose{1.0, 2.0, kPi / 2};
  // WHEN the errors are computed (29)
  const Vec3 ahead = trackingError({1.0, 3.0, kPi / 2}, pose);
  const Vec3 left = trackingError({0.0, 2.0, kPi / 2 + 0.25}, pose);
  // THEN e1 is the along-track, e2 the cross-track error, e3 the heading error
  // (cos(π/2) is 6e-17, so the rotated errors carry that much)
  EXPECT_NEAR(ahead(0), 1.0, 4 * kEps);
  EXPECT_NEAR(ahead(1), 0.0, 4 * kEps);
  EXPECT_NEAR(ahead(2), 0.0, 4 * kEps);
  EXPECT_NEAR(left(0), 0.0, 4 * kEps);
  EXPECT_NEAR(left(1), 1.0, 4 * kEps);
  EXPECT_NEAR(left(2), 0.25, 4 * kEps);
}

TEST(TrackingError, wraps_the_heading_error_into_minus_pi_exclusive_to_pi_inclusive) {
  // GIVEN headings that differ by ±π exactly, and by many turns
  const Pose origin{0, 0, 0};
  // WHEN the heading error is taken
  // THEN +π and −π both give +π (the interval is (−π, π]), 3π/2 gives −π/2
  EXPECT_EQ(trackingError({0, 0, kPi}, origin)(2), kPi);
  EXPECT_EQ(trackingError({0, 0, -kPi}, origin)(2), kPi);
  EXPECT_EQ(trackingError({0, 0, 0}, {0, 0, kPi})(2), kPi);
  EXPECT_NEAR(trackingError({0, 0, 1.5 * kPi}, origin)(2), -0.5 * kPi, 4 * kEps);
  EXPECT_NEAR(trackingError({0, 0, 20 * kPi + 0.3}, origin)(2), 0.3, 64 * kEps * 20 * kPi);
  EXPECT_NEAR(trackingError({0, 0, -0.3}, {0, 0, 40 * kPi})(2), -0.3, 64 * kEps * 40 * kPi);
  // AND for random unwrapped headings the result is in (−π, π] and ≡ Δφ mod 2π: remainder
  // is exact, so only the rounding of Δφ (ε|Δφ|) and of 2π·n remains
  GaussianRng rng(31);
  for (int i = 0; i < 10000; ++i) {
    const double ref = 30.0 * rng.standardNormal(), phi = 30.0 * rng.standardNormal();
    const double e3 = trackingError({0, 0, ref}, {0, 0, phi})(2);
    ASSERT_GT(e3, -kPi);
    ASSERT_LE(e3, kPi);
    const double turns = std::round((ref - phi - e3) / (2 * kPi));
    ASSERT_NEAR(ref - phi - e3, 2 * kPi * turns, 8 * kEps * (std::abs(ref) + std::abs(phi) + 10))
        << ref << " " << phi;
  }
  EXPECT_EQ(wrapAngle(kPi), kPi);
  EXPECT_EQ(wrapAngle(-kPi), kPi);
}

TEST(KinematicCommand, on_the_reference_it_commands_the_reference_velocities) {
  // GIVEN a robot exactly on a reference moving at v_r = 1.1 m/s, ω_r = 0.4 rad/s
  const RobotParams robot = paperScenario().robot;
  ReferencePoint ref;
  ref.pose = {2.0, -1.0, 0.7};
  ref.v_mps = 1.1;
  ref.omega_radps = 0.4;
  // WHEN the command is computed (30)–(31)
  const Vec2 nu_c =
      kinematicCommand(paperScenario().kinematic, robot.r_m, robot.b_m, ref, ref.pose);
  // THEN ν^c = [(v_r + b ω_r)/r, (v_r − b ω_r)/r], and bodyVelocity inverts it
  EXPECT_NEAR(nu_c(0), (1.1 + 0.5 * 0.4) / 0.15, 8 * kEps * 10);
  EXPECT_NEAR(nu_c(1), (1.1 - 0.5 * 0.4) / 0.15, 8 * kEps * 10);
  const Vec2 body = bodyVelocity(robot, nu_c);
  EXPECT_NEAR(body(0), 1.1, 8 * kEps);
  EXPECT_NEAR(body(1), 0.4, 8 * kEps);
}

TEST(KinematicCommand, off_the_reference_it_applies_the_kanayama_feedback) {
  // GIVEN a robot at the origin heading +x and a reference ahead, to the left and turned
  const KinematicGains gains{2.0, 3.0, 4.0};
  ReferencePoint ref;
  ref.pose = {0.3, 0.2, 0.1};
  ref.v_mps = 0.8;
  ref.omega_radps = -0.2;
  // WHEN the command is computed
  const Vec2 nu_c = kinematicCommand(gains, 0.1, 0.4, ref, {0, 0, 0});
  // THEN v_c = v_r cos e3 + k1 e1, ω_c = ω_r + k2 v_r e2 + k3 v_r sin e3 (30), mapped by (31)
  const double v_c = 0.8 * std::cos(0.1) + 2.0 * 0.3;
  const double w_c = -0.2 + 3.0 * 0.8 * 0.2 + 4.0 * 0.8 * std::sin(0.1);
  EXPECT_NEAR(nu_c(0), (v_c + 0.4 * w_c) / 0.1, 16 * kEps * 20);
  EXPECT_NEAR(nu_c(1), (v_c - 0.4 * w_c) / 0.1, 16 * kEps * 20);
}

TEST(KanayamaLoop, drives_a_kinematic_robot_onto_a_circle) {
  // GIVEN a circle of radius 2 m at 1 m/s and a robot starting 0.5 m off and turned 0.5 rad
  TrajectoryConfig circle = paperScenario().trajectory;
  circle.kind = TrajectoryKind::kCircle;
  circle.speed_mps = 1.0;
  circle.radius_m = 2.0;
  const Pose start = sampleTrajectory(circle, 0.0).pose + Pose{-0.3, 0.4, -0.5};
  // WHEN the paper gains track it for 40 s with a 50 ms zero-order hold
  const Vec3 e = trackKinematically(circle, start, 40.0);
  // THEN the error vanishes. On a circle the sampled loop has e = 0 as an exact equilibrium
  // (constant v_r, ω_r held over T trace the circle exactly), and the linearised error
  // decays at ≥ 2.5 /s (e1 at k1 = 6 /s; e2, e3: s² + k3 v s + k2 v² = s² + 5s + 10), so
  // after 40 s only rounding is left; 1e-9 m leaves room for a slower sampled-data rate
  EXPECT_LT(e.norm(), 1e-9) << e.transpose();
}

TEST(KanayamaLoop, drives_a_kinematic_robot_onto_a_line) {
  // GIVEN a line at 1.5 m/s heading 2 rad, and a robot 1 m off to the side, turned 1 rad
  TrajectoryConfig line = paperScenario().trajectory;
  line.kind = TrajectoryKind::kLine;
  line.speed_mps = 1.5;
  line.heading_rad = 2.0;
  const Pose start = sampleTrajectory(line, 0.0).pose + Pose{0.6, 0.8, 1.0};
  // WHEN tracked for 40 s
  const Vec3 e = trackKinematically(line, start, 40.0);
  // THEN the error vanishes (same argument as for the circle, with ω_r = 0)
  EXPECT_LT(e.norm(), 1e-9) << e.transpose();
}

}  // namespace
}  // namespace nadc
