#pragma once
// Each `nadc` subcommand registers itself on the CLI11 app and returns the action to run.
#include <CLI/CLI.hpp>
#include <functional>

namespace nadc::cli {

using Action = std::function<int()>;

void addSimCommand(CLI::App& app, Action& action);
void addScenarioCommand(CLI::App& app, Action& action);
/// `nadc plot DIR`: Fig. 4 and the estimator panels of a recorded or simulated run.
void addPlotCommand(CLI::App& app, Action& action);
/// `nadc mc`: Monte Carlo runs of randomised disturbances (in process, no DDS).
void addMcCommand(CLI::App& app, Action& action);
#ifdef NADC_WITH_DDS
/// `nadc up`: the services as child processes over loopback DDS.
void addUpCommand(CLI::App& app, Action& action);
/// The observability and command commands: topics, echo, hz, record, health, inject, plan.
void addTopicsCommand(CLI::App& app, Action& action);
void addEchoCommand(CLI::App& app, Action& action);
void addHzCommand(CLI::App& app, Action& action);
void addRecordCommand(CLI::App& app, Action& action);
void addHealthCommand(CLI::App& app, Action& action);
void addInjectCommand(CLI::App& app, Action& action);
void addPlanCommand(CLI::App& app, Action& action);
/// `nadc estop [--clear]`: an operator's E-stop of a robot, or its clear.
void addEstopCommand(CLI::App& app, Action& action);
#endif

}  // namespace nadc::cli
