// `nadc scenario`: the effective scenario as YAML, or the list of every key.
#include <iostream>

#include "commands.hpp"
#include "nadc/common/scenario_file.hpp"
#include "nadc/scenario/scenario_keys.hpp"

namespace nadc::cli {

void addScenarioCommand(CLI::App& app, Action& action) {
  struct Options {
    std::string file;
    std::vector<std::string> overrides;
    bool keys{false};
  };
  auto options = std::make_shared<Options>();
  CLI::App* c = app.add_subcommand(
      "scenario", "Print the effective scenario (defaults, file, --set) as YAML, validated");
  c->footer(
      "Example: nadc scenario --set controller.kd=0.3 > my.yaml\n"
      "         nadc scenario --keys");
  c->add_option("--scenario", options->file, "scenario YAML file")->check(CLI::ExistingFile);
  c->add_option("--set", options->overrides, "override one key")->type_name("KEY=VALUE");
  c->add_flag("--keys", options->keys, "list every key with its type and meaning");
  c->callback([options, &action] {
    action = [options] {
      if (options->keys) {
        for (const auto& key : scenarioKeys())
          std::cout << key.name << "  (" << key.type << ")  " << key.description << '\n';
        return 0;
      }
      std::cout << "# nadc scenario (every key; see `nadc scenario --keys`)\n"
                << scenarioToYaml(loadScenario(options->file, options->overrides));
      return 0;
    };
  });
}

}  // namespace nadc::cli
