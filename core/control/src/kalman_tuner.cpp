#include "nadc/control/kalman_tuner.hpp"

#include <Eigen/Cholesky>
#include <cmath>

#include "nadc/base/finite.hpp"

namespace nadc {
namespace {

constexpr int kG = 2 * kNumCentres;  // index of ĝ1 (ĝ2 follows)

// The two O(n²) kernels are plain loops over contiguous columns, cloned for AVX2 and for
// the baseline ISA and picked at load time. Each output element is the same sequence of
// multiplies and adds in every clone (no reductions, no FMA), so the bits do not depend on
// the CPU; only the speed does.

// out += Σ_i c_i · P(:, first + i) for i < count.
[[gnu::target_clones("avx2", "default")]] void addColumnCombination(const double* __restrict P,
                                                                    const double* __restrict c,
                                                                    int first, int count,
                                                                    double* __restrict out) {
  for (int i = 0; i < count; ++i) {
    const double ci = c[i];
    const double* col = P + static_cast<long>(first + i) * kNumWeights;
    for (int r = 0; r < kNumWeights; ++r) out[r] += ci * col[r];
  }
}

// P ← P + sign · A Bᵀ for 100 × 2 factors (A = [a0 a1], B = [b0 b1]). With A = B, P(i, j)
// and P(j, i) get the same two products summed in the same order: symmetry is kept exactly.
[[gnu::target_clones("avx2", "default")]] void addOuterProduct(
    double sign, const double* __restrict a0, const double* __restrict a1,
    const double* __restrict b0, const double* __restrict b1, double* __restrict P) {
  for (int j = 0; j < kNumWeights; ++j) {
    const double x = sign * b0[j], y = sign * b1[j];
    double* col = P + static_cast<long>(j) * kNumWeights;
    for (int i = 0; i < kNumWeights; ++i) col[i] += a0[i] * x + a1[i] * y;
  }
}

void addOuterProduct(double sign, const WeightGain& A, const WeightGain& B, WeightCovariance& P) {
  addOuterProduct(sign, A.col(0).data(), A.col(1).data(), B.col(0).data(), B.col(1).data(),
                  P.data());
}

// U = P Hᵀ (100 × 2), using H's structure: row 0 touches weights [0, 49) and the Γ pair,
// row 1 touches [49, 98) and the Γ pair swapped.
WeightGain covarianceTimesRegressor(const WeightCovariance& P, const Regressor& H) {
  WeightGain U;
  U.col(0) = H.dnu(0) * P.col(kG) + H.dnu(1) * P.col(kG + 1);
  U.col(1) = H.dnu(1) * P.col(kG) + H.dnu(0) * P.col(kG + 1);
  addColumnCombination(P.data(), H.phi.data(), 0, kNumCentres, U.col(0).data());
  addColumnCombination(P.data(), H.phi.data(), kNumCentres, kNumCentres, U.col(1).data());
  return U;
}

// H U for U = P Hᵀ (2 × 2).
Mat2 regressorTimes(const Regressor& H, const WeightGain& U) {
  Mat2 out;
  for (int c = 0; c < 2; ++c) {
    out(0, c) =
        H.phi.dot(U.col(c).head<kNumCentres>()) + H.dnu(0) * U(kG, c) + H.dnu(1) * U(kG + 1, c);
    out(1, c) = H.phi.dot(U.col(c).segment<kNumCentres>(kNumCentres)) + H.dnu(1) * U(kG, c) +
                H.dnu(0) * U(kG + 1, c);
  }
  return out;
}

// With finite gains and a finite P before the update, P after it can only be non-finite by
// overflow, which shows on the diagonal (|P_ij| ≤ √(P_ii P_jj) for P ⪰ 0): checking w and
// the trace is O(n) instead of O(n²).
bool allFinite(const KalmanTunerState& s) { return isFinite(s.w) && std::isfinite(s.trace); }

void symmetrise(WeightCovariance& P) {
  for (int j = 0; j < kNumWeights; ++j)
    for (int i = j + 1; i < kNumWeights; ++i) {
      const double m = 0.5 * (P(i, j) + P(j, i));
      P(i, j) = m;
      P(j, i) = m;
    }
}

void clampVariances(const KalmanTunerConfig& c, WeightCovariance& P) {
  for (int i = 0; i < kNumWeights; ++i) {
    // Floor: adding a non-negative diagonal keeps P positive semi-definite.
    if (c.variance_floor > 0.0 && P(i, i) < c.variance_floor) P(i, i) = c.variance_floor;
    // Ceiling: lowering P_ii alone could make P indefinite (P has near-zero eigenvalues along
    // measured directions); scaling row and column i by √(ceiling / P_ii) is a congruence
    // D P D, which keeps P positive semi-definite and symmetric.
    if (c.variance_ceiling > 0.0 && P(i, i) > c.variance_ceiling) {
      const double scale = std::sqrt(c.variance_ceiling / P(i, i));
      P.row(i) *= scale;
      P.col(i) *= scale;
      P(i, i) = c.variance_ceiling;
    }
  }
}

// U ← U + q Hᵀ: P Hᵀ for P + q I, without forming P + q I (H's structure as above).
void addRegressorTranspose(double q, const Regressor& H, WeightGain& U) {
  U.col(0).head<kNumCentres>() += q * H.phi;
  U.col(1).segment<kNumCentres>(kNumCentres) += q * H.phi;
  U(kG, 0) += q * H.dnu(0);
  U(kG + 1, 0) += q * H.dnu(1);
  U(kG, 1) += q * H.dnu(1);
  U(kG + 1, 1) += q * H.dnu(0);
}

bool predicts(const KalmanTunerConfig& c) { return forgetsWeights(c) || c.q_weights > 0.0; }

// The prediction P ← P/λ + q I (random walk w_{k+1} = w_k + η, η ~ N(0, q I), with
// exponential forgetting λ); P/λ is a positive scaling, so P stays symmetric and ⪰ 0.
void predictCovariance(const KalmanTunerConfig& c, WeightCovariance& P) {
  if (forgetsWeights(c)) P *= 1.0 / c.forgetting;
  if (c.q_weights > 0.0) P.diagonal().array() += c.q_weights;
}

// R ← R + (floor − λ_min(R)) I when λ_min(R) < floor: shifts both eigenvalues, keeps the
// eigenvectors, and keeps S = H P Hᵀ + R positive definite whatever the residuals were.
void floorEigenvalues(double floor, Mat2& R) {
  const double mean = 0.5 * (R(0, 0) + R(1, 1));
  const double half_gap = 0.5 * (R(0, 0) - R(1, 1));
  const double lambda_min = mean - std::sqrt(half_gap * half_gap + R(0, 1) * R(1, 0));
  if (lambda_min < floor) R.diagonal().array() += floor - lambda_min;
}

// Residual-based covariance matching (Mehra 1972; Akhlaghi et al. 2017): with A = H P⁻ Hᵀ
// and the residual ε = τ − H ŵ⁺ = R S⁻¹ i, E[εεᵀ] = R − H P⁺ Hᵀ and H P⁺ Hᵀ = A − A S⁻¹ A, so
// R̂ = εεᵀ + A − A S⁻¹ A is unbiased at R = R_true and positive semi-definite by
// construction (unlike iiᵀ − A). An exponential window of N samples averages it.
void estimateR(const KalmanTunerConfig& c, const Mat2& S, const Mat2& S_inv, const Vec2& i,
               Mat2& R) {
  const Mat2 A = S - R;
  const Vec2 residual = R * (S_inv * i);
  Mat2 sample = residual * residual.transpose() + A - A * S_inv * A;
  sample = 0.5 * (sample + sample.transpose());
  const double alpha = 1.0 / c.adaptive_r_window;
  R = (1.0 - alpha) * R + alpha * sample;
  floorEigenvalues(c.adaptive_r_floor_Nm2, R);
}

void resetCovariance(const KalmanTunerConfig& c, KalmanTunerState& s) {
  s.P.setZero();
  s.P.diagonal().setConstant(c.p0);
  s.trace = c.p0 * kNumWeights;
}

// Non-finite or exploding: restart from the last good weights with P_0.
bool diverged(const KalmanTunerConfig& c, const KalmanTunerState& s) {
  return !allFinite(s) || (c.reset_trace > 0.0 && s.trace > c.reset_trace);
}

KalmanUpdateResult restartFromGoodWeights(const KalmanTunerConfig& c, KalmanTunerState& s) {
  s.w = s.w_good;
  resetCovariance(c, s);
  ++s.resets;
  return KalmanUpdateResult::kReset;
}

}  // namespace

void resetKalmanState(const KalmanTunerConfig& config, const WeightVector& w0,
                      KalmanTunerState& state) {
  state.w = w0;
  state.w_good = w0;
  state.innovation.setZero();
  state.R_Nm2 = config.r_Nm2 * Mat2::Identity();
  state.nis = 0;
  state.updates = state.gated = state.resets = state.consecutive_gated = 0;
  resetCovariance(config, state);
}

KalmanUpdateResult kalmanUpdate(const KalmanTunerConfig& config, const Regressor& H,
                                const Vec2& tau_Nm, KalmanTunerState& s) {
  if (!isFinite(H.phi) || !isFinite(H.dnu) || !isFinite(tau_Nm))
    return KalmanUpdateResult::kRejectedInput;

  // U = P⁻ Hᵀ with P⁻ = P/λ + q I, computed from P so that a rejection leaves P untouched.
  WeightGain U = covarianceTimesRegressor(s.P, H);
  if (forgetsWeights(config)) U *= 1.0 / config.forgetting;
  if (config.q_weights > 0.0) addRegressorTranspose(config.q_weights, H, U);
  Mat2 S = regressorTimes(H, U);  // H P Hᵀ
  S = 0.5 * (S + S.transpose());  // exactly symmetric before the solve
  if (config.adaptive_r)
    S += s.R_Nm2;
  else
    S.diagonal().array() += config.r_Nm2;  // the paper's R = r I, bit for bit as before
  const Eigen::LLT<Mat2> S_llt(S);
  if (S_llt.info() != Eigen::Success) return KalmanUpdateResult::kRejectedInput;
  // K = U S⁻¹ (25) and W = U L⁻ᵀ (S = L Lᵀ), with the 2 × 2 factors formed once: the
  // products are then 100 × 2 by 2 × 2, done coefficient-wise.
  const Mat2 L_inv = S_llt.matrixL().solve(Mat2::Identity());
  const Mat2 S_inv = L_inv.transpose() * L_inv;
  const WeightGain K = U.lazyProduct(S_inv);
  if (!isFinite(K)) return KalmanUpdateResult::kRejectedInput;

  if (predicts(config)) {
    // The time update applies whether or not the measurement is then used: a gated sample
    // still lets the weights drift.
    predictCovariance(config, s.P);
    s.trace = s.P.trace();
    if (diverged(config, s)) return restartFromGoodWeights(config, s);  // P/λ overflowed
  }

  const Vec2 innovation = tau_Nm - H.times(s.w);  // (24)
  const double nis = innovation.dot(S_llt.solve(innovation));
  s.innovation = innovation;
  s.nis = nis;

  if (config.gate_nis > 0.0 && !(nis <= config.gate_nis)) {
    ++s.gated;
    ++s.consecutive_gated;
    if (config.reset_after_rejections > 0 &&
        s.consecutive_gated >= static_cast<std::uint32_t>(config.reset_after_rejections)) {
      // A persistent run of rejections means the model changed, not that the data are bad:
      // reopen the covariance so the filter can learn the new robot.
      resetCovariance(config, s);
      ++s.resets;
      s.consecutive_gated = 0;
      return KalmanUpdateResult::kReset;
    }
    return KalmanUpdateResult::kGated;
  }
  s.consecutive_gated = 0;

  s.w.noalias() += K * innovation;  // (26)
  if (config.form == CovarianceForm::kJoseph) {
    // (I − KH) P (I − KH)ᵀ + K R Kᵀ = P − K Uᵀ − U Kᵀ + K S Kᵀ (with S = HPHᵀ + R): three
    // rank-2 updates that keep P positive semi-definite when K carries rounding error.
    const WeightGain KS = K.lazyProduct(S);
    addOuterProduct(-1.0, K, U, s.P);
    addOuterProduct(-1.0, U, K, s.P);
    addOuterProduct(1.0, KS, K, s.P);
    if (config.symmetrise) symmetrise(s.P);
  } else {
    // (28): K H P = U S⁻¹ Uᵀ = W Wᵀ, exactly symmetric as computed.
    const WeightGain W = U.lazyProduct(L_inv.transpose());
    addOuterProduct(-1.0, W, W, s.P);
  }
  clampVariances(config, s.P);
  ++s.updates;
  s.trace = s.P.trace();

  if (diverged(config, s)) return restartFromGoodWeights(config, s);
  s.w_good = s.w;
  if (config.adaptive_r) estimateR(config, S, S_inv, innovation, s.R_Nm2);
  return KalmanUpdateResult::kApplied;
}

}  // namespace nadc
