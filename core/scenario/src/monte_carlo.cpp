#include "nadc/scenario/monte_carlo.hpp"

#include <charconv>
#include <cmath>
#include <stdexcept>
#include <system_error>

#include "nadc/base/format_number.hpp"
#include "nadc/base/random.hpp"
#include "nadc/record/metrics.hpp"
#include "nadc/scenario/scenario_keys.hpp"
#include "nadc/scenario/simulation.hpp"

namespace nadc {
namespace {

/// A normal draw outside [lo, hi] is redrawn at most this often: more means the interval holds
/// almost none of the distribution, a mistake to report rather than to loop on.
constexpr int kMaxRedraws = 1000;

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  return s;
}

std::invalid_argument badDistribution(std::string_view key, std::string_view text,
                                      const std::string& what) {
  return std::invalid_argument(std::string(key) + ": '" + std::string(text) + "': " + what +
                               " (distributions: uniform(a, b), normal(mu, sigma[, lo, hi]), "
                               "choice(x, y, ...), const(x), same(KEY))");
}

double parseNumber(std::string_view key, std::string_view text, std::string_view arg) {
  double v = 0;
  const auto [ptr, ec] = std::from_chars(arg.data(), arg.data() + arg.size(), v);
  if (ec != std::errc() || ptr != arg.data() + arg.size() || !std::isfinite(v))
    throw badDistribution(key, text, "'" + std::string(arg) + "' is not a finite number");
  return v;
}

/// Checks that the key takes `value` (on a scratch scenario).
void requireValue(std::string_view key, std::string_view text, const std::string& value) {
  Scenario scratch;
  if (auto error = setScenarioValue(scratch, key, value)) throw badDistribution(key, text, *error);
}

}  // namespace

KeyDistribution parseKeyDistribution(std::string_view key, std::string_view distribution) {
  const ScenarioKey* info = findScenarioKey(key);
  if (!info) throw std::invalid_argument("unknown key '" + std::string(key) + "'");
  const std::string_view text = trim(distribution);
  const auto open = text.find('(');
  if (open == std::string_view::npos || text.back() != ')')
    throw badDistribution(key, text, "expected NAME(ARGUMENTS)");
  KeyDistribution d;
  d.key = std::string(key);
  d.text = std::string(text);
  const std::string_view name = trim(text.substr(0, open));
  std::vector<std::string_view> args;
  std::string_view rest = text.substr(open + 1, text.size() - open - 2);
  while (true) {
    const auto comma = rest.find(',');
    args.push_back(trim(rest.substr(0, comma)));
    if (comma == std::string_view::npos) break;
    rest.remove_prefix(comma + 1);
  }
  for (std::string_view a : args)
    if (a.empty()) throw badDistribution(key, text, "an empty argument");
  const bool numeric = name == "uniform" || name == "normal";
  if (numeric && info->type != "number")
    throw badDistribution(key, text,
                          std::string(name) + " needs a number key, this one is " + info->type +
                              " (use choice or const)");
  if (name == "uniform") {
    d.kind = KeyDistribution::Kind::kUniform;
    if (args.size() != 2) throw badDistribution(key, text, "uniform takes 2 numbers (a, b)");
  } else if (name == "normal") {
    d.kind = KeyDistribution::Kind::kNormal;
    if (args.size() != 2 && args.size() != 4)
      throw badDistribution(key, text,
                            "normal takes 2 numbers (mu, sigma) or 4 (mu, sigma, lo, hi)");
  } else if (name == "choice" || name == "const") {
    d.kind = name == "choice" ? KeyDistribution::Kind::kChoice : KeyDistribution::Kind::kConst;
    if (d.kind == KeyDistribution::Kind::kConst && args.size() != 1)
      throw badDistribution(key, text, "const takes 1 value");
    for (std::string_view a : args) {
      d.values.emplace_back(a);
      requireValue(key, text, d.values.back());
    }
    return d;
  } else if (name == "same") {
    d.kind = KeyDistribution::Kind::kSame;
    const ScenarioKey* other = args.size() == 1 ? findScenarioKey(args[0]) : nullptr;
    if (!other) throw badDistribution(key, text, "same takes 1 scenario key");
    if (other->type != info->type)
      throw badDistribution(key, text,
                            std::string(args[0]) + " is " + other->type + ", " + std::string(key) +
                                " is " + info->type);
    d.values.emplace_back(args[0]);
    return d;
  } else {
    throw badDistribution(key, text, "unknown distribution '" + std::string(name) + "'");
  }
  for (std::string_view a : args) d.numbers.push_back(parseNumber(key, text, a));
  const auto& v = d.numbers;
  if (d.kind == KeyDistribution::Kind::kUniform && !(v[0] < v[1]))
    throw badDistribution(key, text, "uniform(a, b) needs a < b");
  if (d.kind == KeyDistribution::Kind::kNormal && !(v[1] > 0))
    throw badDistribution(key, text, "normal needs sigma > 0");
  if (d.kind == KeyDistribution::Kind::kNormal && v.size() == 4 && !(v[2] < v[3]))
    throw badDistribution(key, text, "normal(mu, sigma, lo, hi) needs lo < hi");
  return d;
}

KeyDistribution parseVaryAssignment(std::string_view assignment) {
  const auto eq = assignment.find('=');
  if (eq == std::string_view::npos || eq == 0)
    throw std::invalid_argument("'" + std::string(assignment) + "': expected KEY=DISTRIBUTION");
  return parseKeyDistribution(trim(assignment.substr(0, eq)), assignment.substr(eq + 1));
}

std::uint64_t monteCarloRunSeed(std::uint64_t base_seed, std::size_t run_index) {
  return streamSeed(base_seed, RngStream::kMonteCarloRun, run_index);
}

Scenario drawScenario(const Scenario& base, const std::vector<KeyDistribution>& vary,
                      std::uint64_t base_seed, std::size_t run_index,
                      std::vector<std::string>* drawn) {
  Scenario s = base;
  s.seed = monteCarloRunSeed(base_seed, run_index);
  GaussianRng rng(streamSeed(base_seed, RngStream::kMonteCarloDraws, run_index));
  if (drawn) drawn->clear();
  const std::string run = "run " + std::to_string(run_index);
  for (const KeyDistribution& d : vary) {
    std::string value;
    const auto& v = d.numbers;
    switch (d.kind) {
      case KeyDistribution::Kind::kUniform:
        value = formatNumber(v[0] + (v[1] - v[0]) * rng.uniform01());
        break;
      case KeyDistribution::Kind::kNormal: {
        double x = v[0] + rng.normal(v[1]);
        for (int i = 0; v.size() == 4 && (x < v[2] || x > v[3]); ++i) {
          if (i == kMaxRedraws)
            throw std::invalid_argument(run + ": " + d.key + ": " + d.text +
                                        ": no draw in [lo, hi] in " + std::to_string(kMaxRedraws) +
                                        " tries");
          x = v[0] + rng.normal(v[1]);
        }
        value = formatNumber(x);
        break;
      }
      case KeyDistribution::Kind::kChoice: {
        const auto n = d.values.size();
        value = d.values[std::min(
            n - 1, static_cast<std::size_t>(rng.uniform01() * static_cast<double>(n)))];
        break;
      }
      case KeyDistribution::Kind::kConst:
        value = d.values.front();
        break;
      case KeyDistribution::Kind::kSame:
        value = *getScenarioValue(s, d.values.front());
        break;
    }
    if (auto error = setScenarioValue(s, d.key, value))
      throw std::invalid_argument(run + ": " + *error);
    if (drawn) drawn->push_back(value);
  }
  const auto violations = s.validate();
  if (!violations.empty()) {
    std::string message = run +
                          ": the drawn scenario is invalid (draws must stay in their key's range: "
                          "normal(mu, sigma, lo, hi) bounds them):";
    for (const auto& violation : violations) message += "\n  " + violation;
    throw std::invalid_argument(message);
  }
  return s;
}

std::optional<double> changeTime(const Scenario& s) {
  return firstDisturbanceS(s.disturbances, s.timing.duration_s);
}

RunFigures runFigures(const Scenario& scenario, ControllerKind kind,
                      const PlantEngineFactory& make_plant) {
  return computeRunFigures(simulate(scenario, kind, 1, make_plant), changeTime(scenario));
}

}  // namespace nadc
