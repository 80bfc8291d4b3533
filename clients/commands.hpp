#pragma once
// Each `nadc` subcommand registers itself on the CLI11 app and returns the action to run.
#include <CLI/CLI.hpp>
#include <functional>

namespace nadc::cli {

using Action = std::function<int()>;

void addSimCommand(CLI::App& app, Action& action);
void addScenarioCommand(CLI::App& app, Action& action);
#ifdef NADC_WITH_DDS
/// `nadc up`: the services as child processes over loopback DDS.
void addUpCommand(CLI::App& app, Action& action);
#endif

}  // namespace nadc::cli
