#include "nadc/record/statistics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace nadc {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

/// The continued fraction of the incomplete beta function (modified Lentz; Numerical Recipes
/// 3rd ed. 6.4, betacf): converges fast for x < (a + 1) / (a + b + 2).
double betaContinuedFraction(double a, double b, double x) {
  constexpr double kTiny = 1e-300;  // keeps Lentz's denominators away from 0
  constexpr double kEps = 1e-16;
  const double qab = a + b, qap = a + 1, qam = a - 1;
  double c = 1, d = 1 - qab * x / qap;
  if (std::abs(d) < kTiny) d = kTiny;
  d = 1 / d;
  double h = d;
  for (int m = 1; m <= 1000; ++m) {
    const double m2 = 2.0 * m;
    double aa = m * (b - m) * x / ((qam + m2) * (a + m2));
    d = 1 + aa * d;
    if (std::abs(d) < kTiny) d = kTiny;
    c = 1 + aa / c;
    if (std::abs(c) < kTiny) c = kTiny;
    d = 1 / d;
    h *= d * c;
    aa = -(a + m) * (qab + m) * x / ((a + m2) * (qap + m2));
    d = 1 + aa * d;
    if (std::abs(d) < kTiny) d = kTiny;
    c = 1 + aa / c;
    if (std::abs(c) < kTiny) c = kTiny;
    d = 1 / d;
    const double step = d * c;
    h *= step;
    if (std::abs(step - 1) < kEps) break;
  }
  return h;
}

/// The regularised incomplete beta function I_x(a, b).
double incompleteBeta(double x, double a, double b) {
  if (x <= 0) return 0;
  if (x >= 1) return 1;
  const double front = std::exp(std::lgamma(a + b) - std::lgamma(a) - std::lgamma(b) +
                                a * std::log(x) + b * std::log1p(-x));
  // The symmetry I_x(a, b) = 1 − I_{1−x}(b, a) keeps the fraction where it converges.
  if (x < (a + 1) / (a + b + 2)) return front * betaContinuedFraction(a, b, x) / a;
  return 1 - front * betaContinuedFraction(b, a, 1 - x) / b;
}

}  // namespace

std::vector<double> finiteValues(std::span<const double> v) {
  std::vector<double> out;
  out.reserve(v.size());
  for (double x : v)
    if (std::isfinite(x)) out.push_back(x);
  return out;
}

double nearestRankQuantile(std::vector<double> v, double q) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const double index = std::floor(q * static_cast<double>(v.size() - 1) + 0.5);
  return v[static_cast<std::size_t>(std::clamp(index, 0.0, static_cast<double>(v.size() - 1)))];
}

double median(std::vector<double> v) {
  if (v.empty()) return kNaN;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 == 1 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

double studentTCdf(double t, double dof) {
  // P(|T| > |t|) = I_{ν/(ν + t²)}(ν/2, 1/2).
  const double tail = 0.5 * incompleteBeta(dof / (dof + t * t), 0.5 * dof, 0.5);
  return t > 0 ? 1 - tail : tail;
}

double studentTQuantile(double p, double dof) {
  if (!(p > 0 && p < 1) || !(dof > 0)) return kNaN;
  // The distribution is symmetric: search the upper half, q(p) = −q(1 − p).
  const double upper = p < 0.5 ? 1 - p : p;
  double lo = 0, hi = 1;
  while (studentTCdf(hi, dof) < upper && hi < 1e300) hi *= 2;
  for (int i = 0; i < 2000 && hi - lo > 1e-12 * hi; ++i) {
    const double mid = 0.5 * (lo + hi);
    (studentTCdf(mid, dof) < upper ? lo : hi) = mid;
  }
  const double q = 0.5 * (lo + hi);
  return p < 0.5 ? -q : q;
}

double normalCdf(double z) { return 0.5 * std::erfc(-z / std::numbers::sqrt2); }

Estimate meanWithInterval(std::span<const double> v, double level) {
  Estimate e;
  e.n = v.size();
  if (v.empty()) return {kNaN, kNaN, kNaN, 0};
  double sum = 0;
  for (double x : v) sum += x;
  const auto n = static_cast<double>(v.size());
  e.value = sum / n;
  if (v.size() < 2) {
    e.lower = e.upper = kNaN;
    return e;
  }
  double ss = 0;
  for (double x : v) ss += (x - e.value) * (x - e.value);
  const double half =
      studentTQuantile(0.5 * (1 + level), n - 1) * std::sqrt(ss / (n - 1)) / std::sqrt(n);
  e.lower = e.value - half;
  e.upper = e.value + half;
  return e;
}

Estimate medianWithInterval(std::span<const double> v, double level) {
  std::vector<double> sorted(v.begin(), v.end());
  std::sort(sorted.begin(), sorted.end());
  Estimate e{median(sorted), kNaN, kNaN, sorted.size()};
  const std::size_t n = sorted.size();
  const double alpha_half = 0.5 * (1 - level);
  // Binomial(n, 1/2) probabilities from log C(n, i) − n log 2.
  const double log_c0 = std::lgamma(static_cast<double>(n) + 1);
  double below = 0;  // P(B < j)
  std::size_t j = 0;
  for (std::size_t i = 0; i < n / 2; ++i) {
    const auto di = static_cast<double>(i);
    below += std::exp(log_c0 - std::lgamma(di + 1) - std::lgamma(static_cast<double>(n) - di + 1) -
                      static_cast<double>(n) * std::numbers::ln2);
    if (below > alpha_half) break;
    j = i + 1;  // P(B < i + 1) ≤ α/2
  }
  if (j >= 1) {
    e.lower = sorted[j - 1];
    e.upper = sorted[n - j];
  }
  return e;
}

double SignedRankTest::p_value() const { return std::isnan(p_exact) ? p_normal : p_exact; }

SignedRankTest wilcoxonSignedRank(std::span<const double> differences) {
  SignedRankTest test;
  std::vector<double> d;
  for (double x : differences) {
    if (x == 0) {
      ++test.zeros;
    } else {
      d.push_back(x);
    }
  }
  std::sort(d.begin(), d.end(), [](double a, double b) { return std::abs(a) < std::abs(b); });
  const std::size_t n = d.size();
  test.n = n;
  // Doubled mid-ranks are integers: positions i..j (1-based) share rank (i + j) / 2.
  std::vector<long> rank2(n);
  double tie_sum = 0;  // Σ (t³ − t) over the tie groups
  long w2_plus = 0;
  for (std::size_t i = 0; i < n;) {
    std::size_t j = i;
    while (j + 1 < n && std::abs(d[j + 1]) == std::abs(d[i])) ++j;
    const auto t = static_cast<double>(j - i + 1);
    tie_sum += t * t * t - t;
    for (std::size_t k = i; k <= j; ++k) {
      rank2[k] = static_cast<long>(i + 1 + j + 1);
      if (d[k] > 0) w2_plus += rank2[k];
    }
    i = j + 1;
  }
  test.w_plus = 0.5 * static_cast<double>(w2_plus);
  if (n == 0) {
    test.p_exact = 1;
    return test;
  }
  const auto dn = static_cast<double>(n);
  const double mean = dn * (dn + 1) / 4;
  const double variance = dn * (dn + 1) * (2 * dn + 1) / 24 - tie_sum / 48;
  test.z = variance > 0 ? (test.w_plus - mean) / std::sqrt(variance) : 0;
  test.p_normal = std::min(1.0, 2 * normalCdf(-std::abs(test.z)));
  if (n > kSignedRankExactMax) {
    test.p_exact = kNaN;
    return test;
  }
  // Under H0 each rank is positive with probability 1/2, independently: the distribution of
  // 2 W+ by adding one rank at a time (in place, from the top, so p[s − r] is still the old).
  long total2 = 0;
  for (long r : rank2) total2 += r;
  std::vector<double> p(static_cast<std::size_t>(total2) + 1, 0.0);
  p[0] = 1;
  long reach = 0;
  for (long r : rank2) {
    reach += r;
    for (long s = reach; s >= 0; --s) {
      const auto us = static_cast<std::size_t>(s);
      p[us] = 0.5 * p[us] + (s >= r ? 0.5 * p[us - static_cast<std::size_t>(r)] : 0.0);
    }
  }
  double lower = 0, upper = 0;
  for (long s = 0; s <= total2; ++s) {
    if (s <= w2_plus) lower += p[static_cast<std::size_t>(s)];
    if (s >= w2_plus) upper += p[static_cast<std::size_t>(s)];
  }
  test.p_exact = std::min(1.0, 2 * std::min(lower, upper));
  return test;
}

}  // namespace nadc
