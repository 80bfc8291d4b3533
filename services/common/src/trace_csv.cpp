#include "nadc/common/trace_csv.hpp"

#include <cstdio>
#include <fstream>
#include <stdexcept>

namespace nadc {

std::string traceCsvHeader() {
  std::string header;
  for (const auto& name : kTraceColumns) {
    if (!header.empty()) header += ',';
    header.append(name);
  }
  return header;
}

std::string traceCsvRow(const TraceRow& row) {
  std::string line;
  char buf[40];
  bool first = true;
  for (double v : traceValues(row)) {
    std::snprintf(buf, sizeof buf, "%.17g", v);
    if (!first) line += ',';
    line += buf;
    first = false;
  }
  return line;
}

void writeTraceCsv(const std::string& path, const std::vector<TraceRow>& trace) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error("cannot write '" + path + "'");
  out << traceCsvHeader() << '\n';
  for (const auto& row : trace) out << traceCsvRow(row) << '\n';
  if (!out) throw std::runtime_error("error while writing '" + path + "'");
}

}  // namespace nadc
