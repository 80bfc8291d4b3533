#include "nadc/reference/active_plan.hpp"

#include <algorithm>

namespace nadc {

std::optional<ActivePlan> ActivePlan::joined(const ActivePlan& previous, double switch_s,
                                             std::uint32_t id, PlanCurve curve,
                                             const JoinLimits& limits, std::string& why) {
  const MotionState from = motionOf([&](double t) { return previous.at(t); }, switch_s);
  JoinLimits raised = limits;
  raised.speed_mps = std::max(limits.speed_mps, previous.speedLimit_mps());
  auto join = planJoin(from, curve, raised, why);
  if (!join) return std::nullopt;
  return ActivePlan(id, std::move(curve), switch_s, std::move(*join), raised.speed_mps);
}

ReferencePoint ActivePlan::at(double t_s) const {
  if (!join_) return sampleCurve(curve_, id_ == 0 ? t_s : t_s - start_s_);
  const double local_s = t_s - start_s_;
  const double D = join_->duration_s();
  if (local_s < D) return join_->sample(local_s);
  ReferencePoint r = sampleCurve(curve_, join_->curve_time_s + (local_s - D));
  r.pose(2) += join_->heading_offset_rad;
  return r;
}

}  // namespace nadc
