// Rewrites the golden trace: nadc_write_golden_trace OUTPUT.csv (see tests/golden/update.sh).
#include <cstdio>
#include <exception>

#include "golden_trace.hpp"
#include "nadc/common/trace_csv.hpp"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s OUTPUT.csv\n", argv[0]);
    return 2;
  }
  try {
    nadc::writeTraceCsv(argv[1], nadc::test::goldenTrace());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 1;
  }
  return 0;
}
