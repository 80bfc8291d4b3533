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
  /// --seed and --duration are the keys seed and timing.duration_s: their text is set through
  /// the schema by load(), so a bad one is refused exactly as `--set KEY=VALUE` would be.
  std::optional<std::string> seed_text;
  std::optional<std::string> duration_text;
  /// The same values once they parse (what `nadc up` forwards to its services).
  std::optional<std::uint64_t> seed;
  std::optional<double> duration_s;
  bool deterministic{false};
  std::string out_dir;
  /// With --out: each robot's fig4.png too (--no-robot-figures: a fleet's figures, 0.2 s of
  /// gnuplot each, take longer than its run; fleet.png is drawn either way).
  bool robot_figures{true};

  void addTo(CLI::App& command);
  /// The scenario after file, --set, --seed, --duration, --deterministic, validated; and a
  /// writable --out folder (created if missing). Throws ConfigError before any work.
  Scenario load() const;
  /// What load() starts from: the --scenario file, or nadc's built-in default.
  std::string sourceName() const;
  std::vector<ControllerKind> controllers() const;
};

/// Creates `dir` if missing and checks that a file can be written in it; throws ConfigError
/// naming `option` and the folder otherwise.
void requireWritableFolder(const std::string& option, const std::string& dir);

const char* controllerName(ControllerKind kind);

}  // namespace nadc::cli
