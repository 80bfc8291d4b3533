#include "nadc/health/period_stats.hpp"

#include <algorithm>
#include <cmath>

namespace nadc {

void PeriodFilter::add(double t_s) {
  ++count_;
  if (count_ == 1) {
    last_t_s_ = t_s;
    return;
  }
  const double dt = t_s - last_t_s_;
  last_t_s_ = t_s;
  if (count_ == 2) {  // the first period initialises the filter
    period_s_ = dt;
    return;
  }
  const double deviation = dt - period_s_;
  period_s_ += alpha_ * deviation;
  variance_s2_ += alpha_ * (deviation * deviation - variance_s2_);
}

double PeriodFilter::jitterS() const { return std::sqrt(std::max(variance_s2_, 0.0)); }

void PeriodWindow::add(double t_s) {
  ++arrivals_;
  if (has_last_) {
    const double dt = t_s - last_t_s_;
    ++n_;
    const double delta = dt - mean_;
    mean_ += delta / static_cast<double>(n_);
    m2_ += delta * (dt - mean_);
    min_ = n_ == 1 ? dt : std::min(min_, dt);
    max_ = n_ == 1 ? dt : std::max(max_, dt);
  }
  has_last_ = true;
  last_t_s_ = t_s;
}

void PeriodWindow::reset() {
  arrivals_ = 0;
  n_ = 0;
  mean_ = m2_ = min_ = max_ = 0;
}

double PeriodWindow::stddevS() const {
  return n_ > 1 ? std::sqrt(m2_ / static_cast<double>(n_ - 1)) : 0.0;
}

}  // namespace nadc
