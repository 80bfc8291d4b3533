// The scenario schema: validation, `KEY=VALUE` setting, YAML files and their round trip.
#include "nadc/scenario/scenario.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <sstream>
#include <string>
#include <vector>

#include "nadc/base/format_number.hpp"
#include "nadc/common/scenario_file.hpp"
#include "nadc/scenario/scenario_keys.hpp"

namespace nadc {
namespace {

bool anyMessageStartsWith(const std::vector<std::string>& messages, const std::string& key) {
  for (const auto& m : messages)
    if (m.rfind(key + " = ", 0) == 0) return true;
  return false;
}

std::string joined(const std::vector<std::string>& messages) {
  std::string all;
  for (const auto& m : messages) all += "\n  " + m;
  return all;
}

/// The whole file, or "" if it cannot be read.
std::string readFile(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

/// The repository's root (tests/golden/../..).
const std::string kSourceDir = std::string(NADC_GOLDEN_DIR) + "/../..";

/// The message of the ConfigError thrown by applying `yaml`, or "" if none is thrown.
std::string yamlError(const std::string& yaml) {
  Scenario scenario = paperScenario();
  try {
    applyScenarioYaml(scenario, yaml, "test.yaml");
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(Scenario, paper_defaults_are_valid_and_are_the_model_numbers) {
  // GIVEN the paper scenario
  const Scenario s = paperScenario();
  // WHEN it is validated
  const std::vector<std::string> violations = s.validate();
  // THEN nothing is reported, and the values are docs/MODEL.md's default scenario
  EXPECT_TRUE(violations.empty()) << joined(violations);
  EXPECT_EQ(s.steps(), 3600);
  EXPECT_EQ(s.timing.T_s, 0.05);
  EXPECT_EQ(s.timing.substep_s, 0.001);
  EXPECT_EQ(s.kinematic.k1_per_s, 6.0);
  EXPECT_EQ(s.kinematic.k2_per_m2, 10.0);
  EXPECT_EQ(s.kinematic.k3_per_m, 5.0);
  EXPECT_EQ(s.kd, 0.5);
  EXPECT_EQ(s.torque_limit_Nm, 50.0);
  EXPECT_EQ(s.kalman.p0, 100.0);
  EXPECT_EQ(s.kalman.r_Nm2, 0.1);
  EXPECT_EQ(s.init.w0_sigma, 0.01);
  EXPECT_EQ(s.rbf.variance, 100.0);
  EXPECT_EQ(s.rbf.nu_r_min_radps, -4.0);
  EXPECT_EQ(s.rbf.nu_l_max_radps, 10.0);
  EXPECT_EQ(s.disturbances.payload_time_s, 10.0);
  EXPECT_EQ(s.disturbances.fault.factor, 10.0);
  EXPECT_EQ(s.noise.sigma_xy_m, 0.001);
  EXPECT_EQ(s.noise.sigma_phi_rad, 0.001);
  EXPECT_EQ(s.noise.sigma_nu_radps, 0.01);
  EXPECT_EQ(s.start.dx_m, -0.2);
  EXPECT_EQ(s.start.dy_m, 0.2);
  EXPECT_EQ(s.start.dphi_rad, -0.1);
  EXPECT_EQ(s.trajectory.speed_mps, 1.2);
}

TEST(Scenario, each_bad_value_is_reported_naming_its_key) {
  // GIVEN one out-of-range value at a time
  const std::vector<std::pair<std::string, std::string>> cases{
      {"controller.kd", "1"},
      {"controller.kd", "-1"},
      {"controller.kd", "nan"},
      {"timing.T_s", "0"},
      {"timing.substep_s", "0.1"},
      {"timing.duration_s", "-5"},
      {"timing.deadline_s", "0"},
      {"controller.k1_per_s", "-6"},
      {"controller.k2_per_m2", "0"},
      {"controller.k3_per_m", "-0.1"},
      {"controller.torque_limit_Nm", "0"},
      {"robot.b_m", "0"},
      {"robot.r_m", "-0.15"},
      {"robot.m_c_kg", "inf"},
      {"robot.friction_r", "-0.5"},
      {"estimator.p0", "0"},
      {"estimator.r_Nm2", "-0.1"},
      {"estimator.rbf_variance", "0"},
      {"estimator.nu_r_max_radps", "-5"},
      {"estimator.variance_ceiling", "-1"},
      {"noise.sigma_xy_m", "-0.001"},
      {"trajectory.speed_mps", "0"},
      {"disturbance.payload_mass_kg", "-15"},
  };
  for (const auto& [key, value] : cases) {
    Scenario s = paperScenario();
    ASSERT_EQ(setScenarioValue(s, key, value), std::nullopt) << key << "=" << value;
    // WHEN the scenario is validated
    const std::vector<std::string> violations = s.validate();
    // THEN a violation names that key (as "key = value: rule")
    EXPECT_TRUE(anyMessageStartsWith(violations, key))
        << key << "=" << value << " gave:" << joined(violations);
  }
}

TEST(Scenario, non_finite_rbf_grid_bounds_are_reported_naming_their_key) {
  // GIVEN an RBF grid bound that is ±inf or NaN (accepted by setScenarioValue, which leaves
  // ranges to validate()); an infinite bound gives infinite or NaN centres, so every
  // activation is NaN and the adaptive law never learns
  const std::vector<std::pair<std::string, std::string>> cases{
      {"estimator.nu_r_min_radps", "-inf"}, {"estimator.nu_r_max_radps", "inf"},
      {"estimator.nu_l_min_radps", "-inf"}, {"estimator.nu_l_max_radps", "inf"},
      {"estimator.nu_r_min_radps", "nan"},  {"estimator.nu_l_min_radps", "nan"},
  };
  for (const auto& [key, value] : cases) {
    Scenario s = paperScenario();
    ASSERT_EQ(setScenarioValue(s, key, value), std::nullopt) << key << "=" << value;
    // WHEN the scenario is validated
    const std::vector<std::string> violations = s.validate();
    // THEN a violation starts with that key and its value, as for every other range
    EXPECT_TRUE(anyMessageStartsWith(violations, key))
        << key << "=" << value
        << " gave:" << (violations.empty() ? " nothing" : joined(violations));
  }
}

TEST(Scenario, validation_lists_every_violation_at_once) {
  // GIVEN three independent bad values
  Scenario s = paperScenario();
  s.kd = 2.0;
  s.robot.b_m = -1.0;
  s.kalman.p0 = 0.0;
  // WHEN validated
  const std::vector<std::string> violations = s.validate();
  // THEN all three are reported, each naming its key and value
  EXPECT_EQ(violations.size(), 3u) << joined(violations);
  EXPECT_TRUE(anyMessageStartsWith(violations, "controller.kd"));
  EXPECT_TRUE(anyMessageStartsWith(violations, "robot.b_m"));
  EXPECT_TRUE(anyMessageStartsWith(violations, "estimator.p0"));
  EXPECT_NE(joined(violations).find("controller.kd = 2"), std::string::npos);
  // AND requireValid throws with all of them
  try {
    requireValid(s);
    FAIL() << "requireValid accepted an invalid scenario";
  } catch (const ConfigError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("controller.kd"), std::string::npos) << what;
    EXPECT_NE(what.find("robot.b_m"), std::string::npos) << what;
    EXPECT_NE(what.find("estimator.p0"), std::string::npos) << what;
  }
}

TEST(ScenarioKeys, unknown_keys_are_rejected_naming_the_key) {
  // GIVEN the paper scenario
  Scenario s = paperScenario();
  // WHEN unknown keys are set
  const auto typo = setScenarioValue(s, "controller.kdd", "0.5");
  const auto section = setScenarioValue(s, "robot", "1");
  // THEN each is refused with its name, and nothing changes
  ASSERT_TRUE(typo.has_value());
  EXPECT_NE(typo->find("controller.kdd"), std::string::npos) << *typo;
  ASSERT_TRUE(section.has_value());
  EXPECT_NE(section->find("robot"), std::string::npos) << *section;
  EXPECT_EQ(getScenarioValue(s, "controller.kd"), "0.5");
  EXPECT_EQ(getScenarioValue(s, "controller.kdd"), std::nullopt);
}

TEST(ScenarioKeys, values_of_the_wrong_type_are_rejected_naming_key_and_value) {
  // GIVEN values that do not parse as the key's type
  const std::vector<std::pair<std::string, std::string>> cases{
      {"robot.b_m", "abc"},
      {"robot.b_m", "0.5m"},
      {"robot.b_m", ""},
      {"controller.kd", "1,5"},
      {"noise.enabled", "maybe"},
      {"trajectory.kind", "square"},
      {"seed", "-1"},
      {"seed", "1.5"},
      {"estimator.reset_after_rejections", "x"},
      {"estimator.reset_after_rejections", "2000000"},
  };
  for (const auto& [key, value] : cases) {
    Scenario s = paperScenario();
    const std::string before = *getScenarioValue(s, key);
    // WHEN each is set
    const auto error = setScenarioValue(s, key, value);
    // THEN it is refused with a message naming the key and quoting the value, unchanged
    ASSERT_TRUE(error.has_value()) << key << "=" << value;
    EXPECT_NE(error->find(key), std::string::npos) << *error;
    EXPECT_NE(error->find("'" + value + "'"), std::string::npos) << *error;
    EXPECT_EQ(*getScenarioValue(s, key), before);
  }
  // AND a choice lists its options
  Scenario s = paperScenario();
  const auto error = setScenarioValue(s, "trajectory.kind", "square");
  EXPECT_NE(error->find("figure8|circle|line"), std::string::npos) << *error;
}

TEST(ScenarioKeys, a_path_with_a_control_character_is_refused_naming_the_key) {
  // GIVEN paths with a newline, a tab, a NUL, DEL (what the YAML form would fold or lose;
  // found by fuzz_scenario: a multi-line quoted mjcf did not read back to itself)
  for (const std::string& bad : {std::string("a\nb.xml"), std::string("a\tb.xml"),
                                 std::string("a\0b.xml", 7), std::string("a\x7f.xml")}) {
    Scenario s = paperScenario();
    // WHEN set, THEN refused naming the key, the path unchanged
    const auto error = setScenarioValue(s, "plant.mjcf", bad);
    ASSERT_TRUE(error.has_value()) << bad;
    EXPECT_NE(error->find("plant.mjcf: a path may not contain control characters"),
              std::string::npos)
        << *error;
    EXPECT_EQ(*getScenarioValue(s, "plant.mjcf"), "");
  }
  // AND spaces, quotes, backslashes and UTF-8 are a path like any other, and read back
  Scenario s = paperScenario();
  const std::string odd = "my robots/\"r\\1\" ü.xml";
  ASSERT_FALSE(setScenarioValue(s, "plant.mjcf", odd));
  Scenario again = paperScenario();
  applyScenarioYaml(again, scenarioToYaml(s), "roundtrip.yaml");
  EXPECT_EQ(*getScenarioValue(again, "plant.mjcf"), odd);
}

TEST(ScenarioKeys, numbers_are_read_and_written_round_trip_exact) {
  // GIVEN a scenario
  Scenario s = paperScenario();
  // WHEN numbers that need all 17 digits are set and read back
  ASSERT_EQ(setScenarioValue(s, "robot.d_m", "0.30000000000000004"), std::nullopt);
  ASSERT_EQ(setScenarioValue(s, "seed", "18446744073709551615"), std::nullopt);
  // THEN the field holds exactly that double, and the text is the shortest exact one
  EXPECT_EQ(s.robot.d_m, 0.1 + 0.2);
  EXPECT_EQ(*getScenarioValue(s, "robot.d_m"), "0.30000000000000004");
  EXPECT_EQ(s.seed, 18446744073709551615ull);
  EXPECT_EQ(*getScenarioValue(s, "seed"), "18446744073709551615");
  EXPECT_EQ(*getScenarioValue(s, "robot.b_m"), "0.5");
}

TEST(ScenarioYaml, nested_maps_set_dotted_keys) {
  // GIVEN a YAML document with sections
  Scenario s = paperScenario();
  // WHEN it is applied
  applyScenarioYaml(s,
                    "controller:\n"
                    "  kd: 0.25\n"
                    "  k1_per_s: 3\n"
                    "trajectory:\n"
                    "  kind: circle\n"
                    "seed: 77\n",
                    "test.yaml");
  // THEN each leaf sets its dotted key and nothing else changes
  EXPECT_EQ(s.kd, 0.25);
  EXPECT_EQ(s.kinematic.k1_per_s, 3.0);
  EXPECT_EQ(s.trajectory.kind, TrajectoryKind::kCircle);
  EXPECT_EQ(s.seed, 77u);
  EXPECT_EQ(s.kinematic.k2_per_m2, 10.0);
  // AND an empty document changes nothing
  Scenario t = paperScenario();
  applyScenarioYaml(t, "", "empty.yaml");
  EXPECT_EQ(scenarioToYaml(t), scenarioToYaml(paperScenario()));
}

TEST(ScenarioYaml, errors_name_the_source_line_and_key) {
  // GIVEN YAML documents with a bad value, an unknown key and a list leaf on line 3
  const std::string bad_value = yamlError("robot:\n  b_m: 0.5\n  r_m: big\n");
  const std::string unknown = yamlError("robot:\n  b_m: 0.5\n  wheels: 4\n");
  const std::string list = yamlError("controller:\n  kd: 0.5\n  k1_per_s: [1, 2]\n");
  const std::string top_level = yamlError("timing:\n  T_s: 0.05\nspeed: 3\n");
  // WHEN they are applied (above)
  // THEN each ConfigError names "source:line" and the dotted key
  EXPECT_NE(bad_value.find("test.yaml:3"), std::string::npos) << bad_value;
  EXPECT_NE(bad_value.find("robot.r_m"), std::string::npos) << bad_value;
  EXPECT_NE(bad_value.find("'big'"), std::string::npos) << bad_value;
  EXPECT_NE(unknown.find("test.yaml:3"), std::string::npos) << unknown;
  EXPECT_NE(unknown.find("robot.wheels"), std::string::npos) << unknown;
  EXPECT_NE(list.find("test.yaml:3"), std::string::npos) << list;
  EXPECT_NE(list.find("controller.k1_per_s"), std::string::npos) << list;
  EXPECT_NE(top_level.find("test.yaml:3"), std::string::npos) << top_level;
  EXPECT_NE(top_level.find("speed"), std::string::npos) << top_level;
  // AND malformed YAML and a non-map document are refused naming the source
  EXPECT_NE(yamlError("robot: [unclosed\n").find("test.yaml"), std::string::npos);
  EXPECT_NE(yamlError("- 1\n- 2\n").find("test.yaml"), std::string::npos);
}

TEST(ScenarioYaml, written_scenario_reads_back_to_identical_values) {
  // GIVEN a scenario in which every key has a non-default value
  Scenario s = paperScenario();
  int index = 0;
  for (const ScenarioKey& key : scenarioKeys()) {
    ++index;
    const std::string current = *getScenarioValue(s, key.name);
    std::string value;
    if (key.type == "number") {
      // A value with all 17 significant digits, different for every key.
      char text[32];
      std::snprintf(text, sizeof text, "%.17g", 0.1 * index + 1.0 / 3.0);
      value = text;
    } else if (key.type == "integer") {
      value = key.name == "seed"                        ? "18446744073709551557"
              : key.name == "plant.casters"             ? "1"  // its range is [1, 2]
              : key.name == "diagnostics.every_n_steps" ? "7"  // its range is [1, 20]
                                                        : std::to_string(1000 + index);
    } else if (key.type == "bool") {
      value = current == "true" ? "false" : "true";
    } else if (key.type == "path") {
      value = "my robots/\"r\" \\ " + std::to_string(index) + ".xml";  // quotes, backslash
    } else {
      ASSERT_EQ(key.type.rfind("one of ", 0), 0u) << key.name << ": " << key.type;
      // The first option that is not the current one.
      std::string options = key.type.substr(7) + "|";
      for (std::size_t start = 0, bar; (bar = options.find('|', start)) != std::string::npos;
           start = bar + 1) {
        const std::string option = options.substr(start, bar - start);
        if (option != current) {
          value = option;
          break;
        }
      }
    }
    ASSERT_EQ(setScenarioValue(s, key.name, value), std::nullopt) << key.name << "=" << value;
    ASSERT_NE(*getScenarioValue(s, key.name), current) << key.name;
  }
  // WHEN it is written as YAML and read onto a fresh paper scenario
  const std::string yaml = scenarioToYaml(s);
  Scenario back = paperScenario();
  applyScenarioYaml(back, yaml, "round_trip.yaml");
  // THEN every key has the identical value (numbers round-trip exact)
  for (const ScenarioKey& key : scenarioKeys())
    EXPECT_EQ(*getScenarioValue(back, key.name), *getScenarioValue(s, key.name)) << key.name;
  EXPECT_EQ(back.robot.d_m, s.robot.d_m);
  EXPECT_EQ(back.seed, s.seed);
  // AND writing it again gives the same text
  EXPECT_EQ(scenarioToYaml(back), yaml);
}

TEST(ScenarioYaml, overrides_apply_after_the_file_and_the_result_is_validated) {
  // GIVEN overrides, one of which is invalid
  // WHEN the scenario is loaded
  // THEN a good override is applied, a malformed one names the assignment, a bad value is
  // reported by validation naming the key
  const Scenario s = loadScenario("", {"controller.kd=0.25", "seed=9"});
  EXPECT_EQ(s.kd, 0.25);
  EXPECT_EQ(s.seed, 9u);
  try {
    loadScenario("", {"controller.kd0.25"});
    FAIL() << "a malformed override was accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("controller.kd0.25"), std::string::npos) << e.what();
  }
  try {
    loadScenario("", {"controller.kd=1"});
    FAIL() << "kd = 1 was accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("controller.kd"), std::string::npos) << e.what();
  }
  EXPECT_THROW(loadScenario("/nonexistent/scenario.yaml", {}), ConfigError);
}

TEST(ScenarioSchema, every_key_has_a_type_a_default_a_range_and_a_description) {
  // GIVEN the schema WHEN its keys are listed
  // THEN each has every column, names are unique, and the declared default is what a
  // default-constructed Scenario holds
  const Scenario defaults;
  std::vector<std::string> names;
  for (const ScenarioKey& key : scenarioKeys()) {
    EXPECT_FALSE(key.type.empty()) << key.name;
    if (key.type != "path") {
      EXPECT_FALSE(key.default_value.empty()) << key.name;  // a path's "" is none
    }
    EXPECT_FALSE(key.range.empty()) << key.name;
    EXPECT_FALSE(key.description.empty()) << key.name;
    EXPECT_EQ(key.description.find('['), std::string::npos)
        << key.name << ": the unit has its own column";
    EXPECT_EQ(*getScenarioValue(defaults, key.name), key.default_value) << key.name;
    EXPECT_EQ(findScenarioKey(key.name), &key);
    for (const auto& n : names) EXPECT_NE(n, key.name);
    names.push_back(key.name);
  }
  EXPECT_TRUE(isScenarioSection("robot"));
  EXPECT_TRUE(isScenarioSection("health"));
  EXPECT_FALSE(isScenarioSection("rob"));
  EXPECT_FALSE(isScenarioSection("robot.b_m"));
}

TEST(ScenarioSchema, every_number_must_be_finite_and_a_value_beyond_each_bound_is_reported) {
  // GIVEN every number key of the schema, one at a time
  for (const ScenarioKey& key : scenarioKeys()) {
    if (key.type != "number") continue;
    for (const char* value : {"nan", "inf", "-inf"}) {
      Scenario s;
      ASSERT_EQ(setScenarioValue(s, key.name, value), std::nullopt) << key.name;
      // WHEN a non-finite value is validated THEN it is refused naming the key and value
      const auto violations = s.validate();
      EXPECT_TRUE(anyMessageStartsWith(violations, key.name))
          << key.name << "=" << value << " gave:" << joined(violations);
    }
    // AND a lower bound "> b" or ">= b" (also the "(b, …" of an interval) refuses b − 1
    // (and b itself when open), naming the key
    const std::string& r = key.range;
    double bound = 0;
    bool open = false;
    if (std::sscanf(r.c_str(), "> %lf", &bound) == 1 || std::sscanf(r.c_str(), "(%lf", &bound) == 1)
      open = true;
    else if (!(std::sscanf(r.c_str(), ">= %lf", &bound) == 1 ||
               std::sscanf(r.c_str(), "[%lf", &bound) == 1))
      continue;
    for (const double v : open ? std::vector<double>{bound, bound - 1} : std::vector{bound - 1}) {
      Scenario s;
      ASSERT_EQ(setScenarioValue(s, key.name, formatNumber(v)), std::nullopt);
      const auto violations = s.validate();
      EXPECT_TRUE(anyMessageStartsWith(violations, key.name))
          << key.name << "=" << v << " (range " << r << ") gave:" << joined(violations);
    }
  }
}

/// One key set to one value from the paper scenario, and the one violation it must give.
struct ViolationCase {
  const char* key;
  const char* value;
  const char* expected;
};

/// WHEN each case is validated THEN exactly its violation is reported.
void expectOneViolationEach(std::initializer_list<ViolationCase> cases) {
  for (const ViolationCase& c : cases) {
    Scenario s;
    ASSERT_EQ(setScenarioValue(s, c.key, c.value), std::nullopt) << c.key;
    const auto violations = s.validate();
    ASSERT_EQ(violations.size(), 1u) << c.key << joined(violations);
    EXPECT_EQ(violations[0], c.expected);
  }
}

TEST(ScenarioSchema, estimator_process_model_keys_are_range_checked) {
  // GIVEN the process-noise, forgetting and adaptive-R keys, each set out of its range
  // WHEN validated THEN exactly that key is reported with its range
  using Case = ViolationCase;
  expectOneViolationEach({
      Case{"estimator.q_weights", "-1e-4", "estimator.q_weights = -1e-04: must be >= 0"},
      Case{"estimator.forgetting", "0", "estimator.forgetting = 0: must be in (0, 1]"},
      Case{"estimator.forgetting", "1.01", "estimator.forgetting = 1.01: must be in (0, 1]"},
      Case{"estimator.adaptive_r_floor_Nm2", "0",
           "estimator.adaptive_r_floor_Nm2 = 0: must be > 0"},
  });
  // AND a window of 0 updates is refused when set (1/N would divide by zero)
  Scenario s;
  EXPECT_EQ(setScenarioValue(s, "estimator.adaptive_r_window", "0"),
            "estimator.adaptive_r_window: '0' is not an integer in [1, 1000000]");
  // AND the defaults are off: the paper's w_{k+1} = w_k and R = r I
  EXPECT_EQ(s.kalman.q_weights, 0.0);
  EXPECT_EQ(s.kalman.forgetting, 1.0);
  EXPECT_FALSE(s.kalman.adaptive_r);
}

TEST(ScenarioSchema, cross_key_rules_name_both_keys_and_the_other_value) {
  // GIVEN the cross-key rules, each broken once from the paper scenario
  // WHEN validated THEN exactly that rule is reported
  using Case = ViolationCase;
  expectOneViolationEach({
      Case{"estimator.nu_r_max_radps", "-5",
           "estimator.nu_r_max_radps = -5: must be > estimator.nu_r_min_radps (-4)"},
      Case{"estimator.nu_l_max_radps", "-4",
           "estimator.nu_l_max_radps = -4: must be > estimator.nu_l_min_radps (-4)"},
      Case{"estimator.adaptive_r_floor_Nm2", "0.2",
           "estimator.adaptive_r_floor_Nm2 = 0.2: must be <= estimator.r_Nm2 (0.1)"},
      Case{"timing.substep_s", "0.1", "timing.substep_s = 0.1: must be <= timing.T_s (0.05)"},
      Case{"timing.duration_s", "5e7",
           "timing.duration_s = 5e+07: must be <= 1e+08 * timing.T_s (0.05)"},
      Case{"health.nis_rate_clear", "0.5",
           "health.nis_rate_clear = 0.5: must be < health.nis_rate_degraded (0.25)"},
      Case{"health.innovation_clear_Nm", "5",
           "health.innovation_clear_Nm = 5: must be < health.innovation_degraded_Nm (5)"},
      Case{"health.tracking_error_fault_m", "0.5",
           "health.tracking_error_fault_m = 0.5: must be > "
           "health.tracking_error_degraded_m (0.5)"},
  });
  // AND the variance ceiling is 0 (off) or above the floor
  Scenario s;
  s.kalman.variance_floor = 2.0;
  s.kalman.variance_ceiling = 1.0;
  ASSERT_EQ(s.validate().size(), 1u);
  EXPECT_EQ(s.validate()[0],
            "estimator.variance_ceiling = 1: must be 0 (off) or > estimator.variance_floor (2)");
  s.kalman.variance_ceiling = 0.0;
  EXPECT_TRUE(s.validate().empty());
}

TEST(ScenarioSchema, a_negative_duration_is_one_short_message_naming_the_key) {
  // GIVEN a negative duration (defect 6: `--duration -5` printed a 309-digit range)
  Scenario s;
  ASSERT_EQ(setScenarioValue(s, "timing.duration_s", "-5"), std::nullopt);
  // WHEN validated THEN one message names the key, the value and the bound
  const auto violations = s.validate();
  ASSERT_EQ(violations.size(), 1u) << joined(violations);
  EXPECT_EQ(violations[0], "timing.duration_s = -5: must be > 0");
}

TEST(ScenarioSchema, readme_key_table_is_the_generated_one) {
  // GIVEN README.md's section "## Scenario keys"
  const std::string readme = readFile(kSourceDir + "/README.md");
  ASSERT_FALSE(readme.empty()) << "cannot read " << kSourceDir << "/README.md";
  const auto start = readme.find("\n## Scenario keys\n");
  ASSERT_NE(start, std::string::npos) << "README.md has no section '## Scenario keys'";
  const auto end = readme.find("\n## ", start + 1);
  const std::string section = readme.substr(start, end - start);
  std::string table;
  std::istringstream lines(section);
  for (std::string line; std::getline(lines, line);)
    if (line.rfind("|", 0) == 0) table += line + "\n";
  // WHEN compared with the table generated from the schema
  // THEN they are identical (regenerate: build/bin/nadc scenario --keys --markdown)
  EXPECT_EQ(table, scenarioKeysMarkdown())
      << "README.md's key table differs from `nadc scenario --keys --markdown`";
}

TEST(ScenarioSchema, paper_yaml_spells_out_exactly_the_defaults) {
  // GIVEN deploy/scenarios/paper.yaml and its copy in the fuzz corpus
  const std::string paper = readFile(kSourceDir + "/deploy/scenarios/paper.yaml");
  const std::string corpus = readFile(kSourceDir + "/tests/fuzz/corpus/fuzz_scenario/paper.yaml");
  ASSERT_FALSE(paper.empty());
  // WHEN compared with the defaults written as YAML
  const std::string generated = scenarioToYaml(Scenario{});
  // THEN the file (after its comment header) is that text, key for key, and reads back to
  // the defaults
  ASSERT_GE(paper.size(), generated.size());
  EXPECT_EQ(paper.substr(paper.size() - generated.size()), generated)
      << "regenerate: build/bin/nadc scenario --paper > deploy/scenarios/paper.yaml (keep the "
         "header)";
  Scenario read;
  applyScenarioYaml(read, paper, "paper.yaml");
  EXPECT_EQ(scenarioToYaml(read), generated);
  EXPECT_EQ(corpus, paper);
}

TEST(ScenarioSchema, every_deployed_scenario_loads_and_validates) {
  // GIVEN every deploy/scenarios/*.yaml
  std::vector<std::string> files;
  for (const auto& entry : std::filesystem::directory_iterator(kSourceDir + "/deploy/scenarios"))
    if (entry.path().extension() == ".yaml") files.push_back(entry.path().string());
  ASSERT_GE(files.size(), 6u);
  for (const std::string& file : files) {
    // WHEN loaded THEN it is accepted
    EXPECT_NO_THROW(loadScenario(file, {})) << file;
  }
  // AND nadc-cautious.yaml is nadc.yaml with the cautious law, nothing else
  Scenario cautious = loadScenario(kSourceDir + "/deploy/scenarios/nadc-cautious.yaml", {});
  EXPECT_EQ(cautious.law, ControlLaw::kCautious);
  cautious.law = ControlLaw::kCertaintyEquivalence;
  EXPECT_EQ(scenarioToYaml(cautious),
            scenarioToYaml(loadScenario(kSourceDir + "/deploy/scenarios/nadc.yaml", {})));
}

TEST(ScenarioDefault, without_a_file_nadc_yaml_built_in_is_the_scenario) {
  // GIVEN deploy/scenarios/nadc.yaml as it is in the source tree
  const std::string file = kSourceDir + "/deploy/scenarios/nadc.yaml";
  // WHEN a scenario is loaded without a file
  const Scenario by_default = loadScenario("", {});
  // THEN it is that file's scenario (the built-in text is the file, byte for byte), not the
  // paper's: nadc's estimator has process noise and adaptive R
  EXPECT_EQ(defaultScenarioYaml(), readFile(file)) << "reconfigure: the built-in copy is stale";
  EXPECT_EQ(scenarioToYaml(by_default), scenarioToYaml(loadScenario(file, {})));
  EXPECT_NE(scenarioToYaml(by_default), scenarioToYaml(paperScenario()));
  EXPECT_GT(by_default.kalman.q_weights, 0.0);
  EXPECT_TRUE(by_default.kalman.adaptive_r);
  // AND a file replaces the default (it applies onto the paper's scenario): paper.yaml runs
  // the paper's estimator
  EXPECT_EQ(scenarioToYaml(loadScenario(kSourceDir + "/deploy/scenarios/paper.yaml", {})),
            scenarioToYaml(paperScenario()));
}

TEST(ScenarioDefault, the_containers_run_nadcs_default_but_for_timing_and_disturbances) {
  // GIVEN the compose deployment's scenario (deploy/docker/scenario.yaml)
  Scenario deployed = loadScenario(kSourceDir + "/deploy/docker/scenario.yaml", {});
  const Scenario by_default = loadScenario("", {});
  // WHEN its timing and disturbances (the deployment's own choices) are set aside
  EXPECT_EQ(deployed.timing.mode, TimingMode::kRealtime);
  deployed.timing = by_default.timing;
  deployed.disturbances = by_default.disturbances;
  // THEN every other key is nadc's default: the containers run nadc's estimator
  EXPECT_EQ(scenarioToYaml(deployed), scenarioToYaml(by_default));
}

TEST(ScenarioYaml, a_duplicate_key_is_refused_naming_it_and_both_lines) {
  // GIVEN a key twice in one map, and a section twice at the top level
  const std::string leaf = yamlError("robot:\n  b_m: 0.5\n  r_m: 0.1\n  b_m: 0.6\n");
  const std::string section = yamlError("robot:\n  b_m: 0.5\nseed: 3\nrobot:\n  r_m: 0.1\n");
  // WHEN applied (above) THEN each is refused with the key, its line and the first line
  EXPECT_NE(leaf.find("test.yaml:4: robot.b_m: duplicate key (first at line 2)"), std::string::npos)
      << leaf;
  EXPECT_NE(section.find("test.yaml:4: robot: duplicate key (first at line 1)"), std::string::npos)
      << section;
  // AND the same leaf name in two sections is no duplicate
  EXPECT_EQ(yamlError("start:\n  dx_m: 0.1\ntrajectory:\n  origin_x_m: 1\n"), "");
}

TEST(ScenarioYaml, a_value_of_the_wrong_yaml_type_is_refused_naming_the_key) {
  // GIVEN leaves that are a string, a map, nothing, and a section that is a scalar
  const std::string quoted = yamlError("robot:\n  b_m: \"0.5\"\n");
  const std::string map = yamlError("robot:\n  b_m:\n    value: 1\n");
  const std::string null = yamlError("controller:\n  kd:\n");
  const std::string flag = yamlError("noise:\n  enabled: 'true'\n");
  const std::string section = yamlError("robot: 5\n");
  // WHEN applied (above) THEN each names the line, the key, what was expected and what came
  EXPECT_NE(quoted.find("test.yaml:2: robot.b_m: expected a number, got the string \"0.5\""),
            std::string::npos)
      << quoted;
  EXPECT_NE(map.find("test.yaml:2: robot.b_m: expected a number, got a map"), std::string::npos)
      << map;
  EXPECT_NE(null.find("test.yaml:2: controller.kd: expected a number, got no value"),
            std::string::npos)
      << null;
  EXPECT_NE(flag.find("noise.enabled: expected true or false, got the string \"true\""),
            std::string::npos)
      << flag;
  EXPECT_NE(section.find("test.yaml:1: robot: is a section"), std::string::npos) << section;
  EXPECT_NE(section.find("expected a map, got '5'"), std::string::npos) << section;
  // AND a quoted name is fine where a name is expected
  EXPECT_EQ(yamlError("trajectory:\n  kind: \"circle\"\n"), "");
}

}  // namespace
}  // namespace nadc

namespace nadc {
namespace {

TEST(ScenarioYaml, the_montecarlo_section_is_read_by_nadc_mc_and_skipped_by_the_loader) {
  // GIVEN a scenario file with a montecarlo.vary section
  const std::string path = ::testing::TempDir() + "/mc_section.yaml";
  std::ofstream(path) << "controller:\n  kd: 0.3\nmontecarlo:\n  vary:\n"
                         "    disturbance.fault_factor: uniform(2, 20)\n"
                         "    disturbance.fault_wheel: choice(right, left)\n";
  // WHEN it is loaded as a scenario THEN the section changes no key
  Scenario s = paperScenario();
  applyScenarioFile(s, path);
  EXPECT_EQ(s.kd, 0.3);
  EXPECT_EQ(s.disturbances.fault.factor, paperScenario().disturbances.fault.factor);
  // AND nadc mc reads its entries in file order with their lines
  const std::vector<VaryText> vary = readMonteCarloVary(path);
  ASSERT_EQ(vary.size(), 2u);
  EXPECT_EQ(vary[0].key, "disturbance.fault_factor");
  EXPECT_EQ(vary[0].distribution, "uniform(2, 20)");
  EXPECT_EQ(vary[1].where, path + ":6");
  // AND a malformed section is refused naming it
  EXPECT_NE(yamlError("montecarlo: 3\n").find("montecarlo"), std::string::npos);
  std::ofstream(path) << "montecarlo:\n  runs: 3\n";
  try {
    readMonteCarloVary(path);
    ADD_FAILURE() << "montecarlo.runs accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("unknown key 'runs'"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace nadc
