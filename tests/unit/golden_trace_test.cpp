// The change indicator: a short deterministic closed-loop run must reproduce the committed
// trace digit for digit (tests/golden/update.sh rewrites it on purpose).
#include "golden_trace.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "nadc/common/trace_csv.hpp"

namespace nadc {
namespace {

std::vector<std::string> readLines(const std::string& path) {
  std::ifstream in(path);
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

std::vector<std::string> splitCsv(const std::string& line) {
  std::vector<std::string> fields;
  std::stringstream stream(line);
  for (std::string field; std::getline(stream, field, ',');) fields.push_back(field);
  return fields;
}

/// "row R (k = …), column NAME: golden X, now Y" for the first differing field.
std::string firstDifference(const std::string& golden, const std::string& now, std::size_t row,
                            const std::vector<std::string>& header) {
  const auto g = splitCsv(golden), n = splitCsv(now);
  for (std::size_t c = 0; c < std::max(g.size(), n.size()); ++c) {
    const std::string gv = c < g.size() ? g[c] : "<missing>";
    const std::string nv = c < n.size() ? n[c] : "<missing>";
    if (gv == nv) continue;
    std::ostringstream out;
    out << "first difference at line " << row + 1 << " (data row k = " << (g.empty() ? "?" : g[0])
        << "), column " << c << " (" << (c < header.size() ? header[c] : "?") << "): golden " << gv
        << ", now " << nv
        << "\nIf this numerical change is deliberate, run tests/golden/update.sh and commit "
           "the new CSV with the change that caused it.";
    return out.str();
  }
  return "lines differ but no field does (separator or whitespace?)";
}

TEST(GoldenTrace, deterministic_adaptive_run_matches_the_committed_file) {
  // GIVEN the committed golden trace (deterministic paper scenario, adaptive, 12 s)
  const std::string path = std::string(NADC_GOLDEN_DIR) + "/" + test::kGoldenTraceFile;
  const std::vector<std::string> golden = readLines(path);
  ASSERT_FALSE(golden.empty()) << "cannot read " << path;
  // WHEN the same run is regenerated in-process
  const std::vector<std::string> now = test::goldenTraceLines();
  // THEN every line is textually identical (%.17g: round-trip exact numbers)
  ASSERT_EQ(golden.front(), traceCsvHeader()) << "the trace columns changed";
  const std::vector<std::string> header = splitCsv(golden.front());
  for (std::size_t i = 0; i < std::min(golden.size(), now.size()); ++i)
    ASSERT_EQ(golden[i], now[i]) << firstDifference(golden[i], now[i], i, header);
  ASSERT_EQ(golden.size(), now.size()) << "row count changed (241 rows for 12 s expected)";
  EXPECT_EQ(golden.size(), 1u + 241u);
}

TEST(GoldenTrace, csv_writer_produces_exactly_the_lines_the_test_compares) {
  // GIVEN the golden run
  const std::vector<TraceRow> trace = test::goldenTrace();
  const std::filesystem::path path =
      std::filesystem::path(::testing::TempDir()) / "nadc_golden_trace_writer_test.csv";
  // WHEN it is written by writeTraceCsv (as tests/golden/update.sh does)
  writeTraceCsv(path.string(), trace);
  const std::vector<std::string> written = readLines(path.string());
  std::filesystem::remove(path);
  // THEN the file is the header and one traceCsvRow per sample, each ending in '\n'
  EXPECT_EQ(written, test::goldenTraceLines());
  ASSERT_EQ(written.size(), trace.size() + 1);
  // AND it covers the disturbance at t = 10 s (k = 200) and ends at k = 240
  EXPECT_EQ(trace.back().k, 240);
  EXPECT_EQ(trace[200].t, 10.0);
}

}  // namespace
}  // namespace nadc
