#include "nadc/control/rbf_network.hpp"

#include <cmath>

namespace nadc {

RbfNetwork::RbfNetwork(const RbfGridConfig& config) : half_inv_variance_(0.5 / config.variance) {
  const double step_r = (config.nu_r_max_radps - config.nu_r_min_radps) / (kGridPerAxis - 1);
  const double step_l = (config.nu_l_max_radps - config.nu_l_min_radps) / (kGridPerAxis - 1);
  for (int ir = 0; ir < kGridPerAxis; ++ir)
    for (int il = 0; il < kGridPerAxis; ++il)
      centres_.col(ir * kGridPerAxis + il) << config.nu_r_min_radps + ir * step_r,
          config.nu_l_min_radps + il * step_l;
}

RbfVector RbfNetwork::activations(const Vec2& x) const {
  // (12) with R_f = σ² I: the exponent separates, exp(−(Δr² + Δl²)/(2σ²)) = e_r · e_l, so
  // 14 exponentials serve all 49 centres.
  Eigen::Matrix<double, kGridPerAxis, 1> er, el;
  for (int i = 0; i < kGridPerAxis; ++i) {
    const double dr = x(0) - centres_(0, i * kGridPerAxis);
    const double dl = x(1) - centres_(1, i);
    er(i) = std::exp(-half_inv_variance_ * dr * dr);
    el(i) = std::exp(-half_inv_variance_ * dl * dl);
  }
  RbfVector phi;
  for (int ir = 0; ir < kGridPerAxis; ++ir)
    phi.segment<kGridPerAxis>(ir * kGridPerAxis) = er(ir) * el;
  return phi;
}

Vec2 estimatedF(const WeightVector& w, const RbfVector& phi) {
  return {phi.dot(w.head<kNumCentres>()), phi.dot(w.segment<kNumCentres>(kNumCentres))};
}

Mat2 estimatedG(const WeightVector& w) {
  const double g1 = w(2 * kNumCentres), g2 = w(2 * kNumCentres + 1);
  return (Mat2() << g1, g2, g2, g1).finished();
}

Vec2 Regressor::times(const WeightVector& w) const {
  const double g1 = w(2 * kNumCentres), g2 = w(2 * kNumCentres + 1);
  return {phi.dot(w.head<kNumCentres>()) + dnu(0) * g1 + dnu(1) * g2,
          phi.dot(w.segment<kNumCentres>(kNumCentres)) + dnu(1) * g1 + dnu(0) * g2};
}

Eigen::Matrix<double, 2, kNumWeights> Regressor::dense() const {
  Eigen::Matrix<double, 2, kNumWeights> H = Eigen::Matrix<double, 2, kNumWeights>::Zero();
  H.block<1, kNumCentres>(0, 0) = phi.transpose();
  H.block<1, kNumCentres>(1, kNumCentres) = phi.transpose();
  H(0, 2 * kNumCentres) = dnu(0);  // Γ (18)
  H(0, 2 * kNumCentres + 1) = dnu(1);
  H(1, 2 * kNumCentres) = dnu(1);
  H(1, 2 * kNumCentres + 1) = dnu(0);
  return H;
}

}  // namespace nadc
