#pragma once
// What nadc needs of an MJCF robot, checked once on load (README.md "A user's robot"): the
// chassis body whose origin is P_o on a free joint, the two wheel hinges, a torque motor on
// each, finite and positive masses. A model that breaks it is refused with every reason.
#include <array>
#include <stdexcept>
#include <string>

struct mjModel_;

namespace nadc::mujoco {

/// An MJCF robot that does not load or breaks the contract; the message says what is wrong.
class MujocoModelError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Where the contract's parts live in mjModel's arrays.
struct RobotIndices {
  int chassis_body{-1};
  int root_qpos{-1};  ///< the free joint: x y z, quaternion w x y z
  int root_dof{-1};   ///< the free joint: linear velocity (world), angular velocity (body)
  std::array<int, 2> wheel_qpos{-1, -1};  ///< right, left
  std::array<int, 2> wheel_dof{-1, -1};
  std::array<int, 2> motor{-1, -1};
};

/// The contract's parts; throws MujocoModelError listing every violation ("source: …").
/// A motor's control range must hold ±torque_limit_Nm (the plant reports what it applies).
RobotIndices checkContract(const mjModel_& model, double torque_limit_Nm,
                           const std::string& source);

}  // namespace nadc::mujoco
