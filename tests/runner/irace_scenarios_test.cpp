// The shipped irace scenarios (irace_scenarios/*/scenario.txt) complete with `automode race`
// at small budgets, print irace's commandlines section, and the best PFSM runs with
// `automode run` on the scenario's mission.
#include <gtest/gtest.h>

#include <sstream>
#include <string>
#include <vector>

#include "tests/support/cli.hpp"
#include "tests/support/race_output.hpp"

namespace automode::testing {
namespace {

struct Scenario {
  std::string name, mission;
  std::vector<std::string> overrides;
};

// Vanilla (one F-Race): 150 experiments. Chocolate (iterated race with irace's defaults)
// needs >= 1350 experiments by irace's minimum-budget rule for the 133 parameters, so these
// runs override the iterations and survivors as a user would; 42 = (2 + 1) x 2 x 7 is the
// smallest budget the check then accepts.
const std::vector<Scenario>& scenarios() {
  static const std::vector<Scenario> all = {
      {"vanilla-aggregation", "aggregation.toml", {"--max-experiments", "150"}},
      {"vanilla-foraging", "foraging.toml", {"--max-experiments", "150"}},
      {"chocolate-aggregation",
       "aggregation.toml",
       {"--max-experiments", "42", "--iterations", "2", "--min-survival", "2"}},
      {"chocolate-foraging",
       "foraging.toml",
       {"--max-experiments", "42", "--iterations", "2", "--min-survival", "2"}},
  };
  return all;
}

std::string scenario_file(const std::string& name) {
  return std::string(AUTOMODE_SOURCE_DIR) + "/irace_scenarios/" + name + "/scenario.txt";
}

TEST(IraceScenarios, AutomodeRaceCompletesEveryScenarioAndTheBestRuns) {
  for (const Scenario& s : scenarios()) {
    SCOPED_TRACE(s.name);
    const TempDir dir(s.name);
    std::vector<std::string> args = {"race",     "--scenario", scenario_file(s.name),
                                     "--seed",   "1",          "--parallel",
                                     "2",        "--journal",  dir.file("journal.jsonl"),
                                     "--summary", dir.file("summary.json")};
    args.insert(args.end(), s.overrides.begin(), s.overrides.end());
    const CliResult r = run_cli(args);
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_NE(r.err.find("# Stop:"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("# Experiments used:"), std::string::npos) << r.err;
    const std::vector<std::string> pfsm = best_pfsm(r.out);
    ASSERT_GT(pfsm.size(), 2u) << r.out;
    EXPECT_EQ(pfsm.front(), "--nstates") << r.out;
    // The best is a candidate of this race and its first elite (vanilla: one F-Race, so also
    // the lowest sum of ranks among the configurations run on every row).
    expect_printed_best_is_the_races_best(r.out, read_all(dir.file("journal.jsonl")),
                                          read_all(dir.file("summary.json")),
                                          s.name.rfind("vanilla", 0) == 0);

    std::vector<std::string> run = {
        "run", "--mission",
        std::string(AUTOMODE_SOURCE_DIR) + "/irace_scenarios/missions/" + s.mission, "--seed",
        "7", "--fsm-config"};
    run.insert(run.end(), pfsm.begin(), pfsm.end());
    const CliResult score = run_cli(run);
    ASSERT_EQ(score.status, 0) << score.err;
    EXPECT_EQ(score.out.rfind("Score ", 0), 0u) << score.out;
  }
}

TEST(IraceScenarios, ChocolateKeepsIracesMinimumBudgetRule) {
  // irace's defaults on the 133-parameter space: at least 1350 experiments.
  const CliResult r = run_cli({"race", "--scenario", scenario_file("chocolate-aggregation"),
                               "--max-experiments", "1349"});
  EXPECT_TRUE(is_one_line_error(r, "maxExperiments of at least 1350"));
  EXPECT_NE(r.err.find("but it is 1349\n"), std::string::npos) << r.err;
  // With the small-run overrides, one experiment below the accepted minimum is refused.
  const CliResult small =
      run_cli({"race", "--scenario", scenario_file("chocolate-foraging"), "--max-experiments",
               "41", "--iterations", "2", "--min-survival", "2"});
  EXPECT_TRUE(is_one_line_error(small, "maxExperiments of at least 42"));
  EXPECT_NE(small.err.find("but it is 41\n"), std::string::npos) << small.err;
}

TEST(IraceScenarios, EveryScenarioShipsAnExecutableTargetRunner) {
  for (const Scenario& s : scenarios()) {
    const std::string dir = std::string(AUTOMODE_SOURCE_DIR) + "/irace_scenarios/" + s.name;
    EXPECT_EQ(access((dir + "/target-runner").c_str(), X_OK), 0) << dir;
    EXPECT_EQ(read_all(dir + "/instances.txt"), s.mission + "\n") << dir;
  }
}

}  // namespace
}  // namespace automode::testing
