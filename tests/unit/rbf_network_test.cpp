// The Gaussian RBF network (12)–(14) and the regressor H = [Φ | Γ] (15)–(21).
#include "nadc/control/rbf_network.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "nadc/base/random.hpp"
#include "nadc/scenario/scenario.hpp"

namespace nadc {
namespace {

constexpr double kEps = std::numeric_limits<double>::epsilon();

WeightVector randomWeights(GaussianRng& rng, double sigma) {
  WeightVector w;
  for (int i = 0; i < kNumWeights; ++i) w(i) = rng.normal(sigma);
  return w;
}

RbfVector randomActivations(GaussianRng& rng) {
  RbfVector phi;
  for (int i = 0; i < kNumCentres; ++i) phi(i) = std::abs(rng.standardNormal());
  return phi;
}

TEST(RbfNetwork, centres_form_the_7x7_grid_in_row_major_order) {
  // GIVEN the paper grid χ = [−4, 10]² (7 values per axis, ends included)
  const RbfNetwork network(paperScenario().rbf);
  const double step = 14.0 / 6.0;
  // WHEN the centres are read
  // THEN centre i = ir·7 + il sits at (−4 + ir·step, −4 + il·step), to the rounding of
  // lo + i·step (≤ 2 roundings of values ≤ 10)
  for (int ir = 0; ir < kGridPerAxis; ++ir)
    for (int il = 0; il < kGridPerAxis; ++il) {
      const int i = ir * kGridPerAxis + il;
      EXPECT_NEAR(network.centres()(0, i), -4.0 + ir * step, 4 * kEps * 10) << i;
      EXPECT_NEAR(network.centres()(1, i), -4.0 + il * step, 4 * kEps * 10) << i;
    }
  EXPECT_EQ(network.centres()(0, 0), -4.0);
  EXPECT_EQ(network.centres()(1, kNumCentres - 1), 10.0);
}

TEST(RbfNetwork, activation_is_one_at_its_own_centre) {
  // GIVEN the paper network and an asymmetric one
  RbfGridConfig asymmetric;
  asymmetric.nu_r_min_radps = -1.0;
  asymmetric.nu_r_max_radps = 2.0;
  asymmetric.nu_l_min_radps = 5.0;
  asymmetric.nu_l_max_radps = 30.0;
  asymmetric.variance = 3.0;
  for (const RbfGridConfig& config : {paperScenario().rbf, asymmetric}) {
    const RbfNetwork network(config);
    for (int i = 0; i < kNumCentres; ++i) {
      // WHEN the input is centre i
      const RbfVector phi = network.activations(network.centres().col(i));
      // THEN φ_i = exp(0)·exp(0) = 1 exactly, and every other activation is below 1
      EXPECT_EQ(phi(i), 1.0) << i;
      for (int j = 0; j < kNumCentres; ++j)
        if (j != i) {
          EXPECT_LT(phi(j), 1.0) << i << " " << j;
        }
    }
  }
}

TEST(RbfNetwork, separable_product_equals_the_direct_two_dimensional_gaussian) {
  // GIVEN the paper network (σ² = 100) and random inputs in and well around χ
  const RbfNetwork network(paperScenario().rbf);
  const double variance = 100.0;
  GaussianRng rng(3);
  for (int n = 0; n < 1000; ++n) {
    const Vec2 x{3.0 + 8.0 * rng.standardNormal(), 3.0 + 8.0 * rng.standardNormal()};
    // WHEN the activations are computed
    const RbfVector phi = network.activations(x);
    for (int i = 0; i < kNumCentres; ++i) {
      // THEN φ_i = exp(−|x − m_i|²/(2σ²)) to 1e-14 relative. The product e_r·e_l and the
      // direct exp(a + b) differ by the rounding of the exponents (relative error ε·|a|
      // each, as d exp(a) = exp(a) da) plus ~3 roundings: ≤ ε(|a + b| + 3), below 1e-14
      // while |a + b| ≲ 40, i.e. |x − m| ≲ 90 rad/s (the inputs here stay within ~60).
      const Vec2 d = x - network.centres().col(i);
      const double exponent = d.squaredNorm() / (2 * variance);
      ASSERT_LT(exponent, 40.0);
      const double direct = std::exp(-exponent);
      ASSERT_NEAR(phi(i), direct, 1e-14 * direct) << "x = " << x.transpose() << ", i = " << i;
    }
  }
}

TEST(Regressor, times_equals_the_dense_matrix_product) {
  // GIVEN random activations, wheel-velocity increments and weights
  GaussianRng rng(21);
  for (int n = 0; n < 200; ++n) {
    const Regressor H{randomActivations(rng), {rng.normal(2.0), rng.normal(2.0)}};
    const WeightVector w = randomWeights(rng, 3.0);
    // WHEN H w is computed from the structured pair and from the dense 2×100 matrix
    const Vec2 fast = H.times(w);
    const Eigen::Matrix<double, 2, kNumWeights> dense = H.dense();
    const Vec2 slow = dense * w;
    // THEN they agree to the rounding of 51-term sums in different orders:
    // |Δ| ≤ 2 γ₅₁ (|H||w|) ≈ 102 ε (|H||w|)
    const Vec2 bound = 102 * kEps * (dense.cwiseAbs() * w.cwiseAbs());
    for (int k = 0; k < 2; ++k) ASSERT_LE(std::abs(fast(k) - slow(k)), bound(k)) << n;
  }
}

TEST(Regressor, dense_matrix_has_the_structure_of_equations_15_to_21) {
  // GIVEN a regressor
  GaussianRng rng(4);
  const Regressor H{randomActivations(rng), {0.25, -0.75}};
  // WHEN it is expanded
  const Eigen::Matrix<double, 2, kNumWeights> dense = H.dense();
  // THEN H = [φᵀ 0ᵀ Δνr Δνl; 0ᵀ φᵀ Δνl Δνr]
  const RbfVector row0_network = dense.row(0).segment<kNumCentres>(0).transpose();
  const RbfVector row0_other = dense.row(0).segment<kNumCentres>(kNumCentres).transpose();
  const RbfVector row1_other = dense.row(1).segment<kNumCentres>(0).transpose();
  const RbfVector row1_network = dense.row(1).segment<kNumCentres>(kNumCentres).transpose();
  EXPECT_EQ(row0_network, H.phi);
  EXPECT_TRUE(row0_other.isZero(0.0));
  EXPECT_TRUE(row1_other.isZero(0.0));
  EXPECT_EQ(row1_network, H.phi);
  EXPECT_EQ(dense(0, 2 * kNumCentres), 0.25);
  EXPECT_EQ(dense(0, 2 * kNumCentres + 1), -0.75);
  EXPECT_EQ(dense(1, 2 * kNumCentres), -0.75);
  EXPECT_EQ(dense(1, 2 * kNumCentres + 1), 0.25);
}

TEST(Regressor, prediction_is_the_network_torque_plus_the_gain_times_the_increment) {
  // GIVEN weights w = [ŵ1; ŵ2; ĝ1; ĝ2] and a regressor at some ν_{k−1}
  GaussianRng rng(8);
  const RbfNetwork network(paperScenario().rbf);
  const WeightVector w = randomWeights(rng, 1.0);
  const Regressor H{network.activations({2.0, 5.0}), {0.3, -0.1}};
  // WHEN the model's torque τ̂ = H w (20) is formed
  const Vec2 predicted = H.times(w);
  // THEN it is f̂ + Ĝ Δν, the discrete inverse model (8) with (13)–(14), to rounding of
  // 51-term sums of magnitude ≤ Σφ|w| (102 ε of that)
  const Vec2 expected = estimatedF(w, H.phi) + estimatedG(w) * H.dnu;
  const double scale = H.phi.dot(w.head<kNumCentres>().cwiseAbs()) +
                       H.phi.dot(w.segment<kNumCentres>(kNumCentres).cwiseAbs()) +
                       H.dnu.cwiseAbs().sum() * w.tail<2>().cwiseAbs().sum();
  EXPECT_LE((predicted - expected).cwiseAbs().maxCoeff(), 102 * kEps * scale);
}

TEST(Regressor, estimated_gain_has_equal_diagonal_and_symmetric_coupling) {
  // GIVEN weights with ĝ1 = 1.5, ĝ2 = −0.25
  WeightVector w = WeightVector::Constant(7.0);
  w(2 * kNumCentres) = 1.5;
  w(2 * kNumCentres + 1) = -0.25;
  // WHEN Ĝ is built (14)
  const Mat2 G = estimatedG(w);
  // THEN Ĝ = [ĝ1 ĝ2; ĝ2 ĝ1] exactly, whatever the network weights
  EXPECT_EQ(G, (Mat2() << 1.5, -0.25, -0.25, 1.5).finished());
  EXPECT_EQ(G, G.transpose());
  // AND f̂ = [φᵀŵ1; φᵀŵ2] uses the first and second blocks of 49
  RbfVector phi = RbfVector::Zero();
  phi(3) = 2.0;
  w(3) = 0.5;
  w(kNumCentres + 3) = -4.0;
  EXPECT_EQ(estimatedF(w, phi), Vec2(1.0, -8.0));
}

}  // namespace
}  // namespace nadc
