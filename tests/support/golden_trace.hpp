#pragma once
// The run behind tests/golden/trace_adaptive_deterministic_12s.csv, shared by the golden
// test (which regenerates it in-process) and nadc_write_golden_trace (which rewrites it).
#include <string>
#include <vector>

#include "nadc/record/trace.hpp"
#include "nadc/scenario/scenario.hpp"

namespace nadc::test {

inline constexpr const char* kGoldenTraceFile = "trace_adaptive_deterministic_12s.csv";

/// The paper scenario in deterministic mode, 12 s long, so that it crosses the payload and
/// wheel-fault disturbance at t = 10 s.
Scenario goldenScenario();
/// The adaptive run of goldenScenario().
std::vector<TraceRow> goldenTrace();
/// That trace as CSV lines (header first), without line terminators.
std::vector<std::string> goldenTraceLines();

}  // namespace nadc::test
