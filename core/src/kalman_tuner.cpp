#include "nadc/kalman_tuner.hpp"

#include <Eigen/Cholesky>
#include <cmath>

namespace nadc {
namespace {

constexpr int kG = 2 * kNumCentres;  // index of ĝ1 (ĝ2 follows)

// U = P Hᵀ (100 × 2), using H's structure: row 0 touches weights [0, 49) and the Γ pair,
// row 1 touches [49, 98) and the Γ pair swapped.
WeightGain covarianceTimesRegressor(const WeightCovariance& P, const Regressor& H) {
  WeightGain U;
  U.col(0).noalias() = P.middleCols<kNumCentres>(0) * H.phi;
  U.col(1).noalias() = P.middleCols<kNumCentres>(kNumCentres) * H.phi;
  U.col(0) += H.dnu(0) * P.col(kG) + H.dnu(1) * P.col(kG + 1);
  U.col(1) += H.dnu(1) * P.col(kG) + H.dnu(0) * P.col(kG + 1);
  return U;
}

// H U for U = P Hᵀ (2 × 2).
Mat2 regressorTimes(const Regressor& H, const WeightGain& U) {
  Mat2 out;
  for (int c = 0; c < 2; ++c) {
    out(0, c) = H.phi.dot(U.col(c).head<kNumCentres>()) + H.dnu(0) * U(kG, c) +
                H.dnu(1) * U(kG + 1, c);
    out(1, c) = H.phi.dot(U.col(c).segment<kNumCentres>(kNumCentres)) + H.dnu(1) * U(kG, c) +
                H.dnu(0) * U(kG + 1, c);
  }
  return out;
}

bool allFinite(const KalmanTunerState& s) { return s.w.allFinite() && s.P.allFinite(); }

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
    if (c.variance_floor > 0.0 && P(i, i) < c.variance_floor) P(i, i) = c.variance_floor;
    if (c.variance_ceiling > 0.0 && P(i, i) > c.variance_ceiling) P(i, i) = c.variance_ceiling;
  }
}

void resetCovariance(const KalmanTunerConfig& c, KalmanTunerState& s) {
  s.P.setZero();
  s.P.diagonal().setConstant(c.p0);
  s.trace = c.p0 * kNumWeights;
}

}  // namespace

void resetKalmanState(const KalmanTunerConfig& config, const WeightVector& w0,
                      KalmanTunerState& state) {
  state.w = w0;
  state.w_good = w0;
  state.innovation.setZero();
  state.nis = 0;
  state.updates = state.gated = state.resets = state.consecutive_gated = 0;
  resetCovariance(config, state);
}

KalmanUpdateResult kalmanUpdate(const KalmanTunerConfig& config, const Regressor& H,
                                const Vec2& tau_Nm, KalmanTunerState& s) {
  if (!H.phi.allFinite() || !H.dnu.allFinite() || !tau_Nm.allFinite())
    return KalmanUpdateResult::kRejectedInput;

  const WeightGain U = covarianceTimesRegressor(s.P, H);
  Mat2 S = regressorTimes(H, U);  // H P Hᵀ
  S = 0.5 * (S + S.transpose());  // exactly symmetric before the solve
  S.diagonal().array() += config.r_Nm2;
  const Eigen::LLT<Mat2> S_llt(S);
  if (S_llt.info() != Eigen::Success) return KalmanUpdateResult::kRejectedInput;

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

  // K = U S⁻¹ (25), as Kᵀ = S⁻¹ Uᵀ (S is symmetric).
  const WeightGain K = S_llt.solve(U.transpose()).transpose();
  s.w.noalias() += K * innovation;  // (26)
  if (config.form == CovarianceForm::kJoseph) {
    // (I − KH) P (I − KH)ᵀ + K R Kᵀ = P − K Uᵀ − U Kᵀ + K S Kᵀ (with S = HPHᵀ + R): a rank-4
    // update that keeps P symmetric positive semi-definite under rounding.
    const WeightGain KS = K * S;
    s.P.noalias() -= K * U.transpose();
    s.P.noalias() -= U * K.transpose();
    s.P.noalias() += KS * K.transpose();
  } else {
    s.P.noalias() -= K * U.transpose();  // (28): K H P = K Uᵀ
  }
  if (config.symmetrise) symmetrise(s.P);
  clampVariances(config, s.P);
  ++s.updates;
  s.trace = s.P.trace();

  if (!allFinite(s) || (config.reset_trace > 0.0 && s.trace > config.reset_trace)) {
    // Non-finite or exploding: restart from the last good weights with P_0.
    s.w = s.w_good;
    resetCovariance(config, s);
    ++s.resets;
    return KalmanUpdateResult::kReset;
  }
  s.w_good = s.w;
  return KalmanUpdateResult::kApplied;
}

}  // namespace nadc
