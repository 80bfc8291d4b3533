#pragma once
// Health of a running loop, as pure rules: thresholds with hysteresis and a hold time before a
// condition clears, filtered rates, and event counters that keep a reason up for a while after
// they moved. Nothing here reads a clock: every update takes the time as an argument (the
// monitor passes the sample time t_k for estimator samples, its own monotonic seconds for DDS
// status). Used by nadc-monitor; tested with synthetic inputs and synthetic time.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace nadc {

/// χ²(2) 99 % quantile: P(NIS > 9.21) = 0.01 for a consistent filter with a 2-D innovation
/// (χ²(2) is exponential with mean 2: the quantile is −2 ln 0.01 = 9.2103).
inline constexpr double kChiSquare2Dof99 = 9.21;

enum class HealthLevel : std::uint8_t { kOk = 0, kDegraded = 1, kFault = 2 };

const char* healthLevelName(HealthLevel level);  ///< "OK", "DEGRADED", "FAULT"

/// A robot's state in the convention of ROS diagnostics (diagnostic_msgs/DiagnosticStatus:
/// OK 0, WARN 1, ERROR 2, STALE 3), which dashboards and operators know: OK, DEGRADED and
/// FAULT map to OK, WARN and ERROR; STALE when no data of the robot arrived for
/// health.stale_after_s, whatever the last level (the last verdict is no longer current).
enum class Condition : std::uint8_t { kOk = 0, kWarn = 1, kError = 2, kStale = 3 };

const char* conditionName(Condition condition);  ///< "OK", "WARN", "ERROR", "STALE"

/// The condition of a robot whose rules say `level` and whose newest sample (of any topic) is
/// since_last_data_s old; stale_after_s > 0.
Condition condition(HealthLevel level, double since_last_data_s, double stale_after_s);

/// Thresholds of the health rules: scenario keys `health.*`, whose defaults and ranges are
/// declared in core/scenario/src/scenario_keys.cpp (paperScenario().health; checked by
/// Scenario::validate()). A default-constructed HealthConfig is all zero.
struct HealthConfig {
  double nis_bound{};               ///< NIS above this is an exceedance (χ²(2) 99 %)
  double nis_rate_window_s{};       ///< [s] time constant of the filtered exceedance rate
  double nis_rate_degraded{};       ///< filtered exceedance rate that degrades (consistent: 0.01)
  double nis_rate_clear{};          ///< … and the rate it must fall below to clear
  double innovation_window_s{};     ///< [s] time constant of the filtered ‖i_k‖
  double innovation_degraded_Nm{};  ///< [N m] filtered ‖i_k‖ that degrades
  double innovation_clear_Nm{};     ///< [N m] … and that it must fall below to clear
  double tracking_error_degraded_m{};  ///< ‖e_k‖ (m and rad combined) that degrades
  double tracking_error_fault_m{};     ///< ‖e_k‖ that is a fault
  double saturation_window_s{};        ///< [s] time constant of the filtered saturation
  double saturation_degraded{};        ///< filtered fraction of samples with a saturated wheel
  double clear_ratio{};      ///< tracking error, saturation: clear below ratio × threshold
  double clear_hold_s{};     ///< [s] a value must stay below its clear level this long
  double event_hold_s{};     ///< [s] a counter reason (deadline miss, …) stays up this long
  double silence_fault_s{};  ///< [s] realtime: a service silent this long is a fault
  double stale_after_s{};    ///< [s] a robot with no data this long is STALE (Condition)
};

/// One reason of a health state: what fired, how bad, the value and the threshold it crossed.
struct HealthReason {
  std::string code;  ///< e.g. "nis_rate_high", "deadline_missed", "liveliness_lost"
  HealthLevel level{HealthLevel::kDegraded};
  double value{0};
  double threshold{0};
};

struct HealthReport {
  HealthLevel level{HealthLevel::kOk};
  std::vector<HealthReason> reasons;  ///< empty when OK
};

/// First-order low-pass with a time constant, for irregular sample times:
/// y ← y + (1 − exp(−Δt/τ)) (x − y). The first sample initialises y to `initial` filtered once.
class LowPass {
 public:
  LowPass(double time_constant_s, double initial) : tau_s_(time_constant_s), y_(initial) {}
  double update(double x, double t_s);
  double value() const { return y_; }

 private:
  double tau_s_;
  double y_;
  double last_t_s_{0};
  bool started_{false};
};

/// A condition with hysteresis: it sets when the value exceeds `set_above`, and clears only
/// after the value stayed below `clear_below` for `hold_s`.
class Hysteresis {
 public:
  Hysteresis(double set_above, double clear_below, double hold_s)
      : set_above_(set_above), clear_below_(clear_below), hold_s_(hold_s) {}
  /// Returns whether the condition is active after this value at time t_s.
  bool update(double value, double t_s);
  bool active() const { return active_; }

 private:
  double set_above_, clear_below_, hold_s_;
  bool active_{false};
  bool below_{false};
  double below_since_s_{0};
};

/// A counter that raises a reason for `hold_s` after each increase.
class EventHold {
 public:
  explicit EventHold(double hold_s) : hold_s_(hold_s) {}
  bool update(std::uint64_t total, double t_s);
  bool active(double t_s) const { return seen_ && t_s - last_increase_s_ < hold_s_; }
  std::uint64_t total() const { return total_; }

 private:
  double hold_s_;
  std::uint64_t total_{0};
  bool seen_{false};
  double last_increase_s_{0};
};

/// Who commands a robot: the DDS writer (its GUID) of the newest command, and how many times it
/// changed since the first (a restarted controller, another controller taking over). The
/// monitor counts them (nadc_controller_owner_changes_total) and logs each change.
class OwnerChanges {
 public:
  using WriterId = std::array<std::uint8_t, 16>;
  /// Returns whether `writer` differs from the previous command's writer.
  bool update(const WriterId& writer);
  std::uint64_t changes() const { return changes_; }
  const WriterId& owner() const { return owner_; }
  bool seen() const { return seen_; }  ///< a command has been seen

 private:
  WriterId owner_{};
  bool seen_{false};
  std::uint64_t changes_{0};
};

/// What one EstimatorDiagnostics sample carries for the rules.
struct EstimatorSample {
  long k{0};
  double t_s{0};  ///< t_k [s]
  double innovation_norm_Nm{0};
  double nis{0};
  double p_trace{0};
  double p_diag_mean{0};
  double tracking_error_norm{0};  ///< ‖e_k‖
  bool saturated{false};
  std::uint64_t rejected_inputs{0};    ///< controller's total
  std::uint64_t missing_reference{0};  ///< controller's total
  std::uint8_t kalman_result{0};       ///< 0 applied, 1 gated, 2 reset, 3 rejected input
};

/// EstimatorSample::kalman_result values (KalmanUpdateResult, nadc/control/kalman_tuner.hpp).
inline constexpr std::uint8_t kKalmanGated = 1;
inline constexpr std::uint8_t kKalmanReset = 2;

/// What the newest RobotState carries for the rules.
struct PlantSample {
  double t_s{0};
  std::uint64_t stale_intervals{0};  ///< realtime: intervals run with zero torque
};

/// Figures of one robot (the /metrics series).
struct RobotFigures {
  long k{-1};
  double innovation_norm_Nm{0};
  double innovation_norm_filtered_Nm{0};
  double nis{0};
  double nis_exceedance_rate{0};  ///< filtered fraction of samples with NIS > nis_bound
  double nis_mean{0};             ///< over every sample since start
  double nis_sum{0};  ///< Σ NIS since start: a counter, so Δsum/Δsamples is a window's mean
  std::uint64_t nis_exceedances{0};
  double p_trace{0};
  double p_diag_mean{0};
  double p_trace_trend_per_s{0};  ///< filtered d trace(P)/dt [1/s]
  double tracking_error_norm{0};
  double saturation_ratio{0};  ///< filtered fraction of saturated samples
  std::uint64_t samples{0};
  std::uint64_t saturated_samples{0};
  std::uint64_t kalman_resets{0};
};

/// The rules of one robot's estimator and loop.
class RobotHealth {
 public:
  explicit RobotHealth(const HealthConfig& config);

  void addEstimatorSample(const EstimatorSample& s);
  void addPlantSample(const PlantSample& s);

  /// The state at time t_s (the newest sample time), with every reason that fires.
  HealthReport report(double t_s) const;
  const RobotFigures& figures() const { return figures_; }

 private:
  HealthConfig config_;
  RobotFigures figures_;
  LowPass nis_rate_, innovation_, saturation_, p_trend_;
  Hysteresis nis_high_, innovation_high_, tracking_degraded_, tracking_fault_, saturation_high_;
  EventHold rejected_, missing_reference_, resets_, stale_;
  bool non_finite_{false};
  double last_p_trace_{0};
  double last_p_t_s_{0};
};

/// What the monitor sees of one service's writers on one topic.
struct ServiceObservation {
  int matched_writers{0};
  int alive_writers{0};
  bool ever_matched{false};
  std::uint64_t deadline_missed{0};  ///< total
  std::uint64_t liveliness_lost{0};  ///< total
  double since_last_sample_s{0};     ///< [s] since the newest sample arrived (or since start)
  bool realtime{false};              ///< silence and deadlines only matter in realtime
  /// The loop has closed: the first torque command exists. Before it, gaps between samples
  /// are the start-up (services waiting for each other), not missed deadlines.
  bool loop_closed{true};
};

/// The rules of one service: liveliness, deadlines, silence.
class ServiceHealth {
 public:
  explicit ServiceHealth(const HealthConfig& config);
  void update(const ServiceObservation& o, double now_s);
  HealthReport report(double now_s) const;
  const ServiceObservation& observation() const { return last_; }
  /// Deadline misses since the loop closed (those before it are start-up, not counted).
  std::uint64_t deadlineMissed() const { return last_.deadline_missed - deadline_at_close_; }

 private:
  HealthConfig config_;
  ServiceObservation last_;
  EventHold deadline_, liveliness_;
  std::uint64_t deadline_at_close_{0};  ///< the total when the loop was first seen closed
  bool closed_{false};
};

/// The worse of two levels.
inline HealthLevel worse(HealthLevel a, HealthLevel b) { return a > b ? a : b; }

}  // namespace nadc
