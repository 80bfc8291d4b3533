// The command gate with synthetic time: every level, every transition and clear condition,
// the staleness rule and the counters.
#include "nadc/health/command_gate.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace nadc {
namespace {

class Gate : public ::testing::Test {
 protected:
  // [s] sampling period of these tests: a power of two, so that k T and the holds below are
  // exact and a hold of h seconds is exactly h / T steps.
  static constexpr double kT = 1.0 / 128;
  CommandGateConfig config{0.1, 0.0, 1.0};  // deadline 0.1 s, stop hold 0, clear hold 1 s
  CommandGate gate{config};

  // The plant's stamp of state k (any increasing number will do).
  static std::int64_t tokenOf(std::int64_t k) { return 1000 + 10 * k; }
  static double timeOf(std::int64_t k) { return static_cast<double>(k) * kT; }
  void sample(std::int64_t k) { gate.sampled(k, timeOf(k), tokenOf(k)); }
  static GateCommand answer(std::int64_t k, Vec2 tau = Vec2{1.5, -2.25}) {
    return GateCommand{k, tokenOf(k), tau};
  }
  // Samples k and runs its interval with the on-time answer to it.
  GateOutput onTime(std::int64_t k, Vec2 tau = Vec2{1.5, -2.25}) {
    sample(k);
    const GateCommand c = answer(k, tau);
    return gate.update(timeOf(k), &c);
  }
  // Runs steps [from, to) on time; returns the last output.
  GateOutput onTimeUntil(std::int64_t from, std::int64_t to) {
    GateOutput out;
    for (std::int64_t k = from; k < to; ++k) out = onTime(k);
    return out;
  }
  static std::int64_t stepsIn(double s) { return static_cast<std::int64_t>(std::ceil(s / kT)); }
};

TEST_F(Gate, on_time_commands_stay_nominal_and_pass_the_torque_through_exactly) {
  // GIVEN torques that are not round numbers  WHEN each answers the newest state on time
  for (std::int64_t k = 0; k < 500; ++k) {
    const Vec2 tau{0.1 + 0.2 * static_cast<double>(k), std::nextafter(-3.0, 0.0) / 7.0};
    const GateOutput out = onTime(k, tau);
    // THEN they are applied bit for bit
    ASSERT_EQ(out.tau_Nm(0), tau(0));
    ASSERT_EQ(out.tau_Nm(1), tau(1));
    ASSERT_TRUE(out.applied);
    ASSERT_EQ(out.level, GateLevel::kNominal);
    ASSERT_EQ(out.reasons, kGateReasonNone);
  }
  EXPECT_EQ(gate.counters().stale_intervals, 0u);
  EXPECT_EQ(gate.counters().late_commands, 0u);
  EXPECT_EQ(gate.counters().braked_intervals, 0u);
  EXPECT_EQ(gate.counters().escalations, 0u);
}

TEST_F(Gate, no_command_yet_brakes_and_counts_a_stale_interval) {
  // GIVEN a sampled state  WHEN no command has arrived at all
  sample(0);
  const GateOutput out = gate.update(0.0, nullptr);
  // THEN zero torque, Stop, missing and late
  EXPECT_FALSE(out.applied);
  EXPECT_EQ(out.tau_Nm, Vec2::Zero());
  EXPECT_EQ(out.level, GateLevel::kStop);
  EXPECT_TRUE(out.reasons & kGateCommandMissing);
  EXPECT_TRUE(out.reasons & kGateCommandLate);
  EXPECT_EQ(gate.counters().stale_intervals, 1u);
  EXPECT_EQ(gate.counters().late_commands, 1u);
  EXPECT_EQ(gate.counters().braked_intervals, 1u);
}

TEST_F(Gate, a_command_is_usable_up_to_the_deadline_from_the_sampling_of_its_state) {
  // GIVEN state 0 sampled at t = 0 and its answer, never replaced
  sample(0);
  const GateCommand c = answer(0);
  // WHEN it is exactly deadline_s old  THEN it is still applied (late: states were sampled since)
  sample(10);
  EXPECT_TRUE(gate.update(config.deadline_s, &c).applied);
  EXPECT_EQ(gate.level(), GateLevel::kDegraded);
  // WHEN it is a little older  THEN it is stale: zero torque, counted
  sample(11);
  const GateOutput out = gate.update(std::nextafter(config.deadline_s, 1.0), &c);
  EXPECT_FALSE(out.applied);
  EXPECT_EQ(out.tau_Nm, Vec2::Zero());
  EXPECT_TRUE(out.reasons & kGateCommandStale);
  EXPECT_EQ(gate.level(), GateLevel::kStop);
  EXPECT_EQ(gate.counters().stale_intervals, 1u);
  EXPECT_EQ(gate.counters().late_commands, 2u);
}

TEST_F(Gate, the_age_runs_from_the_sampling_of_the_state_not_from_the_arrival) {
  // GIVEN the answer to state 0 that arrives only when state 20 is sampled (0.2 s later)
  onTimeUntil(0, 20);
  sample(20);
  const GateCommand old = answer(0);
  // WHEN it is the newest command  THEN it is stale, however recently it arrived
  EXPECT_TRUE(gate.update(timeOf(20), &old).reasons & kGateCommandStale);
}

TEST_F(Gate,
       after_a_stale_interval_the_first_usable_command_drives_again_then_nominal_after_the_hold) {
  // GIVEN a nominal run that misses one interval
  onTimeUntil(0, 10);
  sample(10);
  EXPECT_FALSE(gate.update(timeOf(10), nullptr).applied);
  EXPECT_EQ(gate.level(), GateLevel::kStop);
  // WHEN on-time commands resume  THEN they are applied at once (Degraded: recovering)…
  EXPECT_TRUE(onTime(11).applied);
  EXPECT_EQ(gate.level(), GateLevel::kDegraded);
  // …and the level is Nominal again once they have been on time for clear_hold_s
  const std::int64_t hold = stepsIn(config.clear_hold_s);
  EXPECT_EQ(onTimeUntil(12, 11 + hold).level, GateLevel::kDegraded);
  EXPECT_EQ(onTime(11 + hold).level, GateLevel::kNominal);
  EXPECT_EQ(gate.counters().stale_intervals, 1u);
}

TEST_F(Gate, a_late_command_is_applied_degraded_and_a_late_one_during_the_hold_restarts_it) {
  onTimeUntil(0, 10);
  // GIVEN state 10 sampled  WHEN the newest command still answers state 9
  sample(10);
  const GateCommand previous = answer(9, Vec2{0.5, 0.25});
  const GateOutput out = gate.update(timeOf(10), &previous);
  // THEN it is applied (it is young enough), but the gate is Degraded and the command late
  EXPECT_TRUE(out.applied);
  EXPECT_EQ(out.tau_Nm, previous.tau_Nm);
  EXPECT_EQ(out.level, GateLevel::kDegraded);
  EXPECT_EQ(gate.levelReasons(), static_cast<std::uint32_t>(kGateCommandLate));
  EXPECT_EQ(gate.counters().late_commands, 1u);
  EXPECT_EQ(gate.counters().stale_intervals, 0u);
  // WHEN another late one comes half-way through the hold  THEN the hold starts again from it
  const std::int64_t hold = stepsIn(config.clear_hold_s);
  const std::int64_t again = 11 + hold / 2;  // the second late command
  onTimeUntil(11, again);
  sample(again);
  const GateCommand late = answer(again - 1);
  gate.update(timeOf(again), &late);
  // Without the restart it would be Nominal at 11 + hold (clear since 11).
  EXPECT_EQ(onTimeUntil(again + 1, again + hold + 1).level, GateLevel::kDegraded);
  EXPECT_EQ(onTime(again + 1 + hold).level, GateLevel::kNominal);
}

TEST_F(Gate, a_command_for_a_step_not_sampled_yet_is_bogus) {
  onTimeUntil(0, 5);
  sample(5);
  const GateCommand ahead = answer(6);
  const GateOutput out = gate.update(timeOf(5), &ahead);
  EXPECT_FALSE(out.applied);
  EXPECT_TRUE(out.reasons & kGateCommandBogus);
  EXPECT_EQ(gate.counters().bogus_commands, 1u);
  EXPECT_EQ(gate.counters().stale_intervals, 1u);
}

TEST_F(Gate, a_command_of_another_run_of_the_same_robot_is_bogus) {
  // GIVEN a restarted plant at k = 3 again  WHEN a command echoes the old run's stamp of k = 3
  onTimeUntil(0, 3);
  sample(3);
  const GateCommand other_run{3, tokenOf(3) - 5, Vec2{1, 1}};
  EXPECT_FALSE(gate.answersSampled(other_run));
  // THEN it is not applied
  EXPECT_TRUE(gate.update(timeOf(3), &other_run).reasons & kGateCommandBogus);
  EXPECT_EQ(gate.level(), GateLevel::kStop);
}

TEST_F(Gate, a_command_for_a_step_older_than_the_gate_remembers_is_bogus) {
  const auto n = static_cast<std::int64_t>(CommandGate::kRemembered);
  for (std::int64_t k = 0; k <= n; ++k) sample(k);
  // Step 0's slot now holds step n: its answer is not one of this run's remembered states.
  EXPECT_FALSE(gate.answersSampled(answer(0)));
  EXPECT_TRUE(gate.answersSampled(answer(1)));
}

TEST_F(Gate, an_answer_to_any_copy_of_a_resent_state_answers_it) {
  sample(0);
  gate.resent(0, tokenOf(0) + 3);
  gate.resent(0, tokenOf(0) + 7);
  EXPECT_TRUE(gate.answersNewest(GateCommand{0, tokenOf(0), {}}));
  EXPECT_TRUE(gate.answersNewest(GateCommand{0, tokenOf(0) + 7, {}}));
  EXPECT_FALSE(gate.answersNewest(GateCommand{0, tokenOf(0) + 8, {}}));
  EXPECT_FALSE(gate.answersNewest(GateCommand{0, tokenOf(0) - 1, {}}));
}

TEST_F(Gate, a_stop_hold_keeps_braking_until_usable_commands_have_been_there_that_long) {
  // GIVEN a gate that wants 8 periods of usable commands before driving after a Stop
  config.stop_hold_s = 8 * kT;
  gate = CommandGate{config};
  sample(0);
  gate.update(0.0, nullptr);
  // WHEN on-time commands come  THEN it brakes until the hold is over
  const std::int64_t hold = stepsIn(config.stop_hold_s);
  for (std::int64_t k = 1; k <= hold; ++k) EXPECT_FALSE(onTime(k).applied) << "k = " << k;
  EXPECT_TRUE(onTime(hold + 1).applied);
  EXPECT_EQ(gate.level(), GateLevel::kDegraded);
}

TEST_F(Gate, a_non_finite_torque_latches_the_estop_until_a_clear_request_with_nothing_left) {
  onTimeUntil(0, 5);
  // GIVEN a NaN torque  THEN E-stop at once, braking
  sample(5);
  const GateCommand nan{5, tokenOf(5), Vec2{std::numeric_limits<double>::quiet_NaN(), 0}};
  const GateOutput out = gate.update(timeOf(5), &nan);
  EXPECT_FALSE(out.applied);
  EXPECT_EQ(out.tau_Nm, Vec2::Zero());
  EXPECT_EQ(out.level, GateLevel::kEstop);
  EXPECT_TRUE(gate.levelReasons() & kGateNonFinite);
  // WHEN good commands come again, for longer than every hold  THEN it stays latched
  EXPECT_EQ(onTimeUntil(6, 6 + 3 * stepsIn(config.clear_hold_s)).level, GateLevel::kEstop);
  // WHEN a clear request comes while the newest command is still non-finite  THEN latched
  const std::int64_t k = 6 + 3 * stepsIn(config.clear_hold_s);
  sample(k);
  const GateCommand nan_again{k, tokenOf(k), Vec2{0, std::numeric_limits<double>::infinity()}};
  EXPECT_EQ(gate.update(timeOf(k), &nan_again, {.clear_estop = true}).level, GateLevel::kEstop);
  EXPECT_EQ(gate.counters().estop_clears, 0u);
  // WHEN a clear request comes with a good command  THEN Stop (this interval still brakes)…
  sample(k + 1);
  const GateCommand good = answer(k + 1);
  const GateOutput cleared = gate.update(timeOf(k + 1), &good, {.clear_estop = true});
  EXPECT_EQ(cleared.level, GateLevel::kStop);
  EXPECT_FALSE(cleared.applied);
  EXPECT_EQ(gate.counters().estop_clears, 1u);
  // …then drives (Degraded) on the next usable command, Nominal after the hold
  EXPECT_TRUE(onTime(k + 2).applied);
  EXPECT_EQ(gate.level(), GateLevel::kDegraded);
  EXPECT_EQ(onTimeUntil(k + 3, k + 3 + stepsIn(config.clear_hold_s)).level, GateLevel::kNominal);
  EXPECT_EQ(gate.counters().estops, 1u);
}

TEST_F(Gate, an_estop_request_latches_and_a_clear_only_counts_once_the_request_is_gone) {
  onTimeUntil(0, 5);
  sample(5);
  const GateCommand c5 = answer(5);
  EXPECT_EQ(gate.update(timeOf(5), &c5, {.estop = true}).level, GateLevel::kEstop);
  EXPECT_TRUE(gate.levelReasons() & kGateEstopRequest);
  // WHEN the request is still asserted together with the clear  THEN latched
  sample(6);
  const GateCommand c6 = answer(6);
  EXPECT_EQ(gate.update(timeOf(6), &c6, {.estop = true, .clear_estop = true}).level,
            GateLevel::kEstop);
  // WHEN the request is released but no clear comes  THEN latched
  EXPECT_EQ(onTime(7).level, GateLevel::kEstop);
  // WHEN a clear comes alone  THEN Stop
  sample(8);
  const GateCommand c8 = answer(8);
  EXPECT_EQ(gate.update(timeOf(8), &c8, {.clear_estop = true}).level, GateLevel::kStop);
  EXPECT_EQ(gate.counters().estops, 1u);
  EXPECT_EQ(gate.counters().estop_clears, 1u);
}

TEST_F(Gate, a_clear_request_outside_an_estop_changes_nothing) {
  sample(0);
  gate.update(0.0, nullptr, {.clear_estop = true});
  EXPECT_EQ(gate.level(), GateLevel::kStop);  // a Stop is left by a usable command, not a clear
  sample(1);
  gate.update(timeOf(1), nullptr, {.clear_estop = true});
  EXPECT_EQ(gate.level(), GateLevel::kStop);
  EXPECT_EQ(gate.counters().estop_clears, 0u);
}

TEST_F(Gate, a_stale_command_while_degraded_escalates_to_stop_at_once) {
  onTimeUntil(0, 3);
  sample(3);
  const GateCommand late = answer(2);
  gate.update(timeOf(3), &late);
  ASSERT_EQ(gate.level(), GateLevel::kDegraded);
  sample(4);
  EXPECT_EQ(gate.update(timeOf(4), nullptr).level, GateLevel::kStop);
  EXPECT_EQ(gate.counters().escalations, 2u);
}

TEST_F(Gate, a_non_finite_time_makes_the_command_stale) {
  sample(0);
  const GateCommand c = answer(0);
  EXPECT_TRUE(gate.update(std::numeric_limits<double>::quiet_NaN(), &c).reasons &
              kGateCommandStale);
  EXPECT_EQ(gate.level(), GateLevel::kStop);
}

TEST_F(Gate, level_names) {
  EXPECT_STREQ(gateLevelName(GateLevel::kNominal), "nominal");
  EXPECT_STREQ(gateLevelName(GateLevel::kDegraded), "degraded");
  EXPECT_STREQ(gateLevelName(GateLevel::kStop), "stop");
  EXPECT_STREQ(gateLevelName(GateLevel::kEstop), "estop");
}

}  // namespace
}  // namespace nadc
