// libFuzzer target: the scenario parser (YAML text → Scenario → validate()). A bad file may
// only ever produce a ConfigError; anything else (crash, other exception, a scenario that
// validates with a non-finite value) is a bug.
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "nadc/common/scenario_file.hpp"
#include "nadc/scenario/scenario_keys.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  nadc::Scenario scenario = nadc::paperScenario();
  try {
    nadc::applyScenarioYaml(scenario, text, "fuzz.yaml");
  } catch (const nadc::ConfigError&) {
    return 0;
  }
  if (!scenario.validate().empty()) return 0;
  // A valid scenario's numbers are finite and its text form reads back to the same values.
  if (!(scenario.timing.T_s > 0) || !std::isfinite(scenario.kd)) std::abort();
  nadc::Scenario again = nadc::paperScenario();
  nadc::applyScenarioYaml(again, nadc::scenarioToYaml(scenario), "roundtrip.yaml");
  for (const auto& key : nadc::scenarioKeys())
    if (*nadc::getScenarioValue(scenario, key.name) != *nadc::getScenarioValue(again, key.name))
      std::abort();
  return 0;
}
