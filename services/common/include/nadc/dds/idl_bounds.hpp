#pragma once
// The IDL's sequence bounds (sequence<T, N>), checked on every received sample: fastddsgen
// 2.3's deserialize() reads a bounded sequence into an unbounded std::vector, so a sample
// with 101 diag(P) entries would otherwise be accepted (and could not be re-serialized into
// the type's maximum size). Bounded strings are fixed_string<N>, bounded by their type.
#include "diagnostics.h"
#include "health_status.h"
#include "plan_request.h"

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

}  // namespace nadc::dds
