// The statistics of nadc mc against tabulated values and brute-force enumeration.
#include "nadc/record/statistics.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <numbers>
#include <vector>

namespace nadc {
namespace {

TEST(Statistics, student_t_quantiles_match_the_tables) {
  // GIVEN the two-sided 95 % critical values of Student's t (tables to 7 significant digits)
  // WHEN computed THEN they agree to the tables' rounding
  EXPECT_NEAR(studentTQuantile(0.975, 1), 12.706205, 5e-6);
  EXPECT_NEAR(studentTQuantile(0.975, 4), 2.776445, 5e-7);
  EXPECT_NEAR(studentTQuantile(0.975, 10), 2.228139, 5e-7);
  EXPECT_NEAR(studentTQuantile(0.975, 99), 1.984217, 5e-7);
  EXPECT_NEAR(studentTQuantile(0.025, 10), -2.228139, 5e-7);
  // df = 1 is the Cauchy distribution: F(t) = 1/2 + atan(t)/π exactly.
  EXPECT_NEAR(studentTCdf(3.0, 1), 0.5 + std::atan(3.0) / std::numbers::pi, 1e-14);
  EXPECT_NEAR(normalCdf(1.959963985), 0.975, 1e-9);
}

TEST(Statistics, mean_interval_is_the_t_interval) {
  // GIVEN 1..5: mean 3, s² = 2.5 WHEN the 95 % interval is taken THEN 3 ± t(4) √2.5 / √5
  const std::vector<double> v{1, 2, 3, 4, 5};
  const Estimate e = meanWithInterval(v);
  const double half = 2.776445105 * std::sqrt(2.5) / std::sqrt(5.0);
  EXPECT_DOUBLE_EQ(e.value, 3.0);
  EXPECT_NEAR(e.lower, 3 - half, 1e-8);
  EXPECT_NEAR(e.upper, 3 + half, 1e-8);
  EXPECT_TRUE(std::isnan(meanWithInterval(std::vector<double>{1.0}).lower));
}

TEST(Statistics, median_interval_uses_the_binomial_order_statistics) {
  // GIVEN n = 10 (tables: x_(2) .. x_(9), since P(B ≤ 1) = 11/1024 and P(B ≤ 2) = 56/1024)
  const std::vector<double> ten{10, 9, 8, 7, 6, 5, 4, 3, 2, 1};
  const Estimate e = medianWithInterval(ten);
  EXPECT_DOUBLE_EQ(e.value, 5.5);
  EXPECT_DOUBLE_EQ(e.lower, 2);
  EXPECT_DOUBLE_EQ(e.upper, 9);
  // n = 6: P(B = 0) = 1/64 ≤ 0.025, the whole range; n = 5: 1/32 > 0.025, none.
  const Estimate six = medianWithInterval(std::vector<double>{1, 2, 3, 4, 5, 6});
  EXPECT_DOUBLE_EQ(six.lower, 1);
  EXPECT_DOUBLE_EQ(six.upper, 6);
  EXPECT_TRUE(std::isnan(medianWithInterval(std::vector<double>{1, 2, 3, 4, 5}).lower));
}

TEST(Statistics, nearest_rank_quantile_rounds_the_index) {
  const std::vector<double> v{4, 1, 3, 2, 5};
  EXPECT_DOUBLE_EQ(nearestRankQuantile(v, 0.5), 3);
  EXPECT_DOUBLE_EQ(nearestRankQuantile(v, 0.99), 5);
  EXPECT_DOUBLE_EQ(nearestRankQuantile(v, 0.0), 1);
  EXPECT_DOUBLE_EQ(median(std::vector<double>{1, 2, 3, 10}), 2.5);
}

TEST(Statistics, signed_rank_matches_darwins_zea_mays_data) {
  // GIVEN Fisher's Zea mays differences (15 pairs, two negative, no ties): W− = 10 + 14 = 24
  const std::vector<double> d{6, 8, 14, 16, 23, 24, 28, 29, 41, -48, 49, 56, 60, -67, 75};
  const SignedRankTest t = wilcoxonSignedRank(d);
  EXPECT_EQ(t.n, 15u);
  EXPECT_DOUBLE_EQ(t.w_plus, 120 - 24);
  // THEN exact: 2 · 676 / 2^15 (676 of the 2^15 sign patterns have W− ≤ 24);
  // normal: z = (96 − 60) / √310, p = 2 Φ(−|z|) = 0.0408881329 (also scipy's value).
  EXPECT_NEAR(t.p_exact, 2.0 * 676.0 / 32768.0, 1e-15);
  EXPECT_NEAR(t.z, 36.0 / std::sqrt(310.0), 1e-14);
  EXPECT_NEAR(t.p_normal, 0.04088813291185591, 1e-12);
}

/// The two-sided exact p by enumerating every sign pattern of the (mid-)ranks.
double bruteForceP(const std::vector<double>& abs_sorted_ranks, double w_plus) {
  const std::size_t n = abs_sorted_ranks.size();
  std::uint64_t le = 0, ge = 0;
  for (std::uint64_t mask = 0; mask < (std::uint64_t{1} << n); ++mask) {
    double w = 0;
    for (std::size_t i = 0; i < n; ++i)
      if (mask >> i & 1u) w += abs_sorted_ranks[i];
    le += w <= w_plus + 1e-9;
    ge += w >= w_plus - 1e-9;
  }
  const double total = static_cast<double>(std::uint64_t{1} << n);
  return std::min(1.0, 2 * std::min(static_cast<double>(le), static_cast<double>(ge)) / total);
}

TEST(Statistics, signed_rank_exact_p_equals_enumeration_with_ties_and_zeros) {
  // GIVEN differences with tied magnitudes and zeros (dropped); mid-ranks by hand
  const std::vector<double> d{0.5, -0.5, 1, 2, -2, 2, 0, 3, -4, 0, 5, 6};
  // |d| without zeros sorted: .5 .5 1 2 2 2 3 4 5 6 → ranks 1.5 1.5 3 5 5 5 7 8 9 10
  const std::vector<double> ranks{1.5, 1.5, 3, 5, 5, 5, 7, 8, 9, 10};
  const SignedRankTest t = wilcoxonSignedRank(d);
  EXPECT_EQ(t.n, 10u);
  EXPECT_EQ(t.zeros, 2u);
  EXPECT_DOUBLE_EQ(t.w_plus, 1.5 + 3 + 5 + 5 + 7 + 9 + 10);
  // THEN the distribution by DP equals the enumeration of 2^10 patterns (sums of doubles of
  // halves are exact: 1e-15 is rounding of the probability sums)
  EXPECT_NEAR(t.p_exact, bruteForceP(ranks, t.w_plus), 1e-15);
  // and the tie correction: σ² = n(n+1)(2n+1)/24 − Σ(t³−t)/48 = 96.25 − (6 + 24)/48
  EXPECT_NEAR(t.z, (t.w_plus - 27.5) / std::sqrt(96.25 - 30.0 / 48), 1e-14);
}

TEST(Statistics, signed_rank_of_no_difference_is_not_significant) {
  const std::vector<double> zeros(5, 0.0);
  const SignedRankTest t = wilcoxonSignedRank(zeros);
  EXPECT_EQ(t.n, 0u);
  EXPECT_DOUBLE_EQ(t.p_value(), 1.0);
  // A symmetric sample: W+ = W− = n(n+1)/4, p = 1.
  EXPECT_DOUBLE_EQ(wilcoxonSignedRank(std::vector<double>{-1, 1, -2, 2}).p_value(), 1.0);
}

}  // namespace
}  // namespace nadc
