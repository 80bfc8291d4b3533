#pragma once
// The monitor's health rules replayed on an in-process run: what nadc-monitor would report for
// a robot of the scenario, step by step, with the scenario's `health.*` thresholds. Used to
// choose and test the thresholds without DDS, on either plant engine.
#include <cstdint>
#include <string>
#include <vector>

#include "nadc/control/dynamic_controller.hpp"
#include "nadc/health/health_rules.hpp"
#include "nadc/record/trace.hpp"
#include "nadc/robot/plant_engine.hpp"
#include "nadc/scenario/scenario.hpp"

namespace nadc {

/// What one control step's EstimatorDiagnostics carries for the rules (the controller service
/// publishes these fields of ControllerOutput; nadc-monitor reads them back the same way).
EstimatorSample estimatorSample(long k, double t_s, const ControllerOutput& out,
                                const ControllerState& state);

/// A change of the robot's health level, with the reasons of the new level.
struct HealthTransition {
  double t_s{0};
  HealthLevel level{HealthLevel::kOk};
  std::vector<std::string> reasons;  ///< reason codes, empty when OK
};

struct HealthTimeline {
  std::vector<HealthLevel> level;  ///< per step k = 0 … N, after the rules saw step k
  std::vector<TraceRow> trace;     ///< the run's trace (computeRunFigures gives its recovery)
  std::vector<HealthTransition> transitions;  ///< the first is the level at k = 0
};

/// Runs robot `robot_id` of the scenario in the engine make_plant makes and feeds every step
/// to the robot's health rules (scenario.health), as the monitor does in lockstep.
HealthTimeline replayHealth(const Scenario& scenario, ControllerKind kind,
                            std::uint32_t robot_id = 1,
                            const PlantEngineFactory& make_plant = analyticPlantEngine);

}  // namespace nadc
