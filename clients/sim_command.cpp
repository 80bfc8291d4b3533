// `nadc sim`: the paper's simulation study in one process.
#include <chrono>
#include <iostream>

#include "commands.hpp"
#include "fleet_outputs.hpp"
#include "nadc/common/scenario_file.hpp"
#include "nadc/mujoco/plant_engine_factory.hpp"
#include "nadc/scenario/health_replay.hpp"
#include "nadc/scenario/simulation.hpp"
#include "run_outputs.hpp"
#include "scenario_options.hpp"

namespace nadc::cli {

void addSimCommand(CLI::App& app, Action& action) {
  auto options = std::make_shared<ScenarioOptions>();
  auto robots = std::make_shared<int>(1);
  auto health = std::make_shared<bool>(false);
  CLI::App* c = app.add_subcommand("sim", "Run the closed loop in one process (no DDS)");
  c->footer(
      "Example: nadc sim --controller both --out results/\n"
      "         nadc sim --robots 100 --out fleet/   (every robot as nadc up --robots 100 runs "
      "it)");
  options->addTo(*c);
  c->add_option("--robots", *robots,
                "number of robots (ids 1..N, each with its fleet offset and noise stream), one "
                "after the other; with --out, robot_<id>/ per robot and the fleet outputs")
      ->check(CLI::Range(1, 1000))
      ->capture_default_str();
  c->add_flag("--health", *health,
              "also print robot 1's health timeline as nadc-monitor would report it with the "
              "scenario's health.* thresholds (per controller)");
  c->callback([options, robots, health, &action] {
    action = [options, robots, health] {
      const Scenario scenario = options->load();
      std::cout << "scenario " << options->sourceName() << '\n';
      FleetTraces fleet;
      for (ControllerKind kind : options->controllers()) {
        const auto start = std::chrono::steady_clock::now();
        for (int id = 1; id <= *robots; ++id) {
          const auto robot = static_cast<std::uint32_t>(id);
          fleet[robot][controllerName(kind)] =
              simulate(scenario, kind, robot, mujoco::makePlantEngine);
        }
        const double ms =
            std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
                .count();
        std::cout << "simulated " << scenario.timing.duration_s << " s"
                  << (*robots > 1 ? " x " + std::to_string(*robots) + " robots" : "")
                  << " with the " << controllerName(kind) << " controller in " << ms << " ms\n";
      }
      if (*robots == 1) {
        printResults(std::cout, fleet.begin()->second, scenario);
      } else {
        printFleetSummary(std::cout, fleet, scenario);
      }
      if (*health) {
        for (ControllerKind kind : options->controllers())
          printHealthTimeline(std::cout, controllerName(kind),
                              replayHealth(scenario, kind, 1, mujoco::makePlantEngine), scenario);
      }
      if (!options->out_dir.empty())
        writeOutputs(std::cout, options->out_dir, fleet, scenario, options->robot_figures);
      return 0;
    };
  });
}

}  // namespace nadc::cli
