#pragma once
// The trace CSV of docs/MODEL.md: header row, one row per sample, numbers as %.17g.
#include <string>
#include <vector>

#include "nadc/record/trace.hpp"

namespace nadc {

/// Writes the trace; throws std::runtime_error naming the path on failure.
void writeTraceCsv(const std::string& path, const std::vector<TraceRow>& trace);
/// One row as CSV text (no newline).
std::string traceCsvRow(const TraceRow& row);
/// The header row (no newline).
std::string traceCsvHeader();

}  // namespace nadc
