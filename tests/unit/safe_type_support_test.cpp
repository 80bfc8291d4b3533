// SafeTypeSupport refuses what the IDL forbids: a well-formed CDR sample whose bounded
// sequences are longer than their bounds is dropped and counted, exactly at the
// bound + 1 (fastddsgen 2.3's own deserialize() accepts it).
#include <fastdds/rtps/common/SerializedPayload.h>
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "nadc/dds/types.hpp"

namespace nadc::dds {
namespace {

// Serialized by the generated serialize() (SafeTypeSupport keeps it: it does not check
// bounds), into a buffer large enough for any length.
template <class Msg>
eprosima::fastrtps::rtps::SerializedPayload_t serialized(Msg sample) {
  eprosima::fastrtps::rtps::SerializedPayload_t payload(1u << 20);
  typename TypeOf<Msg>::type support;
  EXPECT_TRUE(support.serialize(&sample, &payload));
  return payload;
}

// true when the safe type support accepts the sample; checks the drop counter either way.
template <class Msg>
bool accepted(const Msg& sample) {
  auto payload = serialized(sample);
  typename TypeOf<Msg>::type support;
  Msg out;
  const auto before = malformedSampleCount().load();
  const bool ok = support.deserialize(&payload, &out);
  EXPECT_EQ(malformedSampleCount().load(), before + (ok ? 0 : 1));
  if (ok) {
    EXPECT_EQ(out, sample);
  }
  return ok;
}

msg::EstimatorDiagnostics diagnostics(std::size_t n) {
  msg::EstimatorDiagnostics d;
  d.robot_id(1);
  d.p_diag(std::vector<double>(n, 1.0));
  return d;
}

msg::HealthStatus health(std::size_t reasons) {
  msg::HealthStatus h;
  h.robot_id(1);
  h.service("controller");
  msg::HealthReason r;
  r.code("nis_high");
  r.detail("NIS rate 0.4 > 0.05");
  h.reasons(std::vector<msg::HealthReason>(reasons, r));
  return h;
}

msg::PlanRequest plan(std::size_t n) {
  msg::PlanRequest p;
  p.robot_id(1);
  p.waypoints(std::vector<msg::Waypoint>(n));
  return p;
}

TEST(SafeTypeSupport, DiagonalOfPUpToItsBound) {
  EXPECT_TRUE(accepted(diagnostics(msg::P_DIAG_MAX)));
  EXPECT_FALSE(accepted(diagnostics(msg::P_DIAG_MAX + 1)));
  // What the bound check is for: the generated type support alone accepts it.
  auto payload = serialized(diagnostics(msg::P_DIAG_MAX + 1));
  msg::EstimatorDiagnosticsPubSubType generated;
  msg::EstimatorDiagnostics out;
  EXPECT_TRUE(generated.deserialize(&payload, &out));
  EXPECT_EQ(out.p_diag().size(), msg::P_DIAG_MAX + 1);
}

TEST(SafeTypeSupport, HealthReasonsUpToTheirBound) {
  EXPECT_TRUE(accepted(health(msg::HEALTH_REASONS_MAX)));
  EXPECT_FALSE(accepted(health(msg::HEALTH_REASONS_MAX + 1)));
}

TEST(SafeTypeSupport, WaypointsUpToTheirBound) {
  EXPECT_TRUE(accepted(plan(msg::WAYPOINTS_MAX)));
  EXPECT_FALSE(accepted(plan(msg::WAYPOINTS_MAX + 1)));
}

msg::RobotStateBatch states(std::size_t n) {
  msg::RobotStateBatch b;
  for (std::size_t i = 0; i < n; ++i) {
    msg::RobotState s;
    s.robot_id(static_cast<std::uint32_t>(i + 1));
    s.k(static_cast<std::int64_t>(i));
    s.pose({0.5 * static_cast<double>(i), -1.0, 3.0});
    b.samples().push_back(s);
  }
  return b;
}

// A lockstep batch (batching.hpp) up to its bound, samples and all, round trip; one sample more
// is dropped, and so is a batch that holds one sample breaking its own bound.
TEST(SafeTypeSupport, BatchesUpToTheirBoundAndTheirSamplesBounds) {
  EXPECT_TRUE(accepted(states(msg::ROBOT_STATE_BATCH_MAX)));
  EXPECT_FALSE(accepted(states(msg::ROBOT_STATE_BATCH_MAX + 1)));
  EXPECT_TRUE(accepted(msg::RobotStateBatch{}));

  msg::EstimatorDiagnosticsBatch diags;
  diags.samples(std::vector<msg::EstimatorDiagnostics>(msg::DIAGNOSTICS_BATCH_MAX,
                                                       diagnostics(msg::P_DIAG_MAX)));
  EXPECT_TRUE(accepted(diags));
  diags.samples().back() = diagnostics(msg::P_DIAG_MAX + 1);
  EXPECT_FALSE(accepted(diags));
  diags.samples().pop_back();
  diags.samples().resize(msg::DIAGNOSTICS_BATCH_MAX + 1);
  EXPECT_FALSE(accepted(diags));

  msg::WheelTorqueBatch torques;
  torques.samples(std::vector<msg::WheelTorque>(msg::WHEEL_TORQUE_BATCH_MAX + 1));
  EXPECT_FALSE(accepted(torques));
  torques.samples().pop_back();
  EXPECT_TRUE(accepted(torques));
  msg::ReferenceBatch references;
  references.samples(std::vector<msg::Reference>(msg::REFERENCE_BATCH_MAX + 1));
  EXPECT_FALSE(accepted(references));
}

// A batch whose sample count is past its bound is dropped from the count alone, before fastcdr
// would resize the sequence to it (up to one element per byte left: 200 times the payload).
TEST(SafeTypeSupport, BatchCountPastItsBoundIsDroppedBeforeDeserialising) {
  auto payload = serialized(states(2));
  ASSERT_GE(payload.length, 8u);
  const bool little = (payload.data[1] & 0x01) != 0;
  std::uint32_t count = 0;
  for (int i = 0; i < 4; ++i)
    count |= std::uint32_t{payload.data[4 + i]} << (little ? 8 * i : 24 - 8 * i);
  EXPECT_EQ(count, 2u);  // the count is where the pre-check reads it
  EXPECT_TRUE(batchCountWithinBound(payload, msg::ROBOT_STATE_BATCH_MAX));
  const std::uint32_t huge = payload.length - 8;  // fastcdr's own check lets this through
  for (int i = 0; i < 4; ++i)
    payload.data[4 + i] = static_cast<std::uint8_t>(huge >> (little ? 8 * i : 24 - 8 * i));
  EXPECT_FALSE(batchCountWithinBound(payload, msg::ROBOT_STATE_BATCH_MAX));
  TypeOf<msg::RobotStateBatch>::type support;
  msg::RobotStateBatch out;
  const auto before = malformedSampleCount().load();
  EXPECT_FALSE(support.deserialize(&payload, &out));
  EXPECT_EQ(malformedSampleCount().load(), before + 1);
  EXPECT_TRUE(out.samples().empty());  // never resized
}

TEST(SafeTypeSupport, GateRequestAndStatusRoundTrip) {
  msg::GateRequest r;
  r.robot_id(3);
  r.action(msg::GATE_REQUEST_CLEAR);
  r.request_id(77);
  r.reason(std::string(128, 'x'));  // the IDL bound
  auto payload = serialized(r);
  TypeOf<msg::GateRequest>::type support;
  msg::GateRequest out;
  ASSERT_TRUE(support.deserialize(&payload, &out));
  EXPECT_EQ(out, r);
  payload.length /= 2;  // cut inside the reason
  const auto before = malformedSampleCount().load();
  EXPECT_FALSE(support.deserialize(&payload, &out));
  EXPECT_EQ(malformedSampleCount().load(), before + 1);

  msg::GateStatus g;
  g.robot_id(3);
  g.k(1234);
  g.level(msg::GATE_LEVEL_ESTOP);
  g.estops(2);
  g.last_request_id(77);
  g.last_request_done(true);
  auto status_payload = serialized(g);
  TypeOf<msg::GateStatus>::type status_support;
  msg::GateStatus status_out;
  ASSERT_TRUE(status_support.deserialize(&status_payload, &status_out));
  EXPECT_EQ(status_out, g);
}

TEST(SafeTypeSupport, TruncatedPayloadIsDroppedAndCounted) {
  auto payload = serialized(diagnostics(10));
  payload.length = 40;  // cut inside the fixed part
  TypeOf<msg::EstimatorDiagnostics>::type support;
  msg::EstimatorDiagnostics out;
  const auto before = malformedSampleCount().load();
  EXPECT_FALSE(support.deserialize(&payload, &out));
  EXPECT_EQ(malformedSampleCount().load(), before + 1);
}

}  // namespace
}  // namespace nadc::dds
