// Kalman weight tuning (23)–(28) on a synthetic linear model τ = H w + ε with known w.
#include "nadc/control/kalman_tuner.hpp"

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <cmath>
#include <limits>
#include <memory>
#include <random>

#include "nadc/base/random.hpp"
#include "nadc/scenario/scenario.hpp"

namespace nadc {
namespace {

/// τ = H w_true + ε, ε ~ N(0, r I₂), with random regressors: φ uniform in [0, 1]⁴⁹ and Δν
/// uniform in [−1, 1]². w_true ~ N(0, p0 I) is drawn from the filter's own prior (ŵ_0 = 0,
/// P_0 = p0 I), so the filter is exactly consistent from the first update on.
class SyntheticModel {
 public:
  SyntheticModel(std::uint64_t seed, double p0, double r)
      : engine_(seed), noise_(seed + 1000), sigma_(std::sqrt(r)) {
    GaussianRng prior(seed + 2000);
    for (int i = 0; i < kNumWeights; ++i) w_true(i) = prior.normal(std::sqrt(p0));
  }

  Regressor nextRegressor() {
    Regressor H;
    for (int i = 0; i < kNumCentres; ++i) H.phi(i) = uniform();
    H.dnu = {2 * uniform() - 1, 2 * uniform() - 1};
    return H;
  }
  Vec2 measure(const Regressor& H) {
    return H.times(w_true) + Vec2{noise_.normal(sigma_), noise_.normal(sigma_)};
  }
  /// The random walk w_{k+1} = w_k + η, η ~ N(0, q I).
  void drift(double q) {
    for (int i = 0; i < kNumWeights; ++i) w_true(i) += drift_.normal(std::sqrt(q));
  }

  WeightVector w_true;

 private:
  double uniform() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }  // [0, 1)
  std::mt19937_64 engine_;
  GaussianRng noise_;
  GaussianRng drift_{engine_() ^ 0x5eedu};
  double sigma_;
};

std::unique_ptr<KalmanTunerState> freshState(const KalmanTunerConfig& config) {
  auto state = std::make_unique<KalmanTunerState>();  // P is 80 kB: keep it off the stack
  resetKalmanState(config, WeightVector::Zero(), *state);
  return state;
}

/// χ²_dof quantile by Wilson–Hilferty (relative error < 1e-3 for dof ≥ 30), z the standard
/// normal quantile.
double chiSquareQuantile(double z, double dof) {
  const double a = 2.0 / (9.0 * dof);
  return dof * std::pow(1.0 - a + z * std::sqrt(a), 3);
}
constexpr double kZ975 = 1.959963984540054;

/// 95 % interval of the mean of n independent χ²_dof values: n · mean ~ χ²_{n·dof}.
std::pair<double, double> chiSquareMeanInterval(int n, int dof) {
  const double total = double{1.0} * n * dof;
  return {chiSquareQuantile(-kZ975, total) / n, chiSquareQuantile(kZ975, total) / n};
}

double nees(const KalmanTunerState& s, const WeightVector& w_true) {
  const WeightVector e = s.w - w_true;
  return e.dot(Eigen::LLT<WeightCovariance>(s.P).solve(e));
}

/// `updates` updates on the model's data, whatever their results.
void learn(const KalmanTunerConfig& config, SyntheticModel& model, KalmanTunerState& state,
           int updates) {
  for (int k = 0; k < updates; ++k) {
    const Regressor H = model.nextRegressor();
    kalmanUpdate(config, H, model.measure(H), state);
  }
}

bool identical(const KalmanTunerState& a, const KalmanTunerState& b) {
  return a.w == b.w && a.P == b.P && a.w_good == b.w_good && a.innovation == b.innovation &&
         a.R_Nm2 == b.R_Nm2 && a.nis == b.nis && a.trace == b.trace && a.updates == b.updates &&
         a.gated == b.gated && a.resets == b.resets && a.consecutive_gated == b.consecutive_gated;
}

TEST(KalmanTuner, reset_sets_the_prior) {
  // GIVEN a configuration with P_0 = 100 I and some initial weights
  const KalmanTunerConfig config = paperScenario().kalman;
  const WeightVector w0 = WeightVector::LinSpaced(-1.0, 1.0);
  KalmanTunerState state;
  state.updates = 7;
  // WHEN the state is reset
  resetKalmanState(config, w0, state);
  // THEN ŵ = w0, P = 100 I, trace = 100·100, counters cleared
  EXPECT_EQ(state.w, w0);
  EXPECT_EQ(state.w_good, w0);
  EXPECT_EQ(state.P, (100.0 * WeightCovariance::Identity()).eval());
  EXPECT_EQ(state.trace, 100.0 * kNumWeights);
  EXPECT_EQ(state.updates, 0u);
}

TEST(KalmanTuner, recovers_known_weights_and_is_statistically_consistent) {
  // GIVEN the paper's filter (P_0 = 100 I, R = 0.1 I) and a linear model it matches exactly
  const KalmanTunerConfig config = paperScenario().kalman;
  SyntheticModel model(42, config.p0, config.r_Nm2);
  auto state = freshState(config);
  const double initial_error = (state->w - model.w_true).norm();
  // WHEN N updates are run
  constexpr int kUpdates = 2000;
  double nis_sum = 0;
  double error_after_100 = 0;
  for (int k = 0; k < kUpdates; ++k) {
    const Regressor H = model.nextRegressor();
    ASSERT_EQ(kalmanUpdate(config, H, model.measure(H), *state), KalmanUpdateResult::kApplied);
    nis_sum += state->nis;
    if (k == 99) error_after_100 = (state->w - model.w_true).norm();
  }
  const WeightVector error = state->w - model.w_true;
  // THEN the innovations are white with covariance S: each NIS is χ²(2) and independent, so
  // the mean of N is 2 ± 2/√N (1σ); 5σ bounds it
  const double nis_mean = nis_sum / kUpdates;
  EXPECT_NEAR(nis_mean, 2.0, 5 * 2.0 / std::sqrt(kUpdates)) << "mean NIS";
  // AND the final error is consistent with P: eᵀP⁻¹e ~ χ²(100), mean 100, σ = √200; 5σ
  const Eigen::LLT<WeightCovariance> P_llt(state->P);
  ASSERT_EQ(P_llt.info(), Eigen::Success);
  const double nees = error.dot(P_llt.solve(error));
  EXPECT_NEAR(nees, 100.0, 5 * std::sqrt(200.0)) << "NEES";
  // AND the error shrinks: from the prior's (‖w_true‖ ≈ 10·√100) to a posterior whose
  // standard deviation falls as 1/√N, so from update 100 to 2000 by about √(100/2000) = 0.22
  EXPECT_LT(error_after_100, 0.1 * initial_error);
  EXPECT_LT(error.norm(), 0.5 * error_after_100);
  // AND it ends far below the measurement noise: the least informative direction of
  // E[φφᵀ] (φ uniform: 1/3 on the diagonal, 1/4 off it) has eigenvalue 1/12, so after N
  // updates the posterior standard deviation per weight is about √(12 r / N) ≈ 0.024 N·m·s
  // here, against √r = 0.32 for one torque sample; 2× that bounds the RMS error
  const double rms_error = error.norm() / std::sqrt(double{kNumWeights});
  EXPECT_LT(rms_error, 2 * std::sqrt(12 * config.r_Nm2 / kUpdates));
  EXPECT_LT(rms_error, 0.1 * std::sqrt(config.r_Nm2));
  EXPECT_EQ(state->updates, static_cast<std::uint32_t>(kUpdates));
  EXPECT_EQ(state->w_good, state->w);
}

TEST(KalmanTuner, standard_and_joseph_forms_give_the_same_estimate_to_rounding) {
  // GIVEN two filters that differ only in the covariance form, and the same data
  KalmanTunerConfig standard = paperScenario().kalman, joseph = standard;
  standard.form = CovarianceForm::kStandard;
  joseph.form = CovarianceForm::kJoseph;
  SyntheticModel model(7, standard.p0, standard.r_Nm2);
  auto a = freshState(standard);
  auto b = freshState(joseph);
  // WHEN both run 500 updates
  constexpr int kUpdates = 500;
  for (int k = 0; k < kUpdates; ++k) {
    const Regressor H = model.nextRegressor();
    const Vec2 tau = model.measure(H);
    ASSERT_EQ(kalmanUpdate(standard, H, tau, *a), KalmanUpdateResult::kApplied);
    ASSERT_EQ(kalmanUpdate(joseph, H, tau, *b), KalmanUpdateResult::kApplied);
  }
  // THEN ŵ and P agree to rounding. The two forms are equal in exact arithmetic; each update
  // adds ~n ε = 100 ε ≈ 2e-14 of relative rounding difference (100-term sums), and the
  // filter does not accumulate it: a perturbation of P is forgotten as new information
  // arrives (I − KH is contractive), so the difference stays within a small multiple of one
  // update's rounding, the multiple bounded by the conditioning of the information matrix
  // (≈ 150 for these regressors): 150 × 2e-14 = 3e-12. 1e-11 relative leaves a 3× margin.
  const double w_scale = b->w.cwiseAbs().maxCoeff();
  EXPECT_LE((a->w - b->w).cwiseAbs().maxCoeff(), 1e-11 * w_scale);
  const double P_scale = b->P.cwiseAbs().maxCoeff();
  EXPECT_LE((a->P - b->P).cwiseAbs().maxCoeff(), 1e-11 * P_scale);
  // AND both are close to the truth (the same data, so the same statistical error)
  EXPECT_LT((a->w - model.w_true).norm(), 1.0);
}

TEST(KalmanTuner, covariance_stays_exactly_symmetric_and_positive_definite) {
  for (const CovarianceForm form : {CovarianceForm::kStandard, CovarianceForm::kJoseph}) {
    // GIVEN the default filter with either covariance form
    KalmanTunerConfig config = paperScenario().kalman;
    config.form = form;
    SyntheticModel model(99, config.p0, config.r_Nm2);
    auto state = freshState(config);
    double previous_trace = state->trace;
    // WHEN it runs 3000 updates
    for (int k = 0; k < 3000; ++k) {
      const Regressor H = model.nextRegressor();
      ASSERT_EQ(kalmanUpdate(config, H, model.measure(H), *state), KalmanUpdateResult::kApplied);
      // THEN P never grows (P_{k+1} = P_k − K S Kᵀ): its trace is non-increasing up to the
      // rounding of a 100-term sum (1e-12 relative is ~50× that)
      ASSERT_LE(state->trace, previous_trace * (1 + 1e-12)) << "update " << k;
      previous_trace = state->trace;
      if (k % 100 != 99) continue;
      // AND P is exactly symmetric (standard: W Wᵀ mirrors itself; Joseph: symmetrised),
      // positive definite (Cholesky succeeds), and its variances are positive
      const auto form_name = form == CovarianceForm::kStandard ? "standard" : "joseph";
      ASSERT_EQ(state->P, state->P.transpose()) << form_name << ", update " << k;
      ASSERT_EQ(Eigen::LLT<WeightCovariance>(state->P).info(), Eigen::Success)
          << form_name << ", update " << k;
      ASSERT_GT(state->P.diagonal().minCoeff(), 0.0) << form_name << ", update " << k;
      EXPECT_EQ(state->trace, state->P.trace());
    }
  }
}

TEST(KalmanTuner, non_finite_input_is_rejected_and_leaves_the_state_untouched) {
  // GIVEN a filter that has learnt for a while
  const KalmanTunerConfig config = paperScenario().kalman;
  SyntheticModel model(5, config.p0, config.r_Nm2);
  auto state = freshState(config);
  learn(config, model, *state, 50);
  const KalmanTunerState before = *state;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  const Regressor good = model.nextRegressor();
  Regressor bad_phi = good, bad_dnu = good;
  bad_phi.phi(17) = inf;
  bad_dnu.dnu(1) = nan;
  // WHEN a NaN torque, an infinite activation or a NaN increment arrives
  // THEN each is reported as kRejectedInput and the state is bit-for-bit unchanged
  EXPECT_EQ(kalmanUpdate(config, good, {nan, 0.0}, *state), KalmanUpdateResult::kRejectedInput);
  EXPECT_TRUE(identical(*state, before));
  EXPECT_EQ(kalmanUpdate(config, good, {0.0, -inf}, *state), KalmanUpdateResult::kRejectedInput);
  EXPECT_TRUE(identical(*state, before));
  EXPECT_EQ(kalmanUpdate(config, bad_phi, model.measure(good), *state),
            KalmanUpdateResult::kRejectedInput);
  EXPECT_TRUE(identical(*state, before));
  EXPECT_EQ(kalmanUpdate(config, bad_dnu, model.measure(good), *state),
            KalmanUpdateResult::kRejectedInput);
  EXPECT_TRUE(identical(*state, before));
  // AND the next good sample is applied as usual
  EXPECT_EQ(kalmanUpdate(config, good, model.measure(good), *state), KalmanUpdateResult::kApplied);
  EXPECT_EQ(state->updates, before.updates + 1);
}

TEST(KalmanTuner, gating_counts_rejections_and_keeps_weights_and_covariance) {
  // GIVEN a filter gated at NIS 13.8 (the 99.9 % point of χ²(2), −2 ln 0.001), no reset
  KalmanTunerConfig config = paperScenario().kalman;
  config.gate_nis = 13.8;
  SyntheticModel model(12, config.p0, config.r_Nm2);
  auto state = freshState(config);
  for (int k = 0; k < 200; ++k) {
    const Regressor H = model.nextRegressor();
    ASSERT_NE(kalmanUpdate(config, H, model.measure(H), *state), KalmanUpdateResult::kReset);
  }
  const std::uint32_t gated_before = state->gated;
  const WeightVector w_before = state->w;
  const WeightCovariance P_before = state->P;
  // WHEN ten outliers (100 N·m on top of the model, ~300σ of the noise) arrive
  for (int k = 0; k < 10; ++k) {
    const Regressor H = model.nextRegressor();
    // THEN each is gated: NIS is reported, ŵ and P are kept, the counters grow
    EXPECT_EQ(kalmanUpdate(config, H, model.measure(H) + Vec2{100.0, 0.0}, *state),
              KalmanUpdateResult::kGated);
    EXPECT_GT(state->nis, config.gate_nis);
  }
  EXPECT_EQ(state->gated, gated_before + 10);
  EXPECT_EQ(state->consecutive_gated, 10u);
  EXPECT_EQ(state->resets, 0u);
  EXPECT_EQ(state->w, w_before);
  EXPECT_EQ(state->P, P_before);
  // AND a good sample afterwards is applied and ends the run of rejections
  const Regressor H = model.nextRegressor();
  EXPECT_EQ(kalmanUpdate(config, H, model.measure(H), *state), KalmanUpdateResult::kApplied);
  EXPECT_EQ(state->consecutive_gated, 0u);
}

TEST(KalmanTuner, a_persistent_run_of_rejections_reopens_the_covariance_when_configured) {
  // GIVEN a gated filter that resets after 3 rejections in a row, and has learnt
  KalmanTunerConfig config = paperScenario().kalman;
  config.gate_nis = 13.8;
  config.reset_after_rejections = 3;
  SyntheticModel model(13, config.p0, config.r_Nm2);
  auto state = freshState(config);
  for (int k = 0; k < 200; ++k) {
    const Regressor H = model.nextRegressor();
    kalmanUpdate(config, H, model.measure(H), *state);
  }
  ASSERT_LT(state->trace, 0.01 * config.p0 * kNumWeights);
  const WeightVector w_before = state->w;
  // WHEN the model changes for good (every sample is now 100 N·m off)
  const auto outlier = [&] {
    const Regressor H = model.nextRegressor();
    return kalmanUpdate(config, H, model.measure(H) + Vec2{0.0, 100.0}, *state);
  };
  // THEN two samples are gated, the third resets P to P_0 (weights kept), counters restart
  EXPECT_EQ(outlier(), KalmanUpdateResult::kGated);
  EXPECT_EQ(outlier(), KalmanUpdateResult::kGated);
  EXPECT_EQ(outlier(), KalmanUpdateResult::kReset);
  EXPECT_EQ(state->resets, 1u);
  EXPECT_EQ(state->consecutive_gated, 0u);
  EXPECT_EQ(state->P, (config.p0 * WeightCovariance::Identity()).eval());
  EXPECT_EQ(state->trace, config.p0 * kNumWeights);
  EXPECT_EQ(state->w, w_before);
  // AND with the reopened covariance the shifted data is no longer an outlier: it is learnt
  EXPECT_EQ(outlier(), KalmanUpdateResult::kApplied);
}

TEST(KalmanTuner, without_reset_configured_rejections_never_reset) {
  // GIVEN a gated filter with reset_after_rejections = 0
  KalmanTunerConfig config = paperScenario().kalman;
  config.gate_nis = 13.8;
  SyntheticModel model(14, config.p0, config.r_Nm2);
  auto state = freshState(config);
  for (int k = 0; k < 200; ++k) {
    const Regressor H = model.nextRegressor();
    kalmanUpdate(config, H, model.measure(H), *state);
  }
  // WHEN 50 outliers arrive in a row
  for (int k = 0; k < 50; ++k) {
    const Regressor H = model.nextRegressor();
    // THEN every one is gated and none resets
    ASSERT_EQ(kalmanUpdate(config, H, model.measure(H) + Vec2{100.0, 100.0}, *state),
              KalmanUpdateResult::kGated);
  }
  EXPECT_EQ(state->resets, 0u);
  EXPECT_EQ(state->consecutive_gated, 50u);
}

TEST(KalmanTuner, trace_ceiling_restarts_from_the_last_good_weights) {
  // GIVEN a filter whose reset_trace is below the trace any update can reach
  KalmanTunerConfig config = paperScenario().kalman;
  config.reset_trace = 1.0;
  SyntheticModel model(15, config.p0, config.r_Nm2);
  auto state = freshState(config);
  // WHEN it updates
  const Regressor H = model.nextRegressor();
  // THEN it resets: ŵ back to the last good weights (ŵ_0 here), P back to P_0
  EXPECT_EQ(kalmanUpdate(config, H, model.measure(H), *state), KalmanUpdateResult::kReset);
  EXPECT_EQ(state->w, WeightVector::Zero());
  EXPECT_EQ(state->P, (config.p0 * WeightCovariance::Identity()).eval());
  EXPECT_EQ(state->resets, 1u);
}

TEST(KalmanTuner, variance_floor_keeps_the_covariance_from_collapsing) {
  // GIVEN a filter with a variance floor of 0.5
  KalmanTunerConfig config = paperScenario().kalman;
  config.variance_floor = 0.5;
  SyntheticModel model(16, config.p0, config.r_Nm2);
  auto state = freshState(config);
  // WHEN it sees much more data than needed to shrink P below the floor
  for (int k = 0; k < 1000; ++k) {
    const Regressor H = model.nextRegressor();
    kalmanUpdate(config, H, model.measure(H), *state);
  }
  // THEN every variance is at least the floor
  EXPECT_GE(state->P.diagonal().minCoeff(), 0.5);
}

TEST(KalmanTuner, variance_ceiling_keeps_the_covariance_positive_definite) {
  // GIVEN a filter with a variance ceiling below P_0 (P never grows without process noise,
  // so a ceiling only acts below p0; 50 < 100 passes Scenario::validate())
  KalmanTunerConfig config = paperScenario().kalman;
  config.variance_ceiling = 50.0;
  SyntheticModel model(17, config.p0, config.r_Nm2);
  auto state = freshState(config);
  for (int k = 0; k < 20; ++k) {
    // WHEN it updates
    const Regressor H = model.nextRegressor();
    const KalmanUpdateResult result = kalmanUpdate(config, H, model.measure(H), *state);
    // THEN P stays a covariance (positive definite) and the filter keeps learning.
    // Why a diagonal-only clamp cannot do that: after an update P₁ = p0 I − WWᵀ has a tiny
    // eigenvalue (≈ r/|h|² ≈ 0.006 here) along each measured direction v; lowering the
    // diagonal subtracts D = diag(P₁ᵢᵢ − ceiling) ⪰ 0, and vᵀ(P₁ − D)v ≈ 0.006 − (p0 −
    // ceiling)|v|² < 0. A ceiling that keeps P ⪰ 0 scales instead: P ← ΛPΛ,
    // Λ = diag(min(1, √(ceiling/Pᵢᵢ))).
    ASSERT_EQ(Eigen::LLT<WeightCovariance>(state->P).info(), Eigen::Success)
        << "P is not positive definite after update " << k << ": smallest eigenvalue "
        << Eigen::SelfAdjointEigenSolver<WeightCovariance>(state->P).eigenvalues().minCoeff();
    ASSERT_EQ(result, KalmanUpdateResult::kApplied) << "update " << k;
    ASSERT_LE(state->P.diagonal().maxCoeff(), config.variance_ceiling);
  }
}

TEST(KalmanTuner, random_walk_weights_with_the_matching_process_noise_are_consistent) {
  // GIVEN weights that drift as a random walk with q = 1e-4 per update, the filter told that
  // q (and the true R), and the same filter without process noise (the paper's w_{k+1} = w_k)
  KalmanTunerConfig matched = paperScenario().kalman, paper = matched;
  matched.q_weights = 1e-4;
  SyntheticModel model(21, matched.p0, matched.r_Nm2);
  auto a = freshState(matched);
  auto b = freshState(paper);
  // WHEN both see the same N = 4000 measurements, the truth drifting before each
  constexpr int kUpdates = 4000, kSkip = 200;  // skip the start: b still has P_0 to spend
  double nis_matched = 0, nis_paper = 0, nees_matched = 0;
  int nees_samples = 0;
  for (int k = 0; k < kUpdates; ++k) {
    model.drift(matched.q_weights);
    const Regressor H = model.nextRegressor();
    const Vec2 tau = model.measure(H);
    ASSERT_EQ(kalmanUpdate(matched, H, tau, *a), KalmanUpdateResult::kApplied);
    ASSERT_EQ(kalmanUpdate(paper, H, tau, *b), KalmanUpdateResult::kApplied);
    if (k < kSkip) continue;
    nis_matched += a->nis;
    nis_paper += b->nis;
    // NEES every 500 updates: the error's correlation time is ~1/(q/P) ≈ √(r/q)/|h| ≈ 10–30
    // updates here, so samples 500 apart are independent
    if ((k + 1) % 500 == 0) {
      nees_matched += nees(*a, model.w_true);
      ++nees_samples;
    }
  }
  constexpr int n = kUpdates - kSkip;
  // THEN the matched filter's innovations are white with covariance S: the mean NIS of n
  // is inside the 95 % interval of a χ²(2) mean of n samples
  const auto [nis_lo, nis_hi] = chiSquareMeanInterval(n, 2);
  EXPECT_GE(nis_matched / n, nis_lo);
  EXPECT_LE(nis_matched / n, nis_hi);
  // AND its mean NEES of 8 independent χ²(100) is inside that interval (χ²(800)/8)
  ASSERT_EQ(nees_samples, 8);
  const auto [nees_lo, nees_hi] = chiSquareMeanInterval(nees_samples, kNumWeights);
  EXPECT_GE(nees_matched / nees_samples, nees_lo);
  EXPECT_LE(nees_matched / nees_samples, nees_hi);
  // AND the filter without process noise is not: its P shrinks as 1/k while the truth
  // keeps moving, so its innovations outgrow S (the test's power: it can fail)
  EXPECT_GT(nis_paper / n, 2 * nis_hi);
}

TEST(KalmanTuner, adaptive_r_recovers_a_mis_specified_measurement_noise) {
  for (const double factor : {10.0, 0.1}) {
    // GIVEN a true R = 0.1 I and a filter told R = factor · 0.1 I, with adaptive R over a
    // window of N = 500 updates
    KalmanTunerConfig config = paperScenario().kalman;
    const double r_true = config.r_Nm2;
    config.r_Nm2 = factor * r_true;
    config.adaptive_r = true;
    config.adaptive_r_window = 500;
    config.adaptive_r_floor_Nm2 = 1e-6;
    SyntheticModel model(31, config.p0, r_true);
    auto state = freshState(config);
    // WHEN it runs 8000 updates (the initial error decays as e^(−k/N): e^(−16) at the end),
    // and the NIS of the last 4000 is collected
    constexpr int kUpdates = 8000, kTail = 4000;
    double nis = 0;
    for (int k = 0; k < kUpdates; ++k) {
      const Regressor H = model.nextRegressor();
      ASSERT_EQ(kalmanUpdate(config, H, model.measure(H), *state), KalmanUpdateResult::kApplied);
      if (k >= kUpdates - kTail) nis += state->nis;
    }
    // THEN R̂ is the true R to within 20 %: each sample εεᵀ + H P⁺ Hᵀ has a diagonal of
    // variance ≈ 2 r² (ε² is r χ²(1); H P⁺ Hᵀ ≪ r by now), and the exponential window
    // averages N/2 · ... independent ones, var ≈ 2 r² / (2N − 1): σ ≈ r/√N = 4.5 % of r;
    // 20 % is 4.4 σ. The off-diagonal has σ ≈ r/√(2N) = 0.0032 for 0.1; 0.015 is 4.7 σ.
    const Mat2& R = state->R_Nm2;
    EXPECT_NEAR(R(0, 0), r_true, 0.2 * r_true) << "told R ×" << factor;
    EXPECT_NEAR(R(1, 1), r_true, 0.2 * r_true) << "told R ×" << factor;
    EXPECT_NEAR(R(0, 1), 0.0, 0.15 * r_true) << "told R ×" << factor;
    EXPECT_EQ(R(0, 1), R(1, 0));
    // AND the innovations are consistent with it again: R̂ moves slowly (σ 4.5 %), so the
    // mean NIS of the tail is within the χ²(2) 95 % interval widened by R̂'s own error
    // (NIS ∝ 1/R̂: ±2 × 4.5 % on top of the interval's ±3 %)
    const auto [lo, hi] = chiSquareMeanInterval(kTail, 2);
    EXPECT_GE(nis / kTail, lo * (1 - 0.09)) << "told R ×" << factor;
    EXPECT_LE(nis / kTail, hi * (1 + 0.09)) << "told R ×" << factor;
  }
}

TEST(KalmanTuner, adaptive_r_keeps_r_positive_definite_without_noise) {
  // GIVEN adaptive R with a floor of 1e-3 and noise-free measurements
  KalmanTunerConfig config = paperScenario().kalman;
  config.adaptive_r = true;
  config.adaptive_r_window = 10;
  config.adaptive_r_floor_Nm2 = 1e-3;
  SyntheticModel model(41, config.p0, 0.0);
  auto state = freshState(config);
  // WHEN it runs long enough for R̂ to go to zero without the floor
  for (int k = 0; k < 2000; ++k) {
    const Regressor H = model.nextRegressor();
    ASSERT_EQ(kalmanUpdate(config, H, model.measure(H), *state), KalmanUpdateResult::kApplied);
  }
  // THEN R̂'s smallest eigenvalue is held at the floor (to rounding), R̂ is symmetric
  const double lambda_min =
      Eigen::SelfAdjointEigenSolver<Mat2>(state->R_Nm2).eigenvalues().minCoeff();
  EXPECT_NEAR(lambda_min, config.adaptive_r_floor_Nm2, 1e-12);
  EXPECT_EQ(state->R_Nm2(0, 1), state->R_Nm2(1, 0));
}

TEST(KalmanTuner, forgetting_tracks_a_step_change_where_the_plain_filter_lags) {
  // GIVEN the paper's filter and one with forgetting λ = 0.99 (memory (1 + λ)/(1 − λ) ≈ 200
  // updates), both converged on a model whose every weight then steps by δ = 1
  KalmanTunerConfig plain = paperScenario().kalman, forgetting = plain;
  forgetting.forgetting = 0.99;
  forgetting.variance_ceiling = plain.p0;  // bounds P/λ in directions the data leave
  SyntheticModel model(51, plain.p0, plain.r_Nm2);
  auto a = freshState(plain);
  auto b = freshState(forgetting);
  const auto run = [&](int updates) {
    for (int k = 0; k < updates; ++k) {
      const Regressor H = model.nextRegressor();
      const Vec2 tau = model.measure(H);
      ASSERT_EQ(kalmanUpdate(plain, H, tau, *a), KalmanUpdateResult::kApplied);
      ASSERT_EQ(kalmanUpdate(forgetting, H, tau, *b), KalmanUpdateResult::kApplied);
    }
  };
  run(1000);
  const double delta = 1.0;
  model.w_true.array() += delta;
  // WHEN both see 500 more updates
  run(500);
  const auto rms = [&](const KalmanTunerState& s) {
    return (s.w - model.w_true).norm() / std::sqrt(double{kNumWeights});
  };
  // THEN the plain filter is a least-squares fit over all 1500 samples: the old 1000 hold it
  // at about 1000/1500 = 0.67 δ from the new weights. The forgetting filter weights the old
  // samples by λ^500 = 0.0066 and has its noise error √(12 r (1 − λ)/(1 + λ)) ≈ 0.025 per
  // weight (see recovers_known_weights_...): 0.15 δ bounds it with a wide margin
  EXPECT_GT(rms(*a), 0.5 * delta);
  EXPECT_LT(rms(*b), 0.15 * delta);
}

TEST(KalmanTuner, prediction_applies_to_a_gated_update_and_a_rejected_input_changes_nothing) {
  // GIVEN a gated filter with process noise and forgetting that has learnt
  KalmanTunerConfig config = paperScenario().kalman;
  config.gate_nis = 13.8;
  config.q_weights = 1e-3;
  config.forgetting = 0.999;
  config.adaptive_r = true;
  SyntheticModel model(61, config.p0, config.r_Nm2);
  auto state = freshState(config);
  learn(config, model, *state, 300);
  const KalmanTunerState before = *state;
  // WHEN a non-finite torque arrives
  const Regressor H = model.nextRegressor();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  // THEN it is rejected and nothing changes, the prediction included
  EXPECT_EQ(kalmanUpdate(config, H, {nan, 0.0}, *state), KalmanUpdateResult::kRejectedInput);
  EXPECT_TRUE(identical(*state, before));
  // WHEN an outlier is gated
  EXPECT_EQ(kalmanUpdate(config, H, model.measure(H) + Vec2{100.0, 0.0}, *state),
            KalmanUpdateResult::kGated);
  // THEN P is the prediction P/λ + q I (the time update happens without the measurement),
  // ŵ and R̂ are kept
  const WeightCovariance predicted =
      (before.P * (1.0 / config.forgetting) + config.q_weights * WeightCovariance::Identity())
          .eval();
  EXPECT_LE((state->P - predicted).cwiseAbs().maxCoeff(), 1e-15 * predicted.cwiseAbs().maxCoeff());
  EXPECT_GT(state->trace, before.trace);
  EXPECT_EQ(state->trace, state->P.trace());
  EXPECT_EQ(state->w, before.w);
  EXPECT_EQ(state->R_Nm2, before.R_Nm2);
}

}  // namespace
}  // namespace nadc
