// The real R irace (3.5) runs the shipped vanilla-aggregation scenario unchanged through its
// target-runner wrapper, and its best PFSM beats exploration alone on 20 seeds.
// If irace is missing the test fails (with CI=true always); AUTOMODE_SKIP_R=1 skips it
// explicitly on a machine without R. Install R with `scripts/setup --with-r`.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "tests/support/cli.hpp"

namespace automode::testing {
namespace {

const char* const kIrace = "/usr/lib/R/site-library/irace/bin/irace";

// Mean of the "Score X" lines of `automode run --runs 20` from seed 1.
double mean_score(const std::vector<std::string>& pfsm) {
  std::vector<std::string> run = {"run", "--mission",
                                  std::string(AUTOMODE_SOURCE_DIR) +
                                      "/irace_scenarios/missions/aggregation.toml",
                                  "--seed", "1", "--runs", "20", "--fsm-config"};
  run.insert(run.end(), pfsm.begin(), pfsm.end());
  const CliResult r = run_cli(run);
  EXPECT_EQ(r.status, 0) << r.err;
  std::istringstream lines(r.out);
  double sum = 0;
  int n = 0;
  for (std::string word; lines >> word;) {
    if (word != "Score") continue;
    double v = 0;
    lines >> v;
    sum += v;
    ++n;
  }
  EXPECT_EQ(n, 20) << r.out;
  return n == 0 ? 0.0 : sum / n;
}

TEST(RIrace, VanillaAggregationBestBeatsExplorationAlone) {
  AUTOMODE_REQUIRE_TOOL(kIrace, "R irace");
  const TempDir dir("r-irace");  // irace's execDir, removed with all irace leaves there
  const std::string exec_dir = dir.path();
  const std::string scenario =
      std::string(AUTOMODE_SOURCE_DIR) + "/irace_scenarios/vanilla-aggregation/scenario.txt";
  RunOptions options;
  options.cwd = exec_dir;
  options.env = {{"AUTOMODE_BIN", AUTOMODE_BINARY}};
  options.merge_stderr = true;
  // 400 experiments: with 200, irace's first race is all there is, and under the
  // dynamics2d-like physics its best (seed 1) scored 0.095 against exploration's 0.0975.
  const CliResult r = run_program(kIrace,
                                  {"--scenario", scenario, "--max-experiments", "400", "--seed",
                                   "1", "--parallel", "2", "--exec-dir", exec_dir},
                                  options);
  ASSERT_EQ(r.status, 0) << r.out;
  const std::vector<std::string> pfsm = best_pfsm(r.out);
  ASSERT_GT(pfsm.size(), 1u) << r.out;
  ASSERT_EQ(pfsm.front(), "--nstates") << r.out;

  const double best = mean_score(pfsm);
  const double exploration = mean_score({"--nstates", "1", "--s0", "0", "--rwm0", "50"});
  EXPECT_GT(best, exploration) << "irace's best: " << ::testing::PrintToString(pfsm);
}

// `automode race --log-file` writes the irace.Rdata R reads (docs/race.md, "The irace log"):
// tests/data/race/irace-log/check.R compares it with the log R irace 3.5 wrote for the same toy
// scenario (the same fields and types, the parameters identical) and runs irace's
// getFinalElites() (our best), getConfigurationById() and ablation() on it.
TEST(RIrace, LogFileIsReadByIracesFunctions) {
  AUTOMODE_REQUIRE_TOOL("/usr/bin/Rscript", "R");
  AUTOMODE_REQUIRE_TOOL(kIrace, "R irace");
  const std::string data = std::string(AUTOMODE_SOURCE_DIR) + "/tests/data/race/irace-log";
  const TempDir dir("irace-log");
  for (const char* f : {"scenario.txt", "parameters.txt", "instances.txt", "target-runner"})
    std::filesystem::copy_file(data + "/" + f, dir.path() + "/" + f);
  const std::string log = dir.path() + "/ours.Rdata", summary = dir.path() + "/summary.json";
  RunOptions options;
  options.cwd = dir.path();
  const CliResult race = run_program(AUTOMODE_BINARY,
                                     {"race", "--scenario", "scenario.txt", "--evaluator",
                                      "process", "--log-file", log, "--summary", summary},
                                     options);
  ASSERT_EQ(race.status, 0) << race.err;
  std::ifstream in(summary);
  const nlohmann::json j = nlohmann::json::parse(in);
  const int best = j.at("elites").at(0).at("id").get<int>();
  RunOptions r_options;
  r_options.cwd = dir.path();
  r_options.merge_stderr = true;
  const CliResult check =
      run_program("/usr/bin/Rscript", {data + "/check.R", log, std::to_string(best)}, r_options);
  EXPECT_EQ(check.status, 0) << check.out;
  std::istringstream lines(check.out);
  int ok = 0;
  for (std::string line; std::getline(lines, line);) ok += line.rfind("ok ", 0) == 0 ? 1 : 0;
  EXPECT_GE(ok, 100) << check.out;
  EXPECT_NE(check.out.find("ok ablation()"), std::string::npos) << check.out;
}

// `automode ablation` against R irace's ablation() (docs/ablation.md, "Checked against R"):
// on the log of a race on tests/data/race/irace-log's deterministic toy, both give the same
// trajectory, changes and costs, and R's plotAblation() draws our ablation log
// (tests/data/race/ablation/compare.R).
TEST(RIrace, AblationAsIrace) {
  AUTOMODE_REQUIRE_TOOL("/usr/bin/Rscript", "R");
  AUTOMODE_REQUIRE_TOOL(kIrace, "R irace");
  const std::string data = std::string(AUTOMODE_SOURCE_DIR) + "/tests/data/race";
  const TempDir dir("ablation");
  for (const char* f : {"scenario.txt", "parameters.txt", "instances.txt", "target-runner"})
    std::filesystem::copy_file(data + "/irace-log/" + f, dir.path() + "/" + f);
  RunOptions options;
  options.cwd = dir.path();
  const CliResult race = run_program(
      AUTOMODE_BINARY, {"race", "--scenario", "scenario.txt", "--evaluator", "process"}, options);
  ASSERT_EQ(race.status, 0) << race.err;
  const CliResult ablation =
      run_program(AUTOMODE_BINARY, {"ablation", "-l", "irace.Rdata"}, options);
  ASSERT_EQ(ablation.status, 0) << ablation.err;
  RunOptions r_options;
  r_options.cwd = dir.path();
  r_options.merge_stderr = true;
  const CliResult check =
      run_program("/usr/bin/Rscript",
                  {data + "/ablation/compare.R", "irace.Rdata", "log-ablation.Rdata"}, r_options);
  EXPECT_EQ(check.status, 0) << check.out;
  int ok = 0;
  std::istringstream lines(check.out);
  for (std::string line; std::getline(lines, line);) ok += line.rfind("ok ", 0) == 0 ? 1 : 0;
  EXPECT_EQ(ok, 7) << check.out;
  EXPECT_NE(ablation.out.find("# Trajectory (configuration IDs): 1 -> "), std::string::npos)
      << ablation.out;
}

}  // namespace
}  // namespace automode::testing
