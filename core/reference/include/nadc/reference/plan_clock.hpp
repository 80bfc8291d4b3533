#pragma once
// The plan's clock of one robot in realtime: reference j is the plan at t = j T − offset. While
// the plant brakes (RobotState.braked_intervals grows: a stale command, an E-stop), the robot
// coasts and the plan would run on without it; so on each braked state the clock is set to the
// plan time whose position is nearest the robot's, searched from where the braking began and
// never backwards. When commands come back the reference goes on from where the robot is,
// instead of a plan that ran on (which the robot chased at saturated torque) or one held where
// it stopped (which it would have to back up to, after coasting past it).
#include <cstdint>
#include <optional>

#include "nadc/base/types.hpp"
#include "nadc/reference/active_plan.hpp"

namespace nadc {

/// [s] The plan time in [from_s, to_s], sampled every step_s from from_s (to_s included), whose
/// reference position is nearest `position_m` (the earliest of equals).
double nearestPlanTime_s(const ActivePlan& plan, const Vec2& position_m, double from_s, double to_s,
                         double step_s);

class PlanClock {
 public:
  /// [s] how far past the clock's own time a braked robot is looked for on its plan
  static constexpr double kRejoinAhead_s = 1.0;

  /// [s] the plan time of reference index j: exactly j·T (a double product) until a stop.
  double time_s(long j, double T_s) const { return static_cast<double>(j) * T_s - offset_s_; }

  /// State k: the plant's braked-interval count and the robot's measured position.
  void onState(long k, std::uint64_t braked_intervals, const Vec2& position_m,
               const ActivePlan& plan, double T_s);
  /// A new plant run (its counters start again): j·T again.
  void reset() { *this = PlanClock(); }

  double offset_s() const { return offset_s_; }       ///< [s] plan time behind run time
  std::uint64_t rejoins() const { return rejoins_; }  ///< braked states that set the clock

 private:
  double offset_s_{0};
  std::uint64_t braked_seen_{0};
  std::optional<double> floor_s_;  ///< the last rejoin time while the robot stays braked
  std::uint64_t rejoins_{0};
};

}  // namespace nadc
