// The result windows of a run (core/record metrics): they follow the first scheduled
// disturbance and the duration, hold samples, and a short or late run reports no window past
// its end (issue 9, defect 5: a 30 s run printed "[40,30] 0.00000 / 0.00000").
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "nadc/record/metrics.hpp"

namespace nadc {
namespace {

constexpr double kT = 0.05;  // [s] the paper's sampling interval

/// A trace of duration_s sampled every T with err_norm = error(t).
template <class Error>
std::vector<TraceRow> trace(double duration_s, Error error) {
  std::vector<TraceRow> rows;
  const long n = std::lround(duration_s / kT);
  for (long k = 0; k <= n; ++k) {
    TraceRow r;
    r.k = k;
    r.t = static_cast<double>(k) * kT;
    r.err_norm = error(r.t);
    rows.push_back(r);
  }
  return rows;
}

std::vector<std::string> names(const RunMetrics& m) {
  std::vector<std::string> n;
  for (const ErrorWindow& w : m.windows) n.push_back(w.name);
  return n;
}

DisturbanceSchedule at(double t_s) {
  DisturbanceSchedule s;
  s.payload_enabled = s.fault_enabled = true;
  s.payload_time_s = s.fault_time_s = t_s;
  return s;
}

TEST(MetricsWindows, paper_run_keeps_its_windows_before_after_and_settled) {
  // GIVEN the paper's 180 s run, disturbance at 10 s, error 1 before, 3 just after, 2 settled
  const auto rows = trace(180, [](double t) { return t < 10 ? 1.0 : t < 40 ? 3.0 : 2.0; });
  // WHEN measured
  const RunMetrics m = computeMetrics(rows, 180, at(10));
  // THEN the windows are [5,10), [10,40), [40,180] (the README's rows) with 100, 600, 2801
  // samples at T = 0.05 s, and each RMS is its constant error exactly
  ASSERT_EQ(names(m), (std::vector<std::string>{"[5,10)", "[10,40)", "[40,180]"}));
  EXPECT_EQ(m.windows[0].samples, 100);
  EXPECT_EQ(m.windows[1].samples, 600);
  EXPECT_EQ(m.windows[2].samples, 2801);
  EXPECT_DOUBLE_EQ(m.windows[0].rms_m, 1.0);
  EXPECT_DOUBLE_EQ(m.windows[1].rms_m, 3.0);
  EXPECT_DOUBLE_EQ(m.windows[2].rms_m, 2.0);
  EXPECT_EQ(m.windows[0].role, WindowRole::kBefore);
  EXPECT_EQ(m.windows[2].role, WindowRole::kSettled);
  ASSERT_TRUE(m.disturbance_s.has_value());
  EXPECT_EQ(*m.disturbance_s, 10.0);
}

TEST(MetricsWindows, a_run_shorter_than_the_recovery_has_no_window_past_its_end) {
  // GIVEN a 30 s run with the disturbance at 10 s
  const auto rows = trace(30, [](double t) { return t < 10 ? 1.0 : 3.0; });
  const RunMetrics m = computeMetrics(rows, 30, at(10));
  // THEN "just after" ends at the run's end and includes it; no [40,30] window exists
  ASSERT_EQ(names(m), (std::vector<std::string>{"[5,10)", "[10,30]"}));
  EXPECT_EQ(m.windows[1].samples, 401);  // t = 10, 10.05, …, 30
  for (const ErrorWindow& w : m.windows) EXPECT_GT(w.samples, 0) << w.name;
}

TEST(MetricsWindows, a_late_disturbance_moves_the_windows) {
  // GIVEN the disturbance at 120 s in a 300 s run
  const auto rows = trace(300, [](double t) { return t < 120 ? 1.0 : 2.0; });
  const RunMetrics m = computeMetrics(rows, 300, at(120));
  // THEN the windows are [5,120), [120,150), [150,300]: nothing called "after" before 120 s
  ASSERT_EQ(names(m), (std::vector<std::string>{"[5,120)", "[120,150)", "[150,300]"}));
  EXPECT_DOUBLE_EQ(m.windows[0].rms_m, 1.0);
  EXPECT_DOUBLE_EQ(m.windows[1].rms_m, 2.0);
}

TEST(MetricsWindows, the_first_enabled_disturbance_within_the_run_is_t_d) {
  DisturbanceSchedule s;
  s.payload_enabled = s.fault_enabled = true;
  s.payload_time_s = 60;
  s.fault_time_s = 20;
  EXPECT_EQ(firstDisturbanceS(s, 180).value_or(-1), 20.0);
  s.fault_enabled = false;
  EXPECT_EQ(firstDisturbanceS(s, 180).value_or(-1), 60.0);
  // a disturbance at or after the end never acts: the run is undisturbed
  EXPECT_FALSE(firstDisturbanceS(s, 60).has_value());
  s.payload_enabled = false;
  EXPECT_FALSE(firstDisturbanceS(s, 180).has_value());
}

TEST(MetricsWindows, an_undisturbed_run_is_one_window_from_convergence_to_the_end) {
  DisturbanceSchedule none = at(10);
  none.payload_enabled = none.fault_enabled = false;
  const auto rows = trace(30, [](double) { return 0.5; });
  const RunMetrics m = computeMetrics(rows, 30, none);
  ASSERT_EQ(names(m), (std::vector<std::string>{"[5,30]"}));
  EXPECT_EQ(m.windows[0].role, WindowRole::kUndisturbed);
  EXPECT_EQ(m.windows[0].samples, 501);
  // AND a disturbance scheduled after the end of a 30 s run gives the same window
  EXPECT_EQ(names(computeMetrics(rows, 30, at(40))), names(m));
}

TEST(MetricsWindows, a_run_too_short_to_converge_is_reported_whole) {
  // GIVEN a 3 s run (before the 5 s convergence and the 10 s disturbance)
  const auto rows = trace(3, [](double t) { return t; });
  const RunMetrics m = computeMetrics(rows, 3, at(10));
  ASSERT_EQ(names(m), (std::vector<std::string>{"[0,3]"}));
  EXPECT_EQ(m.windows[0].role, WindowRole::kWhole);
  EXPECT_EQ(m.windows[0].samples, 61);
  EXPECT_DOUBLE_EQ(m.windows[0].max_m, 3.0);
}

TEST(MetricsWindows, a_trace_cut_short_drops_the_windows_it_has_no_sample_in) {
  // GIVEN a 180 s scenario whose trace stops at 20 s (a run interrupted)
  const auto rows = trace(20, [](double) { return 1.0; });
  const RunMetrics m = computeMetrics(rows, 180, at(10));
  // THEN the settled window [40,180] is not reported with 0 samples and RMS 0
  ASSERT_EQ(names(m), (std::vector<std::string>{"[5,10)", "[10,40)"}));
}

}  // namespace
}  // namespace nadc
