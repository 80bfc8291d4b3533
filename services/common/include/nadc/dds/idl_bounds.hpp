#pragma once
// The IDL's sequence bounds (sequence<T, N>), checked on every received sample: fastddsgen
// 2.3's deserialize() reads a bounded sequence into an unbounded std::vector, so a sample
// with 101 diag(P) entries would otherwise be accepted (and could not be re-serialized into
// the type's maximum size). Bounded strings are fixed_string<N>, bounded by their type.
#include <cstddef>
#include <cstdint>

#include "diagnostics.h"
#include "health_status.h"
#include "plan_request.h"
#include "reference.h"
#include "robot_state.h"
#include "wheel_torque.h"

namespace nadc::dds {

/// Types without bounded members.
template <class Msg>
bool withinIdlBounds(const Msg&) {
  return true;
}

inline bool withinIdlBounds(const msg::EstimatorDiagnostics& d) {
  return d.p_diag().size() <= msg::P_DIAG_MAX;
}

inline bool withinIdlBounds(const msg::HealthStatus& h) {
  return h.reasons().size() <= msg::HEALTH_REASONS_MAX;
}

inline bool withinIdlBounds(const msg::PlanRequest& p) {
  return p.waypoints().size() <= msg::WAYPOINTS_MAX;
}

/// The bound of a batch's sample count (0: not a batch), checked on the serialized bytes before
/// the batch is deserialized (SafeTypeSupport): fastcdr resizes a sequence to any count up to
/// the bytes left, which for a sequence of structs of ~200 bytes is 200 times the payload.
template <class Msg>
inline constexpr std::uint32_t kBatchBound = 0;
template <>
inline constexpr std::uint32_t kBatchBound<msg::RobotStateBatch> = msg::ROBOT_STATE_BATCH_MAX;
template <>
inline constexpr std::uint32_t kBatchBound<msg::ReferenceBatch> = msg::REFERENCE_BATCH_MAX;
template <>
inline constexpr std::uint32_t kBatchBound<msg::WheelTorqueBatch> = msg::WHEEL_TORQUE_BATCH_MAX;
template <>
inline constexpr std::uint32_t kBatchBound<msg::EstimatorDiagnosticsBatch> =
    msg::DIAGNOSTICS_BATCH_MAX;

/// A batch (lockstep): within its bound, and each of its samples within theirs.
template <class Batch, std::size_t kMax>
bool batchWithinIdlBounds(const Batch& b) {
  if (b.samples().size() > kMax) return false;
  for (const auto& m : b.samples()) {
    if (!withinIdlBounds(m)) return false;
  }
  return true;
}
inline bool withinIdlBounds(const msg::RobotStateBatch& b) {
  return batchWithinIdlBounds<msg::RobotStateBatch, msg::ROBOT_STATE_BATCH_MAX>(b);
}
inline bool withinIdlBounds(const msg::ReferenceBatch& b) {
  return batchWithinIdlBounds<msg::ReferenceBatch, msg::REFERENCE_BATCH_MAX>(b);
}
inline bool withinIdlBounds(const msg::WheelTorqueBatch& b) {
  return batchWithinIdlBounds<msg::WheelTorqueBatch, msg::WHEEL_TORQUE_BATCH_MAX>(b);
}
inline bool withinIdlBounds(const msg::EstimatorDiagnosticsBatch& b) {
  return batchWithinIdlBounds<msg::EstimatorDiagnosticsBatch, msg::DIAGNOSTICS_BATCH_MAX>(b);
}

}  // namespace nadc::dds
