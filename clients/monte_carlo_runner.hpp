#pragma once
// nadc mc's runs: every configuration (scenario × controller) on the same randomised draw of
// each run, the runs spread over threads. Each run depends only on (base seed, run index), and
// its results land in its own slot: the same numbers for any number of threads.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "nadc/record/run_figures.hpp"
#include "nadc/scenario/monte_carlo.hpp"
#include "nadc/scenario/scenario.hpp"

namespace nadc::cli {

/// One column of the study: a scenario run with one controller.
struct MonteCarloConfiguration {
  std::string label;          ///< e.g. "paper_adaptive"
  std::string scenario_name;  ///< its file's stem, e.g. "paper"
  Scenario scenario;
  ControllerKind kind{ControllerKind::kAdaptive};
};

struct MonteCarloRun {
  std::size_t index{0};
  std::uint64_t seed{0};            ///< the run's seed key
  std::vector<std::string> drawn;   ///< the value of each varied key (first configuration's)
  std::vector<RunFigures> figures;  ///< one per configuration
};

/// Runs `run_indices` on `jobs` threads (at least 1); rows in the order of run_indices.
/// A failing run (e.g. an invalid draw) stops the others and is rethrown.
std::vector<MonteCarloRun> runMonteCarlo(
    const std::vector<MonteCarloConfiguration>& configurations,
    const std::vector<KeyDistribution>& vary, std::uint64_t base_seed,
    const std::vector<std::size_t>& run_indices, unsigned jobs,
    const PlantEngineFactory& make_plant = analyticPlantEngine);

}  // namespace nadc::cli
