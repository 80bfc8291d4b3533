#pragma once
// Figures of merit of a run (docs/MODEL.md "Metrics of a run").
#include <string>
#include <vector>

#include "nadc/record/trace.hpp"

namespace nadc {

struct ErrorWindow {
  std::string name;  ///< e.g. "[40,180]"
  double t_begin_s{0};
  double t_end_s{0};
  bool end_inclusive{false};
  double rms_m{0};  ///< RMS of ‖p_r − p‖ (angle error wrapped) over the window
  double max_m{0};
  long samples{0};
};

struct RunMetrics {
  std::vector<ErrorWindow> windows;
  double innovation_norm_mean_Nm{0};  ///< over k ≥ 1
  double innovation_norm_max_Nm{0};
  double innovation_norm_rms_after_fault_Nm{0};  ///< over [40, end]
  double nis_mean{0};                            ///< over k ≥ 1 (2 for a consistent filter)
  double p_diag_mean_first{0};                   ///< mean diag(P) after the first update
  double p_diag_mean_last{0};
  double saturation_fraction{0};  ///< samples with a saturated wheel torque
  long samples{0};
};

/// The default windows [0,10), [5,10), [10,40), [40,end].
RunMetrics computeMetrics(const std::vector<TraceRow>& trace, double duration_s);

}  // namespace nadc
