#pragma once
// The cautious dynamic control law (docs/MODEL.md "Cautious control"): the τ_k that minimises
// the expected squared one-step velocity error E‖ν*_{k+1} − ν_{k+1}‖² of (10) under the
// estimator's posterior w ~ N(ŵ, P⁻), to second order in P⁻; P⁻ = 0 gives law (34) exactly.
//
// Symbols: ν* = ν^c_{k+1} + k_d (ν^c_k − ν_k) is the target of (33); d = ν* − ν_k the
// increment (34) commands. Wheel modes s = 0 (common, u₀ = (1, 1)) and s = 1 (differential,
// u₁ = (1, −1)): every Ĝ of (14) is diagonal in them, Ĝ u_s = λ_s u_s, λ_s = ĝ1 ± ĝ2, and a
// vector y has modal parts y_s = (y_r ± y_l)/2.
#include "nadc/base/types.hpp"
#include "nadc/control/kalman_tuner.hpp"

namespace nadc {

/// The part of the predicted covariance P⁻ = P/λ + q I (the filter's process model: the
/// weights that act over [t_k, t_{k+1})) that the law needs, per wheel mode s.
struct CautiousModes {
  Vec2 gain_variance{0, 0};     ///< p_s = var(g1 ± g2) [(N·m·s/rad)²]
  Vec2 cross_covariance{0, 0};  ///< κ_s = cov(f_s, g_s) at ν_k [N·m · N·m·s/rad]
};

/// p_s and κ_s from P (the posterior after the update of step k) and φ(ν_k). O(L), no
/// allocation.
CautiousModes cautiousModes(const WeightCovariance& P, const RbfVector& phi,
                            const KalmanTunerConfig& process);

/// The cautious τ_k = f̂ + Ĝ (d + δ) before saturation, per mode
/// δ_s = −(2λ_s² + p_s)(p_s d_s + κ_s) / ((λ_s² + p_s)² + p_s λ_s²); p_s = κ_s = 0 gives
/// δ_s = 0 exactly, hence f̂ + Ĝ d, law (34). A mode whose relative gain variance
/// ρ_s = p_s/λ_s² exceeds rho_max (where the expansion in P stops being valid) has its p_s and
/// κ_s scaled down to ρ_s = rho_max. Never throws; a mode whose δ_s is not finite (λ_s = 0)
/// keeps its certainty-equivalence increment.
Vec2 cautiousTorque(const Vec2& f_hat_Nm, const Mat2& G_hat, const Vec2& d_radps,
                    const CautiousModes& modes, double rho_max);

/// The expected cost the law minimises, E‖ν*_{k+1} − ν_{k+1}‖² [(rad/s)²] for the command τ,
/// to second order in P⁻ (without the τ-independent model noise term E‖G⁻¹ ε‖²). For tests
/// and diagnostics: O(L²), needs λ_s ≠ 0.
double cautiousExpectedCost(const Vec2& f_hat_Nm, const Mat2& G_hat, const Vec2& d_radps,
                            const WeightCovariance& P, const RbfVector& phi,
                            const KalmanTunerConfig& process, const Vec2& tau_Nm);

}  // namespace nadc
