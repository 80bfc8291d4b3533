// `nadc sim` / `nadc up` scenario options (clients/scenario_options.cpp): every bad
// command-line value is refused with a clear message before any work (issue 9, defect 6).
#include "../../clients/scenario_options.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "nadc/common/scenario_file.hpp"

namespace nadc::cli {
namespace {

/// The options after parsing `args` as a `sim` command line (CLI11 parse errors rethrown).
ScenarioOptions parse(std::vector<std::string> args) {
  ScenarioOptions options;
  CLI::App app("test");
  options.addTo(app);
  args.insert(args.begin(), "sim");
  std::vector<const char*> argv;
  for (const auto& a : args) argv.push_back(a.c_str());
  app.parse(static_cast<int>(argv.size()), argv.data());
  return options;
}

/// The ConfigError message of load() after parsing `args`; "" when it loads.
std::string loadError(const std::vector<std::string>& args) {
  const ScenarioOptions options = parse(args);
  try {
    options.load();
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

/// A fresh folder of this test run.
std::filesystem::path scratch(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() /
                   ("nadc_scenario_options_" + std::to_string(::getpid())) / name;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

TEST(ScenarioOptions, a_negative_duration_is_one_short_message_naming_the_key) {
  // GIVEN `--duration -5` (it printed a 309-digit range: CLI11's PositiveNumber check)
  // WHEN parsed and loaded
  const std::string error = loadError({"--duration", "-5"});
  // THEN the one violation names the key, the value and the bound, in a short message
  EXPECT_NE(error.find("timing.duration_s = -5: must be > 0"), std::string::npos) << error;
  EXPECT_LT(error.size(), 100u) << error;
  // AND text that is no number is refused naming the option and the key
  EXPECT_EQ(loadError({"--duration", "long"}),
            "--duration: timing.duration_s: 'long' is not a number");
}

TEST(ScenarioOptions, a_negative_seed_is_refused_as_set_seed_is) {
  // GIVEN `--seed -1` and `--set seed=-1` (the first was accepted, the second refused)
  const std::string option = loadError({"--seed", "-1"});
  const std::string set = loadError({"--set", "seed=-1"});
  // WHEN loaded THEN both are refused with the same message after the option's name
  const std::string message = "seed: '-1' is not an integer in [0, 18446744073709551615]";
  EXPECT_EQ(option, "--seed: " + message);
  EXPECT_EQ(set, "--set: " + message);
  EXPECT_EQ(loadError({"--seed", "1.5"}),
            "--seed: seed: '1.5' is not an integer in [0, "
            "18446744073709551615]");
}

TEST(ScenarioOptions, good_seed_and_duration_set_their_keys_and_the_forwarded_values) {
  // GIVEN a valid seed and duration (after a --set of the same key: the option wins)
  const ScenarioOptions options =
      parse({"--set", "seed=3", "--seed", "18446744073709551615", "--duration", "12.5"});
  // WHEN loaded
  const Scenario s = options.load();
  // THEN the scenario has them, and so do the values `nadc up` forwards to its services
  EXPECT_EQ(s.seed, 18446744073709551615ull);
  EXPECT_EQ(s.timing.duration_s, 12.5);
  EXPECT_EQ(options.seed, 18446744073709551615ull);
  EXPECT_EQ(options.duration_s, 12.5);
  EXPECT_EQ(s.steps(), 250);
}

TEST(ScenarioOptions, an_out_folder_that_cannot_be_written_is_refused_before_the_run) {
  // GIVEN --out below a regular file (no folder can be made there, even as root)
  const auto dir = scratch("out");
  const auto file = dir / "a_file";
  std::ofstream(file) << "x";
  const std::string below_file = (file / "results").string();
  // WHEN loaded THEN the error names the option and the folder, before any simulation
  const std::string error = loadError({"--out", below_file});
  EXPECT_EQ(error.rfind("--out " + below_file + ": cannot create the folder", 0), 0u) << error;
  // AND an existing file as the folder is refused too
  const std::string not_folder = loadError({"--out", file.string()});
  EXPECT_NE(not_folder.find("--out " + file.string() + ": "), std::string::npos) << not_folder;
  // AND a read-only folder, where the user is not root (root writes anyway)
  if (::geteuid() != 0) {
    const auto ro = dir / "read_only";
    std::filesystem::create_directories(ro);
    std::filesystem::permissions(
        ro, std::filesystem::perms::owner_read | std::filesystem::perms::owner_exec);
    const std::string read_only = loadError({"--out", ro.string()});
    EXPECT_NE(read_only.find("cannot write in the folder"), std::string::npos) << read_only;
    std::filesystem::permissions(ro, std::filesystem::perms::owner_all);
  }
  // AND (positive control) a missing but creatable folder is made, and left empty
  const auto fresh = dir / "new" / "deeper";
  EXPECT_EQ(loadError({"--out", fresh.string()}), "");
  EXPECT_TRUE(std::filesystem::is_directory(fresh));
  EXPECT_TRUE(std::filesystem::is_empty(fresh));
  std::filesystem::remove_all(dir.parent_path());
}

}  // namespace
}  // namespace nadc::cli
