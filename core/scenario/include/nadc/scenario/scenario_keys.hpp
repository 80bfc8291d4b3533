#pragma once
// The scenario's parameter schema: every key with its type, unit, range and description, so
// that YAML files, `--set KEY=VALUE` and validation all speak the same names.
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "nadc/scenario/scenario.hpp"

namespace nadc {

struct ScenarioKey {
  std::string name;         ///< dotted key, e.g. "robot.b_m"
  std::string type;         ///< "number", "integer", "bool" or "one of a|b|c"
  std::string description;  ///< meaning and unit
};

/// All keys, in file order.
const std::vector<ScenarioKey>& scenarioKeys();

/// Sets one key from text. Returns an error naming the key, the value and what is allowed,
/// or nothing on success. Ranges are checked by Scenario::validate(), not here.
std::optional<std::string> setScenarioValue(Scenario& scenario, std::string_view key,
                                            std::string_view value);
/// The key's current value as text (numbers round-trip exact).
std::optional<std::string> getScenarioValue(const Scenario& scenario, std::string_view key);

}  // namespace nadc
