#pragma once
#include <nlohmann/json.hpp>

#include "nadc/record/metrics.hpp"

namespace nadc {

/// A run's metrics as metrics.json's "runs.<controller>" object: "tracking_error" lists the
/// windows that hold samples (name, role, bounds, RMS, max, samples); "first_disturbance_s" is
/// null for a run without a scheduled disturbance.
nlohmann::json metricsToJson(const RunMetrics& metrics);

}  // namespace nadc
