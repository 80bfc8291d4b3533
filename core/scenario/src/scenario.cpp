#include "nadc/scenario/scenario.hpp"

#include <cmath>
#include <stdexcept>

#include "nadc/base/random.hpp"
#include "nadc/scenario/scenario_keys.hpp"

namespace nadc {
Scenario::Scenario() { applyScenarioDefaults(*this); }

std::vector<std::string> Scenario::validate() const { return scenarioViolations(*this); }

long Scenario::steps() const {
  return static_cast<long>(std::llround(timing.duration_s / timing.T_s));
}

ControllerConfig controllerConfig(const Scenario& s, ControllerKind kind) {
  ControllerConfig c;
  c.kind = kind;
  c.kinematic = s.kinematic;
  c.kd = s.kd;
  c.law = s.law;
  c.caution_rho_max = s.caution_rho_max;
  c.T_s = s.timing.T_s;
  c.torque_limit_Nm = s.torque_limit_Nm;
  c.nominal = s.robot;
  c.rbf = s.rbf;
  c.kalman = s.kalman;
  c.init = s.init;
  c.project_gain = s.project_gain;
  c.gain_margin = s.gain_margin;
  if (s.deterministic) {
    c.init.zero_network = true;
    c.init.fixed_gain = true;
    c.init.g1_0 = 1.0;
    c.init.g2_0 = 0.0;
  }
  return c;
}

CommandGateConfig commandGateConfig(const Scenario& s) {
  CommandGateConfig c = s.gate;
  c.deadline_s = s.timing.deadline_s;
  return c;
}

RobotSimulatorConfig simulatorConfig(const Scenario& s) {
  RobotSimulatorConfig c;
  c.params = s.robot;
  c.disturbances = s.disturbances;
  c.noise = s.noise;
  if (s.deterministic) c.noise.enabled = false;
  c.T_s = s.timing.T_s;
  c.substep_s = s.timing.substep_s;
  c.torque_limit_Nm = s.torque_limit_Nm;
  return c;
}

std::unique_ptr<PlantEngine> analyticPlantEngine(const Scenario& s, std::uint32_t robot_id) {
  if (s.plant.kind != PlantEngineKind::kModel)
    throw std::invalid_argument(
        "plant.engine = " + *getScenarioValue(s, "plant.engine") +
        ": not the analytic model, and this program runs no other engine (makePlantEngine does)");
  return std::make_unique<AnalyticPlant>(s.robot, initialPlantState(s, robot_id),
                                         s.timing.substep_s);
}

TrajectoryConfig trajectoryForRobot(const Scenario& s, std::uint32_t robot_id) {
  TrajectoryConfig t = s.trajectory;
  const double index = robot_id > 0 ? static_cast<double>(robot_id - 1) : 0.0;
  t.origin_x_m += index * s.fleet.spacing_x_m;
  t.origin_y_m += index * s.fleet.spacing_y_m;
  return t;
}

PlantState initialPlantState(const Scenario& s, std::uint32_t robot_id) {
  const ReferencePoint r0 = sampleTrajectory(trajectoryForRobot(s, robot_id), 0.0);
  PlantState x = PlantState::Zero();
  x(0) = r0.pose(0) + s.start.dx_m;
  x(1) = r0.pose(1) + s.start.dy_m;
  x(2) = r0.pose(2) + s.start.dphi_rad;
  return x;
}

std::uint64_t noiseSeed(const Scenario& s, std::uint32_t robot_id) {
  return streamSeed(s.seed, RngStream::kMeasurementNoise, robot_id);
}
std::uint64_t weightSeed(const Scenario& s, std::uint32_t robot_id) {
  return streamSeed(s.seed, RngStream::kInitialWeights, robot_id);
}

}  // namespace nadc
