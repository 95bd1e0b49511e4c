// `automode race` end to end: F-Race on the aggregation scenario with the builtin evaluator,
// and the printed best PFSM runs with `automode run`.
#include <gtest/gtest.h>

#include <sstream>

#include "tests/support/cli.hpp"

namespace automode::testing {
namespace {

const std::string kScenario =
    std::string(AUTOMODE_SOURCE_DIR) + "/irace_scenarios/vanilla-aggregation/scenario.txt";

TEST(RaceCli, FRaceOnAggregationPrintsABestPfsmThatRuns) {
  const std::string summary = "/tmp/automode-race-cli-summary.json";
  const CliResult r = run_cli({"race", "--scenario", kScenario, "--max-experiments", "600",
                               "--seed", "1", "--parallel", "2", "--summary", summary});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.err.find("# plan:"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("iteration 1 step 1:"), std::string::npos);
  EXPECT_NE(r.err.find("# Stop:"), std::string::npos);
  const std::size_t header = r.out.find("# Best configurations as commandlines");
  ASSERT_NE(header, std::string::npos) << r.out;
  std::istringstream lines(r.out.substr(header));
  std::string line;
  std::getline(lines, line);
  ASSERT_TRUE(std::getline(lines, line)) << r.out;
  std::vector<std::string> tokens = words(line);
  ASSERT_GT(tokens.size(), 2u);
  tokens.erase(tokens.begin());  // the configuration ID
  const std::string json = read_all(summary);
  EXPECT_NE(json.find("\"stop_reason\""), std::string::npos);
  std::remove(summary.c_str());

  std::vector<std::string> run = {"run", "--mission",
                                  std::string(AUTOMODE_SOURCE_DIR) +
                                      "/irace_scenarios/missions/aggregation.toml",
                                  "--seed", "3", "--fsm-config"};
  run.insert(run.end(), tokens.begin(), tokens.end());
  const CliResult score = run_cli(run);
  ASSERT_EQ(score.status, 0) << score.err;
  EXPECT_EQ(score.out.rfind("Score ", 0), 0u) << score.out;
}

TEST(RaceCli, ErrorsAreOneLine) {
  const CliResult r = run_cli({"race", "--scenario", kScenario, "--max-experiments", "10"});
  EXPECT_EQ(r.status, 1);
  EXPECT_EQ(r.err.rfind("automode: ", 0), 0u) << r.err;
  const CliResult missing = run_cli({"race"});
  EXPECT_EQ(missing.status, 1);
  EXPECT_NE(missing.err.find("--scenario"), std::string::npos);
  const CliResult bad = run_cli({"race", "--scenario", kScenario, "--mode", "nope"});
  EXPECT_EQ(bad.status, 1);
}

TEST(RaceCli, Help) {
  const CliResult r = run_cli({"race", "--help"});
  EXPECT_EQ(r.status, 0);
  EXPECT_NE(r.out.find("--scenario"), std::string::npos);
}

}  // namespace
}  // namespace automode::testing
