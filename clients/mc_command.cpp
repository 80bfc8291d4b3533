// `nadc mc`: Monte Carlo runs of randomised disturbances, paired across scenarios and
// controllers (README "Monte Carlo").
#include <algorithm>
#include <chrono>
#include <filesystem>
#include <iostream>
#include <stdexcept>
#include <thread>

#include "commands.hpp"
#include "monte_carlo_outputs.hpp"
#include "nadc/common/scenario_file.hpp"
#include "nadc/mujoco/plant_engine_factory.hpp"
#include "nadc/scenario/scenario_keys.hpp"
#include "nadc/scenario/simulation.hpp"
#include "run_outputs.hpp"
#include "scenario_options.hpp"

namespace nadc::cli {
namespace {

/// The randomised faults when neither the scenario's montecarlo.vary nor --vary names any.
const char* const kDefaultVary[] = {
    "disturbance.payload_mass_kg=uniform(5, 25)",
    "disturbance.payload_offset_m=uniform(0, 0.6)",
    "disturbance.fault_wheel=choice(right, left)",
    "disturbance.fault_factor=uniform(2, 10)",
    "disturbance.fault_time_s=uniform(10, 40)",
    "disturbance.payload_time_s=same(disturbance.fault_time_s)",
    "start.dx_m=uniform(-0.3, 0.3)",
    "start.dy_m=uniform(-0.3, 0.3)",
    "start.dphi_rad=uniform(-0.2, 0.2)",
    "trajectory.speed_mps=uniform(1.0, 1.3)",
};

struct McOptions {
  int runs{0};
  std::optional<std::size_t> run;
  std::string scenario_file;
  std::vector<std::string> compare;
  std::vector<std::string> vary;
  std::vector<std::string> overrides;
  std::string controller{"adaptive"};
  std::string seed_text{"1"};
  unsigned jobs{std::max(1u, std::thread::hardware_concurrency())};
  std::string out_dir;
};

KeyDistribution parseVary(const std::string& where, const std::string& key,
                          const std::string& text) {
  try {
    return parseKeyDistribution(key, text);
  } catch (const std::invalid_argument& e) {
    throw ConfigError(where + ": " + e.what());
  }
}

/// The scenario's montecarlo.vary, then --vary (a key of both: --vary's replaces it in place),
/// then the defaults if still none. Every scenario of --compare must vary the same (paired).
std::vector<KeyDistribution> varyOf(const McOptions& o, const std::vector<std::string>& files) {
  std::vector<KeyDistribution> vary;
  std::vector<VaryText> first;
  for (std::size_t i = 0; i < files.size(); ++i) {
    if (files[i].empty()) continue;
    std::vector<VaryText> entries = readMonteCarloVary(files[i]);
    if (i == 0) {
      first = entries;
      for (const VaryText& v : entries) vary.push_back(parseVary(v.where, v.key, v.distribution));
      continue;
    }
    bool same = entries.size() == first.size();
    for (std::size_t k = 0; same && k < entries.size(); ++k)
      same = entries[k].key == first[k].key && entries[k].distribution == first[k].distribution;
    if (!same)
      throw ConfigError("--compare: " + files[i] + "'s montecarlo.vary differs from " + files[0] +
                        "'s: paired runs need one set of draws (give them with --vary)");
  }
  for (const std::string& v : o.vary) {
    const auto eq = v.find('=');
    if (eq == std::string::npos || eq == 0)
      throw ConfigError("--vary '" + v + "': expected KEY=DISTRIBUTION");
    KeyDistribution d = parseVary("--vary", v.substr(0, eq), v.substr(eq + 1));
    auto it = std::find_if(vary.begin(), vary.end(),
                           [&](const KeyDistribution& e) { return e.key == d.key; });
    if (it != vary.end()) {
      *it = std::move(d);
    } else {
      vary.push_back(std::move(d));
    }
  }
  if (vary.empty())
    for (const char* v : kDefaultVary) vary.push_back(parseVaryAssignment(v));
  return vary;
}

std::string scenarioName(const std::string& file) {
  return file.empty() ? "nadc" : std::filesystem::path(file).stem().string();
}

std::vector<MonteCarloConfiguration> configurationsOf(const McOptions& o,
                                                      const std::vector<std::string>& files) {
  ScenarioOptions controllers;
  controllers.controller = o.controller;
  std::vector<MonteCarloConfiguration> out;
  for (const std::string& file : files) {
    Scenario s = loadScenario(file, o.overrides);
    const std::string name = scenarioName(file);
    for (ControllerKind kind : controllers.controllers())
      out.push_back({name + "_" + controllerName(kind), name, s, kind});
  }
  for (std::size_t i = 0; i < out.size(); ++i)
    for (std::size_t j = 0; j < i; ++j)
      if (out[i].label == out[j].label)
        throw ConfigError("--compare: two scenarios named '" + out[i].label +
                          "' (rename one file: its name labels the results)");
  return out;
}

int runMc(const McOptions& o) {
  if (o.runs <= 0) throw ConfigError("--runs " + std::to_string(o.runs) + ": must be at least 1");
  if (o.jobs == 0) throw ConfigError("--jobs 0: must be at least 1");
  if (!o.scenario_file.empty() && !o.compare.empty())
    throw ConfigError("--scenario and --compare: give one (--compare A.yaml B.yaml runs both)");
  if (o.compare.size() == 1)
    throw ConfigError("--compare " + o.compare[0] + ": needs at least two scenario files");
  if (o.run && *o.run >= static_cast<std::size_t>(o.runs))
    throw ConfigError("--run " + std::to_string(*o.run) + ": not below --runs " +
                      std::to_string(o.runs));
  Scenario seed_parse;
  if (auto error = setScenarioValue(seed_parse, "seed", o.seed_text))
    throw ConfigError("--seed: " + *error);
  const std::vector<std::string> files =
      o.compare.empty() ? std::vector<std::string>{o.scenario_file} : o.compare;
  MonteCarloStudy study;
  study.configurations = configurationsOf(o, files);
  study.vary = varyOf(o, files);
  study.base_seed = seed_parse.seed;
  if (!o.out_dir.empty()) requireWritableFolder("--out", o.out_dir);
  // A draw that breaks a scenario is bad input: check every run's before any work.
  std::vector<std::size_t> indices;
  for (std::size_t i = o.run.value_or(0); i < (o.run ? *o.run + 1 : std::size_t(o.runs)); ++i)
    indices.push_back(i);
  for (const MonteCarloConfiguration& c : study.configurations)
    for (std::size_t i : indices) try {
        drawScenario(c.scenario, study.vary, study.base_seed, i);
      } catch (const std::invalid_argument& e) {
        throw ConfigError(c.label + ": " + e.what());
      }

  const auto start = std::chrono::steady_clock::now();
  study.runs = runMonteCarlo(study.configurations, study.vary, study.base_seed, indices, o.jobs,
                             mujoco::makePlantEngine);
  const double wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::cout << "ran " << indices.size() << " run(s) x " << study.configurations.size()
            << " configuration(s) of " << study.configurations[0].scenario.timing.duration_s
            << " s in " << wall_s << " s wall on " << o.jobs << " thread(s)\n";
  printMonteCarloSummary(std::cout, study);
  if (o.out_dir.empty()) return 0;
  writeMonteCarloOutputs(o.out_dir, study);
  std::cout << "wrote runs.csv, summary.csv, "
            << (study.configurations.size() > 1 ? "paired.csv, " : "")
            << "summary.txt and boxplots.png to " << o.out_dir << '\n';
  if (o.run) {
    // The one run's traces and Fig. 4, per scenario (its controllers together).
    for (const std::string& file : files) {
      TracesByController traces;
      Scenario drawn;
      for (const MonteCarloConfiguration& c : study.configurations) {
        if (c.scenario_name != scenarioName(file)) continue;
        drawn = drawScenario(c.scenario, study.vary, study.base_seed, *o.run);
        traces[controllerName(c.kind)] = simulate(drawn, c.kind, 1, mujoco::makePlantEngine);
      }
      const std::string dir = (std::filesystem::path(o.out_dir) /
                               ("run_" + std::to_string(*o.run) + "_" + scenarioName(file)))
                                  .string();
      requireWritableFolder("--out", dir);
      writeRunOutputs(dir, traces, drawn);
      std::cout << "wrote run " << *o.run << "'s traces, metrics.json and fig4.png to " << dir
                << '\n';
    }
  }
  return 0;
}

}  // namespace

void addMcCommand(CLI::App& app, Action& action) {
  auto o = std::make_shared<McOptions>();
  CLI::App* c = app.add_subcommand(
      "mc", "Monte Carlo: N seeded runs of randomised disturbances, paired across scenarios");
  c->footer(
      "Distributions (--vary KEY=DIST, or a scenario's montecarlo: vary: KEY: DIST):\n"
      "  uniform(a, b), normal(mu, sigma[, lo, hi]), choice(x, y, ...), const(x), same(KEY)\n"
      "Without any: payload mass U(5, 25) kg, offset U(0, 0.6) m, fault wheel right|left,\n"
      "factor U(2, 10), fault time U(10, 40) s (payload at the same time), start offsets\n"
      "U(-0.3, 0.3) m and U(-0.2, 0.2) rad, reference speed U(1.0, 1.3) m/s.\n"
      "Example: nadc mc --runs 100 --compare deploy/scenarios/paper.yaml "
      "deploy/scenarios/resetting.yaml --out mc/");
  c->add_option("--runs", o->runs, "number of runs (run i: seeds from --seed and i)")->required();
  c->add_option("--run", o->run, "only run I (0-based) of the --runs; with --out also its traces")
      ->type_name("I");
  c->add_option("--scenario", o->scenario_file, kScenarioOptionHelp)->check(CLI::ExistingFile);
  c->add_option("--compare", o->compare, "scenario files run on the same draws (paired)")
      ->check(CLI::ExistingFile)
      ->type_name("A.yaml B.yaml");
  c->add_option("--vary", o->vary,
                "randomise a key, e.g. --vary disturbance.fault_factor=uniform(2,20)")
      ->type_name("KEY=DIST");
  c->add_option("--set", o->overrides, "override one scenario key in every scenario")
      ->type_name("KEY=VALUE");
  c->add_option("--controller", o->controller, "adaptive, nonadaptive or both (paired)")
      ->check(CLI::IsMember({"adaptive", "nonadaptive", "both"}))
      ->capture_default_str();
  c->add_option("--seed", o->seed_text, "base seed of the runs")
      ->type_name("N")
      ->capture_default_str();
  c->add_option("--jobs", o->jobs, "threads (results are the same for any number)")
      ->capture_default_str();
  c->add_option("--out", o->out_dir,
                "write runs.csv, summary.csv, paired.csv, summary.txt and boxplots.png here");
  c->callback([o, &action] { action = [o] { return runMc(*o); }; });
}

}  // namespace nadc::cli
