// `nadc sim`: the paper's simulation study in one process.
#include <chrono>
#include <iostream>

#include "commands.hpp"
#include "nadc/common/scenario_file.hpp"
#include "nadc/mujoco/plant_engine_factory.hpp"
#include "nadc/scenario/simulation.hpp"
#include "run_outputs.hpp"
#include "scenario_options.hpp"

namespace nadc::cli {

void addSimCommand(CLI::App& app, Action& action) {
  auto options = std::make_shared<ScenarioOptions>();
  CLI::App* c = app.add_subcommand("sim", "Run the closed loop in one process (no DDS)");
  c->footer("Example: nadc sim --controller both --out results/");
  options->addTo(*c);
  c->callback([options, &action] {
    action = [options] {
      const Scenario scenario = options->load();
      TracesByController traces;
      for (ControllerKind kind : options->controllers()) {
        const auto start = std::chrono::steady_clock::now();
        traces[controllerName(kind)] = simulate(scenario, kind, 1, mujoco::makePlantEngine);
        const double ms =
            std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
                .count();
        std::cout << "simulated " << scenario.timing.duration_s << " s with the "
                  << controllerName(kind) << " controller in " << ms << " ms\n";
      }
      printResults(std::cout, traces, scenario);
      if (!options->out_dir.empty()) {
        writeRunOutputs(options->out_dir, traces, scenario);
        std::cout << "wrote traces, metrics.json and fig4.png to " << options->out_dir << '\n';
      }
      return 0;
    };
  });
}

}  // namespace nadc::cli
