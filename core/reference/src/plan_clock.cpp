#include "nadc/reference/plan_clock.hpp"

#include <algorithm>
#include <cmath>

namespace nadc {

double nearestPlanTime_s(const ActivePlan& plan, const Vec2& position_m, double from_s, double to_s,
                         double step_s) {
  double best_s = from_s;
  double best_m2 = INFINITY;
  const long n = std::max(0L, std::lround(std::floor((to_s - from_s) / step_s + 1e-9)));
  for (long i = 0; i <= n; ++i) {
    const double t = from_s + static_cast<double>(i) * step_s;
    const Pose p = plan.at(t).pose;
    const double d2 = (p.head<2>() - position_m).squaredNorm();
    if (d2 < best_m2) {
      best_m2 = d2;
      best_s = t;
    }
  }
  return best_s;
}

void PlanClock::onState(long k, std::uint64_t braked_intervals, const Vec2& position_m,
                        const ActivePlan& plan, double T_s) {
  if (braked_intervals <= braked_seen_) {
    // Driven over [t_{k-1}, t_k) (or an older sample): the clock runs; a later stop starts afresh.
    if (braked_intervals == braked_seen_) floor_s_.reset();
    return;
  }
  const std::uint64_t newly = braked_intervals - braked_seen_;
  braked_seen_ = braked_intervals;
  const double now_s = time_s(k, T_s);
  // From the plan time of the last driven step (or the last rejoin of this stop), never before
  // the plan's start.
  const double from_s =
      floor_s_ ? *floor_s_ : std::max(0.0, now_s - static_cast<double>(newly + 1) * T_s);
  const double t = nearestPlanTime_s(plan, position_m, from_s, now_s + kRejoinAhead_s, T_s);
  floor_s_ = t;
  offset_s_ = static_cast<double>(k) * T_s - t;
  ++rejoins_;
}

}  // namespace nadc
