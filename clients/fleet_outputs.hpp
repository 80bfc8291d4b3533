#pragma once
// What a fleet run leaves besides each robot's own outputs (run_outputs.hpp, in robot_<id>/):
// fleet.csv (one row per robot and controller with the window metrics), fleet_error.csv (the
// tracking error over robots at every step: median, 95th percentile, max) and fleet.png (that
// distribution over time, and every robot's path on one map); and a summary on stdout.
#include <cstdint>
#include <map>
#include <ostream>
#include <string>

#include "run_outputs.hpp"

namespace nadc::cli {

using FleetTraces = std::map<std::uint32_t, TracesByController>;  // robot id → its runs

/// For every controller and window: the RMS error over robots (median, worst and its robot).
void printFleetSummary(std::ostream& out, const FleetTraces& fleet, const Scenario& scenario);
/// robot_<id>/ for every robot (writeRunOutputs; its fig4.png unless !robot_figures), then
/// fleet.csv, fleet_error.csv and fleet.png in `dir`; throws on failure.
void writeFleetOutputs(const std::string& dir, const FleetTraces& fleet, const Scenario& scenario,
                       bool robot_figures = true);
/// What `nadc sim` and `nadc up` write with --out: one robot's outputs in `dir`, or a fleet's
/// (writeFleetOutputs); then says on `out` what was written.
void writeOutputs(std::ostream& out, const std::string& dir, const FleetTraces& fleet,
                  const Scenario& scenario, bool robot_figures);

}  // namespace nadc::cli
