#pragma once
// What a run leaves behind (shared by `nadc sim` and `nadc up`): trace_<controller>.csv,
// metrics.json, fig4.png, and the results table on stdout.
#include <map>
#include <ostream>
#include <string>
#include <vector>

#include "nadc/record/metrics.hpp"
#include "nadc/record/trace.hpp"
#include "nadc/scenario/health_replay.hpp"
#include "nadc/scenario/scenario.hpp"

namespace nadc::cli {

using TracesByController = std::map<std::string, std::vector<TraceRow>>;  // "adaptive" → rows

/// Prints the results table of every run: the tracking error over the windows that follow
/// the scenario's first disturbance and its duration (nadc/record/metrics.hpp errorWindows),
/// and the non-adaptive / adaptive ratio after the disturbance.
void printResults(std::ostream& out, const TracesByController& traces, const Scenario& scenario);
void printResults(std::ostream& out, const TracesByController& traces,
                  const DisturbanceSchedule& disturbances, double duration_s);
/// Prints a replayed health timeline: every change of level, its time and reasons.
void printHealthTimeline(std::ostream& out, const std::string& controller,
                         const HealthTimeline& timeline, const Scenario& scenario);
/// Writes traces, metrics.json (with the scenario), fig4.png (unless !figure) and, with
/// plant.engine = mujoco, the robot.xml it ran into dir; throws on failure.
void writeRunOutputs(const std::string& dir, const TracesByController& traces,
                     const Scenario& scenario, bool figure = true);

}  // namespace nadc::cli
