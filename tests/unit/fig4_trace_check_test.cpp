// `nadc plot` reads only trace CSVs it can plot (clients/fig4_plot): a garbage file is refused
// with its name and what is wrong, and no figure is written (issue 9, defect 8: a blank
// fig4.png); a non-adaptive trace is told from an adaptive one (it was labelled "(adaptive)").
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>

#include "../../clients/fig4_plot.hpp"
#include "nadc/common/trace_csv.hpp"
#include "nadc/scenario/simulation.hpp"

namespace nadc::cli {
namespace {

namespace fs = std::filesystem;

class Fig4TraceCheck : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("nadc_fig4_check_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) +
            "_" + ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string write(const std::string& name, const std::string& text) {
    const fs::path p = dir_ / name;
    std::ofstream(p) << text;
    return p.string();
  }
  /// The message of checkTraceCsv(path), or "" when it accepts the file.
  static std::string refusal(const std::string& path) {
    try {
      checkTraceCsv(path);
    } catch (const std::invalid_argument& e) {
      return e.what();
    }
    return "";
  }
  fs::path dir_;
};

TEST_F(Fig4TraceCheck, garbage_is_refused_naming_the_file_and_the_problem) {
  const std::string garbage = write("trace_adaptive.csv", "hello,world\n1,2\n3,4\n");
  const std::string message = refusal(garbage);
  EXPECT_NE(message.find(garbage), std::string::npos) << message;
  EXPECT_NE(message.find("no column 't'"), std::string::npos) << message;
  // AND plotFig4 refuses before gnuplot runs: no figure, not even a blank one
  const fs::path png = dir_ / "fig4.png";
  EXPECT_THROW(plotFig4(garbage, "", png.string(), "title"), std::invalid_argument);
  EXPECT_FALSE(fs::exists(png));
}

TEST_F(Fig4TraceCheck, a_non_number_a_short_row_and_a_header_only_file_are_refused_by_line) {
  const std::string header = traceCsvHeader();
  std::vector<TraceRow> rows(3);
  for (std::size_t k = 0; k < rows.size(); ++k) rows[k].k = static_cast<long>(k);
  std::string good = header + "\n";
  for (const TraceRow& r : rows) good += traceCsvRow(r) + "\n";
  EXPECT_EQ(refusal(write("good.csv", good)), "");
  std::string bad_number = good;
  bad_number.replace(bad_number.rfind('\n', bad_number.size() - 2) + 1, 1, "x");  // row 3's k
  EXPECT_NE(refusal(write("n.csv", bad_number)).find(":4: 'x"), std::string::npos)
      << refusal(write("n.csv", bad_number));
  EXPECT_NE(refusal(write("s.csv", good + "1,2\n")).find(":5: 2 fields"), std::string::npos);
  EXPECT_NE(refusal(write("h.csv", header + "\n")).find("0 data row(s)"), std::string::npos);
  EXPECT_NE(refusal(write("e.csv", "")).find("empty file"), std::string::npos);
  EXPECT_NE(refusal((dir_ / "missing.csv").string()).find("cannot be read"), std::string::npos);
}

TEST_F(Fig4TraceCheck, a_non_adaptive_run_is_told_from_an_adaptive_one) {
  // GIVEN 2 s of the paper scenario with each law, as nadc sim writes them
  Scenario scenario = paperScenario();
  scenario.timing.duration_s = 2.0;
  const std::string a = (dir_ / "a.csv").string(), n = (dir_ / "n.csv").string();
  writeTraceCsv(a, simulate(scenario, ControllerKind::kAdaptive));
  writeTraceCsv(n, simulate(scenario, ControllerKind::kNonAdaptive));
  // THEN the adaptive trace has an estimator (innovations), the non-adaptive one has none
  EXPECT_TRUE(checkTraceCsv(a).adaptive);
  EXPECT_FALSE(checkTraceCsv(n).adaptive);
  EXPECT_EQ(checkTraceCsv(n).rows, 41);
}

}  // namespace
}  // namespace nadc::cli
