#pragma once
// The one place that knows every plant engine: plant.engine selects the analytic model
// (core) or MuJoCo (this library). `nadc sim`, `nadc-plant` and `nadc up` make their robots
// here; everything downstream sees only RobotSimulator.
#include <cstdint>
#include <memory>
#include <string>

#include "nadc/mujoco/mujoco_plant.hpp"
#include "nadc/scenario/scenario.hpp"

namespace nadc::mujoco {

/// Robot `robot_id`'s engine at initialPlantState(scenario, robot_id). Throws
/// MujocoModelError when the MuJoCo robot does not load or breaks the contract, or a plant.*
/// key does not fit the physics step.
std::unique_ptr<PlantEngine> makePlantEngine(const Scenario& scenario, std::uint32_t robot_id);

/// The MuJoCo options of a scenario (physics step from timing.*, the torque limit, the
/// platform friction for the generated robot).
MujocoPlantOptions mujocoOptions(const Scenario& scenario);
/// The MJCF the MuJoCo engine runs: plant.mjcf, or the robot generated from robot.*.
MjcfSource plantMjcf(const Scenario& scenario);

/// With plant.engine = mujoco, writes the MJCF it runs to DIR/robot.xml (a user's file is
/// copied) and returns that path; otherwise writes nothing and returns "". Throws on failure.
std::string writePlantModel(const Scenario& scenario, const std::string& dir);

}  // namespace nadc::mujoco
