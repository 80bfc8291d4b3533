// The results table of `nadc sim` / `nadc up` (clients/run_outputs): windows follow the
// scenario's disturbance and duration, empty ones are not printed, a ratio only after a
// disturbance where both runs have an error (issue 9, defect 5: a 30 s run printed
// "[40,30] 0.00000 / 0.00000" and a ratio of 1205.6x).
#include "../../clients/run_outputs.hpp"

#include <gtest/gtest.h>

#include <sstream>
#include <string>

#include "nadc/scenario/simulation.hpp"

namespace nadc::cli {
namespace {

std::string table(Scenario scenario) {
  TracesByController traces;
  traces["adaptive"] = simulate(scenario, ControllerKind::kAdaptive);
  traces["nonadaptive"] = simulate(scenario, ControllerKind::kNonAdaptive);
  std::ostringstream out;
  printResults(out, traces, scenario);
  return out.str();
}

TEST(RunOutputs, a_30_s_run_prints_no_window_past_its_end_and_one_meaningful_ratio) {
  Scenario s = paperScenario();  // disturbance at 10 s
  s.timing.duration_s = 30;
  const std::string text = table(s);
  EXPECT_NE(text.find("  [5,10)"), std::string::npos) << text;
  EXPECT_NE(text.find("  [10,30]"), std::string::npos) << text;
  EXPECT_EQ(text.find("[40"), std::string::npos) << text;
  EXPECT_EQ(text.find("0.00000 / 0.00000"), std::string::npos) << text;
  // the ratio is over the window that exists, [10,30]
  const auto at =
      text.find("just after the disturbance, [10,30] s: non-adaptive / adaptive RMS = ");
  ASSERT_NE(at, std::string::npos) << text;
}

TEST(RunOutputs, a_late_disturbance_is_reported_where_it_happens) {
  Scenario s = paperScenario();
  s.disturbances.payload_time_s = s.disturbances.fault_time_s = 20;
  s.timing.duration_s = 60;
  const std::string text = table(s);
  EXPECT_NE(text.find("first disturbance at t = 20 s"), std::string::npos) << text;
  EXPECT_NE(text.find("  [5,20)"), std::string::npos) << text;
  EXPECT_NE(text.find("  [20,50)"), std::string::npos) << text;
  EXPECT_NE(text.find("after the recovery time, [50,60] s"), std::string::npos) << text;
  EXPECT_EQ(text.find("[40,"), std::string::npos) << text;
}

TEST(RunOutputs, a_run_ending_before_the_disturbance_has_no_ratio) {
  Scenario s = paperScenario();
  s.timing.duration_s = 8;  // the disturbance at 10 s never acts
  const std::string text = table(s);
  EXPECT_NE(text.find("no scheduled disturbance"), std::string::npos) << text;
  EXPECT_NE(text.find("  [5,8]"), std::string::npos) << text;
  EXPECT_EQ(text.find("RMS ="), std::string::npos) << text;
}

}  // namespace
}  // namespace nadc::cli
