#include "golden_trace.hpp"

#include "nadc/common/trace_csv.hpp"
#include "nadc/scenario/simulation.hpp"

namespace nadc::test {

Scenario goldenScenario() {
  Scenario scenario = paperScenario();
  scenario.deterministic = true;
  scenario.timing.duration_s = 12.0;
  return scenario;
}

std::vector<TraceRow> goldenTrace() {
  return simulate(goldenScenario(), ControllerKind::kAdaptive);
}

std::vector<std::string> goldenTraceLines() {
  std::vector<std::string> lines{traceCsvHeader()};
  for (const TraceRow& row : goldenTrace()) lines.push_back(traceCsvRow(row));
  return lines;
}

}  // namespace nadc::test
