#include "scenario_options.hpp"

#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <system_error>

#include "nadc/common/scenario_file.hpp"
#include "nadc/scenario/scenario_keys.hpp"

namespace nadc::cli {

void ScenarioOptions::addTo(CLI::App& c) {
  c.add_option("--controller", controller, "adaptive, nonadaptive or both")
      ->check(CLI::IsMember({"adaptive", "nonadaptive", "both"}))
      ->capture_default_str();
  c.add_option("--scenario", scenario_file, kScenarioOptionHelp)->check(CLI::ExistingFile);
  c.add_option("--set", overrides, "override one scenario key, e.g. --set controller.kd=0.3")
      ->type_name("KEY=VALUE");
  // Parsed by the schema, not by CLI11 (whose checks accepted -1 into an unsigned seed and
  // printed a 309-digit range for a negative duration).
  c.add_option_function<std::string>(
       "--seed",
       [this](const std::string& v) {
         seed_text = v;
         Scenario parsed;
         if (!setScenarioValue(parsed, "seed", v)) seed = parsed.seed;
       },
       "random seed (noise and initial weights): the key seed")
      ->type_name("N");
  c.add_option_function<std::string>(
       "--duration",
       [this](const std::string& v) {
         duration_text = v;
         Scenario parsed;
         if (!setScenarioValue(parsed, "timing.duration_s", v))
           duration_s = parsed.timing.duration_s;
       },
       "simulated time [s]: the key timing.duration_s")
      ->type_name("S");
  c.add_flag("--deterministic", deterministic,
             "no noise, zero network weights, G_0 = I (regression runs)");
  c.add_option("--out", out_dir, "write traces, metrics.json and fig4.png here");
  c.add_flag("--no-robot-figures{false}", robot_figures,
             "with --out: no fig4.png per robot (traces, metrics and the fleet figure only)");
}

namespace {

void setFromOption(Scenario& s, const char* option, const char* key,
                   const std::optional<std::string>& value) {
  if (!value) return;
  if (auto error = setScenarioValue(s, key, *value))
    throw ConfigError(std::string(option) + ": " + *error);
}

}  // namespace

Scenario ScenarioOptions::load() const {
  Scenario s = paperScenario();
  applyScenarioSource(s, scenario_file);
  for (const auto& o : overrides) applyScenarioOverride(s, o);
  setFromOption(s, "--seed", "seed", seed_text);
  setFromOption(s, "--duration", "timing.duration_s", duration_text);
  if (deterministic) s.deterministic = true;
  requireValid(s);
  if (!out_dir.empty()) requireWritableFolder("--out", out_dir);
  return s;
}

std::string ScenarioOptions::sourceName() const { return scenarioSourceName(scenario_file); }

void requireWritableFolder(const std::string& option, const std::string& dir) {
  const std::string what = option + " " + dir + ": ";
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw ConfigError(what + "cannot create the folder: " + ec.message());
  if (!std::filesystem::is_directory(dir, ec)) throw ConfigError(what + "is not a folder");
  // A real write, not access(2): a read-only mount or a full quota answer only to a write.
  const std::filesystem::path probe =
      std::filesystem::path(dir) / (".nadc_write_check_" + std::to_string(::getpid()));
  {
    std::ofstream out(probe);
    if (!(out << "x") || !(out.flush()))
      throw ConfigError(what + "cannot write in the folder: " + std::strerror(errno));
  }
  std::filesystem::remove(probe, ec);
}

std::vector<ControllerKind> ScenarioOptions::controllers() const {
  if (controller == "adaptive") return {ControllerKind::kAdaptive};
  if (controller == "nonadaptive") return {ControllerKind::kNonAdaptive};
  return {ControllerKind::kAdaptive, ControllerKind::kNonAdaptive};
}

const char* controllerName(ControllerKind kind) {
  return kind == ControllerKind::kAdaptive ? "adaptive" : "nonadaptive";
}

}  // namespace nadc::cli
