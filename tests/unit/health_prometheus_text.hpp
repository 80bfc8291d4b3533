#pragma once
// A strict reader of the Prometheus text exposition format 0.0.4 for tests: every sample must
// belong to a family announced by HELP and TYPE lines before it.
#include <cctype>
#include <limits>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace nadc::test {

struct PromSample {
  std::string name;
  std::map<std::string, std::string> labels;
  double value{0};
};

struct PromFamily {
  std::string help;
  std::string type;
  std::vector<PromSample> samples;
};

/// Parses `text`; throws std::runtime_error naming the line on any violation.
inline std::map<std::string, PromFamily> parsePrometheusText(const std::string& text) {
  std::map<std::string, PromFamily> families;
  std::istringstream in(text);
  std::string line;
  int n = 0;
  const auto fail = [&](const std::string& why) {
    throw std::runtime_error("line " + std::to_string(n) + " '" + line + "': " + why);
  };
  while (std::getline(in, line)) {
    ++n;
    if (line.empty()) continue;
    if (line.rfind("# HELP ", 0) == 0 || line.rfind("# TYPE ", 0) == 0) {
      const std::string rest = line.substr(7);
      const auto sp = rest.find(' ');
      if (sp == std::string::npos) fail("no text after the metric name");
      const std::string name = rest.substr(0, sp);
      const std::string arg = rest.substr(sp + 1);
      if (line[2] == 'H') {
        if (!families[name].help.empty()) fail("second HELP");
        families[name].help = arg;
      } else {
        if (arg != "gauge" && arg != "counter" && arg != "histogram" && arg != "summary" &&
            arg != "untyped")
          fail("unknown type");
        if (!families[name].samples.empty()) fail("TYPE after samples");
        families[name].type = arg;
      }
      continue;
    }
    if (line[0] == '#') continue;
    PromSample s;
    std::size_t i = 0;
    while (i < line.size() &&
           (std::isalnum(static_cast<unsigned char>(line[i])) || line[i] == '_' || line[i] == ':'))
      ++i;
    s.name = line.substr(0, i);
    if (s.name.empty() || std::isdigit(static_cast<unsigned char>(s.name[0]))) fail("bad name");
    if (i < line.size() && line[i] == '{') {
      ++i;
      while (i < line.size() && line[i] != '}') {
        const auto eq = line.find('=', i);
        if (eq == std::string::npos || eq + 1 >= line.size() || line[eq + 1] != '"')
          fail("bad label");
        const std::string key = line.substr(i, eq - i);
        auto end = line.find('"', eq + 2);
        if (end == std::string::npos) fail("unterminated label value");
        s.labels[key] = line.substr(eq + 2, end - eq - 2);
        i = end + 1;
        if (i < line.size() && line[i] == ',') ++i;
      }
      if (i >= line.size()) fail("unterminated labels");
      ++i;
    }
    if (i >= line.size() || line[i] != ' ') fail("no space before the value");
    const std::string value = line.substr(i + 1);
    if (value == "NaN") {
      s.value = std::numeric_limits<double>::quiet_NaN();
    } else if (value == "+Inf" || value == "-Inf") {
      s.value = value[0] == '+' ? std::numeric_limits<double>::infinity()
                                : -std::numeric_limits<double>::infinity();
    } else {
      std::size_t used = 0;
      try {
        s.value = std::stod(value, &used);
      } catch (const std::exception&) {
        fail("value is not a number");
      }
      if (used != value.size()) fail("trailing characters after the value");
    }
    auto it = families.find(s.name);
    if (it == families.end() || it->second.help.empty() || it->second.type.empty())
      fail("sample before its HELP and TYPE");
    it->second.samples.push_back(std::move(s));
  }
  return families;
}

}  // namespace nadc::test
