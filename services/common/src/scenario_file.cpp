#include "nadc/common/scenario_file.hpp"

#include <yaml-cpp/yaml.h>

#include <fstream>
#include <sstream>

#include "nadc/scenario/scenario_keys.hpp"

namespace nadc {
namespace {

std::string where(const std::string& source, const YAML::Node& node) {
  const YAML::Mark mark = node.Mark();
  if (mark.is_null()) return source;
  return source + ":" + std::to_string(mark.line + 1);
}

void applyNode(Scenario& s, const YAML::Node& node, const std::string& prefix,
               const std::string& source) {
  for (const auto& item : node) {
    const std::string name = item.first.as<std::string>();
    const std::string key = prefix.empty() ? name : prefix + "." + name;
    const YAML::Node& value = item.second;
    if (value.IsMap()) {
      applyNode(s, value, key, source);
    } else if (value.IsScalar()) {
      if (auto error = setScenarioValue(s, key, value.Scalar()))
        throw ConfigError(where(source, item.first) + ": " + *error);
    } else {
      throw ConfigError(where(source, item.first) + ": " + key +
                        ": expected a single value, got a list or null");
    }
  }
}

}  // namespace

void applyScenarioYaml(Scenario& s, const std::string& text, const std::string& source) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw ConfigError(source + ": not valid YAML: " + e.what());
  }
  if (root.IsNull()) return;  // an empty file changes nothing
  if (!root.IsMap()) throw ConfigError(source + ": the top level must be a map of keys");
  try {
    applyNode(s, root, "", source);
  } catch (const YAML::Exception& e) {
    throw ConfigError(source + ": " + e.what());
  }
}

void applyScenarioFile(Scenario& s, const std::string& path) {
  std::ifstream in(path);
  if (!in) throw ConfigError("cannot read scenario file '" + path + "'");
  std::ostringstream text;
  text << in.rdbuf();
  applyScenarioYaml(s, text.str(), path);
}

void applyScenarioOverride(Scenario& s, const std::string& assignment) {
  const auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0)
    throw ConfigError("--set '" + assignment + "': expected KEY=VALUE");
  if (auto error = setScenarioValue(s, assignment.substr(0, eq), assignment.substr(eq + 1)))
    throw ConfigError("--set: " + *error);
}

void requireValid(const Scenario& s) {
  const auto violations = s.validate();
  if (violations.empty()) return;
  std::string message = "invalid scenario:";
  for (const auto& v : violations) message += "\n  " + v;
  throw ConfigError(message);
}

Scenario loadScenario(const std::string& file, const std::vector<std::string>& overrides) {
  Scenario s = paperScenario();
  if (!file.empty()) applyScenarioFile(s, file);
  for (const auto& o : overrides) applyScenarioOverride(s, o);
  requireValid(s);
  return s;
}

std::string scenarioToYaml(const Scenario& s) {
  std::ostringstream out;
  std::string section;
  for (const auto& key : scenarioKeys()) {
    const auto dot = key.name.find('.');
    const std::string head = dot == std::string::npos ? "" : key.name.substr(0, dot);
    const std::string leaf = dot == std::string::npos ? key.name : key.name.substr(dot + 1);
    if (head != section) {
      section = head;
      out << (head.empty() ? "" : "\n" + head + ":\n");
    }
    out << (head.empty() ? "" : "  ") << leaf << ": " << *getScenarioValue(s, key.name) << "  # "
        << key.description << " (" << key.type << ")\n";
  }
  return out.str();
}

}  // namespace nadc
