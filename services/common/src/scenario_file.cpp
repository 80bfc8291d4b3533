#include "nadc/common/scenario_file.hpp"

#include <yaml-cpp/yaml.h>

#include <fstream>
#include <map>
#include <sstream>
#include <utility>

#include "nadc/scenario/scenario_keys.hpp"

namespace nadc {
namespace {

constexpr const char* kMonteCarloSection = "montecarlo";

std::string readFile(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw ConfigError("cannot read scenario file '" + path + "'");
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

std::string where(const std::string& source, const YAML::Node& node) {
  const YAML::Mark mark = node.Mark();
  if (mark.is_null()) return source;
  return source + ":" + std::to_string(mark.line + 1);
}

/// What a node is, for "expected …, got …" messages.
std::string describe(const YAML::Node& node) {
  if (node.IsMap()) return "a map";
  if (node.IsSequence()) return "a list";
  if (node.IsNull()) return "no value";
  return "'" + node.Scalar() + "'";
}

/// "a number", "an integer", "true or false", "one of a|b".
std::string expected(const ScenarioKey& key) {
  if (key.type == "number") return "a number";
  if (key.type == "integer") return "an integer";
  if (key.type == "bool") return "true or false";
  if (key.type == "path") return "a file path";
  return key.type;
}

void applyNode(Scenario& s, const YAML::Node& node, const std::string& prefix,
               const std::string& source) {
  std::map<std::string, int> seen;  // name → line of its first occurrence in this map
  for (const auto& item : node) {
    if (!item.first.IsScalar())
      throw ConfigError(where(source, item.first) + ": " + (prefix.empty() ? "" : prefix + ": ") +
                        "a key must be a name, got " + describe(item.first));
    const std::string name = item.first.Scalar();
    const std::string key = prefix.empty() ? name : prefix + "." + name;
    const int line = item.first.Mark().is_null() ? 0 : item.first.Mark().line + 1;
    if (const auto [first, inserted] = seen.emplace(name, line); !inserted)
      throw ConfigError(where(source, item.first) + ": " + key + ": duplicate key (first at line " +
                        std::to_string(first->second) + ")");
    const YAML::Node& value = item.second;
    if (prefix.empty() && name == kMonteCarloSection) {
      if (!value.IsMap())
        throw ConfigError(where(source, item.first) + ": " + key +
                          ": expected a map (vary: KEY: DISTRIBUTION), got " + describe(value));
      continue;  // nadc mc's (readMonteCarloVary): not a key of a run
    }
    if (const ScenarioKey* k = findScenarioKey(key)) {
      // A leaf: one scalar of the key's type. A quoted scalar is a string (YAML tag "!"),
      // accepted only where a name or a path is expected (the choices, the paths).
      const bool quoted = value.IsScalar() && value.Tag() == "!";
      const bool text = k->type.rfind("one of ", 0) == 0 || k->type == "path";
      if (!value.IsScalar() || (quoted && !text))
        throw ConfigError(where(source, item.first) + ": " + key + ": expected " + expected(*k) +
                          ", got " +
                          (quoted ? "the string \"" + value.Scalar() + "\"" : describe(value)));
      if (auto error = setScenarioValue(s, key, value.Scalar()))
        throw ConfigError(where(source, item.first) + ": " + *error);
    } else if (isScenarioSection(key)) {
      if (!value.IsMap())
        throw ConfigError(
            where(source, item.first) + ": " + key +
            ": is a section of keys (see `nadc scenario --keys`): expected a map, got " +
            describe(value));
      applyNode(s, value, key, source);
    } else {
      throw ConfigError(where(source, item.first) + ": unknown key '" + key + "'");
    }
  }
}

/// A double-quoted YAML scalar.
std::string yamlQuoted(const std::string& text) {
  std::string out = "\"";
  for (char c : text) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + '"';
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
  applyScenarioYaml(s, readFile(path), path);
}

std::string scenarioSourceName(const std::string& file) {
  return file.empty() ? "deploy/scenarios/nadc.yaml (built in)" : file;
}

void applyScenarioSource(Scenario& s, const std::string& file) {
  if (file.empty()) {
    applyScenarioYaml(s, defaultScenarioYaml(), scenarioSourceName(file));
  } else {
    applyScenarioFile(s, file);
  }
}

std::vector<VaryText> readMonteCarloVary(const std::string& path) {
  std::vector<VaryText> out;
  try {
    const YAML::Node root = YAML::Load(readFile(path));
    if (!root.IsMap() || !root[kMonteCarloSection]) return out;
    const YAML::Node section = root[kMonteCarloSection];
    for (const auto& item : section) {
      const std::string name = item.first.Scalar();
      if (name != "vary")
        throw ConfigError(where(path, item.first) + ": " + kMonteCarloSection + ": unknown key '" +
                          name + "' (expected vary)");
      if (!item.second.IsMap())
        throw ConfigError(where(path, item.first) + ": " + kMonteCarloSection +
                          ".vary: expected a map KEY: DISTRIBUTION, got " + describe(item.second));
      for (const auto& v : item.second) {
        if (!v.first.IsScalar() || !v.second.IsScalar())
          throw ConfigError(where(path, v.first) + ": " + kMonteCarloSection +
                            ".vary: expected KEY: DISTRIBUTION, got " + describe(v.second));
        out.push_back({v.first.Scalar(), v.second.Scalar(), where(path, v.first)});
      }
    }
  } catch (const YAML::Exception& e) {
    throw ConfigError(path + ": not valid YAML: " + e.what());
  }
  return out;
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

Scenario withOverrides(Scenario s, const std::vector<std::string>& overrides) {
  for (const auto& o : overrides) applyScenarioOverride(s, o);
  requireValid(s);
  return s;
}

Scenario loadScenario(const std::string& file, const std::vector<std::string>& overrides) {
  Scenario s = paperScenario();
  applyScenarioSource(s, file);
  return withOverrides(std::move(s), overrides);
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
    std::string value = *getScenarioValue(s, key.name);
    if (key.type == "path") value = yamlQuoted(value);  // "" (none) would read as no value
    out << (head.empty() ? "" : "  ") << leaf << ": " << value << "  # " << key.description
        << (key.unit.empty() ? "" : " [" + key.unit + "]") << " (" << key.type << ")\n";
  }
  return out.str();
}

}  // namespace nadc
