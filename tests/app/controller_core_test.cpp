// The controller's logic (services/controller/controller_core.hpp) in-process with fake I/O:
// the plant's logic (plant_sim/plant_loop.hpp) stands in for the plant, the scenario's
// trajectory for the planner. No DDS; threads only where --threads is tested.
#include "controller_core.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <map>
#include <thread>
#include <tuple>
#include <vector>

#include "plant_loop.hpp"

namespace nadc::controller {
namespace {

Scenario lockstepScenario() {
  Scenario s;
  s.timing.mode = TimingMode::kLockstep;
  s.timing.duration_s = 2.0;
  return s;
}

ReferenceSample referenceOf(const Scenario& scenario, std::uint32_t id, long k) {
  const TrajectoryConfig path = trajectoryForRobot(scenario, id);
  const double T = scenario.timing.T_s;
  return ReferenceSample{id, k, sampleTrajectory(path, static_cast<double>(k) * T),
                         sampleTrajectory(path, static_cast<double>(k + 1) * T)};
}

StateSample stateOf(const plant::StateSample& s) {
  return StateSample{s.robot_id,       s.k,      s.measured.pose, s.measured.nu_radps,
                     s.tau_applied_Nm, s.sent_ns};
}

// One robot's closed loop: the plant's logic answered by the controller's, step by step.
struct Loop {
  Loop(const Scenario& scenario_in, std::uint32_t robot_id)
      : scenario(scenario_in), id(robot_id), plant(scenario_in, robot_id) {}

  // Publishes the next state and its reference to `core`; returns what the core published.
  std::vector<StepResult> step(ControllerCore& core) {
    const plant::StateSample s = plant.sample(0.0, ++sent_ns);
    core.onReference(referenceOf(scenario, id, s.k));
    core.onState(stateOf(s));
    std::vector<StepResult> published;
    core.stepReady([&](const StepResult& r) {
      published.push_back(r);
      torques.push_back(r.out->tau_Nm);
    });
    if (!published.empty())
      plant.integrateAnswer(plant::TorqueSample{
          id, published.back().k, published.back().state_sent_ns, published.back().out->tau_Nm});
    return published;
  }
  void run(ControllerCore& core, long steps) {
    for (long i = 0; i < steps; ++i) ASSERT_EQ(step(core).size(), 1u) << "step " << i;
  }

  Scenario scenario;
  std::uint32_t id;
  plant::PlantLoop plant;
  std::int64_t sent_ns{0};
  std::vector<Vec2> torques;
};

bool sameEstimator(const ControllerState& a, const ControllerState& b) {
  return a.kalman.w == b.kalman.w && a.kalman.P == b.kalman.P;
}

TEST(ControllerCore, answers_each_state_once_and_drops_a_duplicate) {
  const Scenario scenario = lockstepScenario();
  ControllerCore core(scenario, ControllerKind::kAdaptive, nullptr, 1.0);
  Loop loop(scenario, 1);
  loop.run(core, 5);
  // GIVEN state 4 answered  WHEN it arrives again (a plant's repeat)  THEN no second answer
  const ControllerState before = *core.estimator(1);
  core.onState(StateSample{1, 4, Pose{0, 0, 0}, Vec2{0, 0}, Vec2{0, 0}, 99});
  EXPECT_EQ(core.stepReady([](const StepResult&) { FAIL() << "a duplicate was answered"; }), 0u);
  EXPECT_EQ(core.lastStep(1), 4);
  EXPECT_TRUE(sameEstimator(before, *core.estimator(1)));
}

TEST(ControllerCore, a_gap_in_the_states_restarts_the_history_without_a_kalman_update) {
  const Scenario scenario = lockstepScenario();
  ControllerCore core(scenario, ControllerKind::kAdaptive, nullptr, 1.0);
  Loop loop(scenario, 1);
  loop.run(core, 5);  // k = 0..4: an update on every step after the first
  const std::uint32_t updates = core.estimator(1)->kalman.updates;
  ASSERT_EQ(updates, 4u);
  // GIVEN states 5 and 6 lost (realtime keeps the newest; a stalled controller)  WHEN state 7
  // comes  THEN it is answered, but ν_6, τ_6 are unknown: no regressor, no Kalman update
  StateSample s = stateOf(loop.plant.sample(0.0, 100));
  s.k = 7;
  core.onReference(referenceOf(scenario, 1, 7));
  core.onState(s);
  EXPECT_EQ(core.stepReady([](const StepResult&) {}), 1u);
  EXPECT_EQ(core.estimator(1)->kalman.updates, updates);
  // …and state 8, right after 7, updates again
  s.k = 8;
  s.sent_ns = 101;
  core.onReference(referenceOf(scenario, 1, 8));
  core.onState(s);
  EXPECT_EQ(core.stepReady([](const StepResult&) {}), 1u);
  EXPECT_EQ(core.estimator(1)->kalman.updates, updates + 1);
}

TEST(ControllerCore, realtime_sends_only_the_answer_to_the_newest_state_and_learns_from_all) {
  // GIVEN a realtime controller that answered states 0..4
  Scenario scenario = lockstepScenario();
  scenario.timing.mode = TimingMode::kRealtime;
  ControllerCore core(scenario, ControllerKind::kAdaptive, nullptr, 1.0);
  Loop loop(scenario, 1);
  loop.run(core, 5);
  const std::uint32_t updates = core.estimator(1)->kalman.updates;
  // WHEN states 5, 6 and 7 arrive at once (a backlog: a stall, a link back from a cut)
  StateSample s = stateOf(loop.plant.sample(0.0, 100));
  std::vector<StepResult> out;
  for (long k = 5; k <= 7; ++k) {
    s.k = k;
    core.onReference(referenceOf(scenario, 1, k));
    core.onState(s);
  }
  EXPECT_EQ(core.stepReady([&](const StepResult& r) { out.push_back(r); }), 3u);
  // THEN each is stepped in order (three Kalman updates), and only 7's torque is to be sent
  ASSERT_EQ(out.size(), 3u);
  EXPECT_TRUE(out[0].superseded);
  EXPECT_TRUE(out[1].superseded);
  EXPECT_FALSE(out[2].superseded);
  EXPECT_EQ(out[2].k, 7);
  EXPECT_EQ(core.estimator(1)->kalman.updates, updates + 3);
}

TEST(ControllerCore, realtime_does_not_send_the_answer_to_a_state_the_plan_has_passed) {
  // GIVEN a realtime controller that answered states 0..4; D: the plant's deadline in steps
  Scenario scenario = lockstepScenario();
  scenario.timing.mode = TimingMode::kRealtime;
  const long D = std::lround(std::ceil(scenario.timing.deadline_s / scenario.timing.T_s));
  ASSERT_GE(D, 1);
  ControllerCore core(scenario, ControllerKind::kAdaptive, nullptr, 1.0);
  Loop loop(scenario, 1);
  loop.run(core, 5);
  const std::uint32_t updates = core.estimator(1)->kalman.updates;
  StateSample s = stateOf(loop.plant.sample(0.0, 100));
  const auto answer = [&](long k, long newest_reference_k) {
    core.onReference(referenceOf(scenario, 1, newest_reference_k));
    s.k = k;
    core.onState(s);
    std::vector<StepResult> out;
    core.stepReady([&](const StepResult& r) { out.push_back(r); });
    EXPECT_EQ(out.size(), 1u) << "state " << k;
    return out.empty() ? StepResult{} : out[0];
  };
  // WHEN state 5 comes alone and the planner's newest reference is that of 5 + 2 + D (the
  // planner answers state j with reference j + 2: the plant is at state 5 + D, state 5's
  // deadline not yet passed)  THEN its torque is sent
  EXPECT_FALSE(answer(5, 5 + 2 + D).superseded);
  // WHEN state 6 comes alone (a backlog over several passes, after a link cut) and the newest
  // reference is that of 6 + 2 + D + 1 (the plant D + 1 periods past state 6)  THEN it trains
  // the estimator, but its torque would be stale at the plant: it is not sent
  const StepResult passed = answer(6, 6 + 2 + D + 1);
  EXPECT_TRUE(passed.superseded);
  EXPECT_EQ(core.estimator(1)->kalman.updates, updates + 2);
  // WHEN the planner is gone (its newest reference older than the state)  THEN the newest
  // reference is used and the torque sent, as before
  const StepResult late = answer(6 + 2 + D + 5, 3);
  EXPECT_FALSE(late.superseded);
  EXPECT_EQ(late.missing_reference, passed.missing_reference + 1);
}

TEST(ControllerCore, realtime_does_not_send_the_answer_to_a_state_older_than_the_deadline) {
  // GIVEN a realtime controller that answered states 0..4, whose plant's clock is 7 s behind
  // its own (another host) with 2 ms of latency at least; the references keep up
  Scenario scenario = lockstepScenario();
  scenario.timing.mode = TimingMode::kRealtime;
  const std::int64_t deadline_ns = std::llround(scenario.timing.deadline_s * 1e9);
  const std::int64_t T_ns = std::llround(scenario.timing.T_s * 1e9);
  const std::int64_t offset_ns = 7'000'000'000, latency_ns = 2'000'000;
  ControllerCore core(scenario, ControllerKind::kAdaptive, nullptr, 1.0);
  Loop loop(scenario, 1);
  loop.run(core, 5);
  StateSample s = stateOf(loop.plant.sample(0.0, 100));
  const auto answer = [&](long k, std::int64_t received_late_ns, std::int64_t stepped_late_ns) {
    core.onReference(referenceOf(scenario, 1, k));
    s.k = k;
    s.sent_ns = k * T_ns;
    s.received_ns = s.sent_ns + offset_ns + latency_ns + received_late_ns;
    core.onState(s);
    std::vector<StepResult> out;
    core.stepReady([&](const StepResult& r) { out.push_back(r); }, s.received_ns + stepped_late_ns);
    EXPECT_EQ(out.size(), 1u) << "state " << k;
    return out.empty() ? StepResult{} : out[0];
  };
  // WHEN states come with the least latency and are stepped at once  THEN answered
  EXPECT_FALSE(answer(5, 0, 0).superseded);
  EXPECT_FALSE(answer(6, 0, 0).superseded);
  // WHEN one is stepped just within the deadline of its sending  THEN answered
  EXPECT_FALSE(answer(7, 0, deadline_ns - latency_ns).superseded);
  // WHEN one arrives 3 s late (a backlog after a link cut, one state a pass), or is stepped so
  // late that even its age less the least latency (the estimate: never above the true age) is
  // past the deadline  THEN stepped, but its torque is not sent: the plant would refuse it
  EXPECT_TRUE(answer(8, 3'000'000'000, 0).superseded);
  EXPECT_FALSE(answer(9, 0, deadline_ns).superseded);  // true age deadline + latency: kept
  EXPECT_TRUE(answer(10, 0, deadline_ns + 1'000'000).superseded);
  // AND the late arrival did not move the clock estimate: the next fresh state is answered
  EXPECT_FALSE(answer(11, 0, 0).superseded);
  EXPECT_EQ(core.lastStep(1), 11);
}

TEST(ControllerCore, lockstep_waits_for_the_reference_of_the_state) {
  const Scenario scenario = lockstepScenario();
  ControllerCore core(scenario, ControllerKind::kAdaptive, nullptr, 1.0);
  plant::PlantLoop plant(scenario, 1);
  const plant::StateSample s0 = plant.sample(0.0, 1);
  // GIVEN state 0 without Reference 0  THEN nothing is stepped…
  core.onState(stateOf(s0));
  EXPECT_EQ(core.stepReady([](const StepResult&) {}), 0u);
  // …WHEN Reference 0 comes  THEN state 0 is answered, echoing its stamp
  core.onReference(referenceOf(scenario, 1, 0));
  std::vector<StepResult> out;
  EXPECT_EQ(core.stepReady([&](const StepResult& r) { out.push_back(r); }), 1u);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].k, 0);
  EXPECT_EQ(out[0].state_sent_ns, s0.sent_ns);
}

TEST(ControllerCore, keeps_one_estimator_per_robot) {
  // GIVEN one core serving robots 1 and 2, interleaved
  const Scenario scenario = lockstepScenario();
  ControllerCore shared(scenario, ControllerKind::kAdaptive, nullptr, 1.0);
  Loop one(scenario, 1), two(scenario, 2);
  std::vector<std::uint32_t> seen;
  ControllerCore alone(scenario, ControllerKind::kAdaptive, nullptr, 1.0,
                       [&](std::uint32_t id) { seen.push_back(id); });
  Loop two_alone(scenario, 2);
  for (int i = 0; i < 30; ++i) {
    one.step(shared);
    two.step(shared);
    two_alone.step(alone);
  }
  // THEN robot 2's estimator and torques are exactly those of a core serving robot 2 alone
  ASSERT_EQ(shared.robots(), 2u);
  EXPECT_NE(shared.estimator(1), shared.estimator(2));
  EXPECT_TRUE(sameEstimator(*shared.estimator(2), *alone.estimator(2)));
  EXPECT_EQ(two.torques, two_alone.torques);
  // …and robot 1's differs (another path, another seed): the two are not one estimator
  EXPECT_FALSE(sameEstimator(*shared.estimator(1), *shared.estimator(2)));
  EXPECT_EQ(seen, std::vector<std::uint32_t>{2});  // the new-robot hook, once
}

TEST(ControllerCore, starts_each_pass_one_robot_further_so_no_robot_is_always_served_last) {
  // GIVEN one core serving robots 1, 2 and 3, every pass with a state of each
  const Scenario scenario = lockstepScenario();
  ControllerCore core(scenario, ControllerKind::kAdaptive, nullptr, 1.0);
  std::vector<plant::PlantLoop> plants;
  for (std::uint32_t id = 1; id <= 3; ++id) plants.emplace_back(scenario, id);
  std::vector<std::uint32_t> firsts, lasts;
  for (int pass = 0; pass < 4; ++pass) {
    for (plant::PlantLoop& p : plants) {
      const plant::StateSample s = p.sample(0.0, pass + 1);
      core.onReference(referenceOf(scenario, s.robot_id, s.k));
      core.onState(stateOf(s));
    }
    std::vector<StepResult> published;
    core.stepReady([&](const StepResult& r) { published.push_back(r); });
    ASSERT_EQ(published.size(), 3u) << "pass " << pass;
    firsts.push_back(published.front().robot_id);
    lasts.push_back(published.back().robot_id);
    for (std::size_t i = 0; i < 3; ++i) {
      plants[published[i].robot_id - 1].integrateAnswer(
          plant::TorqueSample{published[i].robot_id, published[i].k, published[i].state_sent_ns,
                              published[i].out->tau_Nm});
    }
  }
  // THEN the first robot served moves on by one each pass (round robin), and so does the last
  EXPECT_EQ(firsts, (std::vector<std::uint32_t>{1, 2, 3, 1}));
  EXPECT_EQ(lasts, (std::vector<std::uint32_t>{3, 1, 2, 3}));
}

TEST(ControllerCore, publishes_the_diagnostics_of_every_nth_step_only) {
  // GIVEN diagnostics.every_n_steps = 4
  Scenario scenario = lockstepScenario();
  scenario.diagnostics.every_n_steps = 4;
  ControllerCore core(scenario, ControllerKind::kAdaptive, nullptr, 1.0);
  Loop loop(scenario, 1);
  // WHEN 10 steps run THEN every step is answered, and steps 0, 4 and 8 carry diagnostics
  std::vector<long> with_diagnostics;
  for (int i = 0; i < 10; ++i) {
    const std::vector<StepResult> published = loop.step(core);
    ASSERT_EQ(published.size(), 1u);
    if (published[0].diagnostics) with_diagnostics.push_back(published[0].k);
  }
  EXPECT_EQ(with_diagnostics, (std::vector<long>{0, 4, 8}));
}

TEST(ControllerCore, threads_give_every_robot_the_one_thread_result_bit_for_bit) {
  // GIVEN a core on 3 threads and one on 1, each serving robots 1-5: lockstep, a closed loop
  // per robot; realtime, two states of each robot pending at every pass (a backlog)
  Scenario scenario = lockstepScenario();
  for (TimingMode mode : {TimingMode::kLockstep, TimingMode::kRealtime}) {
    scenario.timing.mode = mode;
    const bool backlog = mode == TimingMode::kRealtime;
    ControllerCore threaded(scenario, ControllerKind::kAdaptive, nullptr, 1.0, {}, 3);
    ControllerCore single(scenario, ControllerKind::kAdaptive, nullptr, 1.0);
    std::vector<plant::PlantLoop> plants;
    for (std::uint32_t id = 1; id <= 5; ++id) plants.emplace_back(lockstepScenario(), id);
    std::map<std::uint32_t, std::vector<long>> ks;  // what the threaded core published
    for (int pass = 0; pass < 20; ++pass) {
      for (plant::PlantLoop& p : plants) {
        StateSample s = stateOf(p.sample(0.0, pass + 1));
        for (long extra = 0; extra < (backlog ? 2 : 1); ++extra) {
          if (backlog) s.k = 2 * pass + extra;
          for (ControllerCore* core : {&threaded, &single}) {
            core->onReference(referenceOf(scenario, s.robot_id, s.k));
            core->onState(s);
          }
        }
      }
      // Each robot's steps: k, superseded, torque (a round of one step per robot on the
      // threads interleaves the robots of a backlog differently, each robot's order is kept).
      using Steps = std::map<std::uint32_t, std::vector<std::tuple<long, bool, double, double>>>;
      Steps a, b;
      std::vector<StepResult> answered;
      threaded.stepReady([&](const StepResult& r) {
        a[r.robot_id].emplace_back(r.k, r.superseded, r.out->tau_Nm(0), r.out->tau_Nm(1));
        ks[r.robot_id].push_back(r.k);
        answered.push_back(r);
      });
      single.stepReady([&](const StepResult& r) {
        b[r.robot_id].emplace_back(r.k, r.superseded, r.out->tau_Nm(0), r.out->tau_Nm(1));
      });
      // WHEN both step THEN each robot gets the same steps with the same torques
      ASSERT_EQ(answered.size(), backlog ? 10u : 5u) << "pass " << pass;
      EXPECT_EQ(a, b) << "pass " << pass;
      if (backlog) continue;
      for (const StepResult& r : answered)
        plants[r.robot_id - 1].integrateAnswer(
            plant::TorqueSample{r.robot_id, r.k, r.state_sent_ns, r.out->tau_Nm});
    }
    // THEN every estimator is bit for bit the single thread's, and each robot's steps came
    // in k order, every one of them
    for (std::uint32_t id = 1; id <= 5; ++id) {
      EXPECT_TRUE(sameEstimator(*threaded.estimator(id), *single.estimator(id))) << id;
      EXPECT_TRUE(std::is_sorted(ks[id].begin(), ks[id].end())) << id;
      EXPECT_EQ(ks[id].size(), backlog ? 40u : 20u) << id;
    }
  }
}

TEST(ControllerCore, rejects_a_bad_state_without_changing_its_estimator) {
  const Scenario scenario = lockstepScenario();
  ControllerCore core(scenario, ControllerKind::kAdaptive, nullptr, 1.0);
  Loop loop(scenario, 1);
  loop.run(core, 9);
  const ControllerState at_9 = *core.estimator(1);
  loop.run(core, 1);
  const ControllerState before = *core.estimator(1);
  ASSERT_FALSE(sameEstimator(at_9, before));  // positive control: a good state changes it
  // GIVEN a state with a NaN position  WHEN it is stepped
  const double nan = std::numeric_limits<double>::quiet_NaN();
  core.onReference(referenceOf(scenario, 1, 10));
  core.onState(StateSample{1, 10, Pose{nan, 0, 0}, Vec2{1, 1}, Vec2{0, 0}, 1234});
  std::vector<StepResult> out;
  core.stepReady([&](const StepResult& r) {
    out.push_back(r);
    EXPECT_EQ(r.out->status, StepStatus::kRejectedInput);
  });
  // THEN it is answered as rejected, the estimator unchanged, the rejection counted
  ASSERT_EQ(out.size(), 1u);
  EXPECT_TRUE(sameEstimator(before, *core.estimator(1)));
  EXPECT_EQ(core.estimator(1)->rejected, before.rejected + 1);
}

TEST(ControllerCore, a_new_plant_run_is_answered_from_its_first_step_with_the_estimator_kept) {
  const Scenario scenario = lockstepScenario();
  ControllerCore core(scenario, ControllerKind::kAdaptive, nullptr, 1.0);
  Loop first(scenario, 1);
  first.run(core, 20);
  const ControllerState learned = *core.estimator(1);
  // GIVEN a restarted plant (k = 0 again)  WHEN its run is announced
  core.onNewRun(1, 0);
  EXPECT_TRUE(sameEstimator(learned, *core.estimator(1)));
  EXPECT_FALSE(core.estimator(1)->has_history);
  // THEN its k = 0 is answered although 0 < the last step of the old run
  Loop second(scenario, 1);
  EXPECT_EQ(second.step(core).size(), 1u);
  EXPECT_EQ(core.lastStep(1), 0);
}

class ControllerCoreCheckpoint : public ::testing::Test {
 protected:
  std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("nadc_app_ckpt_" + std::to_string(::getpid()));
  void TearDown() override { std::filesystem::remove_all(dir); }
};

TEST_F(ControllerCoreCheckpoint, a_restarted_controller_resumes_where_the_checkpoint_left_off) {
  const Scenario scenario = lockstepScenario();
  const ControllerConfig config = controllerConfig(scenario, ControllerKind::kAdaptive);
  // GIVEN an uninterrupted run of 30 steps
  ControllerCore uninterrupted(scenario, ControllerKind::kAdaptive, nullptr, 1.0);
  Loop reference(scenario, 1);
  reference.run(uninterrupted, 30);
  // WHEN another run stops cleanly after 20 steps and a new controller takes over
  Loop loop(scenario, 1);
  {
    CheckpointStore store(dir, config);
    ControllerCore before(scenario, ControllerKind::kAdaptive, &store, 1.0);
    loop.run(before, 20);
    before.finish();  // writes robot_1.ckpt (state after step 19)
  }
  CheckpointStore store(dir, config);
  ControllerCore after(scenario, ControllerKind::kAdaptive, &store, 1.0);
  loop.run(after, 10);
  // THEN the torques and the estimator are bit for bit those of the uninterrupted run
  EXPECT_EQ(loop.torques, reference.torques);
  EXPECT_TRUE(sameEstimator(*after.estimator(1), *uninterrupted.estimator(1)));
  // Positive control: a cold controller taking over at step 20 does not match.
  Loop cold_loop(scenario, 1);
  ControllerCore warm(scenario, ControllerKind::kAdaptive, nullptr, 1.0);
  cold_loop.run(warm, 20);
  ControllerCore cold(scenario, ControllerKind::kAdaptive, nullptr, 1.0);
  cold_loop.run(cold, 10);
  EXPECT_NE(cold_loop.torques, reference.torques);
}

TEST_F(ControllerCoreCheckpoint, a_primary_and_its_standby_share_the_folder_without_a_lost_write) {
  const Scenario scenario = lockstepScenario();
  const ControllerConfig config = controllerConfig(scenario, ControllerKind::kAdaptive);
  ControllerCore core(scenario, ControllerKind::kAdaptive, nullptr, 1.0);
  Loop loop(scenario, 1);
  loop.run(core, 5);
  const ControllerState state = *core.estimator(1);
  // GIVEN two stores on one folder in one process (one pid, like two containers' pid 7)
  CheckpointStore primary(dir, config), standby(dir, config);
  // WHEN both write robot 1's checkpoint at once, many times
  constexpr int kWrites = 100;
  std::thread other([&] {
    for (int i = 0; i < kWrites; ++i) standby.save(1, 2 * i + 1, state);
  });
  for (int i = 0; i < kWrites; ++i) primary.save(1, 2 * i, state);
  other.join();
  // THEN no write was lost, the file holds one whole checkpoint, and no temporary file is left
  EXPECT_EQ(primary.failedWrites(), 0u);
  EXPECT_EQ(standby.failedWrites(), 0u);
  const auto loaded = primary.load(1);
  ASSERT_NE(loaded, nullptr);
  EXPECT_TRUE(sameEstimator(loaded->state, state));
  int files = 0;
  for ([[maybe_unused]] const auto& entry : std::filesystem::directory_iterator(dir)) ++files;
  EXPECT_EQ(files, 1);
}

}  // namespace
}  // namespace nadc::controller
