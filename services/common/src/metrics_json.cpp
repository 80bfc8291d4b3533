#include "nadc/common/metrics_json.hpp"

namespace nadc {

nlohmann::json metricsToJson(const RunMetrics& m) {
  nlohmann::json windows = nlohmann::json::array();
  for (const auto& w : m.windows)
    windows.push_back({{"window_s", w.name},
                       {"rms_error", w.rms_m},
                       {"max_error", w.max_m},
                       {"samples", w.samples}});
  return {{"samples", m.samples},
          {"tracking_error", windows},
          {"innovation_norm_mean_Nm", m.innovation_norm_mean_Nm},
          {"innovation_norm_max_Nm", m.innovation_norm_max_Nm},
          {"innovation_norm_rms_after_40s_Nm", m.innovation_norm_rms_after_fault_Nm},
          {"nis_mean", m.nis_mean},
          {"p_diag_mean_first", m.p_diag_mean_first},
          {"p_diag_mean_last", m.p_diag_mean_last},
          {"saturation_fraction", m.saturation_fraction}};
}

}  // namespace nadc
