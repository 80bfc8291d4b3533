// The health rules of nadc-monitor (core/health/include/nadc/health/health_rules.hpp) with
// synthetic inputs and synthetic time, then fed with real closed-loop runs of nadc::simulate.
#include "nadc/health/health_rules.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <string>

#include "nadc/scenario/scenario.hpp"
#include "nadc/scenario/scenario_keys.hpp"
#include "nadc/scenario/simulation.hpp"

namespace nadc {
namespace {

constexpr double kT = 0.05;  // [s] sampling interval of the synthetic streams

/// The thresholds of the default scenario (the scenario keys' defaults, not HealthConfig{}).
HealthConfig defaults() { return paperScenario().health; }

EstimatorSample quiet(long k) {
  EstimatorSample s;
  s.k = k;
  s.t_s = static_cast<double>(k) * kT;
  s.innovation_norm_Nm = 0.3;
  s.nis = 1.0;
  s.p_trace = 8000;
  s.p_diag_mean = 80;
  s.tracking_error_norm = 0.01;
  return s;
}

bool hasReason(const HealthReport& r, const std::string& code) {
  return std::any_of(r.reasons.begin(), r.reasons.end(),
                     [&](const HealthReason& x) { return x.code == code; });
}

/// Feeds samples k = from … to−1 made by `make(k)`; returns the first k at which the level
/// differs from `start_level`, or −1.
template <class Make>
long feedUntilChange(RobotHealth& h, long from, long to, HealthLevel start_level, Make make) {
  for (long k = from; k < to; ++k) {
    const EstimatorSample s = make(k);
    h.addEstimatorSample(s);
    if (h.report(s.t_s).level != start_level) return k;
  }
  return -1;
}

TEST(HealthRules, chi_square_bound_is_the_99_percent_quantile_for_two_dof) {
  // χ²(2) survival function is exp(−x/2).
  EXPECT_NEAR(std::exp(-kChiSquare2Dof99 / 2.0), 0.01, 1e-4);
  EXPECT_EQ(defaults().nis_bound, kChiSquare2Dof99);
}

TEST(HealthRules, quiet_estimator_is_ok_with_no_reason) {
  // GIVEN the default rules WHEN 60 s of nominal samples arrive
  RobotHealth h(defaults());
  for (long k = 0; k < 1200; ++k) h.addEstimatorSample(quiet(k));
  // THEN the robot is OK, and the figures are the samples'
  const HealthReport r = h.report(60.0);
  EXPECT_EQ(r.level, HealthLevel::kOk);
  EXPECT_TRUE(r.reasons.empty());
  EXPECT_EQ(h.figures().samples, 1200u);
  EXPECT_DOUBLE_EQ(h.figures().nis_mean, 1.0);
  EXPECT_DOUBLE_EQ(h.figures().nis_sum, 1200.0);  // NIS 1 each: the counter of window means
  EXPECT_EQ(h.figures().nis_exceedances, 0u);
  EXPECT_NEAR(h.figures().innovation_norm_filtered_Nm, 0.3, 1e-9);
}

TEST(HealthRules, persistent_nis_exceedances_degrade_once_the_filtered_rate_crosses_its_threshold) {
  // GIVEN the default rules (rate window 30 s, threshold 0.25) and innovations small enough
  // that only the NIS rule can fire
  HealthConfig c = defaults();
  RobotHealth h(c);
  for (long k = 0; k < 200; ++k) h.addEstimatorSample(quiet(k));
  // WHEN every sample from t = 10 s exceeds the χ² bound
  const long changed = feedUntilChange(h, 200, 4000, HealthLevel::kOk, [](long k) {
    EstimatorSample s = quiet(k);
    s.nis = 50;
    return s;
  });
  // THEN the state turns DEGRADED when 1 − exp(−Δt/30 s) reaches 0.25: Δt = 30 ln(4/3) = 8.6 s
  ASSERT_GT(changed, 0);
  const double delay_s = static_cast<double>(changed - 200) * kT;
  EXPECT_NEAR(delay_s, 30.0 * std::log(4.0 / 3.0), 2 * kT);
  const HealthReport r = h.report(static_cast<double>(changed) * kT);
  EXPECT_EQ(r.level, HealthLevel::kDegraded);
  ASSERT_TRUE(hasReason(r, "nis_rate_high"));
  EXPECT_EQ(r.reasons.front().threshold, c.nis_rate_degraded);
  EXPECT_GT(r.reasons.front().value, c.nis_rate_degraded);
}

TEST(HealthRules, a_single_outlier_does_not_degrade) {
  RobotHealth h(defaults());
  for (long k = 0; k < 400; ++k) {
    EstimatorSample s = quiet(k);
    if (k == 300) {
      s.nis = 1e4;
      s.innovation_norm_Nm = 30;  // filtered over 1 s: 30 × (1 − e^−0.05) = 1.5 N m < 5
    }
    h.addEstimatorSample(s);
    ASSERT_EQ(h.report(s.t_s).level, HealthLevel::kOk) << "k = " << k;
  }
}

TEST(HealthRules, nis_rate_between_clear_and_degraded_levels_keeps_the_state) {
  // GIVEN a robot degraded by NIS exceedances
  RobotHealth h(defaults());
  long k = 0;
  for (; k < 1000; ++k) {
    EstimatorSample s = quiet(k);
    s.nis = 50;
    h.addEstimatorSample(s);
  }
  ASSERT_EQ(h.report(50.0).level, HealthLevel::kDegraded);
  // WHEN the exceedances drop to one sample in five (rate 0.2: below 0.25, above 0.15)
  for (; k < 5000; ++k) {
    EstimatorSample s = quiet(k);
    if (k % 5 == 0) s.nis = 50;
    h.addEstimatorSample(s);
  }
  // THEN the hysteresis keeps it DEGRADED
  EXPECT_NEAR(h.figures().nis_exceedance_rate, 0.2, 0.02);
  EXPECT_EQ(h.report(250.0).level, HealthLevel::kDegraded);
}

TEST(HealthRules, degraded_clears_only_after_the_rate_stays_below_its_clear_level_for_the_hold) {
  HealthConfig c = defaults();
  c.clear_hold_s = 5.0;
  RobotHealth h(c);
  long k = 0;
  for (; k < 1000; ++k) {
    EstimatorSample s = quiet(k);
    s.nis = 50;
    h.addEstimatorSample(s);
  }
  const double rate_at_50 = h.figures().nis_exceedance_rate;  // 1 − exp(−50/30) = 0.81
  EXPECT_NEAR(rate_at_50, 1.0 - std::exp(-50.0 / 30.0), 0.01);
  // WHEN the estimator is consistent again
  double below_since = -1;
  long cleared = -1;
  for (; k < 6000 && cleared < 0; ++k) {
    const EstimatorSample s = quiet(k);
    h.addEstimatorSample(s);
    if (below_since < 0 && h.figures().nis_exceedance_rate < c.nis_rate_clear) below_since = s.t_s;
    if (h.report(s.t_s).level == HealthLevel::kOk) cleared = k;
  }
  // THEN it clears exactly one hold time after the rate fell below 0.15 (rate from ~1: 30
  // ln(1/0.15))
  ASSERT_GT(cleared, 0);
  ASSERT_GT(below_since, 0);
  EXPECT_NEAR(static_cast<double>(cleared) * kT - below_since, c.clear_hold_s, 1.5 * kT);
  EXPECT_NEAR(below_since - 50.0, 30.0 * std::log(rate_at_50 / 0.15), 2 * kT);
  EXPECT_TRUE(h.report(static_cast<double>(cleared) * kT).reasons.empty());
}

TEST(HealthRules, a_relapse_during_the_hold_restarts_it) {
  HealthConfig c = defaults();
  c.innovation_degraded_Nm = 5;
  c.innovation_clear_Nm = 2.5;
  c.innovation_window_s = 0.05;  // almost unfiltered, to steer the value sample by sample
  c.clear_hold_s = 1.0;
  RobotHealth h(c);
  long k = 0;
  const auto feed = [&](double innovation, long n) {
    for (long i = 0; i < n; ++i, ++k) {
      EstimatorSample s = quiet(k);
      s.innovation_norm_Nm = innovation;
      h.addEstimatorSample(s);
    }
  };
  feed(10, 40);
  ASSERT_TRUE(hasReason(h.report(2.0), "innovation_high"));
  feed(1, 15);  // 0.75 s below the clear level
  feed(3, 5);   // between the levels: still degraded, hold restarts
  feed(1, 15);  // 0.75 s again: not yet 1 s in a row
  EXPECT_TRUE(hasReason(h.report(static_cast<double>(k) * kT), "innovation_high"));
  feed(1, 10);  // now 1.25 s in a row
  EXPECT_FALSE(hasReason(h.report(static_cast<double>(k) * kT), "innovation_high"));
}

TEST(HealthRules, tracking_error_degrades_then_faults_and_clears_with_the_clear_ratio) {
  HealthConfig c = defaults();  // degraded 0.5, fault 2.0, clear ratio 0.8, hold 5 s
  RobotHealth h(c);
  long k = 0;
  const auto feed = [&](double e, long n) {
    for (long i = 0; i < n; ++i, ++k) {
      EstimatorSample s = quiet(k);
      s.tracking_error_norm = e;
      h.addEstimatorSample(s);
    }
    return h.report(static_cast<double>(k - 1) * kT);
  };
  EXPECT_EQ(feed(0.49, 10).level, HealthLevel::kOk);
  HealthReport r = feed(0.6, 1);
  EXPECT_EQ(r.level, HealthLevel::kDegraded);
  EXPECT_TRUE(hasReason(r, "tracking_error_high"));
  r = feed(2.5, 1);
  EXPECT_EQ(r.level, HealthLevel::kFault);
  EXPECT_TRUE(hasReason(r, "tracking_error_fault"));
  EXPECT_FALSE(hasReason(r, "tracking_error_high"));  // the worse one only
  // 1.7 is below the fault level but above its clear level 1.6: still a fault
  EXPECT_EQ(feed(1.7, 200).level, HealthLevel::kFault);
  // below 1.6 for 5 s: the fault clears, the degraded condition remains
  r = feed(1.0, 101);
  EXPECT_EQ(r.level, HealthLevel::kDegraded);
  // below 0.4 for 5 s: OK
  EXPECT_EQ(feed(0.39, 99).level, HealthLevel::kDegraded);
  EXPECT_EQ(feed(0.39, 2).level, HealthLevel::kOk);
}

TEST(HealthRules, saturation_ratio_is_filtered) {
  RobotHealth h(defaults());  // window 5 s, threshold 0.5
  long k = 0;
  for (; k < 200; ++k) {
    EstimatorSample s = quiet(k);
    s.saturated = (k % 4 == 0);  // 25 %
    h.addEstimatorSample(s);
  }
  EXPECT_NEAR(h.figures().saturation_ratio, 0.25, 0.06);
  EXPECT_EQ(h.report(10.0).level, HealthLevel::kOk);
  for (; k < 400; ++k) {
    EstimatorSample s = quiet(k);
    s.saturated = true;
    h.addEstimatorSample(s);
  }
  EXPECT_TRUE(hasReason(h.report(20.0), "saturation_high"));
  EXPECT_EQ(h.figures().saturated_samples, 50u + 200u);
}

TEST(HealthRules, non_finite_estimator_output_is_a_fault_that_stays) {
  RobotHealth h(defaults());
  for (long k = 0; k < 10; ++k) h.addEstimatorSample(quiet(k));
  EstimatorSample bad = quiet(10);
  bad.p_trace = std::nan("");
  h.addEstimatorSample(bad);
  for (long k = 11; k < 1000; ++k) h.addEstimatorSample(quiet(k));
  const HealthReport r = h.report(50.0);
  EXPECT_EQ(r.level, HealthLevel::kFault);
  EXPECT_TRUE(hasReason(r, "estimator_non_finite"));
}

TEST(HealthRules, counter_reasons_hold_for_the_event_hold_after_each_increase) {
  HealthConfig c = defaults();
  c.event_hold_s = 5.0;
  RobotHealth h(c);
  h.addPlantSample({0.0, 0});
  EXPECT_EQ(h.report(0.0).level, HealthLevel::kOk);
  h.addPlantSample({10.0, 3});  // three stale intervals appear at 10 s
  EXPECT_TRUE(hasReason(h.report(10.0), "stale_commands"));
  h.addPlantSample({12.0, 3});
  EXPECT_TRUE(hasReason(h.report(14.9), "stale_commands"));
  EXPECT_FALSE(hasReason(h.report(15.0), "stale_commands"));
  h.addPlantSample({20.0, 4});  // one more
  EXPECT_EQ(h.report(20.0).level, HealthLevel::kDegraded);
  EXPECT_EQ(h.report(25.1).level, HealthLevel::kOk);

  EstimatorSample s = quiet(600);
  s.rejected_inputs = 1;
  h.addEstimatorSample(s);
  EXPECT_TRUE(hasReason(h.report(s.t_s), "input_rejected"));
  s = quiet(601);
  s.kalman_result = 2;
  h.addEstimatorSample(s);
  EXPECT_TRUE(hasReason(h.report(s.t_s), "estimator_reset"));
  EXPECT_EQ(h.figures().kalman_resets, 1u);
}

TEST(HealthRules, service_gone_not_alive_silent_and_deadline_missed) {
  HealthConfig c = defaults();
  ServiceHealth svc(c);
  ServiceObservation o;
  svc.update(o, 0.0);
  EXPECT_EQ(svc.report(0.0).level, HealthLevel::kOk);  // never matched: nothing to judge yet
  o.ever_matched = true;
  o.matched_writers = o.alive_writers = 1;
  svc.update(o, 1.0);
  EXPECT_EQ(svc.report(1.0).level, HealthLevel::kOk);
  o.deadline_missed = 2;
  svc.update(o, 2.0);
  HealthReport r = svc.report(2.0);
  EXPECT_EQ(r.level, HealthLevel::kDegraded);
  EXPECT_TRUE(hasReason(r, "deadline_missed"));
  EXPECT_EQ(r.reasons.front().value, 2.0);
  EXPECT_EQ(svc.report(7.1).level, HealthLevel::kOk);
  o.alive_writers = 0;
  o.liveliness_lost = 1;
  svc.update(o, 8.0);
  r = svc.report(8.0);
  EXPECT_EQ(r.level, HealthLevel::kFault);
  EXPECT_TRUE(hasReason(r, "not_alive"));
  EXPECT_TRUE(hasReason(r, "liveliness_lost"));
  o.matched_writers = 0;
  svc.update(o, 9.0);
  EXPECT_TRUE(hasReason(svc.report(9.0), "service_gone"));
  // silence counts in realtime only
  o.matched_writers = o.alive_writers = 1;
  o.since_last_sample_s = 3.0;
  svc.update(o, 20.0);
  EXPECT_EQ(svc.report(20.0).level, HealthLevel::kOk);
  o.realtime = true;
  svc.update(o, 21.0);
  EXPECT_TRUE(hasReason(svc.report(21.0), "silent"));
}

TEST(HealthRules, deadline_misses_before_the_loop_closed_are_start_up_not_a_degradation) {
  // GIVEN a realtime plant whose first state waits for its first command: the monitor's
  // 200 ms deadline on RobotState expires every 200 ms while the plant repeats state 0
  HealthConfig c = defaults();
  ServiceHealth svc(c);
  ServiceObservation o;
  o.ever_matched = true;
  o.matched_writers = o.alive_writers = 1;
  o.realtime = true;
  o.loop_closed = false;
  for (int i = 1; i <= 5; ++i) {  // WHEN 5 misses arrive before the first torque (t = 0…1 s)
    o.deadline_missed = static_cast<std::uint64_t>(i);
    svc.update(o, 0.2 * i);
    // THEN none of them is a reason, and none is counted
    EXPECT_EQ(svc.report(0.2 * i).level, HealthLevel::kOk) << "miss " << i;
    EXPECT_EQ(svc.deadlineMissed(), 0u);
  }
  // WHEN the loop closes (first torque) with no further miss: still OK
  o.loop_closed = true;
  svc.update(o, 1.1);
  EXPECT_EQ(svc.report(1.1).level, HealthLevel::kOk);
  EXPECT_EQ(svc.deadlineMissed(), 0u);
  // AND a miss after the loop closed is one: DEGRADED with value 1 (not 6)
  o.deadline_missed = 6;
  svc.update(o, 2.0);
  const HealthReport r = svc.report(2.0);
  ASSERT_TRUE(hasReason(r, "deadline_missed"));
  EXPECT_EQ(r.level, HealthLevel::kDegraded);
  EXPECT_EQ(r.reasons.front().value, 1.0);
  EXPECT_EQ(svc.deadlineMissed(), 1u);
  // AND the loop does not "open" again: a later loop_closed = false (not sent by the monitor)
  // keeps counting from the same base
  o.deadline_missed = 7;
  svc.update(o, 3.0);
  EXPECT_EQ(svc.deadlineMissed(), 2u);
}

TEST(HealthRules, conditions_follow_the_ros_diagnostics_convention_and_stale_wins) {
  // OK/DEGRADED/FAULT are OK/WARN/ERROR while data is fresh (ages below stale_after_s)
  EXPECT_EQ(condition(HealthLevel::kOk, 0.0, 5.0), Condition::kOk);
  EXPECT_EQ(condition(HealthLevel::kDegraded, 4.99, 5.0), Condition::kWarn);
  EXPECT_EQ(condition(HealthLevel::kFault, 1.0, 5.0), Condition::kError);
  // at or past stale_after_s every level is STALE: the last verdict is no longer current
  for (HealthLevel l : {HealthLevel::kOk, HealthLevel::kDegraded, HealthLevel::kFault}) {
    EXPECT_EQ(condition(l, 5.0, 5.0), Condition::kStale);
    EXPECT_EQ(condition(l, std::nan(""), 5.0), Condition::kStale);
  }
  EXPECT_STREQ(conditionName(Condition::kWarn), "WARN");
  EXPECT_STREQ(conditionName(Condition::kStale), "STALE");
  EXPECT_EQ(static_cast<int>(Condition::kStale), 3);  // diagnostic_msgs/DiagnosticStatus.STALE
  EXPECT_EQ(paperScenario().health.stale_after_s, 5.0);
}

TEST(HealthRules, owner_changes_count_every_new_writer_after_the_first) {
  OwnerChanges owner;
  const OwnerChanges::WriterId a{1, 2, 3}, b{1, 2, 4};
  EXPECT_FALSE(owner.seen());
  EXPECT_FALSE(owner.update(a));  // the first controller is not a change
  EXPECT_TRUE(owner.seen());
  EXPECT_FALSE(owner.update(a));
  EXPECT_TRUE(owner.update(b));  // a restarted (or another) controller
  EXPECT_FALSE(owner.update(b));
  EXPECT_TRUE(owner.update(a));  // and back
  EXPECT_EQ(owner.changes(), 2u);
  EXPECT_EQ(owner.owner(), a);
}

TEST(HealthRules, thresholds_are_scenario_keys_validated_by_name) {
  Scenario s;
  EXPECT_FALSE(setScenarioValue(s, "health.nis_rate_degraded", "0.4").has_value());
  EXPECT_EQ(s.health.nis_rate_degraded, 0.4);
  EXPECT_EQ(getScenarioValue(s, "health.nis_bound").value(), "9.21");
  const auto error = setScenarioValue(s, "health.clear_hold_s", "soon");
  ASSERT_TRUE(error.has_value());
  EXPECT_NE(error->find("health.clear_hold_s"), std::string::npos);
  s.health.nis_rate_clear = 0.5;  // above the degrade level: no hysteresis
  s.health.silence_fault_s = -1;
  const auto violations = s.validate();
  ASSERT_EQ(violations.size(), 2u);
  EXPECT_EQ(violations[0].rfind("health.nis_rate_clear = 0.5", 0), 0u) << violations[0];
  EXPECT_EQ(violations[1].rfind("health.silence_fault_s = -1", 0), 0u) << violations[1];
}

// --- NIS statistics --------------------------------------------------------------------

TEST(HealthNis, chi_square_two_dof_samples_exceed_the_bound_one_percent_of_the_time_and_stay_ok) {
  // GIVEN NIS ~ χ²(2) (exponential, mean 2), as from a consistent filter
  std::mt19937_64 rng(7);
  std::exponential_distribution<double> chi2(0.5);
  RobotHealth h(defaults());
  const long n = 200000;
  double max_rate = 0;
  for (long k = 0; k < n; ++k) {
    EstimatorSample s = quiet(k);
    s.nis = chi2(rng);
    h.addEstimatorSample(s);
    max_rate = std::max(max_rate, h.figures().nis_exceedance_rate);
    ASSERT_EQ(h.report(s.t_s).level, HealthLevel::kOk) << "k = " << k;
  }
  // THEN the exceedance fraction is 1 % (binomial sd 0.02 %) and the mean is 2
  const double fraction = static_cast<double>(h.figures().nis_exceedances) / static_cast<double>(n);
  EXPECT_NEAR(fraction, 0.01, 0.001);
  EXPECT_NEAR(h.figures().nis_mean, 2.0, 0.03);
  EXPECT_LT(max_rate, 0.06);  // the 30-s filter never gets near 0.25
}

Scenario shortScenario(double duration_s, bool disturbed) {
  Scenario s;
  s.timing.duration_s = duration_s;
  s.disturbances.payload_enabled = disturbed;
  s.disturbances.fault_enabled = disturbed;
  return s;
}

EstimatorSample fromRow(const TraceRow& row) {
  EstimatorSample s;
  s.k = row.k;
  s.t_s = row.t;
  s.innovation_norm_Nm = std::hypot(row.innov_r, row.innov_l);
  s.nis = row.nis;
  s.p_trace = row.p_trace;
  s.p_diag_mean = row.p_diag_mean;
  s.tracking_error_norm = row.err_norm;
  s.saturated = row.tau_cmd_r != row.tau_r || row.tau_cmd_l != row.tau_l;
  return s;
}

TEST(HealthNis, clean_closed_loop_run_is_consistent_with_chi_square_two_dof) {
  // GIVEN the paper's scenario without payload or fault (noise on)
  const std::vector<TraceRow> trace =
      simulate(shortScenario(120.0, false), ControllerKind::kAdaptive);
  RobotHealth h(defaults());
  long exceed = 0, n = 0;
  for (const TraceRow& row : trace) {
    const EstimatorSample s = fromRow(row);
    h.addEstimatorSample(s);
    EXPECT_EQ(h.report(s.t_s).level, HealthLevel::kOk) << "t = " << s.t_s;
    if (row.t >= 5.0) {  // after the start-up transient
      ++n;
      if (row.nis > kChiSquare2Dof99) ++exceed;
    }
  }
  // THEN no more than the χ²(2) 1 % exceed the 99 % bound (the filter's R is conservative)
  EXPECT_LE(static_cast<double>(exceed) / static_cast<double>(n), 0.01);
  EXPECT_LT(h.figures().nis_exceedance_rate, 0.05);
}

TEST(HealthNis, paper_run_degrades_at_the_disturbance_and_recovers_after_the_estimator_adapts) {
  // GIVEN the paper's scenario (payload and right-wheel fault at 10 s), 900 s long
  const std::vector<TraceRow> trace =
      simulate(shortScenario(900.0, true), ControllerKind::kAdaptive);
  RobotHealth h(defaults());
  double degraded_at = -1, ok_again_at = -1;
  HealthLevel before = HealthLevel::kOk;
  int changes = 0;
  for (const TraceRow& row : trace) {
    const EstimatorSample s = fromRow(row);
    h.addEstimatorSample(s);
    const HealthLevel level = h.report(s.t_s).level;
    if (row.t < 10.0) {
      ASSERT_EQ(level, HealthLevel::kOk) << "t = " << row.t;
    }
    if (level != before) ++changes;
    if (level == HealthLevel::kDegraded && degraded_at < 0) degraded_at = row.t;
    if (degraded_at > 0 && level == HealthLevel::kOk && ok_again_at < 0) ok_again_at = row.t;
    before = level;
  }
  // THEN DEGRADED within a second of the disturbance (innovation_high fires first) …
  EXPECT_GE(degraded_at, 10.0);
  EXPECT_LT(degraded_at, 11.0);
  // … and OK again once the NIS exceedance rate is back near nominal, well before the end
  EXPECT_GT(ok_again_at, 100.0);
  EXPECT_LT(ok_again_at, 850.0);
  EXPECT_EQ(before, HealthLevel::kOk);
  EXPECT_LE(changes, 4) << "the state flaps";
}

}  // namespace
}  // namespace nadc
