#pragma once
// The figures of one run that nadc mc compares across runs (README "Monte Carlo"), relative to
// the run's change t_d (its first disturbance, firstDisturbanceS).
#include <array>
#include <optional>
#include <string_view>
#include <vector>

#include "nadc/record/trace.hpp"

namespace nadc {

/// Where the figures look [s] and the recovery rule.
struct RunFiguresConfig {
  double settled_from_s{40};    ///< [s] rms_settled_m over [this, end]
  double peak_window_s{5};      ///< [s] peak_after_m over [t_d, t_d + this]
  double after_window_s{30};    ///< [s] rms_after_m over [t_d, t_d + this)
  double baseline_from_s{5};    ///< [s] the pre-change level: RMS over [this, t_d)
  double recovery_ratio{1.5};   ///< recovered: moving RMS ≤ ratio × pre-change level
  double recovery_window_s{5};  ///< [s] the moving RMS's window (t − this, t]
  double nis_from_s{60};        ///< [s] nis_mean over [this, end]
};

/// One run's figures. NaN where the run has no change, or no sample in a window.
struct RunFigures {
  double rms_settled_m{0};  ///< RMS of ‖p_r − p‖ over [40, end]
  double peak_after_m{0};   ///< max of ‖p_r − p‖ over [t_d, t_d + 5]
  double rms_after_m{0};    ///< RMS over [t_d, t_d + 30)
  /// [s] τ such that the error's 5 s moving RMS, for every window ending at or after t_d + τ,
  /// is ≤ 1.5 × the RMS over [5, t_d) (so τ ≥ 5 s: the first window after t_d ends then);
  /// end − t_d when it never settles (censored: see recovered).
  double recovery_time_s{0};
  double recovered{0};            ///< 1 if the run recovered by that rule before its end, else 0
  double saturation_fraction{0};  ///< samples with a saturated wheel torque, whole run
  double nis_mean{0};             ///< mean NIS over [60, end] (0 for the non-adaptive law)
};

/// The figures in a fixed order (CSV columns, summary rows): name, unit, member.
struct RunFigureField {
  std::string_view name;
  std::string_view unit;
  double RunFigures::*member;
};
inline constexpr std::array<RunFigureField, 7> kRunFigureFields{{
    {"rms_settled_m", "m", &RunFigures::rms_settled_m},
    {"peak_after_m", "m", &RunFigures::peak_after_m},
    {"rms_after_m", "m", &RunFigures::rms_after_m},
    {"recovery_time_s", "s", &RunFigures::recovery_time_s},
    {"recovered", "-", &RunFigures::recovered},
    {"saturation_fraction", "-", &RunFigures::saturation_fraction},
    {"nis_mean", "-", &RunFigures::nis_mean},
}};

/// The figures of a trace (rows k = 0 … N at t_k = k T), its change at change_s (none:
/// nullopt).
RunFigures computeRunFigures(const std::vector<TraceRow>& trace, std::optional<double> change_s,
                             const RunFiguresConfig& config = {});

}  // namespace nadc
