// The plant's logic (plant_sim/plant_loop.hpp) in-process with fake I/O: samples in, time in,
// what to publish out. No DDS, no threads, no clocks: time is synthetic.
#include "plant_loop.hpp"

#include <gtest/gtest.h>

#include <limits>

namespace nadc::plant {
namespace {

constexpr std::uint32_t kRobot = 1;

Scenario shortScenario(TimingMode mode) {
  Scenario s;
  s.timing.mode = mode;
  s.timing.duration_s = 1.0;
  s.disturbances = DisturbanceSchedule{};  // none scheduled: the tests inject their own
  return s;
}

// The controller's answer to a published state (the fake controller of these tests).
TorqueSample answerTo(const StateSample& s, Vec2 tau = Vec2{0.8, 0.6}) {
  return TorqueSample{s.robot_id, s.k, s.sent_ns, tau};
}

// A varying torque within the actuator limit, so that saturation does not mask a difference.
Vec2 torqueOf(long k) { return Vec2{1.0 + 0.01 * static_cast<double>(k % 7), 0.9}; }

TEST(PlantLoopLockstep, answers_a_step_only_with_the_command_for_that_state_of_this_run) {
  // GIVEN a lockstep plant that published state 0
  PlantLoop loop(shortScenario(TimingMode::kLockstep), kRobot);
  const StateSample s0 = loop.sample(0.0, /*sent_ns=*/5000);
  ASSERT_TRUE(loop.waitsForAnswer());
  // THEN a command for another step, or echoing another send (another run), is no answer
  EXPECT_FALSE(loop.isAnswer(TorqueSample{kRobot, 1, 5000, {}}));
  EXPECT_FALSE(loop.isAnswer(TorqueSample{kRobot, 0, 4999, {}}));
  EXPECT_TRUE(loop.isAnswer(answerTo(s0)));
  // WHEN the state is repeated (no answer yet)  THEN an answer to either copy answers it
  const StateSample again = loop.resend(6000);
  EXPECT_EQ(again.k, 0);
  EXPECT_TRUE(loop.isAnswer(answerTo(again)));
  EXPECT_TRUE(loop.isAnswer(answerTo(s0)));
  // WHEN it is answered  THEN the plant moves to step 1, and the old answer is no answer to it
  loop.integrateAnswer(answerTo(s0));
  EXPECT_EQ(loop.step(), 1);
  const StateSample s1 = loop.sample(0.0, 7000);
  EXPECT_FALSE(loop.isAnswer(answerTo(s0)));
  EXPECT_TRUE(loop.isAnswer(answerTo(s1)));
}

TEST(PlantLoopLockstep, the_gate_passes_every_answer_through_bit_for_bit) {
  // GIVEN the same scenario driven by the plant logic and by the bare simulator
  const Scenario scenario = shortScenario(TimingMode::kLockstep);
  PlantLoop loop(scenario, kRobot);
  RobotSimulator bare(simulatorConfig(scenario), initialPlantState(scenario, kRobot),
                      noiseSeed(scenario, kRobot));
  // WHEN every state is answered with a torque  THEN the published states are identical
  std::int64_t sent_ns = 1;
  long states = 0;
  while (!loop.finished()) {
    const StateSample s = loop.sample(0.0, ++sent_ns);
    const Measurement m = bare.sample();
    ASSERT_EQ(s.k, bare.step());
    ASSERT_EQ(s.true_state, bare.state()) << "k = " << s.k;
    ASSERT_EQ(s.measured.pose, m.pose) << "k = " << s.k;
    ASSERT_EQ(s.tau_applied_Nm, bare.lastApplied()) << "k = " << s.k;
    const GateOutput out = loop.integrateAnswer(answerTo(s, torqueOf(s.k)));
    ASSERT_EQ(out.level, GateLevel::kNominal);
    if (s.k < scenario.steps()) bare.advance(torqueOf(s.k));
    ++states;
  }
  EXPECT_EQ(states, scenario.steps() + 1);
  EXPECT_EQ(loop.gate().counters().stale_intervals, 0u);
  EXPECT_EQ(loop.gate().counters().braked_intervals, 0u);
}

TEST(PlantLoopLockstep, applies_a_disturbance_at_its_time) {
  // GIVEN two plants driven alike, one with a 15 kg payload injected for t = 0.5 s
  const Scenario scenario = shortScenario(TimingMode::kLockstep);
  PlantLoop plain(scenario, kRobot), loaded(scenario, kRobot);
  DisturbanceEvent payload;
  payload.kind = DisturbanceEvent::Kind::kPayload;
  payload.time_s = 0.5;
  payload.payload = Payload{15.0, 0.1};
  ASSERT_TRUE(loaded.inject(payload));
  // WHEN both run  THEN their states are identical up to t = 0.5 s and differ after it
  const long k_d = std::lround(payload.time_s / scenario.timing.T_s);
  std::int64_t sent_ns = 1;
  while (!plain.finished()) {
    const StateSample a = plain.sample(0.0, ++sent_ns);
    const StateSample b = loaded.sample(0.0, sent_ns);
    if (a.k <= k_d)
      ASSERT_EQ(a.true_state, b.true_state) << "k = " << a.k;
    else
      EXPECT_NE(a.true_state, b.true_state) << "k = " << a.k;
    EXPECT_EQ(b.disturbances_applied, 1u);
    plain.integrateAnswer(answerTo(a, torqueOf(a.k)));
    loaded.integrateAnswer(answerTo(b, torqueOf(b.k)));
  }
}

TEST(PlantLoop, counts_each_received_command_by_its_writer_and_its_step) {
  // GIVEN a plant and two controllers' writers A and B (a primary and its standby)
  PlantLoop loop(shortScenario(TimingMode::kRealtime), kRobot);
  OwnerChanges::WriterId a{}, b{};
  a[0] = 1;
  b[0] = 2;
  const auto from = [](const OwnerChanges::WriterId& w, std::int64_t k) {
    TorqueSample t{kRobot, k, 0, {}};
    t.writer = w;
    return t;
  };
  // WHEN A answers 0 and 1, B takes over at 1 (a step A answered) and answers 2 twice, then
  // A answers 3
  const bool changed[] = {loop.noteReceived(from(a, 0)), loop.noteReceived(from(a, 1)),
                          loop.noteReceived(from(b, 1)), loop.noteReceived(from(b, 2)),
                          loop.noteReceived(from(b, 2)), loop.noteReceived(from(a, 3))};
  // THEN the owner changed at B's first command and at A's return only; two commands were for
  // a step already commanded
  const bool expected[] = {false, false, true, false, false, true};
  for (std::size_t i = 0; i < std::size(changed); ++i) EXPECT_EQ(changed[i], expected[i]) << i;
  EXPECT_EQ(loop.received().commands, 6u);
  EXPECT_EQ(loop.received().duplicates, 2u);
  EXPECT_EQ(loop.received().writers.changes(), 2u);
  EXPECT_EQ(loop.received().writers.owner(), a);
}

TEST(PlantLoop, refuses_a_non_finite_command_and_ignores_other_robots) {
  PlantLoop loop(shortScenario(TimingMode::kLockstep), kRobot);
  const StateSample s0 = loop.sample(0.0, 10);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(loop.admit(answerTo(s0, Vec2{nan, 0})), Admission::kRefused);
  EXPECT_EQ(loop.admit(answerTo(s0, Vec2{0, std::numeric_limits<double>::infinity()})),
            Admission::kRefused);
  EXPECT_EQ(loop.admit(TorqueSample{kRobot, -1, 10, {}}), Admission::kRefused);
  EXPECT_EQ(loop.admit(TorqueSample{kRobot + 1, 0, 10, {1, 1}}), Admission::kOtherRobot);
  EXPECT_EQ(loop.admit(answerTo(s0)), Admission::kAccepted);
  // Even when handed over regardless, the gate brakes and latches the E-stop.
  const GateOutput out = loop.integrateAnswer(answerTo(s0, Vec2{nan, 0}));
  EXPECT_FALSE(out.applied);
  EXPECT_EQ(out.level, GateLevel::kEstop);
  EXPECT_EQ(loop.robot().lastApplied(), Vec2::Zero());
}

class PlantLoopRealtime : public ::testing::Test {
 protected:
  Scenario scenario = shortScenario(TimingMode::kRealtime);
  PlantLoop loop{scenario, kRobot};
  double T = scenario.timing.T_s;
  std::int64_t sent_ns = 100;

  // Closes the loop: state 0 and its answer (the wait of the first realtime sample).
  void start() {
    const StateSample s0 = loop.sample(0.0, ++sent_ns);
    ASSERT_TRUE(loop.waitsForAnswer());
    loop.integrateAnswer(answerTo(s0));
    ASSERT_FALSE(loop.waitsForAnswer());
  }
};

TEST_F(PlantLoopRealtime, applies_a_command_younger_than_the_deadline_exactly) {
  start();
  // GIVEN state 1 sampled at t = T  WHEN its answer is applied half a deadline later
  const StateSample s1 = loop.sample(T, ++sent_ns);
  const Vec2 tau{1.25, -0.5};
  const TorqueSample w = answerTo(s1, tau);
  const GateOutput out = loop.integrate(T + 0.5 * scenario.timing.deadline_s, &w);
  // THEN it is the torque applied on [t_1, t_2), and its age is what the clock says
  EXPECT_TRUE(out.applied);
  EXPECT_EQ(loop.robot().lastApplied(), tau);
  EXPECT_DOUBLE_EQ(out.age_s, 0.5 * scenario.timing.deadline_s);
  EXPECT_EQ(loop.sample(2 * T, ++sent_ns).stale_intervals, 0u);
}

TEST_F(PlantLoopRealtime, brakes_on_a_command_older_than_the_deadline_and_counts_it) {
  start();
  // GIVEN the answer to state 1, and no newer one  WHEN state 1 is older than the deadline
  const StateSample s1 = loop.sample(T, ++sent_ns);
  const TorqueSample w1 = answerTo(s1, Vec2{1.25, -0.5});
  loop.integrate(T, &w1);
  const double late_s = T + scenario.timing.deadline_s + T;  // past the deadline of state 1
  loop.sample(late_s, ++sent_ns);
  const GateOutput out = loop.integrate(late_s, &w1);
  // THEN zero torque on that interval, counted as stale and late in the next state
  EXPECT_FALSE(out.applied);
  EXPECT_EQ(loop.robot().lastApplied(), Vec2::Zero());
  const StateSample next = loop.sample(late_s + T, ++sent_ns);
  EXPECT_EQ(next.stale_intervals, 1u);
  EXPECT_EQ(next.braked_intervals, 1u);  // what the planner's plan clock follows
  EXPECT_EQ(next.late_commands, 1u);
  EXPECT_EQ(next.tau_applied_Nm, Vec2::Zero());
  // WHEN a fresh answer comes  THEN it drives again at once (today's rule: stop hold 0)
  const TorqueSample fresh = answerTo(next, Vec2{0.75, 0.25});
  EXPECT_TRUE(loop.integrate(late_s + T, &fresh).applied);
  EXPECT_EQ(loop.robot().lastApplied(), fresh.tau_Nm);
}

TEST_F(PlantLoopRealtime, a_command_of_another_run_is_not_applied) {
  start();
  // GIVEN state 1  WHEN a command for k = 1 echoes another run's send stamp (a restarted plant)
  const StateSample s1 = loop.sample(T, ++sent_ns);
  const TorqueSample other_run{kRobot, s1.k, s1.sent_ns - 1000, Vec2{2, 2}};
  const GateOutput out = loop.integrate(T, &other_run);
  // THEN it is not applied
  EXPECT_FALSE(out.applied);
  EXPECT_TRUE(out.reasons & kGateCommandBogus);
  EXPECT_EQ(loop.robot().lastApplied(), Vec2::Zero());
}

TEST_F(PlantLoopRealtime, no_command_at_all_brakes) {
  start();
  loop.sample(T, ++sent_ns);
  EXPECT_FALSE(loop.integrate(T, nullptr).applied);
  EXPECT_EQ(loop.gate().counters().stale_intervals, 1u);
}

TEST_F(PlantLoopRealtime, an_operator_estop_brakes_until_its_clear_and_the_newest_request_wins) {
  start();
  double t = T;
  const auto step = [&](bool expect_applied) {
    const StateSample s = loop.sample(t, ++sent_ns);
    const TorqueSample w = answerTo(s, Vec2{1.0, 0.5});
    const GateOutput out = loop.integrate(t, &w);
    EXPECT_EQ(out.applied, expect_applied) << "t = " << t;
    t += T;
    return out;
  };
  step(true);
  // GIVEN a clear then an E-stop before one interval  THEN the E-stop (the newer) holds
  loop.requestGate(false);
  loop.requestGate(true);
  EXPECT_EQ(step(false).level, GateLevel::kEstop);
  EXPECT_EQ(loop.robot().lastApplied(), Vec2::Zero());
  // AND fresh on-time commands do not leave it: it is latched
  for (int i = 0; i < 8; ++i) EXPECT_EQ(step(false).level, GateLevel::kEstop);  // (20 steps in all)
  // WHEN cleared  THEN Stop for that interval, then it drives again (stop hold 0)
  loop.requestGate(false);
  EXPECT_EQ(step(false).level, GateLevel::kStop);
  EXPECT_NE(step(true).level, GateLevel::kEstop);
  EXPECT_EQ(loop.gate().counters().estops, 1u);
  EXPECT_EQ(loop.gate().counters().estop_clears, 1u);
  // AND the states count every braked interval, the E-stop's too (none of them stale): 9 of
  // the E-stop and 1 of the Stop after the clear
  const StateSample after = loop.sample(loop.time_s(), ++sent_ns);
  EXPECT_EQ(after.braked_intervals, 10u);
  EXPECT_EQ(after.stale_intervals, 0u);
}

}  // namespace
}  // namespace nadc::plant
