#pragma once
// Scenario files (YAML) and `--set KEY=VALUE` overrides, checked against the key schema.
#include <stdexcept>
#include <string>
#include <vector>

#include "nadc/scenario/scenario.hpp"

namespace nadc {

/// Bad configuration: the message names the key, the value and what is allowed.
class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Applies a YAML document (nested maps; leaves are scalars) onto `scenario`. Unknown keys, a
/// key twice in one map, a leaf that is not a scalar of the key's type (a map, a list, no value,
/// a quoted string where a number or bool is expected), a section that is not a map, and bad
/// values throw ConfigError naming the key (and the file:line).
void applyScenarioYaml(Scenario& scenario, const std::string& yaml_text,
                       const std::string& source_name);
/// Reads a scenario file onto `scenario`.
void applyScenarioFile(Scenario& scenario, const std::string& path);
/// One entry of a scenario file's `montecarlo: vary:` map (nadc mc's randomised keys; the
/// scenario loaders skip the section).
struct VaryText {
  std::string key;
  std::string distribution;  ///< e.g. "uniform(5, 25)"
  std::string where;         ///< "file:line"
};
/// The file's montecarlo.vary entries in file order (none without the section); throws
/// ConfigError naming the file:line of a malformed one.
std::vector<VaryText> readMonteCarloVary(const std::string& path);
/// nadc's default scenario file: deploy/scenarios/nadc.yaml, built into the binary (so an
/// installed service or a container needs no source tree). Every command and service given
/// no --scenario runs it: the paper's scenario with nadc's estimator, whose uncertainty is
/// true (issue 13). A --scenario file replaces it; run the paper's own estimator with
/// --scenario deploy/scenarios/paper.yaml.
const std::string& defaultScenarioYaml();
/// The --scenario option's help text (every command and service).
inline constexpr const char* kScenarioOptionHelp =
    "scenario YAML file (default: nadc's, deploy/scenarios/nadc.yaml, built in; the paper's "
    "estimator: deploy/scenarios/paper.yaml)";
/// How messages name the scenario source of `file`: the file, or for none the built-in default
/// ("deploy/scenarios/nadc.yaml (built in)").
std::string scenarioSourceName(const std::string& file);
/// The scenario source onto `scenario`: the file if one is given, else the built-in default.
void applyScenarioSource(Scenario& scenario, const std::string& file);
/// Applies "KEY=VALUE".
void applyScenarioOverride(Scenario& scenario, const std::string& assignment);

/// The paper scenario, then the file (the built-in default if none: applyScenarioSource), then
/// the overrides, then validate(): throws
/// ConfigError listing every violation.
Scenario loadScenario(const std::string& file, const std::vector<std::string>& overrides);

/// Throws ConfigError listing every violation of scenario.validate().
void requireValid(const Scenario& scenario);
/// `scenario` with the overrides applied, then validate()d (requireValid).
Scenario withOverrides(Scenario scenario, const std::vector<std::string>& overrides);

/// Every key and its value as a YAML document (nested by the dotted names), with comments.
std::string scenarioToYaml(const Scenario& scenario);

}  // namespace nadc
