// The two number grammars of docs/numbers.md through the `automode` binary: automode's own
// flags and the PFSM string follow ours (strict decimal), what irace reads follows R's.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "tests/support/cli.hpp"
#include "tests/support/scenes.hpp"
#include "tests/support/temp_dir.hpp"

namespace automode::runner {
namespace {

using testing::CliResult;
using testing::run_cli;

const std::string kSynthetic = std::string(AUTOMODE_SOURCE_DIR) + "/tests/data/race/synthetic";
const std::string kPfsm = "--nstates 1 --s0 1";  // one stop state: the shortest run

struct Case {
  std::string value;
  std::string error;  // the whole message after "automode: "
};

std::vector<std::string> run_args(const std::string& seed, const std::string& runs) {
  return {"run",       "--mission", testing::mission_path("aggregation"),
          "--seed",    seed,        "--runs",
          runs,        "--quiet",   "--fsm-config",
          "--nstates", "1",         "--s0",
          "1"};
}

TEST(NumberGrammarCli, RunSeedTable) {
  const std::vector<Case> cases = {
      {"-1", "--seed: \"-1\" is not an integer"},
      {"01", "--seed: \"01\" is not an integer"},
      {"+1", "--seed: \"+1\" is not an integer"},
      {"1e3", "--seed: \"1e3\" is not an integer"},
      {"0x10", "--seed: \"0x10\" is not an integer"},
      {"1.0", "--seed: \"1.0\" is not an integer"},
      {"", "--seed: \"\" is not an integer"},
      {"7\n", "--seed: \"7\\n\" is not an integer"},
      {"4294967296", "--seed: 4294967296 out of range [0, 4294967295]"},
      {"99999999999999999999", "--seed: 99999999999999999999 out of range [0, 4294967295]"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.value);
    EXPECT_TRUE(testing::is_one_line_error(run_cli(run_args(c.value, "1")), "automode: " + c.error + "\n"));
  }
}

TEST(NumberGrammarCli, RunRunsTable) {
  const std::vector<Case> cases = {
      {"0", "--runs: 0 out of range [1, 1000000]"},
      {"1000001", "--runs: 1000001 out of range [1, 1000000]"},
      {"-1", "--runs: \"-1\" is not an integer"},
      {"02", "--runs: \"02\" is not an integer"},
      {"1e1", "--runs: \"1e1\" is not an integer"},
      {"2.", "--runs: \"2.\" is not an integer"},
      {"", "--runs: \"\" is not an integer"},
      {"\t", "--runs: \"\\t\" is not an integer"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.value);
    EXPECT_TRUE(testing::is_one_line_error(run_cli(run_args("1", c.value)), "automode: " + c.error + "\n"));
  }
  // The largest seed is accepted as written.
  const CliResult ok = run_cli(run_args("4294967295", "1"));
  EXPECT_EQ(ok.status, 0) << ok.err;
}

// The PFSM string's numbers, through `automode dot` (the same parser as run and
// target-runner, without a simulation).
TEST(NumberGrammarCli, PfsmNumbersTable) {
  const std::string transition = "--nstates 2 --s0 1 --n0 1 --n0x0 0 --c0x0 5 --s1 1 --p0x0 ";
  const std::vector<Case> cases = {
      {"--nstates 1 --s0 4 --att0 .5", "--att0: \".5\" is not a number"},
      {"--nstates 1 --s0 4 --att0 0x10", "--att0: \"0x10\" is not a number"},
      {"--nstates 1 --s0 4 --att0 1.", "--att0: \"1.\" is not a number"},
      {"--nstates 1 --s0 4 --att0 01", "--att0: \"01\" is not a number"},
      {"--nstates 1 --s0 4 --att0 Inf", "--att0: \"Inf\" is not a number"},
      {"--nstates 1 --s0 4 --att0 NaN", "--att0: \"NaN\" is not a number"},
      {"--nstates 1 --s0 4 --att0 +2", "--att0: \"+2\" is not a number"},
      {"--nstates 1 --s0 4 --att0 1e309", "--att0: 1e309 out of range [1, 5]"},
      {transition + "1.", "--p0x0: \"1.\" is not a number"},
      {transition + ".5", "--p0x0: \".5\" is not a number"},
      {"--nstates 01 --s0 1", "--nstates: \"01\" is not an integer"},
      {"--nstates 1 --s0 -0", "--s0: \"-0\" is not an integer"},
      {"--nstates 1 --s0 0 --rwm0 0x10", "--rwm0: \"0x10\" is not an integer"},
      {"--nstates 1 --s0 0 --rwm0 1e1", "--rwm0: \"1e1\" is not an integer"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.value);
    std::vector<std::string> args = {"dot"};
    std::istringstream words(c.value);
    for (std::string token; words >> token;) args.push_back(token);
    EXPECT_TRUE(testing::is_one_line_error(run_cli(args), "automode: " + c.error + "\n"));
  }
  // What irace prints (format(x, digits = 15, scientific = FALSE)) and what R prints (1e-04).
  for (const std::string ok : {"3", "3.0", "1.0001", "4.99999", "1e0", "2.5e+0"}) {
    SCOPED_TRACE(ok);
    EXPECT_EQ(run_cli({"dot", "--nstates", "1", "--s0", "4", "--att0", ok}).status, 0);
  }
  for (const std::string ok : {"0.0001", "1e-04", "0.00001", "1e-05", "0", "-0"}) {
    SCOPED_TRACE(ok);
    const CliResult r = run_cli({"dot", "--nstates", "2", "--s0", "1", "--n0", "1", "--n0x0", "0",
                                 "--c0x0", "5", "--p0x0", ok, "--s1", "1"});
    EXPECT_EQ(r.status, 0) << r.err;
  }
}

// `automode race --seed` is an irace option: R's grammar, and a problem names the command
// line, not the scenario file.
TEST(NumberGrammarCli, RaceSeedOnTheCommandLineTable) {
  const std::vector<Case> cases = {
      {"99999999999",
       "command line --seed 99999999999: seed 99999999999 out of range [0, 2147483647]"},
      {"1e18", "command line --seed 1e18: seed 1e18 out of range [0, 2147483647]"},
      {"2147483648",
       "command line --seed 2147483648: seed 2147483648 out of range [0, 2147483647]"},
      {"-1", "command line --seed -1: seed -1 out of range [0, 2147483647]"},
      {"0.5", "command line --seed 0.5: seed must be an integer, not 0.5"},
      {"", "command line --seed \"\": seed must be a number, not \"\""},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.value);
    const CliResult r =
        run_cli({"race", "--scenario", kSynthetic + "/scenario.txt", "--seed", c.value});
    EXPECT_TRUE(testing::is_one_line_error(r, "automode: " + c.error + "\n"));
    EXPECT_EQ(r.err.find("scenario.txt"), std::string::npos) << r.err;
  }
}

TEST(NumberGrammarCli, RaceTimeoutFollowsOurs) {
  const std::vector<Case> cases = {
      {".5", "race: --timeout: \".5\" is not a number"},
      {"1.", "race: --timeout: \"1.\" is not a number"},
      {"0x10", "race: --timeout: \"0x10\" is not a number"},
      {"Inf", "race: --timeout: \"Inf\" is not a number"},
      {"-1", "race: --timeout: -1 out of range [0, 1000000000]"},
      {"", "race: --timeout: \"\" is not a number"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.value);
    const CliResult r =
        run_cli({"race", "--scenario", kSynthetic + "/scenario.txt", "--timeout", c.value});
    EXPECT_TRUE(testing::is_one_line_error(r, c.error + "\n"));
  }
}

// A scenario's seed = 0x10 is 16 and a target-runner's output is read as R reads it: the plan
// line shows the seed, each elite's mean cost the number the runner printed (every call
// prints the same).
TEST(NumberGrammarCli, ScenarioSeedAndTargetRunnerOutputReadAsRTable) {
  const std::string dir = testing::test_dir().path();
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"0x10", "16"},  {".5", "0.5"}, {"1.", "1"},    {"01", "1"},
      {"1e3", "1000"}, {"+2", "2"},   {"0x1p3", "8"},
  };
  for (std::size_t k = 0; k < cases.size(); ++k) {
    const auto& [printed, mean] = cases[k];
    SCOPED_TRACE(printed);
    const std::string runner = dir + "/runner" + std::to_string(k);
    std::ofstream(runner) << "#!/bin/sh\necho '" << printed << "'\n";
    ASSERT_EQ(::chmod(runner.c_str(), 0755), 0);
    const std::string scenario = dir + "/scenario" + std::to_string(k) + ".txt";
    std::ofstream(scenario) << "parameterFile = \"" << kSynthetic << "/parameters.txt\"\n"
                            << "trainInstancesDir = \"\"\n"
                            << "trainInstancesFile = \"" << kSynthetic << "/instances.txt\"\n"
                            << "targetRunner = \"" << runner << "\"\n"
                            << "maxExperiments = 60\nseed = 0x10\n";
    const CliResult r = run_cli({"race", "--scenario", scenario, "--mode", "frace"});
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_NE(r.err.find(", seed 16, "), std::string::npos) << r.err;
    EXPECT_NE(r.err.find(": mean cost " + mean + " over "), std::string::npos) << r.err;
  }
}

// Each --help says which grammar its numbers follow.
TEST(NumberGrammarCli, EveryHelpNamesItsGrammar) {
  const std::vector<std::vector<std::string>> helps = {
      {"--help"},
      {"run", "--help"},
      {"target-runner", "--help"},
      {"dot", "--help"},
      {"grammar", "--help"},
      {"bench", "--help"},
      {"race", "--help"},
      {"evostick", "--help"},
      {"evostick", "design", "--help"},
      {"evostick", "run", "--help"},
      {"evostick", "target-runner", "--help"},
      {"evostick", "random-genome", "--help"},
  };
  for (const auto& args : helps) {
    SCOPED_TRACE(args[0] + (args.size() > 1 ? " " + args[1] : ""));
    const CliResult r = run_cli(args);
    EXPECT_EQ(r.status, 0);
    EXPECT_NE(r.out.find("docs/numbers.md"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("grammar"), std::string::npos) << r.out;
  }
}

}  // namespace
}  // namespace automode::runner
