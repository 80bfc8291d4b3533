#include "nadc/common/metrics_json.hpp"

namespace nadc {

nlohmann::json metricsToJson(const RunMetrics& m) {
  nlohmann::json windows = nlohmann::json::array();
  for (const auto& w : m.windows)
    windows.push_back({{"window_s", w.name},
                       {"role", windowRoleLabel(w.role)},
                       {"begin_s", w.t_begin_s},
                       {"end_s", w.t_end_s},
                       {"end_inclusive", w.end_inclusive},
                       {"rms_error", w.rms_m},
                       {"max_error", w.max_m},
                       {"samples", w.samples}});
  nlohmann::json j = {{"samples", m.samples},
                      {"first_disturbance_s", nullptr},
                      {"tracking_error", windows},
                      {"innovation_norm_mean_Nm", m.innovation_norm_mean_Nm},
                      {"innovation_norm_max_Nm", m.innovation_norm_max_Nm},
                      {"innovation_norm_rms_last_window_Nm", m.innovation_norm_rms_settled_Nm},
                      {"nis_mean", m.nis_mean},
                      {"p_diag_mean_first", m.p_diag_mean_first},
                      {"p_diag_mean_last", m.p_diag_mean_last},
                      {"saturation_fraction", m.saturation_fraction}};
  if (m.disturbance_s) j["first_disturbance_s"] = *m.disturbance_s;
  return j;
}

}  // namespace nadc
