#include "scenario_options.hpp"

#include "nadc/common/scenario_file.hpp"

namespace nadc::cli {

void ScenarioOptions::addTo(CLI::App& c) {
  c.add_option("--controller", controller, "adaptive, nonadaptive or both")
      ->check(CLI::IsMember({"adaptive", "nonadaptive", "both"}))
      ->capture_default_str();
  c.add_option("--scenario", scenario_file, "scenario YAML file (default: the paper's)")
      ->check(CLI::ExistingFile);
  c.add_option("--set", overrides, "override one scenario key, e.g. --set controller.kd=0.3")
      ->type_name("KEY=VALUE");
  c.add_option("--seed", seed, "random seed (noise and initial weights)");
  c.add_option("--duration", duration_s, "simulated time [s]")->check(CLI::PositiveNumber);
  c.add_flag("--deterministic", deterministic,
             "no noise, zero network weights, G_0 = I (regression runs)");
  c.add_option("--out", out_dir, "write traces, metrics.json and fig4.png here");
}

Scenario ScenarioOptions::load() const {
  std::vector<std::string> all = overrides;
  if (seed) all.push_back("seed=" + std::to_string(*seed));
  if (duration_s) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "timing.duration_s=%.17g", *duration_s);
    all.emplace_back(buf);
  }
  if (deterministic) all.emplace_back("deterministic=true");
  return loadScenario(scenario_file, all);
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
