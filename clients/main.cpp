// The `nadc` command line.
#include <iostream>

#include "commands.hpp"
#ifdef NADC_WITH_DDS
#include "dds_client.hpp"
#endif
#include "nadc/common/scenario_file.hpp"

int main(int argc, char** argv) {
  CLI::App app{"nadc: neuro-adaptive dynamic control of differential-drive robots"};
  app.require_subcommand(1);
  nadc::cli::Action action;
  nadc::cli::addSimCommand(app, action);
  nadc::cli::addScenarioCommand(app, action);
  nadc::cli::addPlotCommand(app, action);
  nadc::cli::addMcCommand(app, action);
#ifdef NADC_WITH_DDS
  nadc::cli::addUpCommand(app, action);
  nadc::cli::addTopicsCommand(app, action);
  nadc::cli::addEchoCommand(app, action);
  nadc::cli::addHzCommand(app, action);
  nadc::cli::addRecordCommand(app, action);
  nadc::cli::addHealthCommand(app, action);
  nadc::cli::addInjectCommand(app, action);
  nadc::cli::addEstopCommand(app, action);
  nadc::cli::addPlanCommand(app, action);
#endif
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  try {
    const int code = action ? action() : 0;
#ifdef NADC_WITH_DDS
    // A client stopped by SIGINT/SIGTERM says so (a service-less wait would look like a hang).
    if (nadc::cli::interrupted()) {
      std::cerr << "nadc " << app.get_subcommands().front()->get_name() << ": stopped by "
                << nadc::cli::interruptSignalName() << '\n';
    }
#endif
    return code;
  } catch (const nadc::ConfigError& e) {
    std::cerr << "nadc: " << e.what() << '\n';
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "nadc: " << e.what() << '\n';
    return 1;
  }
}
