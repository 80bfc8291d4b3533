#include "nadc/robot/plant_engine.hpp"

namespace nadc {

// NOLINTNEXTLINE(modernize-pass-by-value): fixed-size Eigen vector, by reference
AnalyticPlant::AnalyticPlant(const RobotParams& params, const PlantState& initial, double substep_s)
    : params_(params),
      dynamics_(RobotDynamics::from(params)),
      state_(initial),
      substep_s_(substep_s) {}

void AnalyticPlant::advance(const Vec2& tau_Nm, double T_s) {
  state_ = integrateInterval(params_, dynamics_, state_, tau_Nm, T_s, substep_s_);
}

void AnalyticPlant::apply(const DisturbanceEvent& /*event*/, const RobotParams& after) {
  params_ = after;
  dynamics_ = RobotDynamics::from(after);
}

}  // namespace nadc
