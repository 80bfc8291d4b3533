// The continuous-time plant: RK4 integration of (4) and (6) under a held torque.
#include "nadc/robot/plant.hpp"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <limits>
#include <vector>

#include "nadc/robot/actuator.hpp"
#include "nadc/robot/disturbance.hpp"
#include "nadc/scenario/scenario.hpp"

namespace nadc {
namespace {

constexpr double kEps = std::numeric_limits<double>::epsilon();

PlantState stateWith(double phi, const Vec2& nu) {
  PlantState s = PlantState::Zero();
  s(2) = phi;
  s.tail<2>() = nu;
  return s;
}

PlantState integrate(const RobotParams& params, const RobotDynamics& dyn, PlantState s,
                     const Vec2& tau, double duration_s, int steps) {
  const double h = duration_s / steps;
  for (int i = 0; i < steps; ++i) s = rk4Step(params, dyn, s, tau, h);
  return s;
}

TEST(Plant, kinetic_energy_never_increases_without_torque) {
  // GIVEN the paper robot and the disturbed one (heavier, larger V̄, one sticky wheel), and
  // initial velocities that roll, spin, and mix both
  const RobotParams paper = paperScenario().robot;
  const RobotParams disturbed = withFrictionFault(
      withPayload(paper, paperScenario().disturbances.payload), paperScenario().disturbances.fault);
  const std::vector<Vec2> initial_nu{{10, 10}, {10, -10}, {20, 3}, {-8, 2}, {0.5, -15}};
  for (const RobotParams& params : {paper, disturbed}) {
    const RobotDynamics dyn = RobotDynamics::from(params);
    // Energy bounds from dE/dt = −νᵀF̄ν (V̄ is skew): with λ = eigenvalues,
    // −2 λmax(F̄)/λmin(M̄) E ≤ dE/dt ≤ −2 λmin(F̄)/λmax(M̄) E.
    const Eigen::SelfAdjointEigenSolver<Mat2> mass_eig(dyn.mass), friction_eig(dyn.friction);
    const double slowest =
        2 * friction_eig.eigenvalues().minCoeff() / mass_eig.eigenvalues().maxCoeff();
    const double fastest =
        2 * friction_eig.eigenvalues().maxCoeff() / mass_eig.eigenvalues().minCoeff();
    ASSERT_GT(slowest, 0.0);
    for (const Vec2& nu0 : initial_nu) {
      PlantState s = stateWith(0.4, nu0);
      const double e0 = kineticEnergy(dyn, nu0);
      double e_prev = e0;
      // WHEN the free robot is integrated with the plant's 1 ms RK4 substep for 5 s
      const double h = 0.001;
      const int steps = 5000;
      for (int k = 0; k < steps; ++k) {
        s = rk4Step(params, dyn, s, Vec2::Zero(), h);
        const double e = kineticEnergy(dyn, wheelVelocityOf(s));
        // THEN the energy decreases at every step: per step it loses at least
        // (1 − e^{−slowest·h}) ≈ 1e-3 of itself, far above RK4's O(h⁵) local error and the
        // rounding of ½νᵀM̄ν (a few ε)
        ASSERT_LT(e, e_prev) << "step " << k << ", nu0 = " << nu0.transpose();
        e_prev = e;
      }
      // AND it stays between the two exponential envelopes (1e-9 relative slack covers the
      // RK4 global error, ~(λh)⁴ ≈ 1e-12 relative)
      const double t = h * steps;
      EXPECT_LE(e_prev, e0 * std::exp(-slowest * t) * (1 + 1e-9));
      EXPECT_GE(e_prev, e0 * std::exp(-fastest * t) * (1 - 1e-9));
    }
  }
}

TEST(Plant, rk4_converges_at_fourth_order) {
  // GIVEN the disturbed robot (all of V̄, F̄ and the kinematics active), a constant torque and
  // a turning initial state
  const RobotParams params =
      withPayload(paperScenario().robot, paperScenario().disturbances.payload);
  const RobotDynamics dyn = RobotDynamics::from(params);
  const PlantState s0 = stateWith(0.3, {6.0, -2.0});
  const Vec2 tau{8.0, -5.0};
  const double duration = 2.0;
  // WHEN the same 2 s are integrated with h = 0.1 s, h/2, h/4, h/8, h/16
  std::vector<PlantState> results;
  for (int steps = 20; steps <= 320; steps *= 2)
    results.push_back(integrate(params, dyn, s0, tau, duration, steps));
  // THEN successive differences shrink by 2⁴ = 16 (self-convergence: y_h = y + C h⁴ +
  // O(h⁵), so (y_h − y_{h/2})/(y_{h/2} − y_{h/4}) = 16 + O(h)); [12, 20] allows the O(h)
  // term at the coarsest h (λh ≈ 0.2 for the fastest mode here)
  for (std::size_t i = 0; i + 2 < results.size(); ++i) {
    const double coarse = (results[i] - results[i + 1]).norm();
    const double fine = (results[i + 1] - results[i + 2]).norm();
    ASSERT_GT(fine, 1e3 * kEps * results[i].norm()) << "differences must be above rounding";
    const double ratio = coarse / fine;
    EXPECT_GE(ratio, 12.0) << "level " << i;
    EXPECT_LE(ratio, 20.0) << "level " << i;
  }
}

TEST(Plant, interval_is_split_into_equal_substeps_that_end_exactly_at_T) {
  // GIVEN a state and a held torque
  const RobotParams params = paperScenario().robot;
  const RobotDynamics dyn = RobotDynamics::from(params);
  const PlantState s0 = stateWith(-1.0, {3.0, 4.0});
  const Vec2 tau{2.0, 1.0};
  // WHEN one 50 ms interval is integrated with a 1 ms and with a 3 ms substep limit
  const PlantState by_1ms = integrateInterval(params, dyn, s0, tau, 0.05, 0.001);
  const PlantState by_3ms = integrateInterval(params, dyn, s0, tau, 0.05, 0.003);
  // THEN they are exactly 50 RK4 steps of 1 ms and ceil(50/3) = 17 steps of 50/17 ms
  EXPECT_EQ(by_1ms, integrate(params, dyn, s0, tau, 0.05, 50));
  EXPECT_EQ(by_3ms, integrate(params, dyn, s0, tau, 0.05, 17));
  // AND a substep longer than T gives one step of T
  EXPECT_EQ(integrateInterval(params, dyn, s0, tau, 0.05, 0.2),
            rk4Step(params, dyn, s0, tau, 0.05));
}

TEST(Plant, derivative_is_the_kinematics_and_the_solved_dynamics) {
  // GIVEN a moving robot and a torque
  const RobotParams params = paperScenario().robot;
  const RobotDynamics dyn = RobotDynamics::from(params);
  const PlantState s = stateWith(0.9, {4.0, 1.0});
  const Vec2 tau{3.0, -2.0};
  // WHEN ṡ is evaluated
  const PlantState ds = plantDerivative(params, dyn, s, tau);
  // THEN (4) gives the pose and wheel-angle rates, and M̄ ν̇ = τ − V̄ν − F̄ (6) holds to rounding
  // of a 2×2 solve (cond(M̄) ≈ 2.2, so 16 ε relative to |τ| + |V̄ν + F̄| is ample)
  const Vec2 body = bodyVelocity(params, wheelVelocityOf(s));
  EXPECT_NEAR(ds(0), body(0) * std::cos(0.9), 4 * kEps);
  EXPECT_NEAR(ds(1), body(0) * std::sin(0.9), 4 * kEps);
  EXPECT_NEAR(ds(2), body(1), 4 * kEps);
  EXPECT_EQ(ds(3), 4.0);
  EXPECT_EQ(ds(4), 1.0);
  const Vec2 residual = dyn.mass * ds.tail<2>() - (tau - dyn.nonInertialTorque({4.0, 1.0}, 0.9));
  EXPECT_LE(residual.cwiseAbs().maxCoeff(),
            16 * kEps * (tau.norm() + dyn.nonInertialTorque({4.0, 1.0}, 0.9).norm()));
}

TEST(Plant, saturation_clips_each_wheel_and_zeroes_non_finite_torques) {
  // GIVEN torques inside, at and beyond ±50 N·m, and non-finite ones
  const double inf = std::numeric_limits<double>::infinity();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  // WHEN they are saturated
  // THEN each wheel is clipped independently and NaN/±inf become 0 (a fault must not
  // command full torque)
  EXPECT_EQ(saturateTorque({10, -20}, 50), Vec2(10, -20));
  EXPECT_EQ(saturateTorque({50, -50}, 50), Vec2(50, -50));
  EXPECT_EQ(saturateTorque({70, -90}, 50), Vec2(50, -50));
  EXPECT_EQ(saturateTorque({70, 3}, 50), Vec2(50, 3));
  EXPECT_EQ(saturateTorque({nan, 3}, 50), Vec2(0, 3));
  EXPECT_EQ(saturateTorque({inf, -inf}, 50), Vec2(0, 0));
}

}  // namespace
}  // namespace nadc
