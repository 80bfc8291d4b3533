#pragma once
// Gaussian RBF network (12)–(13) on a regular 7×7 grid of centres over χ = [lo, hi]².
#include "nadc/base/types.hpp"

namespace nadc {

/// Scenario keys estimator.nu_*, estimator.rbf_variance (defaults in
/// core/scenario/src/scenario_keys.cpp: paperScenario().rbf).
struct RbfGridConfig {
  double nu_r_min_radps{};  ///< [rad/s] χ along νr (first and last centre)
  double nu_r_max_radps{};  ///< [rad/s]
  double nu_l_min_radps{};  ///< [rad/s] χ along νl
  double nu_l_max_radps{};  ///< [rad/s]
  double variance{};        ///< [(rad/s)²] R_f = variance · I₂
};

class RbfNetwork {
 public:
  explicit RbfNetwork(const RbfGridConfig& config);

  /// φ(x), φ_i = exp(−(x − m_i)ᵀ R_f⁻¹ (x − m_i)/2)  (12). Centre i = ir·7 + il.
  RbfVector activations(const Vec2& x_radps) const;
  const Eigen::Matrix<double, 2, kNumCentres>& centres() const { return centres_; }

 private:
  Eigen::Matrix<double, 2, kNumCentres> centres_;
  double half_inv_variance_;
};

/// f̂ = [φᵀ ŵ1; φᵀ ŵ2] (13) and Ĝ = [ĝ1 ĝ2; ĝ2 ĝ1] (14) from the weights.
Vec2 estimatedF(const WeightVector& w, const RbfVector& phi);
Mat2 estimatedG(const WeightVector& w);

/// The regressor H = [Φ | Γ] (15)–(21) is never stored as a 2×100 matrix; it is this pair.
/// Row 0: [φᵀ, 0ᵀ, Δνr, Δνl]; row 1: [0ᵀ, φᵀ, Δνl, Δνr].
struct Regressor {
  RbfVector phi;  ///< φ(ν_{k−1})
  Vec2 dnu;       ///< Δν = ν_k − ν_{k−1} [rad/s]

  /// H w (the model's torque prediction τ̂_{k−1}) [N·m].
  Vec2 times(const WeightVector& w) const;
  /// Dense 2×100 H, for tests and diagnostics only.
  Eigen::Matrix<double, 2, kNumWeights> dense() const;
};

}  // namespace nadc
