// The failsafe state machine with synthetic time.
#include "nadc/health/failsafe.hpp"

#include <gtest/gtest.h>

#include <limits>

namespace nadc {
namespace {

class Failsafe : public ::testing::Test {
 protected:
  FailsafeConfig config;  // timeout 0.1 s, hold 1 s, errors 0.2 / 1 / 3 m
  FailsafeState state;

  FailsafeAction at(double t, FailsafeInputs in = {}) {
    in.t_s = t;
    return failsafeUpdate(config, state, in);
  }
  static FailsafeInputs stale() {
    FailsafeInputs in;
    in.command_age_s = 0.5;
    return in;
  }
  static FailsafeInputs error(double m) {
    FailsafeInputs in;
    in.tracking_error_m = m;
    return in;
  }
};

TEST_F(Failsafe, clear_inputs_stay_nominal_and_apply_the_command) {
  for (double t = 0; t < 5; t += 0.05) EXPECT_EQ(at(t), FailsafeAction::kApplyCommand);
  EXPECT_EQ(state.level, FailsafeLevel::kNominal);
  EXPECT_EQ(state.escalations, 0u);
}

TEST_F(Failsafe, stale_command_brakes_at_once_and_steps_down_one_level_per_hold) {
  // GIVEN a nominal robot  WHEN the newest command is older than the timeout
  at(0.0);
  EXPECT_EQ(at(0.05, stale()), FailsafeAction::kBrake);
  // THEN it stops at once, with the reason
  EXPECT_EQ(state.level, FailsafeLevel::kStop);
  EXPECT_TRUE(state.reasons & kReasonCommandStale);
  // WHEN commands resume, it stays stopped for the hold time…
  at(0.10);
  EXPECT_EQ(at(1.05), FailsafeAction::kBrake);
  // …then goes to Degraded (driving again), and to Nominal only after a second hold.
  EXPECT_EQ(at(1.10), FailsafeAction::kApplyCommand);
  EXPECT_EQ(state.level, FailsafeLevel::kDegraded);
  at(2.05);
  EXPECT_EQ(state.level, FailsafeLevel::kDegraded);
  at(2.10);
  EXPECT_EQ(state.level, FailsafeLevel::kNominal);
}

TEST_F(Failsafe, a_new_trigger_during_the_hold_restarts_it) {
  at(0.0, stale());
  at(0.5);           // clear since 0.5
  at(0.9, stale());  // triggered again
  at(1.6);           // clear since 1.6
  EXPECT_EQ(state.level, FailsafeLevel::kStop);
  at(2.5);
  EXPECT_EQ(state.level, FailsafeLevel::kStop);
  at(2.6);
  EXPECT_EQ(state.level, FailsafeLevel::kDegraded);
}

TEST_F(Failsafe, degraded_escalates_to_stop_immediately) {
  at(0.0, error(0.5));
  EXPECT_EQ(state.level, FailsafeLevel::kDegraded);
  at(0.05, error(1.5));
  EXPECT_EQ(state.level, FailsafeLevel::kStop);
  EXPECT_EQ(state.escalations, 2u);
}

TEST_F(Failsafe, estop_latches_until_an_explicit_reset_while_clear) {
  // GIVEN a tracking error beyond the E-stop bound
  EXPECT_EQ(at(0.0, error(5.0)), FailsafeAction::kBrake);
  EXPECT_EQ(state.level, FailsafeLevel::kEstop);
  // WHEN the error goes away, THEN it stays latched however long it waits
  for (double t = 0.05; t < 10; t += 0.05) at(t);
  EXPECT_EQ(state.level, FailsafeLevel::kEstop);
  // WHEN a reset is requested while the cause persists, THEN it is refused
  FailsafeInputs reset_while_bad = error(5.0);
  reset_while_bad.estop_reset_request = true;
  at(10.0, reset_while_bad);
  EXPECT_EQ(state.level, FailsafeLevel::kEstop);
  // WHEN a reset is requested while clear, THEN it goes to Stop (never straight to driving)
  FailsafeInputs reset;
  reset.estop_reset_request = true;
  EXPECT_EQ(at(10.05, reset), FailsafeAction::kBrake);
  EXPECT_EQ(state.level, FailsafeLevel::kStop);
  EXPECT_EQ(state.estop_resets, 1u);
  at(11.05);
  EXPECT_EQ(state.level, FailsafeLevel::kDegraded);
}

TEST_F(Failsafe, an_operator_request_or_a_non_finite_input_is_an_estop) {
  FailsafeInputs request;
  request.estop_request = true;
  at(0.0, request);
  EXPECT_EQ(state.level, FailsafeLevel::kEstop);
  EXPECT_TRUE(state.reasons & kReasonEstopRequest);

  FailsafeState other;
  FailsafeInputs nan = error(std::numeric_limits<double>::quiet_NaN());
  failsafeUpdate(config, other, nan);
  EXPECT_EQ(other.level, FailsafeLevel::kEstop);
  EXPECT_TRUE(other.reasons & kReasonNonFinite);
}

TEST_F(Failsafe, an_estimator_reset_keeps_the_robot_degraded_for_the_hold_time) {
  FailsafeInputs reset;
  reset.estimator_reset = true;
  at(0.0, reset);
  EXPECT_EQ(state.level, FailsafeLevel::kDegraded);
  EXPECT_TRUE(state.reasons & kReasonEstimatorReset);
  at(0.5);
  EXPECT_EQ(state.level, FailsafeLevel::kDegraded);  // reset still within the hold
  at(1.0);                                           // the reset is 1 s old: clear from here
  at(1.95);
  EXPECT_EQ(state.level, FailsafeLevel::kDegraded);
  at(2.0);
  EXPECT_EQ(state.level, FailsafeLevel::kNominal);
}

}  // namespace
}  // namespace nadc
