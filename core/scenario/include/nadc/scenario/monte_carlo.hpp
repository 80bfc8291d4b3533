#pragma once
// Randomised scenarios for nadc mc: a distribution per scenario key, drawn per run from a
// stream seeded by (base seed, run index), so run i is the same alone or among any others.
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "nadc/record/run_figures.hpp"
#include "nadc/scenario/scenario.hpp"

namespace nadc {

/// A distribution of one key's value:
///   uniform(a, b)                 number keys: U[a, b)
///   normal(mu, sigma[, lo, hi])   number keys: N(mu, sigma²), redrawn until in [lo, hi]
///   choice(x, y, …)               any key: one of the values, equally likely
///   const(x)                      any key: x
///   same(KEY)                     any key: the value KEY has in this run (drawn above, or the
///                                 scenario's), e.g. payload time = fault time
struct KeyDistribution {
  enum class Kind { kUniform, kNormal, kChoice, kConst, kSame };
  std::string key;
  std::string text;  ///< as written, e.g. "uniform(5, 25)"
  Kind kind{Kind::kConst};
  std::vector<double> numbers;      ///< uniform: a, b; normal: mu, sigma[, lo, hi]
  std::vector<std::string> values;  ///< choice, const: the texts; same: the key
};

/// Parses `distribution` for `key`; throws std::invalid_argument naming the key and what is
/// wrong (unknown key, unknown or malformed distribution, a value the key refuses, a numeric
/// distribution on a key that is not a number).
KeyDistribution parseKeyDistribution(std::string_view key, std::string_view distribution);
/// "KEY=DIST", the text of --vary.
KeyDistribution parseVaryAssignment(std::string_view assignment);

/// Run i's seed key and the seed of its draws.
std::uint64_t monteCarloRunSeed(std::uint64_t base_seed, std::size_t run_index);

/// One run's scenario: `base` with seed = monteCarloRunSeed, then each distribution drawn in
/// order; `drawn` (if given) gets each key's value as text. Throws std::invalid_argument naming
/// the run, the key and the value when a draw makes the scenario invalid.
Scenario drawScenario(const Scenario& base, const std::vector<KeyDistribution>& vary,
                      std::uint64_t base_seed, std::size_t run_index,
                      std::vector<std::string>* drawn = nullptr);

/// The scenario's change t_d (its first disturbance within the run).
std::optional<double> changeTime(const Scenario& scenario);

/// One closed-loop run of the scenario's robot 1 with `kind`, in the engine make_plant makes,
/// reduced to its figures.
RunFigures runFigures(const Scenario& scenario, ControllerKind kind,
                      const PlantEngineFactory& make_plant = analyticPlantEngine);

}  // namespace nadc
