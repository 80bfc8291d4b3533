#pragma once
// A PX4-style failsafe state machine for one robot: Nominal < Degraded < Stop < E-stop
// (latched). Escalation is immediate; de-escalation goes one level at a time, only after the
// conditions of the current level have been clear for `clear_hold_s`. The E-stop is left
// only by an explicit reset request, and only while nothing would trigger it again. Time is
// an argument: the machine is pure and deterministic.
#include <cstdint>

namespace nadc {

enum class FailsafeLevel : std::uint8_t { kNominal = 0, kDegraded = 1, kStop = 2, kEstop = 3 };

/// What the robot's actuators may do at each level.
enum class FailsafeAction : std::uint8_t {
  kApplyCommand,  ///< Nominal, Degraded: the controller's torque
  kBrake,         ///< Stop, E-stop: zero torque
};

/// Bit flags naming why the level is what it is.
enum FailsafeReason : std::uint32_t {
  kReasonNone = 0,
  kReasonCommandStale = 1u << 0,    ///< newest torque older than command_timeout_s
  kReasonTrackingError = 1u << 1,   ///< ‖p_r − p‖ above a threshold
  kReasonInnovation = 1u << 2,      ///< filtered NIS exceedance rate above threshold
  kReasonEstimatorReset = 1u << 3,  ///< the Kalman tuner reset within clear_hold_s
  kReasonInputRejected = 1u << 4,   ///< the controller refused its input
  kReasonNonFinite = 1u << 5,       ///< a non-finite state or command reached the check
  kReasonEstopRequest = 1u << 6,    ///< an operator asked for the E-stop
};

struct FailsafeConfig {
  double command_timeout_s{0.1};  ///< [s] stale command → Stop
  double degraded_error_m{0.2};   ///< [m] tracking error → Degraded
  double stop_error_m{1.0};       ///< [m] tracking error → Stop
  double estop_error_m{3.0};      ///< [m] tracking error → E-stop
  double degraded_nis_rate{0.2};  ///< filtered fraction of NIS > χ²₂(99 %) → Degraded
  double clear_hold_s{1.0};       ///< [s] clear this long before stepping down one level
};

struct FailsafeInputs {
  double t_s{0};                  ///< [s] now
  double command_age_s{0};        ///< [s] age of the newest torque command
  double tracking_error_m{0};     ///< ‖p_r − p‖
  double nis_exceedance_rate{0};  ///< filtered, in [0, 1]
  bool estimator_reset{false};    ///< a reset happened at this step
  bool input_rejected{false};
  bool estop_request{false};
  bool estop_reset_request{false};
};

struct FailsafeState {
  FailsafeLevel level{FailsafeLevel::kNominal};
  std::uint32_t reasons{kReasonNone};  ///< of the current level's trigger(s)
  double level_since_s{0};             ///< [s] when the level was entered
  double clear_since_s{-1};     ///< [s] since when the level's conditions are clear; < 0: not clear
  double last_reset_s{-1e300};  ///< [s] time of the last estimator reset
  std::uint32_t escalations{0};
  std::uint32_t estop_resets{0};
};

/// The level the inputs call for on their own, and why (no latching, no hold).
FailsafeLevel demandedLevel(const FailsafeConfig& config, const FailsafeState& state,
                            const FailsafeInputs& inputs, std::uint32_t& reasons);

/// One update; returns the action for the actuators.
FailsafeAction failsafeUpdate(const FailsafeConfig& config, FailsafeState& state,
                              const FailsafeInputs& inputs);

inline FailsafeAction actionFor(FailsafeLevel level) {
  return level >= FailsafeLevel::kStop ? FailsafeAction::kBrake : FailsafeAction::kApplyCommand;
}

const char* failsafeLevelName(FailsafeLevel level);

}  // namespace nadc
