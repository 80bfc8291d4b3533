// Kinematics (1)–(4) and reduced dynamics (5)–(7) of docs/MODEL.md.
#include "nadc/robot/robot_model.hpp"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <limits>
#include <numbers>

#include "nadc/base/random.hpp"
#include "nadc/robot/disturbance.hpp"
#include "nadc/scenario/scenario.hpp"

namespace nadc {
namespace {

constexpr double kEps = std::numeric_limits<double>::epsilon();
constexpr double kPi = std::numbers::pi;

/// F_c = diag(params.friction) of (7).
Eigen::Matrix<double, 5, 5> frictionMatrix(const RobotParams& params) {
  Eigen::Matrix<double, 5, 1> diag;
  for (int i = 0; i < 5; ++i) diag(i) = params.friction[i];
  return diag.asDiagonal();
}

TEST(RobotKinematics, constraint_matrix_annihilates_the_velocity_map_at_every_heading) {
  // GIVEN the paper robot and headings covering several turns, including the axes
  const RobotParams params = paperScenario().robot;
  GaussianRng rng(11);
  for (int i = 0; i < 2000; ++i) {
    const double phi = i < 8 ? i * kPi / 4.0 : 20.0 * kPi * rng.standardNormal();
    // WHEN A(q) and S(q) are multiplied
    const ConstraintMatrix A = constraintMatrix(params, phi);
    const VelocityMap S = velocityMap(params, phi);
    const Eigen::Matrix<double, 3, 2> AS = A * S;
    // THEN A S = 0 up to rounding: each entry is a sum of 5 products whose inputs carry
    // ≤ 2 roundings (libm sin/cos, then r/2 or r/(2b)), so |fl(AS)| ≤ (5 + 2·2 + 1) ε |A||S|
    // entrywise (Higham's γ_n bound plus the input errors): about 1e-16 here.
    const Eigen::Matrix<double, 3, 2> bound = 10.0 * kEps * (A.cwiseAbs() * S.cwiseAbs());
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 2; ++c)
        ASSERT_LE(std::abs(AS(r, c)), bound(r, c)) << "phi = " << phi << " entry " << r << c;
    ASSERT_LT(AS.cwiseAbs().maxCoeff(), 1e-15);
  }
}

TEST(RobotKinematics, velocity_map_moves_the_axle_midpoint_along_the_heading) {
  // GIVEN a heading and wheel velocities
  const RobotParams params = paperScenario().robot;
  const double phi = 0.7;
  const Vec2 nu{3.0, -1.0};
  // WHEN q̇ = S(q) ν (4)
  const Eigen::Matrix<double, 5, 1> qdot = velocityMap(params, phi) * nu;
  // THEN ẋ = v cos φ, ẏ = v sin φ, φ̇ = ω with v, ω of bodyVelocity, and θ̇ = ν
  const Vec2 body = bodyVelocity(params, nu);
  EXPECT_DOUBLE_EQ(body(0), 0.15 * (3.0 - 1.0) / 2.0);
  EXPECT_DOUBLE_EQ(body(1), 0.15 * (3.0 + 1.0) / (2.0 * 0.5));
  EXPECT_NEAR(qdot(0), body(0) * std::cos(phi), 4 * kEps);
  EXPECT_NEAR(qdot(1), body(0) * std::sin(phi), 4 * kEps);
  EXPECT_NEAR(qdot(2), body(1), 4 * kEps);
  EXPECT_EQ(qdot(3), nu(0));
  EXPECT_EQ(qdot(4), nu(1));
}

TEST(RobotDynamics, reduced_mass_matrix_is_symmetric_positive_definite) {
  // GIVEN the paper robot, the robot after the payload and wheel fault, and a light robot
  const RobotParams paper = paperScenario().robot;
  const RobotParams disturbed = withFrictionFault(
      withPayload(paper, paperScenario().disturbances.payload), paperScenario().disturbances.fault);
  RobotParams light = paperScenario().robot;
  light.m_c_kg = 2.0;
  light.I_c_kgm2 = 0.05;
  light.d_m = 0.0;
  for (const RobotParams& params : {paper, disturbed, light}) {
    // WHEN the dynamics are precomputed
    const RobotDynamics dyn = RobotDynamics::from(params);
    // THEN M̄ is exactly symmetric (its off-diagonal entries are one expression) and
    // positive definite (Cholesky succeeds, eigenvalues > 0)
    EXPECT_EQ(dyn.mass(0, 1), dyn.mass(1, 0));
    EXPECT_EQ(dyn.mass(0, 0), dyn.mass(1, 1));
    EXPECT_EQ(dyn.mass.llt().info(), Eigen::Success);
    const Eigen::SelfAdjointEigenSolver<Mat2> eig(dyn.mass);
    EXPECT_GT(eig.eigenvalues().minCoeff(), 0.0);
    // AND the precomputed M̄⁻¹ inverts it: ‖M̄ M̄⁻¹ − I‖ ≤ c ε cond(M̄) for a Cholesky-based
    // inverse (c = 16 covers the 2×2 factorisation, the two solves and the check product)
    const double condition = eig.eigenvalues().maxCoeff() / eig.eigenvalues().minCoeff();
    EXPECT_LE((dyn.mass * dyn.mass_inverse - Mat2::Identity()).cwiseAbs().maxCoeff(),
              16 * kEps * condition);
  }
}

TEST(RobotDynamics, reduced_mass_matrix_matches_the_closed_form_for_the_paper_parameters) {
  // GIVEN the paper robot: m = 32 kg, I = 15.625 + 30·0.2² + 2(0.0025 + 0.5²) = 17.33 kg·m²,
  // r²/(4b²) = 0.0225
  const RobotParams params = paperScenario().robot;
  ASSERT_NEAR(params.totalMass(), 32.0, 0.0);
  ASSERT_NEAR(params.totalInertia(), 17.33, 4 * kEps * 17.33);
  // WHEN the dynamics are precomputed
  const RobotDynamics dyn = RobotDynamics::from(params);
  // THEN M̄ = [0.0225(8 + 17.33) + 0.005, 0.0225(8 − 17.33); …] = [0.574925, −0.209925; …],
  // up to the ~10 roundings of the chain of sums and products (16 ε relative is generous)
  const double tol = 16 * kEps * 0.574925;
  EXPECT_NEAR(dyn.mass(0, 0), 0.574925, tol);
  EXPECT_NEAR(dyn.mass(1, 1), 0.574925, tol);
  EXPECT_NEAR(dyn.mass(0, 1), -0.209925, tol);
  EXPECT_NEAR(dyn.mass(1, 0), -0.209925, tol);
  // and the same from docs/MODEL.md's formula written out independently
  const double b = params.b_m, r = params.r_m;
  const double m = params.m_c_kg + 2 * params.m_w_kg;
  const double I = params.I_c_kgm2 + params.m_c_kg * params.d_m * params.d_m +
                   2 * (params.I_m_kgm2 + params.m_w_kg * b * b);
  EXPECT_NEAR(dyn.mass(0, 0), r * r / (4 * b * b) * (m * b * b + I) + params.I_w_kgm2, tol);
  EXPECT_NEAR(dyn.mass(0, 1), r * r / (4 * b * b) * (m * b * b - I), tol);
  // V̄ coefficient r² m_c d/(2b) = 0.0225·30·0.2/1 = 0.135; F̄ = SᵀF_cS =
  // [(r/2)²·2 + (r/2b)²·5 + 0.5, (r/2)²·2 − (r/2b)²·5] = [0.62375, −0.10125]
  EXPECT_NEAR(dyn.coriolis_coeff, 0.135, 8 * kEps * 0.135);
  EXPECT_NEAR(dyn.friction(0, 0), 0.62375, 8 * kEps);
  EXPECT_NEAR(dyn.friction(1, 1), 0.62375, 8 * kEps);
  EXPECT_NEAR(dyn.friction(0, 1), -0.10125, 8 * kEps);
  EXPECT_NEAR(dyn.friction(1, 0), -0.10125, 8 * kEps);
  EXPECT_DOUBLE_EQ(dyn.omega_per_nu, 0.15);
}

TEST(RobotDynamics, non_inertial_torque_equals_the_dense_model_at_any_heading) {
  // GIVEN the paper robot, and one with F_x ≠ F_y (so F̄ = SᵀF_cS depends on φ)
  RobotParams anisotropic = paperScenario().robot;
  anisotropic.friction = {2.0, 7.0, 5.0, 0.5, 3.0};
  anisotropic.d_m = 0.3;
  GaussianRng rng(5);
  for (const RobotParams& params : {paperScenario().robot, anisotropic}) {
    const RobotDynamics dyn = RobotDynamics::from(params);
    const Eigen::Matrix<double, 5, 5> Fc = frictionMatrix(params);
    for (int i = 0; i < 500; ++i) {
      const Vec2 nu{5.0 * rng.standardNormal(), 5.0 * rng.standardNormal()};
      const double phi = 10.0 * rng.standardNormal();
      // WHEN V̄(φ̇)ν + F̄ is evaluated by the precomputed terms and densely from (7)
      const Vec2 fast = dyn.nonInertialTorque(nu, phi);
      const VelocityMap S = velocityMap(params, phi);
      const double phidot = params.r_m * (nu(0) - nu(1)) / (2 * params.b_m);
      const double c = params.r_m * params.r_m * params.m_c_kg * params.d_m / (2 * params.b_m);
      Mat2 V;
      V << 0, c * phidot, -c * phidot, 0;
      const Vec2 dense = V * nu + S.transpose() * Fc * S * nu;
      // THEN they agree to rounding: both are short sums (≤ 10 terms) of products of
      // rounded inputs, so 32 ε relative to the sum of the magnitudes bounds the difference
      const Vec2 scale = V.cwiseAbs() * nu.cwiseAbs() +
                         S.transpose().cwiseAbs() * Fc * S.cwiseAbs() * nu.cwiseAbs();
      for (int k = 0; k < 2; ++k)
        ASSERT_LE(std::abs(fast(k) - dense(k)), 32 * kEps * scale(k))
            << "nu = " << nu.transpose() << ", phi = " << phi;
    }
  }
}

TEST(RobotDynamics, coriolis_term_does_no_work_and_friction_dissipates) {
  // GIVEN the disturbed robot (largest V̄) and random velocities
  const RobotParams params =
      withPayload(paperScenario().robot, paperScenario().disturbances.payload);
  const RobotDynamics dyn = RobotDynamics::from(params);
  GaussianRng rng(9);
  for (int i = 0; i < 200; ++i) {
    const Vec2 nu{10.0 * rng.standardNormal(), 10.0 * rng.standardNormal()};
    // WHEN the power νᵀ(V̄ν + F̄) is computed
    const double power = nu.dot(dyn.nonInertialTorque(nu, 0.3));
    const double friction_power = nu.dot(dyn.friction * nu);
    // THEN νᵀV̄ν = 0 (V̄ skew) up to rounding, so all of it is the friction's νᵀF̄ν ≥ 0
    EXPECT_GE(friction_power, 0.0);
    EXPECT_NEAR(
        power, friction_power,
        16 * kEps * (dyn.coriolis_coeff * 0.15 * 3 * std::pow(nu.norm(), 3) + friction_power));
  }
}

}  // namespace
}  // namespace nadc
