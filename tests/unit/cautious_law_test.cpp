// The cautious law (docs/MODEL.md "Cautious control") against the expectation it
// approximates, computed by sampling w ~ N(ŵ, P) on a synthetic model.
//
// Sampling design (why the tolerances below are not sampling noise): the samples come in
// antithetic pairs (z, −z) and are whitened so that their sample covariance is exactly I.
// Every odd moment of the sample is then exactly 0 and every second moment exact, so for
// P = s P₁ the sampled cost is c₀ + s a₁ + s² â₂ + O(s³) with the EXACT first-order coefficient
// a₁ (the quadratic term of a Taylor expansion is a quadratic form in z). The law's expansion is
// c₀ + s a₁ + s² a₂, so their difference is O(s²) with no O(s/√N) sampling term: halving s
// must divide it by about 4. An approximation that is only first order in P (linearising ν_{k+1}
// in w) leaves an O(s) term and divides it by 2 — the test tells the two apart.
#include "nadc/control/cautious_law.hpp"

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <memory>

#include "nadc/base/random.hpp"
#include "nadc/control/dynamic_controller.hpp"
#include "nadc/control/rbf_network.hpp"
#include "nadc/reference/trajectory.hpp"
#include "nadc/robot/robot_simulator.hpp"
#include "nadc/scenario/scenario.hpp"

namespace nadc {
namespace {

constexpr int kG = 2 * kNumCentres;
constexpr int kPairs = 10000;  // 20000 samples

/// A synthetic step: ŵ, φ(ν_k), d, and Ĝ with modal gains λ = (12, 8) N·m·s/rad.
struct Model {
  WeightVector w_hat;
  RbfVector phi;
  Vec2 d_radps{0.4, -0.1};
  Vec2 f_hat() const { return estimatedF(w_hat, phi); }
  Mat2 G_hat() const { return estimatedG(w_hat); }
  Vec2 ceTorque() const { return f_hat() + G_hat() * d_radps; }
};

Model syntheticModel() {
  Model m;
  GaussianRng rng(7);
  for (int i = 0; i < kNumWeights; ++i) m.w_hat(i) = rng.normal(1.0);
  m.w_hat(kG) = 10.0;
  m.w_hat(kG + 1) = 2.0;
  m.phi = RbfNetwork(paperScenario().rbf).activations(Vec2{3.0, 2.0});
  return m;
}

/// P₁ = B Bᵀ: network weights with standard deviation ~0.05, the gains ~1, correlated with
/// each other and with the network weights (so κ_s ≠ 0). `gains_only`: only the gain block.
WeightCovariance baseCovariance(bool gains_only = false) {
  Eigen::MatrixXd B(kNumWeights, kNumWeights);
  GaussianRng rng(11);
  for (int i = 0; i < kNumWeights; ++i)
    for (int j = 0; j < kNumWeights; ++j) B(i, j) = rng.normal(0.1);
  B.topRows(kG) *= 0.05;
  if (gains_only) B.topRows(kG).setZero();
  return B * B.transpose();
}

/// Whitened antithetic standard normal samples (columns): mean exactly 0, covariance I.
Eigen::MatrixXd whitenedSamples() {
  Eigen::MatrixXd Z(kNumWeights, 2 * kPairs);
  GaussianRng rng(2026);
  for (int n = 0; n < kPairs; ++n)
    for (int i = 0; i < kNumWeights; ++i) {
      Z(i, 2 * n) = rng.standardNormal();
      Z(i, 2 * n + 1) = -Z(i, 2 * n);
    }
  const Eigen::MatrixXd C = Z * Z.transpose() / static_cast<double>(Z.cols());
  const Eigen::LLT<Eigen::MatrixXd> llt(C);
  llt.matrixL().solveInPlace(Z);
  return Z;
}

const Eigen::MatrixXd& samples() {
  static const Eigen::MatrixXd Z = whitenedSamples();
  return Z;
}

/// ‖ν* − ν_{k+1}‖² = ‖d − G(w)⁻¹ (τ − f(w))‖² of model (10) without ε, for weights w.
double squaredError(const Model& m, const WeightVector& w, const Vec2& tau) {
  const Vec2 e = m.d_radps - estimatedG(w).partialPivLu().solve(tau - estimatedF(w, m.phi));
  return e.squaredNorm();
}

struct Sampled {
  double mean{0};      ///< the sampled E‖ν* − ν_{k+1}‖²
  double mean_lin{0};  ///< the same with ν_{k+1} linearised in w about ŵ
};

/// Sampled expectations under w = ŵ + L z, P = L Lᵀ.
Sampled sampledCost(const Model& m, const WeightCovariance& P, const Vec2& tau) {
  const Eigen::MatrixXd L = Eigen::LLT<Eigen::MatrixXd>(P).matrixL();
  const Mat2 G_hat = m.G_hat();
  const Vec2 x_hat = G_hat.partialPivLu().solve(tau - m.f_hat());
  const Vec2 e0 = m.d_radps - x_hat;
  Sampled out;
  const Eigen::MatrixXd& Z = samples();
  for (int n = 0; n < Z.cols(); ++n) {
    const WeightVector dw = L * Z.col(n);
    out.mean += squaredError(m, m.w_hat + dw, tau);
    // e ≈ e0 + Ĝ⁻¹ (Φ Δw_f + G(Δg) x̂): first order in Δw
    const Vec2 jdw = G_hat.partialPivLu().solve(estimatedF(dw, m.phi) + estimatedG(dw) * x_hat);
    out.mean_lin += (e0 + jdw).squaredNorm();
  }
  out.mean /= static_cast<double>(Z.cols());
  out.mean_lin /= static_cast<double>(Z.cols());
  return out;
}

const KalmanTunerConfig kNoProcessNoise{};
constexpr double kRhoMax = 1e300;  // no cap: the expansion itself is under test

double approxCost(const Model& m, const WeightCovariance& P, const Vec2& tau) {
  return cautiousExpectedCost(m.f_hat(), m.G_hat(), m.d_radps, P, m.phi, kNoProcessNoise, tau);
}

Vec2 cautious(const Model& m, const WeightCovariance& P) {
  return cautiousTorque(m.f_hat(), m.G_hat(), m.d_radps, cautiousModes(P, m.phi, kNoProcessNoise),
                        kRhoMax);
}

Vec2 modes(const Vec2& y) { return {0.5 * (y(0) + y(1)), 0.5 * (y(0) - y(1))}; }

/// The modal parts x_s of the increment x = Ĝ⁻¹ (τ − f̂) a command asks for: (τ_s − f̂_s)/λ_s.
Vec2 modalIncrement(const Mat2& G, const Vec2& tau_minus_f) {
  const Vec2 y = modes(tau_minus_f);
  return {y(0) / (G(0, 0) + G(0, 1)), y(1) / (G(0, 0) - G(0, 1))};
}

TEST(CautiousLaw, expected_cost_is_second_order_accurate_in_P) {
  // GIVEN the synthetic model, P = s P₁ at s = 0.5 and 0.25 (gain standard deviations ≈ 0.7
  // and 0.5 against modal gains 12 and 8: G(w) is ≥ 8 σ from singular, no sample comes near),
  // and three commands: CE, cautious, and one with a large CE error e₀
  const Model m = syntheticModel();
  const WeightCovariance P1 = baseCovariance();
  const Vec2 offset_tau = m.f_hat() + m.G_hat() * (m.d_radps + Vec2{0.2, -0.3});
  for (const Vec2& tau : {m.ceTorque(), cautious(m, 0.5 * P1), offset_tau}) {
    // WHEN the law's expected cost and the sampled one are compared at both sizes of P
    const double s = 0.5;
    const Sampled big = sampledCost(m, s * P1, tau), small = sampledCost(m, 0.5 * s * P1, tau);
    const double err_big = approxCost(m, s * P1, tau) - big.mean;
    const double err_small = approxCost(m, 0.5 * s * P1, tau) - small.mean;
    const double e0_sq =
        (m.d_radps - m.G_hat().partialPivLu().solve(tau - m.f_hat())).squaredNorm();
    // THEN the error is O(s²): halving s divides it by 4 (0.25; 0.15–0.35 leaves room for the
    // O(s³) term, whose relative size is that of the gain variance, ρ ≈ 0.016)
    EXPECT_GT(err_small / err_big, 0.15) << err_small << " " << err_big;
    EXPECT_LT(err_small / err_big, 0.35) << err_small << " " << err_big;
    // AND it is small against the part of the cost that P causes (relative size O(ρ))
    EXPECT_LT(std::abs(err_big), 0.1 * (big.mean - e0_sq));
    // AND where e₀ is large, the first-order linearisation is only O(s): it halves instead
    if (e0_sq > 0.01) {
      const double lin_big = big.mean_lin - big.mean, lin_small = small.mean_lin - small.mean;
      EXPECT_GT(lin_small / lin_big, 0.42) << lin_small << " " << lin_big;
      EXPECT_GT(std::abs(lin_big), 5.0 * std::abs(err_big));
    }
  }
}

TEST(CautiousLaw, cautious_command_has_a_lower_sampled_expected_error_than_ce) {
  // GIVEN P = s P₁ with s = 0.9 (gain variance relative to the modal gains ρ ≈ 0.013, 0.028;
  // 6 σ from a singular G) and the CE and cautious commands
  const Model m = syntheticModel();
  const WeightCovariance P = 0.9 * baseCovariance();
  const Vec2 tau_ce = m.ceTorque(), tau_c = cautious(m, P);
  // WHEN their squared errors are sampled with the same draws; the antithetic pair means are
  // independent, so the standard error of the mean difference is sd(pair means)/√pairs
  const Eigen::MatrixXd L = Eigen::LLT<Eigen::MatrixXd>(P).matrixL();
  const Eigen::MatrixXd& Z = samples();
  Eigen::VectorXd diff(kPairs);
  for (int n = 0; n < kPairs; ++n) {
    diff(n) = 0;
    for (int a = 0; a < 2; ++a) {
      const WeightVector w = m.w_hat + L * Z.col(2 * n + a);
      diff(n) += 0.5 * (squaredError(m, w, tau_ce) - squaredError(m, w, tau_c));
    }
  }
  const double mean = diff.mean();
  const double se = std::sqrt((diff.array() - mean).square().sum() / (kPairs - 1) / kPairs);
  // THEN the cautious command's expected error is lower, by more than 5 standard errors
  EXPECT_GT(mean, 5.0 * se) << mean << " " << se;
  // AND by about what the law's own cost predicts. That gain is O(P²), the same order as the
  // cost's error, so only its leading term is right: for one mode with κ = 0 the exact
  // minimiser is x = d (1 − 2ρ − 6ρ² …) and the law's d (1 − 2ρ + 5ρ² …), so the prediction
  // (2ρ − 5ρ²)² d² is low by a factor (1 + 5.5ρ)² ≈ 1 + 11ρ; allow 15ρ at the largest ρ
  const double predicted = approxCost(m, P, tau_ce) - approxCost(m, P, tau_c);
  const CautiousModes modes_of_P = cautiousModes(P, m.phi, kNoProcessNoise);
  const double rho = std::max(modes_of_P.gain_variance(0) / (12.0 * 12.0),
                              modes_of_P.gain_variance(1) / (8.0 * 8.0));
  EXPECT_GT(predicted, 0.0);
  EXPECT_NEAR(mean, predicted, 15.0 * rho * predicted) << "rho " << rho;
}

TEST(CautiousLaw, zero_covariance_gives_exactly_the_ce_command) {
  // GIVEN the synthetic model and P = 0
  const Model m = syntheticModel();
  const WeightCovariance P = WeightCovariance::Zero();
  // WHEN the cautious command is computed THEN it is (34)'s f̂ + Ĝ d, bit for bit
  const Vec2 tau = cautious(m, P);
  EXPECT_EQ(tau(0), m.ceTorque()(0));
  EXPECT_EQ(tau(1), m.ceTorque()(1));
  // AND with the gain's uncertainty it is not
  EXPECT_NE(cautious(m, baseCovariance())(1), m.ceTorque()(1));
}

TEST(CautiousLaw, zero_covariance_controller_equals_the_ce_controller_bit_for_bit) {
  // GIVEN two adaptive controllers of the paper scenario with P_0 = 0 (and no process noise,
  // so P stays 0), one with each law, closed around the same plant samples
  Scenario scenario = paperScenario();
  scenario.kalman.p0 = 0.0;
  ControllerConfig ce = controllerConfig(scenario, ControllerKind::kAdaptive);
  ControllerConfig cc = ce;
  cc.law = ControlLaw::kCautious;
  const DynamicController ce_controller(ce), cautious_controller(cc);
  auto ce_state = std::make_unique<ControllerState>();
  auto cc_state = std::make_unique<ControllerState>();
  ce_controller.initialise(*ce_state, 3);
  cautious_controller.initialise(*cc_state, 3);
  RobotSimulator robot(simulatorConfig(scenario), initialPlantState(scenario, 1), 5);
  const TrajectoryConfig trajectory = trajectoryForRobot(scenario, 1);
  const double T = scenario.timing.T_s;
  for (long k = 0; k < 300; ++k) {
    const Measurement s = robot.sample();
    const ControllerInput in{s.pose, s.nu_radps, robot.lastApplied(),
                             sampleTrajectory(trajectory, k * T),
                             sampleTrajectory(trajectory, (k + 1) * T)};
    // WHEN each steps THEN the commands are identical
    const ControllerOutput a = ce_controller.step(*ce_state, in);
    const ControllerOutput b = cautious_controller.step(*cc_state, in);
    ASSERT_EQ(a.tau_cmd_Nm(0), b.tau_cmd_Nm(0)) << "k = " << k;
    ASSERT_EQ(a.tau_cmd_Nm(1), b.tau_cmd_Nm(1)) << "k = " << k;
    robot.advance(a.tau_Nm);
  }
}

/// The modal increments of the first step of the paper scenario's adaptive controller with
/// `law` and controller.caution_rho_max = rho_max, from P_0 = 100 I and ŵ_0 ~ N(0, 0.01²).
struct FirstStep {
  Vec2 x_ce, x_c;
};
FirstStep firstStepIncrements(double rho_max) {
  const Scenario scenario = paperScenario();
  ControllerConfig cc = controllerConfig(scenario, ControllerKind::kAdaptive);
  const DynamicController ce_controller(cc);
  cc.law = ControlLaw::kCautious;
  cc.caution_rho_max = rho_max;
  const DynamicController cautious_controller(cc);
  auto ce_state = std::make_unique<ControllerState>();
  auto cc_state = std::make_unique<ControllerState>();
  ce_controller.initialise(*ce_state, 3);
  cautious_controller.initialise(*cc_state, 3);
  const TrajectoryConfig trajectory = trajectoryForRobot(scenario, 1);
  const Pose p = poseOf(initialPlantState(scenario, 1));
  const double T = scenario.timing.T_s;
  const ControllerInput in{p, Vec2{1.0, 0.5}, Vec2{0, 0}, sampleTrajectory(trajectory, 0),
                           sampleTrajectory(trajectory, T)};
  const ControllerOutput a = ce_controller.step(*ce_state, in);
  const ControllerOutput b = cautious_controller.step(*cc_state, in);
  EXPECT_EQ(a.G_hat, b.G_hat);
  return {modalIncrement(a.G_hat, a.tau_cmd_Nm - a.f_hat_Nm),
          modalIncrement(b.G_hat, b.tau_cmd_Nm - b.f_hat_Nm)};
}

TEST(CautiousLaw, an_unknown_gain_without_the_cap_turns_the_controller_off) {
  // GIVEN the first step, where var(ĝ1 ± ĝ2) = 200 against λ_s ≈ 0.01 (ρ ≈ 10⁶), uncapped
  // WHEN both laws step once from the same state
  const FirstStep step = firstStepIncrements(kRhoMax);
  // THEN the cautious increment all but vanishes in both modes (τ ≈ f̂: "turn-off")
  EXPECT_LT(std::abs(step.x_c(0)), 0.01 * std::abs(step.x_ce(0)));
  EXPECT_LT(std::abs(step.x_c(1)), 0.01 * std::abs(step.x_ce(1)));
}

TEST(CautiousLaw, an_unknown_gain_is_acted_on_as_if_rho_were_rho_max) {
  // GIVEN the same first step with the scenario's cap ρ ≤ 0.1 (P_0 is diagonal: κ = 0)
  const double rho = 0.1;
  // WHEN both laws step once
  const FirstStep step = firstStepIncrements(rho);
  // THEN each mode's increment is CE's times (1 + ρ)/((1 + ρ)² + ρ) = 0.84 at ρ = 0.1
  const double factor = (1 + rho) / ((1 + rho) * (1 + rho) + rho);
  EXPECT_NEAR(step.x_c(0) / step.x_ce(0), factor, 1e-9);
  EXPECT_NEAR(step.x_c(1) / step.x_ce(1), factor, 1e-9);
}

TEST(CautiousLaw, each_mode_is_shrunk_by_its_gain_uncertainty_never_enlarged) {
  // GIVEN a P with the gains' block only (κ = 0): var(ĝ1 − ĝ2) 100 times var(ĝ1 + ĝ2)
  const Model m = syntheticModel();
  WeightCovariance P = WeightCovariance::Zero();
  P(kG, kG) = P(kG + 1, kG + 1) = 2.0;
  P(kG, kG + 1) = P(kG + 1, kG) = -1.98;  // p₀ = 0.04, p₁ = 7.96
  // WHEN the cautious command is computed
  const Vec2 x_ce = modes(m.d_radps);
  const Vec2 x_c = modalIncrement(m.G_hat(), cautious(m, P) - m.f_hat());
  // THEN in each mode the increment keeps its sign and shrinks by
  // λ²(λ² + p)/((λ² + p)² + p λ²) ≤ 1: barely in the well known mode, much in the other
  const double lambda[2] = {12.0, 8.0}, p[2] = {0.04, 7.96};
  for (int s = 0; s < 2; ++s) {
    const double l2 = lambda[s] * lambda[s];
    const double factor = l2 * (l2 + p[s]) / ((l2 + p[s]) * (l2 + p[s]) + p[s] * l2);
    EXPECT_NEAR(x_c(s), factor * x_ce(s), 1e-14) << "mode " << s;
    EXPECT_LT(std::abs(x_c(s)), std::abs(x_ce(s)));
  }
  EXPECT_GT(x_c(0) / x_ce(0), 0.999);
  EXPECT_LT(x_c(1) / x_ce(1), 0.82);
  // AND over random gain covariances (κ = 0) the increment is never larger than CE's
  const WeightCovariance P_gains = baseCovariance(true);
  for (double s : {0.01, 0.1, 1.0, 10.0, 1000.0}) {
    const Vec2 x = modalIncrement(m.G_hat(), cautious(m, s * P_gains) - m.f_hat());
    EXPECT_LE(std::abs(x(0)), std::abs(x_ce(0))) << s;
    EXPECT_LE(std::abs(x(1)), std::abs(x_ce(1))) << s;
    EXPECT_GE(x(0) * x_ce(0), 0.0) << s;
    EXPECT_GE(x(1) * x_ce(1), 0.0) << s;
  }
}

TEST(CautiousLaw, modes_use_the_filters_predicted_covariance) {
  // GIVEN P and the process model P⁻ = P/λ + q I (λ = 0.5, q = 0.25)
  const Model m = syntheticModel();
  const WeightCovariance P = baseCovariance();
  KalmanTunerConfig process;
  process.forgetting = 0.5;
  process.q_weights = 0.25;
  // WHEN the modes are formed from P with the process model, and from P⁻ without it
  WeightCovariance P_pred = P / 0.5;
  P_pred.diagonal().array() += 0.25;
  const CautiousModes with = cautiousModes(P, m.phi, process);
  const CautiousModes pred = cautiousModes(P_pred, m.phi, kNoProcessNoise);
  // THEN they agree
  EXPECT_NEAR(with.gain_variance(0), pred.gain_variance(0), 1e-12);
  EXPECT_NEAR(with.gain_variance(1), pred.gain_variance(1), 1e-12);
  EXPECT_NEAR(with.cross_covariance(0), pred.cross_covariance(0), 1e-12);
  EXPECT_NEAR(with.cross_covariance(1), pred.cross_covariance(1), 1e-12);
  const Vec2 tau = m.ceTorque();
  EXPECT_NEAR(cautiousExpectedCost(m.f_hat(), m.G_hat(), m.d_radps, P, m.phi, process, tau),
              approxCost(m, P_pred, tau), 1e-12);
}

}  // namespace
}  // namespace nadc
