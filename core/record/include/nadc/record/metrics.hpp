#pragma once
// Figures of merit of a run (docs/MODEL.md "Metrics of a run"): the tracking error over windows
// that follow the run's disturbance and duration, innovation, NIS, covariance and saturation.
#include <optional>
#include <string>
#include <vector>

#include "nadc/record/trace.hpp"
#include "nadc/robot/disturbance.hpp"

namespace nadc {

/// The loop has converged from its start error this long after t = 0 [s].
inline constexpr double kConvergedAfter_s = 5.0;
/// The adaptive law has relearnt the robot this long after a disturbance [s] (the paper's
/// Fig. 4: 30 s after the change at 10 s).
inline constexpr double kRecoveryAfter_s = 30.0;

/// What a window of the run is, relative to its first disturbance t_d.
enum class WindowRole {
  kBefore,       ///< [5, t_d): converged, before the disturbance
  kAfter,        ///< [t_d, t_d + 30): just after it, while the estimator relearns
  kSettled,      ///< [t_d + 30, end]: after the recovery time
  kUndisturbed,  ///< [5, end]: a run without a disturbance
  kWhole,        ///< [0, end]: a run too short for any of the above (end ≤ 5 s)
};

const char* windowRoleLabel(WindowRole role);  ///< e.g. "before the disturbance"

struct ErrorWindow {
  std::string name;  ///< e.g. "[40,180]"
  WindowRole role{WindowRole::kWhole};
  double t_begin_s{0};
  double t_end_s{0};
  bool end_inclusive{false};
  double rms_m{0};  ///< RMS of ‖p_r − p‖ (angle error wrapped) over the window
  double max_m{0};
  long samples{0};
};

struct RunMetrics {
  std::vector<ErrorWindow> windows;     ///< only windows that hold samples, in time order
  std::optional<double> disturbance_s;  ///< [s] t_d, the first disturbance within the run
  double innovation_norm_mean_Nm{0};    ///< over k ≥ 1
  double innovation_norm_max_Nm{0};
  double innovation_norm_rms_settled_Nm{0};  ///< over the last window (after the recovery)
  double nis_mean{0};                        ///< over k ≥ 1 (2 for a consistent filter)
  double p_diag_mean_first{0};               ///< mean diag(P) after the first update
  double p_diag_mean_last{0};
  double saturation_fraction{0};  ///< samples with a saturated wheel torque
  long samples{0};
};

/// t_d: the earliest enabled scheduled disturbance in [0, duration_s), if any.
std::optional<double> firstDisturbanceS(const DisturbanceSchedule& schedule, double duration_s);

/// The windows of a run of duration_s with its first disturbance at t_d (none: nullopt):
/// before [5, t_d), just after [t_d, t_d + 30), settled [t_d + 30, end]; without a
/// disturbance [5, end]; [0, end] when none of these is longer than zero. A window that would
/// end at or before it begins is left out; a window reaching the end includes it.
std::vector<ErrorWindow> errorWindows(double duration_s, std::optional<double> disturbance_s);

/// The metrics of a trace over errorWindows(duration_s, disturbance_s); windows without a
/// sample are dropped.
RunMetrics computeMetrics(const std::vector<TraceRow>& trace, double duration_s,
                          std::optional<double> disturbance_s);
/// The same with t_d from the schedule (firstDisturbanceS).
RunMetrics computeMetrics(const std::vector<TraceRow>& trace, double duration_s,
                          const DisturbanceSchedule& schedule);

}  // namespace nadc
