#include "nadc/mujoco/plant_engine_factory.hpp"

#include <filesystem>
#include <fstream>

#include "nadc/base/format_number.hpp"
#include "nadc/mujoco/robot_mjcf.hpp"

namespace nadc::mujoco {

MujocoPlantOptions mujocoOptions(const Scenario& s) {
  MujocoPlantOptions o;
  o.timestep_s = physicsStep(s.timing.T_s, s.timing.substep_s);
  o.torque_limit_Nm = s.torque_limit_Nm;
  if (s.plant.mjcf_path.empty())
    o.platform_damping = {s.robot.friction[0], s.robot.friction[1], s.robot.friction[2]};
  return o;
}

MjcfSource plantMjcf(const Scenario& s) {
  if (!s.plant.mjcf_path.empty()) return MjcfSource::file(s.plant.mjcf_path);
  return MjcfSource::text(robotMjcf(s.robot, s.plant, s.torque_limit_Nm,
                                    physicsStep(s.timing.T_s, s.timing.substep_s)));
}

std::unique_ptr<PlantEngine> makePlantEngine(const Scenario& s, std::uint32_t robot_id) {
  if (s.plant.kind == PlantEngineKind::kModel) return analyticPlantEngine(s, robot_id);
  const MujocoPlantOptions options = mujocoOptions(s);
  // MuJoCo's soft contacts are stable only with a time constant of two steps or more (it
  // would silently clamp a shorter one).
  if (s.plant.mjcf_path.empty() && s.plant.contact_time_constant_s < 2.0 * options.timestep_s)
    throw MujocoModelError(
        "plant.contact_time_constant_s = " + formatNumber(s.plant.contact_time_constant_s) +
        ": must be >= 2 physics steps (2 * " + formatNumber(options.timestep_s) +
        " s, timing.substep_s)");
  return std::make_unique<MujocoPlant>(plantMjcf(s), options, initialPlantState(s, robot_id));
}

std::string writePlantModel(const Scenario& s, const std::string& dir) {
  if (s.plant.kind != PlantEngineKind::kMujoco) return "";
  std::filesystem::create_directories(dir);
  const std::string out = (std::filesystem::path(dir) / "robot.xml").string();
  const MjcfSource source = plantMjcf(s);
  if (!source.path.empty()) {
    std::filesystem::copy_file(source.path, out, std::filesystem::copy_options::overwrite_existing);
    return out;
  }
  std::ofstream file(out);
  file << source.xml;
  if (!file) throw std::runtime_error("cannot write " + out);
  return out;
}

}  // namespace nadc::mujoco
