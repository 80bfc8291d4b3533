#pragma once
// Every parameter of a run. Each field is a scenario key of the schema (scenario_keys.cpp),
// which declares its default (docs/MODEL.md's "default scenario", the paper's), unit and range.
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "nadc/control/dynamic_controller.hpp"
#include "nadc/health/command_gate.hpp"
#include "nadc/health/health_rules.hpp"
#include "nadc/reference/trajectory.hpp"
#include "nadc/robot/robot_simulator.hpp"

namespace nadc {

enum class TimingMode { kLockstep, kRealtime };

struct StartOffset {
  double dx_m{};      ///< p_0 − p_r(0), x [m]
  double dy_m{};      ///< [m]
  double dphi_rad{};  ///< [rad]
};

struct TimingConfig {
  double T_s{};         ///< [s] sampling interval
  double substep_s{};   ///< [s] plant RK4 substep
  double duration_s{};  ///< [s] run length (N = duration / T samples after k = 0)
  TimingMode mode{};
  double deadline_s{};  ///< [s] realtime: a command older than this is not applied
};

struct FleetConfig {
  double spacing_x_m{};  ///< [m] robot i's trajectory is translated by (i−1)·spacing in x
  double spacing_y_m{};  ///< [m]
};

struct DiagnosticsConfig {
  /// The controller publishes EstimatorDiagnostics k of a robot for k mod n = 0 only.
  long every_n_steps{};
};

struct Scenario {
  /// Every key at the schema's default (the paper scenario).
  Scenario();

  RobotParams robot{};        ///< the true robot at t = 0, and the model of (32)
  PlantEngineConfig plant{};  ///< which engine runs the robot (keys plant.*)
  DisturbanceSchedule disturbances{};
  MeasurementNoise noise{};
  TrajectoryConfig trajectory{};
  StartOffset start{};
  KinematicGains kinematic{};
  double kd{};               ///< (32)/(34), |kd| < 1
  double torque_limit_Nm{};  ///< [N·m]
  ControlLaw law{};          ///< the adaptive law: (34) or cautious
  double caution_rho_max{};  ///< cautious law: its largest var(ĝ1 ± ĝ2)/(ĝ1 ± ĝ2)²
  RbfGridConfig rbf{};
  KalmanTunerConfig kalman{};
  EstimatorInit init{};
  bool project_gain{};
  double gain_margin{};  ///< [N·m·s/rad]
  TimingConfig timing{};
  FleetConfig fleet{};
  std::uint64_t seed{};
  bool deterministic{};             ///< docs/MODEL.md "Deterministic mode"
  HealthConfig health{};            ///< nadc-monitor rules (keys health.*)
  DiagnosticsConfig diagnostics{};  ///< what the controller publishes of its estimator
  CommandGateConfig
      gate{};  ///< the plant's command gate (keys gate.*; deadline: timing.deadline_s)

  /// Every violated range and cross-key rule of the schema, one message each naming the key
  /// and the value; empty if valid.
  std::vector<std::string> validate() const;
  /// Number of sampling intervals N (rows k = 0 … N).
  long steps() const;
};

/// The default (paper) scenario.
inline Scenario paperScenario() { return Scenario{}; }

/// The controller of a scenario (deterministic mode: ŵ1 = ŵ2 = 0, Ĝ_0 = I).
ControllerConfig controllerConfig(const Scenario& scenario, ControllerKind kind);
/// The plant's command gate of a scenario (its deadline is timing.deadline_s).
CommandGateConfig commandGateConfig(const Scenario& scenario);
/// The simulated robot of a scenario (deterministic mode: no measurement noise).
RobotSimulatorConfig simulatorConfig(const Scenario& scenario);
/// Makes robot i's plant engine at initialPlantState(scenario, i). The one function that
/// knows every engine is makePlantEngine (plant_sim/mujoco/plant_engine_factory.hpp).
using PlantEngineFactory =
    std::function<std::unique_ptr<PlantEngine>(const Scenario&, std::uint32_t robot_id)>;
/// The analytic engine (plant.engine = model); throws std::invalid_argument naming the key
/// for any other engine (the core has no other).
std::unique_ptr<PlantEngine> analyticPlantEngine(const Scenario& scenario, std::uint32_t robot_id);
/// Robot i's trajectory (translated by the fleet spacing; robot ids start at 1).
TrajectoryConfig trajectoryForRobot(const Scenario& scenario, std::uint32_t robot_id);
/// Robot i's initial plant state: p_r(0) + start offset, at rest.
PlantState initialPlantState(const Scenario& scenario, std::uint32_t robot_id);
/// Seeds of robot i's random streams.
std::uint64_t noiseSeed(const Scenario& scenario, std::uint32_t robot_id);
std::uint64_t weightSeed(const Scenario& scenario, std::uint32_t robot_id);

}  // namespace nadc
