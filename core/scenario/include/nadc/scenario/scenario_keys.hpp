#pragma once
// The scenario's parameter schema: every key declared once (scenario_keys.cpp) with its type,
// default, unit, allowed range and description. From that one table come the defaults of a
// default-constructed Scenario, Scenario::validate(), setScenarioValue/getScenarioValue, the
// YAML reader (services/common), `nadc scenario --keys [--markdown]` and the README key table.
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "nadc/scenario/scenario.hpp"

namespace nadc {

/// One key as text, generated from its declaration.
struct ScenarioKey {
  std::string name;           ///< dotted key, e.g. "robot.b_m"
  std::string type;           ///< "number", "integer", "bool" or "one of a|b|c"
  std::string default_value;  ///< the declared default, as getScenarioValue writes it
  std::string unit;           ///< e.g. "m", "N m s"; empty when dimensionless
  std::string range;          ///< allowed values, e.g. "> 0", "(-1, 1)"; with the cross-key rules
  std::string description;
};

/// All keys, in file order.
const std::vector<ScenarioKey>& scenarioKeys();
/// The key of that name, or nullptr.
const ScenarioKey* findScenarioKey(std::string_view name);
/// True when `prefix` is a section of keys (e.g. "robot" for "robot.b_m").
bool isScenarioSection(std::string_view prefix);

/// Sets every key to its declared default (what Scenario's constructor does).
void applyScenarioDefaults(Scenario& scenario);

/// Sets one key from text. Returns an error naming the key, the value and what is allowed,
/// or nothing on success. A text that is not of the key's type is refused here (an integer
/// outside its range too: the field could not hold it); the ranges of numbers are checked by
/// scenarioViolations().
std::optional<std::string> setScenarioValue(Scenario& scenario, std::string_view key,
                                            std::string_view value);
/// The key's current value as text (numbers round-trip exact).
std::optional<std::string> getScenarioValue(const Scenario& scenario, std::string_view key);

/// Every violated range and cross-key rule, in key order, each "key = value: must be …".
std::vector<std::string> scenarioViolations(const Scenario& scenario);

/// The key table, one key a line: name, type, default, unit, range, description.
std::string scenarioKeysText();
/// The key table as a Markdown table (README.md "Scenario keys").
std::string scenarioKeysMarkdown();

}  // namespace nadc
