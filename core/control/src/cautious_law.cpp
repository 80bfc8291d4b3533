#include "nadc/control/cautious_law.hpp"

#include <cmath>

namespace nadc {
namespace {

constexpr int kG = 2 * kNumCentres;  // index of ĝ1 (ĝ2 follows)

// y_s = (y_r ± y_l)/2 and back, y = y₀ u₀ + y₁ u₁.
Vec2 toModes(const Vec2& y) { return {0.5 * (y(0) + y(1)), 0.5 * (y(0) - y(1))}; }
Vec2 fromModes(const Vec2& y) { return {y(0) + y(1), y(0) - y(1)}; }

// λ_s = ĝ1 ± ĝ2, the eigenvalues of Ĝ (14).
Vec2 modalGains(const Mat2& G) { return {G(0, 0) + G(0, 1), G(0, 0) - G(0, 1)}; }

// P⁻ = scale · P + q I (docs/MODEL.md "Discrete inverse dynamics and the estimator").
double predictionScale(const KalmanTunerConfig& c) {
  return forgetsWeights(c) ? 1.0 / c.forgetting : 1.0;
}
double predictionNoise(const KalmanTunerConfig& c) { return c.q_weights > 0.0 ? c.q_weights : 0.0; }

}  // namespace

CautiousModes cautiousModes(const WeightCovariance& P, const RbfVector& phi,
                            const KalmanTunerConfig& process) {
  const double scale = predictionScale(process);
  const double q = predictionNoise(process);
  CautiousModes m;
  // var(g1 ± g2) = P_g1g1 ± 2 P_g1g2 + P_g2g2; q I adds q to both variances.
  const double common = P(kG, kG) + P(kG + 1, kG + 1);
  const double cross = 2.0 * P(kG, kG + 1);
  m.gain_variance = {scale * (common + cross) + 2.0 * q, scale * (common - cross) + 2.0 * q};
  // cov(f_r, g_j) = φᵀ P(ŵ1, g_j), cov(f_l, g_j) = φᵀ P(ŵ2, g_j) (13); q I has no cross terms.
  const double r1 = phi.dot(P.col(kG).head<kNumCentres>());
  const double r2 = phi.dot(P.col(kG + 1).head<kNumCentres>());
  const double l1 = phi.dot(P.col(kG).segment<kNumCentres>(kNumCentres));
  const double l2 = phi.dot(P.col(kG + 1).segment<kNumCentres>(kNumCentres));
  // cov((f_r ± f_l)/2, g1 ± g2) = (r1 + l2 ± (r2 + l1))/2.
  m.cross_covariance = {0.5 * scale * (r1 + l2 + (r2 + l1)), 0.5 * scale * (r1 + l2 - (r2 + l1))};
  return m;
}

Vec2 cautiousTorque(const Vec2& f_hat_Nm, const Mat2& G_hat, const Vec2& d_radps,
                    const CautiousModes& modes, double rho_max) {
  const Vec2 lambda = modalGains(G_hat);
  const Vec2 d = toModes(d_radps);
  Vec2 delta;
  for (int s = 0; s < 2; ++s) {
    // A negative variance can only be rounding in a P that lost definiteness: treat as known.
    double p = std::fmax(modes.gain_variance(s), 0.0);
    double kappa = modes.cross_covariance(s);
    const double l2 = lambda(s) * lambda(s);
    // The expansion is asymptotic in ρ = p/λ²: beyond rho_max (a gain not yet known, as at
    // start-up or after a covariance reset) the law would all but stop acting ("turn-off"),
    // and the filter would then learn nothing; the mode's covariance is scaled to ρ = rho_max.
    if (p > rho_max * l2) {
      const double scale = rho_max * l2 / p;
      p *= scale;
      kappa *= scale;
    }
    // The minimiser of the mode's cost, written without dividing by λ_s.
    const double v = -(2.0 * l2 + p) * (p * d(s) + kappa) / ((l2 + p) * (l2 + p) + p * l2);
    delta(s) = std::isfinite(v) ? v : 0.0;  // λ_s = 0: 0/0, keep (34)'s increment
  }
  return f_hat_Nm + G_hat * (d_radps + fromModes(delta));
}

double cautiousExpectedCost(const Vec2& f_hat_Nm, const Mat2& G_hat, const Vec2& d_radps,
                            const WeightCovariance& P, const RbfVector& phi,
                            const KalmanTunerConfig& process, const Vec2& tau_Nm) {
  const CautiousModes modes = cautiousModes(P, phi, process);
  const double scale = predictionScale(process);
  // var(f_s) = (φᵀP_11φ ± 2 φᵀP_12φ + φᵀP_22φ)/4 under P⁻ (q I adds q‖φ‖²/2).
  const auto block = [&](int i, int j) {
    return phi.dot(P.block<kNumCentres, kNumCentres>(i * kNumCentres, j * kNumCentres) * phi);
  };
  const double f11 = block(0, 0), f12 = block(0, 1), f22 = block(1, 1);
  const double q_f = 0.5 * predictionNoise(process) * phi.squaredNorm();
  const Vec2 var_f{0.25 * scale * (f11 + 2.0 * f12 + f22) + q_f,
                   0.25 * scale * (f11 - 2.0 * f12 + f22) + q_f};
  const Vec2 lambda = modalGains(G_hat);
  const Vec2 d = toModes(d_radps);
  const Vec2 x_all = toModes(tau_Nm - f_hat_Nm);
  double cost = 0;
  for (int s = 0; s < 2; ++s) {
    const double l2 = lambda(s) * lambda(s);
    const double x = x_all(s) / lambda(s);  // the increment the mean model predicts
    const double rho = modes.gain_variance(s) / l2;
    const double beta = modes.cross_covariance(s) / l2;
    // e_s = d_s − (τ_s − f_s)/g_s: mean to second order, variance to first order in P⁻.
    const double mean = d(s) - beta - (1.0 + rho) * x;
    const double variance = rho * x * x + 2.0 * beta * x + var_f(s) / l2;
    cost += 2.0 * (mean * mean + variance);  // ‖y‖² = 2 (y₀² + y₁²)
  }
  return cost;
}

}  // namespace nadc
