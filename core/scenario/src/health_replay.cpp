#include "nadc/scenario/health_replay.hpp"

#include <cmath>
#include <memory>

#include "nadc/scenario/simulation.hpp"

namespace nadc {

static_assert(static_cast<std::uint8_t>(KalmanUpdateResult::kGated) == kKalmanGated &&
                  static_cast<std::uint8_t>(KalmanUpdateResult::kReset) == kKalmanReset,
              "EstimatorSample::kalman_result carries KalmanUpdateResult");

EstimatorSample estimatorSample(long k, double t_s, const ControllerOutput& out,
                                const ControllerState& state) {
  EstimatorSample e;
  e.k = k;
  e.t_s = t_s;
  e.innovation_norm_Nm = out.innovation_Nm.norm();
  e.nis = out.nis;
  e.p_trace = out.p_trace;
  e.p_diag_mean = out.p_diag_mean;
  e.tracking_error_norm = out.tracking_error.norm();
  e.saturated = out.saturated;
  e.rejected_inputs = state.rejected;
  e.kalman_result = static_cast<std::uint8_t>(out.kalman);
  return e;
}

namespace {

std::vector<std::string> reasonCodes(const HealthReport& report) {
  std::vector<std::string> codes;
  for (const HealthReason& r : report.reasons) codes.push_back(r.code);
  return codes;
}

}  // namespace

HealthTimeline replayHealth(const Scenario& scenario, ControllerKind kind, std::uint32_t robot_id,
                            const PlantEngineFactory& make_plant) {
  ClosedLoop loop(scenario, robot_id, make_plant);
  const DynamicController controller(controllerConfig(scenario, kind));
  auto state = std::make_unique<ControllerState>();  // ~80 kB: P lives on the heap
  controller.initialise(*state, weightSeed(scenario, robot_id));
  RobotHealth rules(scenario.health);
  HealthTimeline timeline;
  const auto steps = static_cast<std::size_t>(scenario.steps() + 1);
  timeline.level.reserve(steps);
  timeline.trace.reserve(steps);
  while (!loop.done()) {
    const TraceRow row = loop.step(controller, *state);
    rules.addEstimatorSample(estimatorSample(row.k, row.t, loop.lastOutput(), *state));
    const HealthReport report = rules.report(row.t);
    if (timeline.transitions.empty() || timeline.transitions.back().level != report.level) {
      timeline.transitions.push_back({row.t, report.level, reasonCodes(report)});
    }
    timeline.level.push_back(report.level);
    timeline.trace.push_back(row);
  }
  return timeline;
}

}  // namespace nadc
