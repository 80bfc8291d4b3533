#pragma once
#include <nlohmann/json.hpp>

#include "nadc/record/metrics.hpp"

namespace nadc {

nlohmann::json metricsToJson(const RunMetrics& metrics);

}  // namespace nadc
