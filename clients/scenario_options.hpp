#pragma once
// The scenario options shared by `nadc sim` and `nadc up`.
#include <CLI/CLI.hpp>
#include <optional>
#include <string>
#include <vector>

#include "nadc/control/dynamic_controller.hpp"
#include "nadc/scenario/scenario.hpp"

namespace nadc::cli {

struct ScenarioOptions {
  std::string controller{"both"};
  std::string scenario_file;
  std::vector<std::string> overrides;
  std::optional<std::uint64_t> seed;
  std::optional<double> duration_s;
  bool deterministic{false};
  std::string out_dir;

  void addTo(CLI::App& command);
  /// The scenario after file, --set, --seed, --duration, --deterministic; throws ConfigError.
  Scenario load() const;
  std::vector<ControllerKind> controllers() const;
};

const char* controllerName(ControllerKind kind);

}  // namespace nadc::cli
