// What irace reads follows R's grammar (docs/numbers.md): scenario values, irace's
// command-line overrides, parameter and configurations files, target-runner output.
#include <gtest/gtest.h>

#include <functional>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "race/error.hpp"
#include "race/evaluator.hpp"
#include "race/parameters.hpp"
#include "race/process_evaluator.hpp"
#include "race/scenario.hpp"

namespace automode::race {
namespace {

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const RaceError& e) {
    return e.what();
  }
  return "";
}

TEST(RNumbers, ScenarioSeedAsRReadsItTable) {
  struct Case {
    std::string value;
    std::optional<std::int64_t> seed;
    std::string error;
  };
  const std::vector<Case> cases = {
      {"0x10", 16, ""},
      {"0X1a", 26, ""},
      {"1e3", 1000, ""},
      {"01", 1, ""},
      {"16.", 16, ""},
      {"+5", 5, ""},
      {"2147483647", 2147483647, ""},
      {"1e18", std::nullopt, "/s/scenario.txt:1: seed 1e18 out of range [0, 2147483647]"},
      {"2147483648", std::nullopt,
       "/s/scenario.txt:1: seed 2147483648 out of range [0, 2147483647]"},
      {"-1", std::nullopt, "/s/scenario.txt:1: seed -1 out of range [0, 2147483647]"},
      {"2^40", std::nullopt, "/s/scenario.txt:1: seed 1099511627776 out of range [0, 2147483647]"},
      {"1.5", std::nullopt, "/s/scenario.txt:1: seed must be an integer, not 1.5"},
      {"Inf", std::nullopt, "/s/scenario.txt:1: seed Inf out of range [0, 2147483647]"},
      {"\"7\"", std::nullopt, "/s/scenario.txt:1: seed must be a number, not \"7\""},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.value);
    Scenario s;
    const std::string error =
        error_of([&] { s = parse_scenario("seed = " + c.value + "\n", "/s/scenario.txt"); });
    EXPECT_EQ(error, c.error);
    if (c.seed) {
      EXPECT_EQ(s.seed, c.seed);
    }
  }
}

// An override's problem names the command line, never the scenario file it overrides.
TEST(RNumbers, CommandLineSeedNamesTheCommandLineTable) {
  struct Case {
    std::string flag, value;
    std::string error;
  };
  const std::vector<Case> cases = {
      {"--seed", "99999999999",
       "command line --seed 99999999999: seed 99999999999 out of range [0, 2147483647]"},
      {"--seed", "1e18", "command line --seed 1e18: seed 1e18 out of range [0, 2147483647]"},
      {"--seed", "-3", "command line --seed -3: seed -3 out of range [0, 2147483647]"},
      {"--seed", "2.5", "command line --seed 2.5: seed must be an integer, not 2.5"},
      {"--seed", "x", "command line --seed x: seed must be a number, not \"x\""},
      {"--seed", "", "command line --seed \"\": seed must be a number, not \"\""},
      {"--seed", "1x\n", "command line --seed \"1x\\n\": seed must be a number, not \"1x\\n\""},
      {"--first-test", "1e10",
       "command line --first-test 1e10: firstTest 1e10 out of range [-2147483647, 2147483647]"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.value);
    Scenario s = parse_scenario("seed = 1\n", "/s/scenario.txt");
    const std::string error = error_of([&] { apply_override(s, c.flag, c.value); });
    EXPECT_EQ(error, c.error);
    EXPECT_EQ(error.find("scenario.txt"), std::string::npos);
  }
  Scenario s = parse_scenario("seed = 1\n", "/s/scenario.txt");
  apply_override(s, "--seed", "0x10");
  EXPECT_EQ(s.seed, 16);
  apply_override(s, "--seed", " 7\n");  // R trims the blanks around a number
  EXPECT_EQ(s.seed, 7);
}

TEST(RNumbers, TargetRunnerOutputAsRReadsItTable) {
  const double inf = std::numeric_limits<double>::infinity();
  const std::vector<std::pair<std::string, double>> cases = {
      {"0x10", 16.0},      {".5", 0.5},  {"1.", 1.0},       {"01", 1.0},
      {"1e3", 1000.0},     {"+1", 1.0},  {"-0x10", -16},    {"0x1p3", 8.0},
      {"1e-04\r\n", 1e-4}, {"Inf", inf}, {"infinity", inf},
  };
  for (const auto& [output, cost] : cases) {
    SCOPED_TRACE(output);
    EXPECT_EQ(parse_runner_output(output).cost, cost);
  }
  for (const std::string bad : {"NaN", "nan", "NA", "1e", "0x", "1L", "TRUE", ""}) {
    SCOPED_TRACE(bad);
    EXPECT_THROW(parse_runner_output(bad), RaceError);
  }
}

TEST(RNumbers, ParameterFileRangesAndConfigurationsAsRReadsThem) {
  const ParameterSpace space =
      parse_parameters("x \"--x \" r (.5, 0x10)\nn \"--n \" i (01, 1e2)\n", "p.txt");
  EXPECT_EQ(space[0].lower.value, 0.5);
  EXPECT_EQ(space[0].upper.value, 16.0);
  EXPECT_EQ(space[1].lower.value, 1.0);
  EXPECT_EQ(space[1].upper.value, 100.0);
  const ConfigurationsFile file = parse_configurations("x n\n1. 0x10\n", "c.txt", space);
  ASSERT_EQ(file.configurations.size(), 1u);
  EXPECT_EQ(file.configurations[0][0].number, 1.0);
  EXPECT_EQ(file.configurations[0][1].number, 16.0);
}

}  // namespace
}  // namespace automode::race
