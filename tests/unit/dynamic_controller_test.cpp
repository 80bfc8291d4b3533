// The dynamic control laws (32) and (34) and the control step of docs/MODEL.md.
#include "nadc/control/dynamic_controller.hpp"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <limits>
#include <memory>

#include "nadc/reference/trajectory.hpp"
#include "nadc/robot/actuator.hpp"
#include "nadc/scenario/scenario.hpp"

namespace nadc {
namespace {

constexpr double kEps = std::numeric_limits<double>::epsilon();

ControllerConfig nonAdaptiveConfig(double kd) {
  ControllerConfig config = controllerConfig(paperScenario(), ControllerKind::kNonAdaptive);
  config.kd = kd;
  config.torque_limit_Nm = 1e6;  // never saturates: (32) must act unclipped
  return config;
}

/// Closes the loop of (32) around the exact discrete model it was designed for, (8) without
/// noise: ν_{k+1} = ν_k + G⁻¹(τ_k − f_k), f_k = V̄(φ̇_k)ν_k + F̄_k of the nominal robot,
/// G = M̄/T; the pose moves by forward Euler (any pose sequence would do). Checks
/// e_{k+1} = −k_d e_k for the velocity error e_k = ν_k − ν^c_k at every step.
void expectVelocityErrorContractsByMinusKd(double kd) {
  const ControllerConfig config = nonAdaptiveConfig(kd);
  const DynamicController controller(config);
  auto state = std::make_unique<ControllerState>();
  controller.initialise(*state, 1);
  const RobotDynamics nominal = RobotDynamics::from(config.nominal);
  const Mat2 G = nominal.mass / config.T_s;
  const Eigen::LLT<Mat2> G_llt(G);
  const Eigen::SelfAdjointEigenSolver<Mat2> eig(nominal.mass);
  const double condition = eig.eigenvalues().maxCoeff() / eig.eigenvalues().minCoeff();

  const Scenario scenario = paperScenario();
  const TrajectoryConfig trajectory = trajectoryForRobot(scenario, 1);
  const double T = config.T_s;
  Pose p = poseOf(initialPlantState(scenario, 1));
  Vec2 nu{0, 0};
  Vec2 tau_prev{0, 0};
  Vec2 previous_error{0, 0};
  for (long k = 0; k < 400; ++k) {
    const ControllerOutput out =
        controller.step(*state, {p, nu, tau_prev, sampleTrajectory(trajectory, k * T),
                                 sampleTrajectory(trajectory, (k + 1) * T)});
    ASSERT_EQ(out.status, StepStatus::kOk);
    ASSERT_FALSE(out.saturated);
    const Vec2 error = nu - out.nu_c_now;
    if (k > 0) {
      // THEN e_k = −k_d e_{k−1}, to rounding: the law and the model each take O(10)
      // operations on quantities of size |ν|, |ν^c| and the 2×2 solve multiplies their
      // rounding by cond(M̄) ≈ 2.2; 64 ε cond(M̄) (|ν| + |ν^c| + 1) bounds it
      const double scale = nu.cwiseAbs().maxCoeff() + out.nu_c_now.cwiseAbs().maxCoeff() +
                           out.nu_c_next.cwiseAbs().maxCoeff() + 1.0;
      const Vec2 residual = error + kd * previous_error;
      ASSERT_LE(residual.cwiseAbs().maxCoeff(), 64 * kEps * condition * scale)
          << "k = " << k << ", e_k = " << error.transpose()
          << ", e_{k-1} = " << previous_error.transpose();
    }
    previous_error = error;
    // The exact discrete plant (8) driven by the computed torque.
    const Vec2 f = nominal.nonInertialTorque(nu, p(2));
    const Vec2 body = bodyVelocity(config.nominal, nu);
    p += T * Pose{body(0) * std::cos(p(2)), body(0) * std::sin(p(2)), body(1)};
    nu += G_llt.solve(out.tau_Nm - f);
    tau_prev = out.tau_Nm;
  }
}

TEST(NonAdaptiveLaw, is_deadbeat_on_the_exact_discrete_model_when_kd_is_zero) {
  // GIVEN (32) with k_d = 0 and a robot starting at rest off the reference (e_0 ≠ 0)
  // WHEN the loop is closed around the model (8) it inverts
  // THEN e_{k+1} = 0·e_k: the velocity error is zero from the first step on
  expectVelocityErrorContractsByMinusKd(0.0);
}

TEST(NonAdaptiveLaw, velocity_error_obeys_e_next_equals_minus_kd_e) {
  // GIVEN (32) with k_d = 0.5 (the paper's) and with k_d = −0.5
  // WHEN the loop is closed around the exact discrete model
  // THEN e_{k+1} = −k_d e_k at every step
  expectVelocityErrorContractsByMinusKd(0.5);
  expectVelocityErrorContractsByMinusKd(-0.5);
}

TEST(ControlStep, shifts_the_next_command_into_the_current_one) {
  // GIVEN the adaptive paper controller
  const Scenario scenario = paperScenario();
  const DynamicController controller(controllerConfig(scenario, ControllerKind::kAdaptive));
  auto state = std::make_unique<ControllerState>();
  controller.initialise(*state, weightSeed(scenario, 1));
  const TrajectoryConfig trajectory = trajectoryForRobot(scenario, 1);
  const Pose p0 = poseOf(initialPlantState(scenario, 1));
  const ReferencePoint r0 = sampleTrajectory(trajectory, 0.0);
  const ReferencePoint r1 = sampleTrajectory(trajectory, 0.05);
  const ReferencePoint r2 = sampleTrajectory(trajectory, 0.10);
  // WHEN two steps are taken
  const ControllerOutput first = controller.step(*state, {p0, {0, 0}, {0, 0}, r0, r1});
  const Pose p1 = p0 + Pose{0.01, 0.02, 0.001};
  const ControllerOutput second = controller.step(*state, {p1, {1, 1}, first.tau_Nm, r1, r2});
  // THEN ν^c_0 is the kinematic command at p_0 against p_r(0); ν^c_1 uses p̂_1 = p_0 (p_{−1} =
  // p_0); step 1 starts from ν^c_1 and predicts p̂_2 = 2p_1 − p_0
  const RobotParams& robot = scenario.robot;
  EXPECT_EQ(first.nu_c_now, kinematicCommand(scenario.kinematic, robot.r_m, robot.b_m, r0, p0));
  EXPECT_EQ(first.nu_c_next, kinematicCommand(scenario.kinematic, robot.r_m, robot.b_m, r1, p0));
  EXPECT_EQ(second.nu_c_now, first.nu_c_next);
  EXPECT_EQ(second.nu_c_next,
            kinematicCommand(scenario.kinematic, robot.r_m, robot.b_m, r2, (2.0 * p1 - p0).eval()));
  // AND the first step makes no Kalman update (no τ_{−1}), the second makes one
  EXPECT_EQ(first.innovation_Nm, Vec2::Zero());
  EXPECT_EQ(state->kalman.updates, 1u);
  EXPECT_EQ(state->steps, 2u);
  EXPECT_EQ(first.tracking_error, trackingError(r0.pose, p0));
}

TEST(ControlStep, adaptive_law_uses_the_network_estimates_in_equation_34) {
  // GIVEN the adaptive controller in deterministic mode (ŵ1 = ŵ2 = 0, Ĝ_0 = I)
  Scenario scenario = paperScenario();
  scenario.deterministic = true;
  const DynamicController controller(controllerConfig(scenario, ControllerKind::kAdaptive));
  auto state = std::make_unique<ControllerState>();
  controller.initialise(*state, 123);
  EXPECT_TRUE(state->kalman.w.head<2 * kNumCentres>().isZero(0.0));
  EXPECT_EQ(state->kalman.w(2 * kNumCentres), 1.0);
  EXPECT_EQ(state->kalman.w(2 * kNumCentres + 1), 0.0);
  const TrajectoryConfig trajectory = trajectoryForRobot(scenario, 1);
  const Pose p0 = poseOf(initialPlantState(scenario, 1));
  // WHEN the first step is taken (no Kalman update yet)
  const ControllerOutput out = controller.step(*state, {p0,
                                                        {0.5, 0.2},
                                                        {0, 0},
                                                        sampleTrajectory(trajectory, 0.0),
                                                        sampleTrajectory(trajectory, 0.05)});
  // THEN τ = f̂ + Ĝ(ν^c_1 − ν_0 + k_d(ν^c_0 − ν_0)) with f̂ = 0 and Ĝ = I
  const Vec2 nu0{0.5, 0.2};
  EXPECT_EQ(out.f_hat_Nm, Vec2::Zero());
  EXPECT_EQ(out.G_hat, Mat2::Identity());
  const Vec2 expected = out.nu_c_next - nu0 + 0.5 * (out.nu_c_now - nu0);
  EXPECT_NEAR((out.tau_cmd_Nm - expected).cwiseAbs().maxCoeff(), 0.0,
              8 * kEps * (out.nu_c_next.norm() + out.nu_c_now.norm() + 1));
}

TEST(ControlStep, saturates_the_command_and_reports_it) {
  // GIVEN the non-adaptive controller with a 1 N·m limit and a large initial error
  ControllerConfig config = nonAdaptiveConfig(0.5);
  config.torque_limit_Nm = 1.0;
  const DynamicController controller(config);
  auto state = std::make_unique<ControllerState>();
  controller.initialise(*state, 1);
  ReferencePoint ref;
  ref.pose = {1.0, 0.0, 0.0};
  ref.v_mps = 1.0;
  // WHEN a step is taken
  const ControllerOutput out = controller.step(*state, {{0, 0, 0}, {0, 0}, {0, 0}, ref, ref});
  // THEN the command exceeds the limit, the applied torque is clipped, and it says so
  EXPECT_GT(out.tau_cmd_Nm.cwiseAbs().maxCoeff(), 1.0);
  EXPECT_EQ(out.tau_Nm, saturateTorque(out.tau_cmd_Nm, 1.0));
  EXPECT_TRUE(out.saturated);
  EXPECT_EQ(state->last_tau_Nm, out.tau_Nm);
}

TEST(ControlStep, rejects_non_finite_or_out_of_range_input_and_keeps_its_state) {
  // GIVEN an adaptive controller after two good steps
  const Scenario scenario = paperScenario();
  const DynamicController controller(controllerConfig(scenario, ControllerKind::kAdaptive));
  auto state = std::make_unique<ControllerState>();
  controller.initialise(*state, 5);
  const TrajectoryConfig trajectory = trajectoryForRobot(scenario, 1);
  const Pose p0 = poseOf(initialPlantState(scenario, 1));
  const ReferencePoint r0 = sampleTrajectory(trajectory, 0.0),
                       r1 = sampleTrajectory(trajectory, 0.05);
  controller.step(*state, {p0, {0, 0}, {0, 0}, r0, r1});
  const ControllerOutput good = controller.step(*state, {p0, {0.1, 0.1}, {1, 1}, r0, r1});
  const auto before = std::make_unique<ControllerState>(*state);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  // WHEN inputs with a NaN pose, a 1000 rad/s wheel speed or a NaN reference arrive
  ControllerInput bad_pose{p0, {0.1, 0.1}, {1, 1}, r0, r1};
  bad_pose.pose(1) = nan;
  ControllerInput bad_speed{p0, {1000.0, 0.1}, {1, 1}, r0, r1};
  ControllerInput bad_ref{p0, {0.1, 0.1}, {1, 1}, r0, r1};
  bad_ref.ref_next.v_mps = nan;
  for (const ControllerInput& input : {bad_pose, bad_speed, bad_ref}) {
    const ControllerOutput out = controller.step(*state, input);
    // THEN each is rejected, the last command is repeated and only the rejection counter moves
    EXPECT_EQ(out.status, StepStatus::kRejectedInput);
    EXPECT_EQ(out.tau_Nm, good.tau_Nm);
    EXPECT_EQ(state->kalman.w, before->kalman.w);
    EXPECT_EQ(state->kalman.P, before->kalman.P);
    EXPECT_EQ(state->nu_prev, before->nu_prev);
    EXPECT_EQ(state->nu_c_now, before->nu_c_now);
    EXPECT_EQ(state->steps, before->steps);
  }
  EXPECT_EQ(state->rejected, before->rejected + 3);
}

}  // namespace
}  // namespace nadc
