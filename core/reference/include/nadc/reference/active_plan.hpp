#pragma once
// The plan a planner follows: plan 0 is the scenario's curve at run time; plan n > 0 starts at
// its switch time with the join from where the previous reference was (plan_transition.hpp),
// then follows its curve from the join's end, so the reference never jumps.
#include <cstdint>
#include <optional>
#include <string>

#include "nadc/reference/plan_spec.hpp"
#include "nadc/reference/plan_transition.hpp"

namespace nadc {

class ActivePlan {
 public:
  /// Plan 0: `curve` at the run's own time (exactly the in-process loop's expression).
  explicit ActivePlan(const TrajectoryConfig& curve)
      : curve_(curve), speed_limit_mps_(curve.speed_mps) {}

  /// Plan `id` replacing `previous` at run time switch_s: the join from previous.at(switch_s)
  /// onto `curve` within `limits` (its speed limit raised to the previous plan's: the join may
  /// keep the speed the robot had), or std::nullopt with the reason in `why`.
  static std::optional<ActivePlan> joined(const ActivePlan& previous, double switch_s,
                                          std::uint32_t id, PlanCurve curve,
                                          const JoinLimits& limits, std::string& why);

  /// The reference at run time t_s.
  ReferencePoint at(double t_s) const;

  std::uint32_t id() const { return id_; }
  double start_s() const { return start_s_; }
  /// [m/s] no reference of this plan is faster: plan 0 its curve's (peak) speed, plan n its
  /// join's speed limit.
  double speedLimit_mps() const { return speed_limit_mps_; }
  /// [s] the join's duration (0 for plan 0).
  double joinDuration_s() const { return join_ ? join_->duration_s() : 0.0; }
  /// [s] the curve's own time at the join's end (0 for plan 0): after it, at(t) is the curve at
  /// joinCurveTime_s() + (t − start_s − joinDuration_s()), its heading + 2πn.
  double joinCurveTime_s() const { return join_ ? join_->curve_time_s : 0.0; }
  /// A new plant run: the plan (join included) starts again at run time start_s.
  void restartAt(double start_s) { start_s_ = start_s; }

 private:
  ActivePlan(std::uint32_t id, PlanCurve curve, double start_s, Join join, double speed_limit_mps)
      : id_(id),
        curve_(std::move(curve)),
        start_s_(start_s),
        join_(std::move(join)),
        speed_limit_mps_(speed_limit_mps) {}

  std::uint32_t id_{0};
  PlanCurve curve_;
  double start_s_{0};  ///< [s] run time of the switch
  std::optional<Join> join_;
  double speed_limit_mps_{0};
};

}  // namespace nadc
