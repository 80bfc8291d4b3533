#pragma once
// Statistics of a set of runs (nadc mc): quantiles, the mean and the median with their 95 %
// confidence intervals, and the Wilcoxon signed-rank test of paired differences. Pure functions
// of their inputs; NaN values are the caller's to leave out (finiteValues).
#include <cstddef>
#include <span>
#include <vector>

namespace nadc {

/// The values of `v` that are finite, in order.
std::vector<double> finiteValues(std::span<const double> v);

/// The q-quantile by nearest rank: the sorted value at index round(q (n − 1)); 0 for none.
double nearestRankQuantile(std::vector<double> v, double q);
/// The median (the mean of the two middle values when n is even); NaN for none.
double median(std::vector<double> v);

/// Student's t distribution with `dof` degrees of freedom: P(T ≤ t).
double studentTCdf(double t, double dof);
/// Its p-quantile, p in (0, 1), by bisection on studentTCdf (to 1e-12 relative).
double studentTQuantile(double p, double dof);
/// The standard normal distribution: P(Z ≤ z).
double normalCdf(double z);

/// A point estimate and a confidence interval [lower, upper] (NaN where there are too few
/// values to give one).
struct Estimate {
  double value{0};
  double lower{0};
  double upper{0};
  std::size_t n{0};
};

/// The mean with its t interval: mean ± t_{(1+level)/2, n−1} s / √n (s: the sample standard
/// deviation). The interval needs n ≥ 2.
Estimate meanWithInterval(std::span<const double> v, double level = 0.95);
/// The median with its distribution-free interval [x_(j), x_(n+1−j)] of the order statistics,
/// j the largest rank with P(Binomial(n, 1/2) < j) ≤ (1 − level)/2: coverage ≥ level whatever
/// the distribution. The interval needs n ≥ 6 at 95 %.
Estimate medianWithInterval(std::span<const double> v, double level = 0.95);

/// The Wilcoxon signed-rank test of paired differences d_i against a median of 0.
/// Zero differences are dropped (Wilcoxon's rule); tied |d| share their mean rank.
struct SignedRankTest {
  std::size_t n{0};        ///< non-zero differences, the ones ranked
  std::size_t zeros{0};    ///< differences equal to 0, dropped
  double w_plus{0};        ///< sum of the ranks of the positive differences
  double z{0};             ///< (W+ − n(n+1)/4) / σ, σ² with the tie correction
  double p_normal{1};      ///< two-sided, normal approximation (no continuity correction)
  double p_exact{1};       ///< two-sided, the exact permutation distribution of W+ given the
                           ///< ranks (ties included); NaN when n > kSignedRankExactMax
  double p_value() const;  ///< p_exact where computed, else p_normal
};
/// Above this many non-zero differences only the normal approximation is computed (the exact
/// distribution costs n² (n + 1) operations).
inline constexpr std::size_t kSignedRankExactMax = 200;
SignedRankTest wilcoxonSignedRank(std::span<const double> differences);

}  // namespace nadc
