#include "nadc/health/failsafe.hpp"

#include <algorithm>
#include <cmath>

namespace nadc {

FailsafeLevel demandedLevel(const FailsafeConfig& c, const FailsafeState& s,
                            const FailsafeInputs& in, std::uint32_t& reasons) {
  reasons = kReasonNone;
  FailsafeLevel level = FailsafeLevel::kNominal;
  const auto raise = [&](FailsafeLevel to, std::uint32_t why) {
    reasons |= why;
    level = std::max(level, to);
  };
  // Non-finite numbers make every comparison below false: treat them as the worst case.
  if (!std::isfinite(in.tracking_error_m) || !std::isfinite(in.command_age_s) ||
      !std::isfinite(in.nis_exceedance_rate))
    raise(FailsafeLevel::kEstop, kReasonNonFinite);
  if (in.estop_request) raise(FailsafeLevel::kEstop, kReasonEstopRequest);
  if (in.tracking_error_m > c.estop_error_m)
    raise(FailsafeLevel::kEstop, kReasonTrackingError);
  else if (in.tracking_error_m > c.stop_error_m)
    raise(FailsafeLevel::kStop, kReasonTrackingError);
  else if (in.tracking_error_m > c.degraded_error_m)
    raise(FailsafeLevel::kDegraded, kReasonTrackingError);
  if (in.command_age_s > c.command_timeout_s) raise(FailsafeLevel::kStop, kReasonCommandStale);
  if (in.nis_exceedance_rate > c.degraded_nis_rate)
    raise(FailsafeLevel::kDegraded, kReasonInnovation);
  if (in.estimator_reset || in.t_s - s.last_reset_s < c.clear_hold_s)
    raise(FailsafeLevel::kDegraded, kReasonEstimatorReset);
  if (in.input_rejected) raise(FailsafeLevel::kDegraded, kReasonInputRejected);
  return level;
}

FailsafeAction failsafeUpdate(const FailsafeConfig& c, FailsafeState& s, const FailsafeInputs& in) {
  if (in.estimator_reset) s.last_reset_s = in.t_s;
  std::uint32_t reasons = kReasonNone;
  const FailsafeLevel demanded = demandedLevel(c, s, in, reasons);

  if (demanded > s.level) {  // escalate at once
    s.level = demanded;
    s.reasons = reasons;
    s.level_since_s = in.t_s;
    s.clear_since_s = -1;
    ++s.escalations;
    return actionFor(s.level);
  }
  if (demanded == s.level) {  // still called for: refresh the reasons, restart the hold
    s.reasons = reasons;
    s.clear_since_s = -1;
    return actionFor(s.level);
  }
  // demanded < level: the current level's conditions are clear.
  if (s.level == FailsafeLevel::kEstop) {
    // Latched: only an explicit reset leaves it, to Stop (never straight to driving).
    if (in.estop_reset_request) {
      s.level = FailsafeLevel::kStop;
      s.reasons = reasons;
      s.level_since_s = in.t_s;
      s.clear_since_s = in.t_s;
      ++s.estop_resets;
    }
    return actionFor(s.level);
  }
  if (s.clear_since_s < 0) s.clear_since_s = in.t_s;
  if (in.t_s - s.clear_since_s >= c.clear_hold_s) {
    // One level down; the next step down needs its own hold.
    s.level = static_cast<FailsafeLevel>(static_cast<int>(s.level) - 1);
    s.reasons = reasons;
    s.level_since_s = in.t_s;
    s.clear_since_s = in.t_s;
    if (demanded == s.level) s.clear_since_s = -1;
  }
  return actionFor(s.level);
}

const char* failsafeLevelName(FailsafeLevel level) {
  switch (level) {
    case FailsafeLevel::kNominal:
      return "nominal";
    case FailsafeLevel::kDegraded:
      return "degraded";
    case FailsafeLevel::kStop:
      return "stop";
    case FailsafeLevel::kEstop:
      return "estop";
  }
  return "?";
}

}  // namespace nadc
