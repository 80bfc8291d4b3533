#pragma once
// The scenario's robot as an MJCF document (plant_sim/mujoco/README.md "The generated robot"),
// the names every MJCF robot must use (the contract a user's model is checked against), and
// the physics step.
#include <string>

#include "nadc/robot/plant_engine.hpp"
#include "nadc/robot/robot_params.hpp"

namespace nadc::mujoco {

/// The contract of an MJCF robot (README.md "A user's robot").
inline constexpr const char* kChassisBody = "chassis";  ///< origin P_o; a free joint to the world
inline constexpr const char* kWheelJoint[2] = {"wheel_right", "wheel_left"};  ///< hinges
inline constexpr const char* kMotor[2] = {"motor_right", "motor_left"};       ///< torque on them

/// The physics step: the sampling interval T split into equal steps no longer than
/// `longest_s` (timing.substep_s), as the analytic plant splits it into RK4 substeps.
double physicsStep(double T_s, double longest_s);

/// MJCF of the robot: chassis (m_c, I_c at d ahead of P_o), two wheels (m_w, I_w, I_m at ±b)
/// on hinges damped by the wheels' viscous friction, torque motors limited to ±torque_limit,
/// 1 or 2 ball casters, a floor; contact friction and softness from `plant`.
std::string robotMjcf(const RobotParams& robot, const PlantEngineConfig& plant,
                      double torque_limit_Nm, double timestep_s);

}  // namespace nadc::mujoco
