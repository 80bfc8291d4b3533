#pragma once
// The closed loop in one process: robot simulator, planner and controller stepped in order.
#include <cstdint>
#include <vector>

#include "nadc/control/dynamic_controller.hpp"
#include "nadc/record/trace.hpp"
#include "nadc/reference/trajectory.hpp"
#include "nadc/robot/robot_simulator.hpp"
#include "nadc/scenario/scenario.hpp"

namespace nadc {

/// One trace row from what a step saw and did (shared by the in-process run and the
/// recorder of a DDS run, so both write the same numbers).
TraceRow makeTraceRow(long k, double t_s, const PlantState& true_state,
                      const ReferencePoint& ref_now, const ControllerOutput& out,
                      const Vec2& tau_applied_Nm, const RobotParams& nominal);
/// What a DDS run knows of a step whose EstimatorDiagnostics it has not (decimated by
/// diagnostics.every_n_steps, or lost): every field but the torques NaN, so its trace row's
/// estimator columns are empty points of the plots, not counted by computeMetrics.
ControllerOutput withoutDiagnostics();

/// The closed loop without its controller: robot simulator and trajectory of one robot,
/// stepped with a controller and state the caller owns (so a test can swap them mid-run).
class ClosedLoop {
 public:
  /// The robot runs in the engine make_plant makes (the analytic one by default).
  ClosedLoop(const Scenario& scenario, std::uint32_t robot_id,
             const PlantEngineFactory& make_plant = analyticPlantEngine);

  /// Step k: sample, control, advance (the last step, k = N, does not advance); its trace row.
  TraceRow step(const DynamicController& controller, ControllerState& state);
  long k() const { return k_; }  ///< the next step
  /// The controller's output of the last step (what its EstimatorDiagnostics would carry).
  const ControllerOutput& lastOutput() const { return last_out_; }
  bool done() const { return k_ > steps_; }

 private:
  RobotParams nominal_;
  TrajectoryConfig trajectory_;
  RobotSimulator robot_;
  double T_s_;
  long steps_;
  long k_{0};
  ReferencePoint ref_now_;
  ControllerOutput last_out_{};
};

/// Runs robot `robot_id` of the scenario with the given controller, the robot in the engine
/// make_plant makes; rows k = 0 … N.
std::vector<TraceRow> simulate(const Scenario& scenario, ControllerKind kind,
                               std::uint32_t robot_id = 1,
                               const PlantEngineFactory& make_plant = analyticPlantEngine);

}  // namespace nadc
