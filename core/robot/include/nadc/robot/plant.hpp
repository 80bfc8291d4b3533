#pragma once
// The continuous-time plant: kinematics (4) and dynamics (6) integrated by fixed-step RK4
// under a zero-order-held torque (docs/MODEL.md "Simulation of the plant").
#include <Eigen/Core>

#include "nadc/base/types.hpp"
#include "nadc/robot/robot_model.hpp"

namespace nadc {

/// Plant state s = [x m, y m, φ rad, θr rad, θl rad, νr rad/s, νl rad/s].
using PlantState = Eigen::Matrix<double, 7, 1>;

inline Pose poseOf(const PlantState& s) { return s.head<3>(); }
inline Vec2 wheelVelocityOf(const PlantState& s) { return s.tail<2>(); }

/// ṡ for a held torque τ [N·m].
PlantState plantDerivative(const RobotParams& params, const RobotDynamics& dyn, const PlantState& s,
                           const Vec2& tau_Nm);

/// One classical RK4 step of length h_s.
PlantState rk4Step(const RobotParams& params, const RobotDynamics& dyn, const PlantState& s,
                   const Vec2& tau_Nm, double h_s);

/// Integrates over one sampling interval of length T_s with RK4 substeps no longer than
/// substep_s (the interval is split into ceil(T/substep) equal substeps).
PlantState integrateInterval(const RobotParams& params, const RobotDynamics& dyn,
                             const PlantState& s, const Vec2& tau_Nm, double T_s, double substep_s);

/// Kinetic energy ½ νᵀ M̄ ν [J] (the reduced system's; decreases under zero torque).
inline double kineticEnergy(const RobotDynamics& dyn, const Vec2& nu_radps) {
  return 0.5 * nu_radps.dot(dyn.mass * nu_radps);
}

}  // namespace nadc
