#pragma once
// Rate and period jitter of a stream of arrival times (seconds on any monotonic clock, given
// by the caller): a filtered estimate for live monitoring, and window statistics for `nadc hz`.
#include <cstdint>

namespace nadc {

/// Filtered period and jitter: p ← p + α (Δt − p), j² ← j² + α ((Δt − p)² − j²), α fixed.
class PeriodFilter {
 public:
  explicit PeriodFilter(double alpha = 0.05) : alpha_(alpha) {}
  void add(double t_s);
  double periodS() const { return period_s_; }
  double rateHz() const { return period_s_ > 0 ? 1.0 / period_s_ : 0.0; }
  double jitterS() const;  ///< filtered standard deviation of the period [s]
  std::uint64_t count() const { return count_; }

 private:
  double alpha_;
  double last_t_s_{0};
  double period_s_{0};
  double variance_s2_{0};
  std::uint64_t count_{0};
};

/// Periods between arrivals since the last reset(): count, mean, standard deviation, min, max
/// (Welford's update, so a long window loses no precision).
class PeriodWindow {
 public:
  void add(double t_s);
  void reset();  ///< starts a new window (the next period is measured from the last arrival)
  std::uint64_t arrivals() const { return arrivals_; }
  std::uint64_t periods() const { return n_; }
  double meanS() const { return mean_; }
  double rateHz() const { return mean_ > 0 ? 1.0 / mean_ : 0.0; }
  double stddevS() const;
  double minS() const { return min_; }
  double maxS() const { return max_; }

 private:
  bool has_last_{false};
  double last_t_s_{0};
  std::uint64_t arrivals_{0};
  std::uint64_t n_{0};
  double mean_{0}, m2_{0}, min_{0}, max_{0};
};

}  // namespace nadc
