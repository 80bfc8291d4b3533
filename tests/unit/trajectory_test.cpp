// Reference trajectories: analytic v_r, ω_r, φ_r against finite differences of the positions.
#include "nadc/reference/trajectory.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <tuple>

#include "nadc/base/angle.hpp"
#include "nadc/scenario/scenario.hpp"

namespace nadc {
namespace {

constexpr double kEps = std::numeric_limits<double>::epsilon();
constexpr double kPi = std::numbers::pi;

/// Central differences with step h of the position and heading of a trajectory.
struct Differences {
  double vx, vy, omega;
};
Differences centralDifferences(const TrajectoryConfig& c, double t, double h) {
  const ReferencePoint before = sampleTrajectory(c, t - h), after = sampleTrajectory(c, t + h);
  return {(after.pose(0) - before.pose(0)) / (2 * h), (after.pose(1) - before.pose(1)) / (2 * h),
          (after.pose(2) - before.pose(2)) / (2 * h)};
}

/// Checks v_r, φ_r, ω_r at t against central differences. Tolerances: truncation h²/6 times
/// the third-derivative bound, plus rounding ~ε|value|/h of the differences.
void expectAnalyticMatchesDifferences(const TrajectoryConfig& c, double t, double h,
                                      double position_third_derivative,
                                      double heading_third_derivative, double min_speed,
                                      double position_scale, double heading_scale) {
  const ReferencePoint r = sampleTrajectory(c, t);
  const Differences d = centralDifferences(c, t, h);
  const double tol_velocity = h * h / 6 * position_third_derivative + 4 * kEps * position_scale / h;
  const double tol_omega = h * h / 6 * heading_third_derivative + 4 * kEps * heading_scale / h;
  ASSERT_NEAR(r.v_mps, std::hypot(d.vx, d.vy), 2 * tol_velocity) << "t = " << t;
  // |δφ| ≤ |δṗ|/|ṗ| for a velocity error δṗ
  ASSERT_NEAR(wrapAngle(r.pose(2) - std::atan2(d.vy, d.vx)), 0.0, 2 * tol_velocity / min_speed)
      << "t = " << t;
  ASSERT_NEAR(r.omega_radps, d.omega, tol_omega) << "t = " << t;
}

TrajectoryConfig kind(TrajectoryKind k) {
  TrajectoryConfig c = paperScenario().trajectory;
  c.kind = k;
  return c;
}

TEST(FigureEight, frequency_and_start_match_the_paper_scenario) {
  // GIVEN the default figure-eight (A_x = 3 m, A_y = 4 m, peak 1.2 m/s)
  const TrajectoryConfig c = paperScenario().trajectory;
  // WHEN the frequency and the start are read
  // THEN a = 1.2/√(3² + 8²), the curve starts at the origin heading atan2(8, 3) at 1.2 m/s
  EXPECT_NEAR(figureEightFrequency(c), 1.2 / std::sqrt(73.0), 4 * kEps);
  const ReferencePoint r0 = sampleTrajectory(c, 0.0);
  EXPECT_EQ(r0.pose(0), 0.0);
  EXPECT_EQ(r0.pose(1), 0.0);
  EXPECT_NEAR(r0.pose(2), std::atan2(8.0, 3.0), 4 * kEps);
  EXPECT_NEAR(r0.v_mps, 1.2, 4 * kEps);
  EXPECT_NEAR(r0.omega_radps, 0.0, 4 * kEps);
  // AND the speed never exceeds the peak, the curve stays in [−3, 3] × [−4, 4]
  for (double t = 0; t < 50; t += 0.01) {
    const ReferencePoint r = sampleTrajectory(c, t);
    ASSERT_LE(r.v_mps, 1.2 * (1 + 4 * kEps));
    ASSERT_LE(std::abs(r.pose(0)), 3.0);
    ASSERT_LE(std::abs(r.pose(1)), 4.0);
  }
}

TEST(FigureEight, analytic_velocity_heading_and_turn_rate_match_finite_differences) {
  // GIVEN the paper figure-eight, a = 0.1404 rad/s: |p'''| ≤ a³√(A_x² + (8A_y)²) = 0.089 m/s³,
  // |φ'''| = |ω''| ≤ 2.6 rad/s³ (its maximum, 2.52, is at the lobes), v_r ≥ 0.29 m/s (the
  // minimum of a√(9cos²(at) + 64cos²(2at)) is 0.2953), |p| ≤ 5 m, |φ| ≤ 2π
  const TrajectoryConfig c = paperScenario().trajectory;
  const double a = figureEightFrequency(c);
  const double jerk = a * a * a * std::hypot(3.0, 32.0);
  // WHEN sampled across three periods, including the branch crossings of atan2 at
  // a t = 3π/4 and 5π/4, with h = 1e-4 s (truncation 4e-9, rounding 1e-11)
  for (double t = 1e-3; t < 3 * 2 * kPi / a; t += 0.37)
    expectAnalyticMatchesDifferences(c, t, 1e-4, jerk, 2.6, 0.29, 5.0, 2 * kPi);
  for (const double phase : {0.75 * kPi, 1.25 * kPi, 2.75 * kPi, 3.25 * kPi})
    for (const double offset : {-1e-3, 1e-3, 0.1, -0.1})
      expectAnalyticMatchesDifferences(c, phase / a + offset, 1e-4, jerk, 2.6, 0.29, 5.0, 2 * kPi);
  // THEN (asserted inside) they agree
}

TEST(FigureEight, heading_is_continuous_across_several_periods) {
  // GIVEN the paper figure-eight and a 10 ms grid over four periods (~179 s)
  const TrajectoryConfig c = paperScenario().trajectory;
  const double a = figureEightFrequency(c), period = 2 * kPi / a, dt = 0.01;
  ReferencePoint previous = sampleTrajectory(c, 0.0);
  // WHEN consecutive headings are compared
  for (double t = dt; t < 4 * period; t += dt) {
    const ReferencePoint r = sampleTrajectory(c, t);
    // THEN each increment is the trapezoidal integral of ω_r, to its error dt³/12·max|φ'''|
    // (2.1e-7 with |φ'''| ≤ 2.6 rad/s³) — a 2π jump anywhere would miss this by far
    const double increment = r.pose(2) - previous.pose(2);
    ASSERT_NEAR(increment, 0.5 * (r.omega_radps + previous.omega_radps) * dt,
                dt * dt * dt / 12 * 2.6 + 64 * kEps * 2 * kPi)
        << "t = " << t;
    previous = r;
  }
  // AND a whole period turns by zero net (a figure-eight has no winding), so φ_r is periodic
  for (double t = 0.3; t < period; t += 3.1)
    EXPECT_NEAR(sampleTrajectory(c, t + 2 * period).pose(2), sampleTrajectory(c, t).pose(2), 1e-12);
  // AND just before and after each branch crossing of atan2 the heading barely moves
  for (const double phase : {0.75 * kPi, 1.25 * kPi}) {
    const double t = phase / a;
    EXPECT_NEAR(sampleTrajectory(c, t + 1e-6).pose(2), sampleTrajectory(c, t - 1e-6).pose(2), 1e-5);
  }
}

TEST(FigureEight, heading_has_no_branch_jumps_for_other_shapes) {
  // GIVEN figure-eights with other amplitudes and speeds (the atan2 branch is crossed at
  // a t = 3π/4 and 5π/4 whatever the amplitudes: ẏ = 0 with ẋ < 0)
  for (const auto& [ax, ay, speed] :
       {std::tuple{1.0, 5.0, 2.0}, std::tuple{6.0, 0.5, 0.3}, std::tuple{2.0, 2.0, 1.0}}) {
    TrajectoryConfig c = paperScenario().trajectory;
    c.amplitude_x_m = ax;
    c.amplitude_y_m = ay;
    c.speed_mps = speed;
    const double period = 2 * kPi / figureEightFrequency(c), dt = 1e-3;
    ReferencePoint previous = sampleTrajectory(c, 0.0);
    // WHEN the heading is followed over two periods in 1 ms steps
    for (double t = dt; t < 2 * period; t += dt) {
      const ReferencePoint r = sampleTrajectory(c, t);
      // THEN it moves as the integral of ω: a branch jump would be off by 2π, while the
      // trapezoid's error for a smooth heading is dt³/12 · max|φ‴| (< 1e-3 rad unless
      // |φ‴| > 1e6 rad/s³)
      ASSERT_NEAR(r.pose(2) - previous.pose(2), 0.5 * (r.omega_radps + previous.omega_radps) * dt,
                  1e-3)
          << "A = (" << ax << ", " << ay << "), t = " << t;
      previous = r;
    }
  }
}

TEST(Circle, is_counter_clockwise_at_constant_speed_with_analytic_heading) {
  // GIVEN a circle of radius 2 m at 1.2 m/s, translated by (1, −3)
  TrajectoryConfig c = kind(TrajectoryKind::kCircle);
  c.radius_m = 2.0;
  c.speed_mps = 1.2;
  c.origin_x_m = 1.0;
  c.origin_y_m = -3.0;
  const double w = 0.6;  // v/R
  for (double t = 0.01; t < 30; t += 0.73) {
    // WHEN sampled
    const ReferencePoint r = sampleTrajectory(c, t);
    // THEN it lies on the circle about the origin's translate, φ_r = ωt (unwrapped),
    // v_r, ω_r constant; |p'''| = Rω³ = 0.432, |φ'''| = 0, |p| ≤ 6, |φ| ≤ 18
    EXPECT_NEAR(std::hypot(r.pose(0) - 1.0, r.pose(1) + 3.0), 2.0, 16 * kEps * 6);
    EXPECT_NEAR(r.pose(2), w * t, 4 * kEps * w * t);
    EXPECT_EQ(r.v_mps, 1.2);
    EXPECT_NEAR(r.omega_radps, w, 2 * kEps);
    expectAnalyticMatchesDifferences(c, t, 1e-4, 2.0 * w * w * w, 0.0, 1.2, 6.0, 18.0);
  }
  // AND it starts at (0, −R) (translated) heading +x
  EXPECT_NEAR(sampleTrajectory(c, 0.0).pose(0), 1.0, 0.0);
  EXPECT_NEAR(sampleTrajectory(c, 0.0).pose(1), -5.0, 0.0);
}

TEST(Line, moves_along_its_heading_at_constant_speed) {
  // GIVEN a line heading 2.5 rad at 0.7 m/s from (4, 5)
  TrajectoryConfig c = kind(TrajectoryKind::kLine);
  c.heading_rad = 2.5;
  c.speed_mps = 0.7;
  c.origin_x_m = 4.0;
  c.origin_y_m = 5.0;
  for (double t = 0.01; t < 30; t += 0.91) {
    // WHEN sampled
    const ReferencePoint r = sampleTrajectory(c, t);
    // THEN p = origin + v t (cos, sin), φ_r constant, ω_r = 0; |p'''| = 0, |p| ≤ 30
    EXPECT_NEAR(r.pose(0), 4.0 + 0.7 * t * std::cos(2.5), 8 * kEps * 30);
    EXPECT_NEAR(r.pose(1), 5.0 + 0.7 * t * std::sin(2.5), 8 * kEps * 30);
    EXPECT_EQ(r.pose(2), 2.5);
    EXPECT_EQ(r.v_mps, 0.7);
    EXPECT_EQ(r.omega_radps, 0.0);
    expectAnalyticMatchesDifferences(c, t, 1e-3, 0.0, 0.0, 0.7, 30.0, 2.5);
  }
}

}  // namespace
}  // namespace nadc
