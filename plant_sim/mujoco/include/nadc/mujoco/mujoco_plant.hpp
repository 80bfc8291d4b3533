#pragma once
// The robot in MuJoCo as a plant engine (nadc/robot/plant_engine.hpp): an MJCF robot that
// keeps the contract (mjcf_contract.hpp) stepped at a fixed physics step under the held wheel
// torques; its state is P_o's pose and the wheel joints' angles and velocities. A payload is
// mass added to the chassis at its offset (mass, centre of mass, inertia, then mj_setConst);
// the friction fault multiplies the wheel joint's damping.
#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <utility>

#include "nadc/mujoco/mjcf_contract.hpp"
#include "nadc/robot/plant_engine.hpp"

struct mjModel_;
struct mjData_;

namespace nadc::mujoco {

struct MujocoPlantOptions {
  double timestep_s{0.001};    ///< [s] physics step (physicsStep of robot_mjcf.hpp)
  double torque_limit_Nm{50};  ///< [N m] the controller's limit the motors must hold
  /// Viscous friction on the chassis's free-joint dofs x, y [N s/m] and yaw [N m s]
  /// (robot.friction_x/_y/_phi, F_c of (1)); none for a user's model.
  std::optional<std::array<double, 3>> platform_damping;
  double settle_s{1.0};  ///< [s] of physics at rest before t = 0 (the contacts settle)
};

/// An MJCF document: a file (its meshes and includes load relative to it) or text.
struct MjcfSource {
  static MjcfSource file(std::string path) { return {std::move(path), {}}; }
  static MjcfSource text(std::string xml) { return {{}, std::move(xml)}; }
  std::string path;  ///< when not empty, the file
  std::string xml;   ///< otherwise this text
  std::string name() const { return path.empty() ? "the generated robot" : path; }
};

class MujocoPlant final : public PlantEngine {
 public:
  /// Loads the MJCF and places the robot at `initial` (pose and wheel angles; at rest);
  /// throws MujocoModelError if it does not load or breaks the contract.
  MujocoPlant(const MjcfSource& mjcf, const MujocoPlantOptions& options, const PlantState& initial);
  ~MujocoPlant() override;
  MujocoPlant(const MujocoPlant&) = delete;
  MujocoPlant& operator=(const MujocoPlant&) = delete;

  void advance(const Vec2& tau_Nm, double T_s) override;
  void apply(const DisturbanceEvent& event, const RobotParams& after) override;
  const PlantState& state() const override { return state_; }

  const mjModel_& model() const { return *model_; }
  const mjData_& data() const { return *data_; }
  const RobotIndices& indices() const { return ix_; }
  /// Physics steps whose state MuJoCo found not finite (it then resets; the state here is NaN).
  std::uint64_t badSteps() const { return bad_steps_; }

 private:
  void addPayload(const Payload& payload);
  void readState();

  struct ModelDeleter {
    void operator()(mjModel_* m) const;
  };
  struct DataDeleter {
    void operator()(mjData_* d) const;
  };
  std::unique_ptr<mjModel_, ModelDeleter> model_;
  std::unique_ptr<mjData_, DataDeleter> data_;
  std::unique_ptr<mjData_, DataDeleter> scratch_;  ///< for mj_setConst (it overwrites qpos)
  RobotIndices ix_;
  PlantState state_;
  std::uint64_t bad_steps_{0};
};

}  // namespace nadc::mujoco
