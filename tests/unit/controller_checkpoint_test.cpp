// Checkpoints of the controller's per-robot state (nadc/controller_checkpoint.hpp): a restore
// is bit-exact, and anything that is not exactly a checkpoint of this network is refused with
// the right reason and leaves the target untouched.
#include "nadc/record/controller_checkpoint.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <memory>
#include <vector>

#include "nadc/record/crc32.hpp"
#include "nadc/scenario/simulation.hpp"

namespace nadc {
namespace {

bool sameBits(const TraceRow& a, const TraceRow& b) {
  const auto va = traceValues(a), vb = traceValues(b);
  return std::memcmp(va.data(), vb.data(), sizeof(double) * va.size()) == 0;
}

// The adaptive controller of the paper scenario after `steps` steps of the closed loop, as a
// checkpoint (the loop itself is returned too, to go on with).
struct Checkpointed {
  std::unique_ptr<ClosedLoop> loop;
  std::unique_ptr<ControllerCheckpoint> checkpoint = std::make_unique<ControllerCheckpoint>();
};

Checkpointed runAndCheckpoint(const Scenario& scenario, long steps) {
  Checkpointed c;
  c.loop = std::make_unique<ClosedLoop>(scenario, 1);
  const ControllerConfig config = controllerConfig(scenario, ControllerKind::kAdaptive);
  const DynamicController controller(config);
  auto state = std::make_unique<ControllerState>();
  controller.initialise(*state, weightSeed(scenario, 1));
  while (c.loop->k() < steps) c.loop->step(controller, *state);
  exportCheckpoint(config, 1, steps - 1, *state, *c.checkpoint);
  return c;
}

std::vector<std::uint8_t> encode(const ControllerCheckpoint& c) {
  std::vector<std::uint8_t> bytes(checkpointBytes());
  EXPECT_EQ(encodeCheckpoint(c, bytes), bytes.size());
  return bytes;
}

// Rewrites the CRC after a deliberate edit, so that the check under test is the one that fires.
void resealCrc(std::vector<std::uint8_t>& bytes) {
  const std::uint32_t crc = crc32(std::span(bytes).first(bytes.size() - 4));
  for (int i = 0; i < 4; ++i)
    bytes[bytes.size() - 4 + i] = static_cast<std::uint8_t>(crc >> (8 * i));
}

class Refusal : public ::testing::Test {
 protected:
  void SetUp() override {
    Scenario scenario = paperScenario();
    scenario.timing.duration_s = 2.0;
    config_ = controllerConfig(scenario, ControllerKind::kAdaptive);
    bytes_ = encode(*runAndCheckpoint(scenario, 30).checkpoint);
    untouched_->k = 12345;
  }
  // Decodes into a target that must stay as it was.
  CheckpointCheck decode(const std::vector<std::uint8_t>& bytes, std::uint32_t robot_id = 1) {
    const CheckpointCheck check =
        decodeCheckpoint(bytes, checkpointIdentity(config_, robot_id), *untouched_);
    EXPECT_EQ(untouched_->k, 12345) << "a refused checkpoint was half-loaded";
    return check;
  }
  ControllerConfig config_;
  std::vector<std::uint8_t> bytes_;
  std::unique_ptr<ControllerCheckpoint> untouched_ = std::make_unique<ControllerCheckpoint>();
};

TEST(Crc32, matches_the_standard_check_value) {
  const char* text = "123456789";
  EXPECT_EQ(crc32(std::span(reinterpret_cast<const std::uint8_t*>(text), 9)), 0xCBF43926u);
}

void expectRestoredControllerContinuesBitForBit(Scenario scenario) {
  // GIVEN the scenario cut at 30 s (the disturbance at 10 s: the estimator is learning)
  scenario.timing.duration_s = 30.0;
  const std::vector<TraceRow> uninterrupted = simulate(scenario, ControllerKind::kAdaptive);
  // WHEN the loop is run to k = 300 (15 s), the controller checkpointed and encoded, and the
  // bytes decoded into a fresh controller whose state was initialised from another seed
  const long k = 300;
  Checkpointed run = runAndCheckpoint(scenario, k);
  const std::vector<std::uint8_t> bytes = encode(*run.checkpoint);
  const ControllerConfig config = controllerConfig(scenario, ControllerKind::kAdaptive);
  const DynamicController fresh(config);
  auto decoded = std::make_unique<ControllerCheckpoint>();
  const CheckpointCheck check = decodeCheckpoint(bytes, checkpointIdentity(config, 1), *decoded);
  ASSERT_TRUE(check.ok()) << check.reason;
  EXPECT_EQ(decoded->k, k - 1);
  auto state = std::make_unique<ControllerState>();
  fresh.initialise(*state, 999);
  importCheckpoint(*decoded, k, *state);
  std::vector<TraceRow> resumed;
  while (!run.loop->done()) resumed.push_back(run.loop->step(fresh, *state));
  // THEN every row from k on is the uninterrupted run's, compared as bits
  ASSERT_EQ(resumed.size(), uninterrupted.size() - static_cast<std::size_t>(k));
  for (std::size_t i = 0; i < resumed.size(); ++i)
    ASSERT_TRUE(sameBits(resumed[i], uninterrupted[static_cast<std::size_t>(k) + i]))
        << "rows differ at k = " << resumed[i].k;
  // AND the counters went on (without gating: an update at every k from 1)
  if (scenario.kalman.gate_nis == 0.0) {
    EXPECT_EQ(state->kalman.updates, uninterrupted.size() - 1);
  }
  EXPECT_EQ(state->steps, uninterrupted.size());
}

TEST(ControllerCheckpoint, restored_controller_continues_the_uninterrupted_trace_bit_for_bit) {
  expectRestoredControllerContinuesBitForBit(paperScenario());
}

TEST(ControllerCheckpoint, restored_controller_keeps_the_adaptive_r_estimate) {
  // R̂ is state: a resumed controller that restarted it from r I would differ from k on
  Scenario scenario = paperScenario();
  scenario.kalman.adaptive_r = true;
  scenario.kalman.q_weights = 3e-5;
  scenario.kalman.gate_nis = 13.8;
  scenario.kalman.reset_after_rejections = 5;
  expectRestoredControllerContinuesBitForBit(scenario);
}

TEST(ControllerCheckpoint, a_cold_controller_at_the_same_step_does_worse) {
  // GIVEN the paper scenario, the estimator having relearnt the robot by 60 s (positive
  // control of the test above: the restored state is what keeps the error low)
  Scenario scenario = paperScenario();
  scenario.timing.duration_s = 70.0;
  const std::vector<TraceRow> uninterrupted = simulate(scenario, ControllerKind::kAdaptive);
  const long k = 1200;
  Checkpointed run = runAndCheckpoint(scenario, k);
  // WHEN the controller is replaced at k by a freshly initialised one
  const DynamicController cold(controllerConfig(scenario, ControllerKind::kAdaptive));
  auto state = std::make_unique<ControllerState>();
  cold.initialise(*state, weightSeed(scenario, 1));
  std::vector<TraceRow> resumed;
  while (!run.loop->done()) resumed.push_back(run.loop->step(cold, *state));
  // THEN its RMS error over the next 10 s is many times the uninterrupted run's
  double cold_sq = 0, warm_sq = 0;
  for (std::size_t i = 0; i < 200; ++i) {
    cold_sq += resumed[i].err_norm * resumed[i].err_norm;
    const double e = uninterrupted[static_cast<std::size_t>(k) + i].err_norm;
    warm_sq += e * e;
  }
  EXPECT_GT(cold_sq, 100 * warm_sq) << "RMS ratio " << std::sqrt(cold_sq / warm_sq);
}

TEST(ControllerCheckpoint, a_gap_before_the_next_sample_forgets_only_the_history) {
  // GIVEN a checkpoint after step 29
  Scenario scenario = paperScenario();
  scenario.timing.duration_s = 2.0;
  const Checkpointed run = runAndCheckpoint(scenario, 30);
  auto state = std::make_unique<ControllerState>();
  // WHEN it is imported to answer step 35 (samples 30 … 34 were answered by no one)
  importCheckpoint(*run.checkpoint, 35, *state);
  // THEN the next step starts up without a Kalman update, with ŵ, P and the counters kept
  EXPECT_FALSE(state->has_history);
  EXPECT_EQ(state->kalman.updates, run.checkpoint->state.kalman.updates);
  EXPECT_TRUE(state->kalman.P == run.checkpoint->state.kalman.P);
  // AND importing it for step 30 keeps the history
  importCheckpoint(*run.checkpoint, 30, *state);
  EXPECT_TRUE(state->has_history);
}

TEST_F(Refusal, an_intact_checkpoint_is_accepted) {
  const CheckpointCheck check =
      decodeCheckpoint(bytes_, checkpointIdentity(config_, 1), *untouched_);
  EXPECT_TRUE(check.ok()) << check.reason;
  EXPECT_EQ(untouched_->k, 29);
}

TEST_F(Refusal, every_truncation_is_refused_as_truncated) {
  for (const std::size_t keep : {std::size_t{0}, std::size_t{7}, std::size_t{15}, std::size_t{16},
                                 std::size_t{100}, bytes_.size() / 2, bytes_.size() - 1}) {
    const std::vector<std::uint8_t> cut(bytes_.begin(), bytes_.begin() + static_cast<long>(keep));
    const CheckpointCheck check = decode(cut);
    EXPECT_EQ(check.error, CheckpointError::kTruncated) << keep << ": " << check.reason;
    EXPECT_NE(check.reason.find("truncated"), std::string::npos) << check.reason;
  }
  std::vector<std::uint8_t> longer = bytes_;
  longer.push_back(0);
  EXPECT_EQ(decode(longer).error, CheckpointError::kTrailingBytes);
}

TEST_F(Refusal, a_flipped_bit_anywhere_is_refused_as_corrupted) {
  // Header bytes have their own reasons (magic, version, length); everything after them, the
  // shape fields included, is covered by the CRC.
  for (const std::size_t at : {std::size_t{16}, std::size_t{24}, std::size_t{100},
                               bytes_.size() / 2, bytes_.size() - 40, bytes_.size() - 1}) {
    std::vector<std::uint8_t> bad = bytes_;
    bad[at] ^= 0x10;
    const CheckpointCheck check = decode(bad);
    EXPECT_EQ(check.error, CheckpointError::kChecksumMismatch) << at << ": " << check.reason;
    EXPECT_NE(check.reason.find("corrupted"), std::string::npos) << check.reason;
  }
}

TEST_F(Refusal, another_file_and_another_version_are_refused_with_their_reason) {
  std::vector<std::uint8_t> other = bytes_;
  other[0] = 'X';
  EXPECT_EQ(decode(other).error, CheckpointError::kNotACheckpoint);
  std::vector<std::uint8_t> v1 = bytes_;
  v1[8] = 1;  // version, little-endian u32 after the magic: version 1 had no R
  const CheckpointCheck check = decode(v1);
  EXPECT_EQ(check.error, CheckpointError::kUnsupportedVersion);
  EXPECT_NE(check.reason.find("version 1"), std::string::npos) << check.reason;
}

TEST_F(Refusal, a_checkpoint_of_another_network_shape_is_refused_as_wrong_shape) {
  // GIVEN an intact file whose header says 9×9 centres (as another build would write)
  std::vector<std::uint8_t> bytes = bytes_;
  const std::size_t grid_at = 16 + 8;  // after robot_id, kind and padding
  bytes[grid_at] = 9;
  bytes[grid_at + 4] = 81;
  bytes[grid_at + 8] = 164;
  resealCrc(bytes);
  // WHEN decoded THEN refused, naming both shapes
  const CheckpointCheck check = decode(bytes);
  EXPECT_EQ(check.error, CheckpointError::kWrongShape);
  EXPECT_NE(check.reason.find("81 centres"), std::string::npos) << check.reason;
  EXPECT_NE(check.reason.find("49 centres"), std::string::npos) << check.reason;
}

TEST_F(Refusal, a_checkpoint_of_another_scenario_or_robot_is_refused) {
  // GIVEN a controller whose RBF grid differs from the checkpoint's
  ControllerConfig other = config_;
  other.rbf.variance = 50.0;
  auto target = std::make_unique<ControllerCheckpoint>();
  CheckpointCheck check = decodeCheckpoint(bytes_, checkpointIdentity(other, 1), *target);
  EXPECT_EQ(check.error, CheckpointError::kWrongScenario);
  EXPECT_NE(check.reason.find("estimator.rbf_variance: checkpoint 100, this controller 50"),
            std::string::npos)
      << check.reason;
  other = config_;
  other.T_s = 0.01;
  EXPECT_EQ(decodeCheckpoint(bytes_, checkpointIdentity(other, 1), *target).error,
            CheckpointError::kWrongScenario);
  other = config_;
  other.kind = ControllerKind::kNonAdaptive;
  EXPECT_EQ(decodeCheckpoint(bytes_, checkpointIdentity(other, 1), *target).error,
            CheckpointError::kWrongScenario);
  // AND one for robot 1 is not loaded for robot 2
  check = decode(bytes_, 2);
  EXPECT_EQ(check.error, CheckpointError::kWrongRobot);
  EXPECT_EQ(check.reason, "written for robot 1, not robot 2");
}

TEST_F(Refusal, a_non_finite_state_is_refused) {
  // GIVEN an intact encoding of a state with a NaN weight
  Scenario scenario = paperScenario();
  scenario.timing.duration_s = 2.0;
  Checkpointed run = runAndCheckpoint(scenario, 30);
  run.checkpoint->state.kalman.w(3) = std::numeric_limits<double>::quiet_NaN();
  // WHEN decoded THEN refused
  EXPECT_EQ(decode(encode(*run.checkpoint)).error, CheckpointError::kNonFinite);
}

TEST(ControllerCheckpoint, encoding_into_a_short_buffer_writes_nothing) {
  const auto checkpoint = std::make_unique<ControllerCheckpoint>();
  std::vector<std::uint8_t> small(100, 0xAB);
  EXPECT_EQ(encodeCheckpoint(*checkpoint, small), 0u);
  for (const std::uint8_t b : small) ASSERT_EQ(b, 0xAB);
}

}  // namespace
}  // namespace nadc
