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
    bool markdown{false};
    bool paper{false};
  };
  auto options = std::make_shared<Options>();
  CLI::App* c = app.add_subcommand(
      "scenario",
      "Print the effective scenario (nadc's default or the file, then --set) as YAML, validated");
  c->footer(
      "Example: nadc scenario --set controller.kd=0.3 > my.yaml\n"
      "         nadc scenario --paper > deploy/scenarios/paper.yaml   (every key's paper value)\n"
      "         nadc scenario --keys\n"
      "         nadc scenario --keys --markdown   (the README's key table)");
  CLI::Option* file =
      c->add_option("--scenario", options->file, kScenarioOptionHelp)->check(CLI::ExistingFile);
  c->add_flag("--paper", options->paper,
              "the paper's scenario (each key's default) instead of nadc's default")
      ->excludes(file);
  c->add_option("--set", options->overrides, "override one key")->type_name("KEY=VALUE");
  c->add_flag("--keys", options->keys,
              "list every key: type, default, unit, allowed range, meaning");
  c->add_flag("--markdown", options->markdown, "with --keys: as a Markdown table")->needs("--keys");
  c->callback([options, &action] {
    action = [options] {
      if (options->keys) {
        std::cout << (options->markdown ? scenarioKeysMarkdown() : scenarioKeysText());
        return 0;
      }
      // Loaded (and refused) before anything is printed.
      const Scenario scenario = options->paper ? withOverrides(paperScenario(), options->overrides)
                                               : loadScenario(options->file, options->overrides);
      std::cout << "# nadc scenario (every key; see `nadc scenario --keys`)\n"
                << scenarioToYaml(scenario);
      return 0;
    };
  });
}

}  // namespace nadc::cli
