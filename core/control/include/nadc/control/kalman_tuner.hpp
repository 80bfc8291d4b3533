#pragma once
// Kalman-filter weight tuning (23)–(28) of the RBF network, with the numerical guards of a
// production estimator (each is a setting; the paper's update is the default).
#include <cstdint>

#include "nadc/base/types.hpp"
#include "nadc/control/rbf_network.hpp"

namespace nadc {

enum class CovarianceForm {
  kStandard,  ///< P ← P − K H P  (28), computed as P − W Wᵀ: exactly symmetric, 1 rank-2 update
  kJoseph,  ///< P ← (I − K H) P (I − K H)ᵀ + K R Kᵀ, as 3 rank-2 updates (same in exact maths)
};

/// Scenario keys estimator.* (defaults in core/scenario/src/scenario_keys.cpp: the paper's
/// update, paperScenario().kalman); a default-constructed config is all zero.
struct KalmanTunerConfig {
  double p0{};     ///< P_0 = p0 · I
  double r_Nm2{};  ///< R = r · I₂ [N²·m²], covariance of ε in (10)
  CovarianceForm form{};
  bool symmetrise{};             ///< Joseph form: P ← (P + Pᵀ)/2 after each update
  double variance_floor{};       ///< diag(P) floor; 0 = off (keeps P from collapsing)
  double variance_ceiling{};     ///< diag(P) ceiling; 0 = off
  double gate_nis{};             ///< reject an update whose NIS exceeds this; 0 = off
  int reset_after_rejections{};  ///< that many rejections in a row → reset; 0 = never
  double reset_trace{};          ///< reset when trace(P) exceeds this; 0 = off
  // Process models (docs/MODEL.md "Discrete inverse dynamics and the estimator"): the paper's
  // w_{k+1} = w_k is q_weights = 0, forgetting = 1. A default-constructed config has
  // forgetting 0, which kalmanUpdate() treats as 1 (no forgetting).
  double q_weights{};   ///< random walk w_{k+1} = w_k + η, η ~ N(0, q I): P ← P + q I; 0 = off
  double forgetting{};  ///< λ ∈ (0, 1]: P ← P / λ before each update; 1 (or 0) = off
  bool adaptive_r{};    ///< estimate R from the residuals (covariance matching); off: R = r I
  int adaptive_r_window{};  ///< N [samples]: R̂ ← (1 − 1/N) R̂ + (εεᵀ + H P⁺ Hᵀ)/N
  double adaptive_r_floor_Nm2{};  ///< smallest eigenvalue of R̂ [N²·m²] (keeps S invertible)
};

/// Whether the prediction divides P by λ = forgetting (0 and 1 both mean no forgetting).
inline bool forgetsWeights(const KalmanTunerConfig& c) {
  return c.forgetting > 0.0 && c.forgetting < 1.0;
}

enum class KalmanUpdateResult : std::uint8_t { kApplied, kGated, kReset, kRejectedInput };

struct KalmanTunerState {
  WeightVector w = WeightVector::Zero();          ///< ŵ_k
  WeightCovariance P = WeightCovariance::Zero();  ///< P_k
  WeightVector w_good =
      WeightVector::Zero();   ///< last weights that passed the finiteness check (reset target)
  Vec2 innovation{0, 0};      ///< i_k of the last update [N·m]
  Mat2 R_Nm2 = Mat2::Zero();  ///< R for the next update [N²·m²]: r I, or R̂ with adaptive_r
  double nis{0};              ///< i_kᵀ S⁻¹ i_k of the last update
  double trace{0};            ///< trace(P) after the last update
  std::uint32_t updates{0};
  std::uint32_t gated{0};
  std::uint32_t resets{0};
  std::uint32_t consecutive_gated{0};
};

/// P_0 = p0 I, ŵ = w0, R = r I, trace set.
void resetKalmanState(const KalmanTunerConfig& config, const WeightVector& w0,
                      KalmanTunerState& state);

/// One update (25)–(28) with measurement τ_{k−1} (the applied torque) and regressor H,
/// preceded by the prediction P ← P/λ + q I when configured (also before a gated update).
/// Never throws, never allocates; non-finite inputs leave the state unchanged.
KalmanUpdateResult kalmanUpdate(const KalmanTunerConfig& config, const Regressor& H,
                                const Vec2& tau_Nm, KalmanTunerState& state);

}  // namespace nadc
