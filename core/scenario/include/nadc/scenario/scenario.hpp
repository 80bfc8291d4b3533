#pragma once
// Every parameter of a run. Defaults are docs/MODEL.md's "default scenario" (the paper's).
#include <cstdint>
#include <string>
#include <vector>

#include "nadc/control/dynamic_controller.hpp"
#include "nadc/health/health_rules.hpp"
#include "nadc/reference/trajectory.hpp"
#include "nadc/robot/robot_simulator.hpp"

namespace nadc {

enum class TimingMode { kLockstep, kRealtime };

struct StartOffset {
  double dx_m{-0.2};      ///< p_0 − p_r(0), x [m]
  double dy_m{0.2};       ///< [m]
  double dphi_rad{-0.1};  ///< [rad]
};

struct TimingConfig {
  double T_s{0.05};          ///< [s] sampling interval
  double substep_s{0.001};   ///< [s] plant RK4 substep
  double duration_s{180.0};  ///< [s] run length (N = duration / T samples after k = 0)
  TimingMode mode{TimingMode::kLockstep};
  double deadline_s{0.1};  ///< [s] realtime: a command older than this is not applied
};

struct FleetConfig {
  double spacing_x_m{10.0};  ///< [m] robot i's trajectory is translated by i·spacing in x
  double spacing_y_m{0.0};   ///< [m]
};

struct Scenario {
  RobotParams robot{};  ///< the true robot at t = 0, and the model of (32)
  DisturbanceSchedule disturbances{};
  MeasurementNoise noise{};
  TrajectoryConfig trajectory{};
  StartOffset start{};
  KinematicGains kinematic{};
  double kd{0.5};                ///< (32)/(34), |kd| < 1
  double torque_limit_Nm{50.0};  ///< [N·m]
  RbfGridConfig rbf{};
  KalmanTunerConfig kalman{};
  EstimatorInit init{};
  bool project_gain{false};
  double gain_margin{0.1};
  TimingConfig timing{};
  FleetConfig fleet{};
  std::uint64_t seed{1};
  bool deterministic{false};  ///< docs/MODEL.md "Deterministic mode"
  HealthConfig health{};      ///< nadc-monitor rules (keys health.*)

  /// Every violated range, one message each naming the key and the value; empty if valid.
  std::vector<std::string> validate() const;
  /// Number of sampling intervals N (rows k = 0 … N).
  long steps() const;
};

/// The default (paper) scenario.
inline Scenario paperScenario() { return Scenario{}; }

/// The controller of a scenario (deterministic mode: ŵ1 = ŵ2 = 0, Ĝ_0 = I).
ControllerConfig controllerConfig(const Scenario& scenario, ControllerKind kind);
/// The simulated robot of a scenario (deterministic mode: no measurement noise).
RobotSimulatorConfig simulatorConfig(const Scenario& scenario);
/// Robot i's trajectory (translated by the fleet spacing; robot ids start at 1).
TrajectoryConfig trajectoryForRobot(const Scenario& scenario, std::uint32_t robot_id);
/// Robot i's initial plant state: p_r(0) + start offset, at rest.
PlantState initialPlantState(const Scenario& scenario, std::uint32_t robot_id);
/// Seeds of robot i's random streams.
std::uint64_t noiseSeed(const Scenario& scenario, std::uint32_t robot_id);
std::uint64_t weightSeed(const Scenario& scenario, std::uint32_t robot_id);

}  // namespace nadc
