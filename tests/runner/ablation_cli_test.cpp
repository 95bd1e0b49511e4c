// `automode ablation` end to end (docs/ablation.md) on the log of a race on the deterministic
// toy of tests/data/race/irace-log: the report, the ablation log, determinism, --type racing,
// --params, and every bad input as a one-line error. RIrace.AblationAsIrace checks the results
// against R irace's ablation().
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>

#include <filesystem>
#include <string>
#include <vector>

#include "tests/support/cli.hpp"
#include "tests/support/temp_dir.hpp"

namespace automode::testing {
namespace {

// A folder holding the toy scenario and the irace.Rdata of a race on it.
class AblationCli : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new TempDir("ablation-cli");
    const std::string data = std::string(AUTOMODE_SOURCE_DIR) + "/tests/data/race/irace-log";
    for (const char* f : {"scenario.txt", "parameters.txt", "instances.txt", "target-runner"})
      std::filesystem::copy_file(data + "/" + f, dir_->file(f));
    RunOptions options;
    options.cwd = dir_->path();
    const CliResult race = run_program(
        AUTOMODE_BINARY, {"race", "--scenario", "scenario.txt", "--evaluator", "process"}, options);
    ASSERT_EQ(race.status, 0) << race.err;
  }
  static void TearDownTestSuite() {
    delete dir_;
    dir_ = nullptr;
  }
  static CliResult ablation(std::vector<std::string> args) {
    args.insert(args.begin(), "ablation");
    RunOptions options;
    options.cwd = dir_->path();
    return run_program(AUTOMODE_BINARY, args, options);
  }
  static std::string log() { return dir_->file("irace.Rdata"); }
  static TempDir* dir_;
};

TempDir* AblationCli::dir_ = nullptr;

std::vector<std::string> lines_starting(const std::string& text, const std::string& prefix) {
  std::vector<std::string> out;
  std::size_t at = 0;
  while (at < text.size()) {
    const std::size_t end = text.find('\n', at);
    const std::string line =
        text.substr(at, end == std::string::npos ? std::string::npos : end - at);
    if (line.rfind(prefix, 0) == 0) out.push_back(line);
    if (end == std::string::npos) break;
    at = end + 1;
  }
  return out;
}

TEST_F(AblationCli, ReportsEachStepAndWritesTheAblationLog) {
  const std::string out_file = dir_->file("ablog.Rdata");
  const CliResult r = ablation({"-l", log(), "-o", out_file});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.out.rfind("# Starting ablation from 1 to ", 0), 0u) << r.out;
  EXPECT_NE(r.out.find("# Seed: 1234567\n"), std::string::npos);
  EXPECT_NE(r.out.find("# Source configuration (row number is ID):\n"), std::string::npos);
  EXPECT_NE(r.out.find("# Target configuration (row number is ID):\n"), std::string::npos);
  EXPECT_NE(r.out.find("# Executing source and target configurations on the given instances (5)"),
            std::string::npos);
  const auto steps = lines_starting(r.out, "# Generating configurations");
  const auto best = lines_starting(r.out, "# Best changed parameters:");
  ASSERT_FALSE(steps.empty()) << r.out;
  EXPECT_EQ(best.size(), steps.size());
  EXPECT_EQ(lines_starting(r.out, "# Ablation (full) of ").size(), steps.size());
  // One configuration ID per step between the source (1) and the target (the last ID).
  const auto trajectory = lines_starting(r.out, "# Trajectory (configuration IDs): 1 -> ");
  ASSERT_EQ(trajectory.size(), 1u) << r.out;
  std::size_t arrows = 0;
  for (std::size_t at = trajectory[0].find(" -> "); at != std::string::npos;
       at = trajectory[0].find(" -> ", at + 1))
    ++arrows;
  EXPECT_EQ(arrows, steps.size() + 1);
  EXPECT_NE(r.out.find("# Final best configuration:\n"), std::string::npos);
  EXPECT_EQ(read_all(out_file).substr(0, 7), "RDX2\nX\n");
  EXPECT_NE(read_all(out_file).find("trajectory"), std::string::npos);
  EXPECT_NE(r.err.find("ablation: wrote " + out_file), std::string::npos) << r.err;
  // The same seed gives the same ablation, whatever the parallelism.
  const CliResult again = ablation({"-l", log(), "-o", "", "--parallel", "2"});
  ASSERT_EQ(again.status, 0) << again.err;
  EXPECT_EQ(again.out, r.out);
}

TEST_F(AblationCli, RacingAndChosenParameters) {
  const CliResult racing = ablation({"-l", log(), "-o", "", "--type", "racing", "--seed", "7"});
  ASSERT_EQ(racing.status, 0) << racing.err;
  EXPECT_FALSE(lines_starting(racing.out, "# Ablation (racing) of ").empty()) << racing.out;
  EXPECT_NE(racing.out.find("# Seed: 7\n"), std::string::npos);
  // Only n changes: no step (one parameter left), source then target.
  const CliResult only_n = ablation({"-l", log(), "-o", "", "-P", "n"});
  ASSERT_EQ(only_n.status, 0) << only_n.err;
  EXPECT_TRUE(lines_starting(only_n.out, "# Generating configurations").empty()) << only_n.out;
  EXPECT_EQ(lines_starting(only_n.out, "# Trajectory (configuration IDs): 1 -> 2").size(), 1u)
      << only_n.out;
  // Two parameters: one step of two configurations, each changing one of them.
  const CliResult two = ablation({"-l", log(), "-o", "", "--params", "x, n"});
  ASSERT_EQ(two.status, 0) << two.err;
  EXPECT_EQ(lines_starting(two.out, "# Generating configurations (row number is ID): x n").size(),
            1u)
      << two.out;
  EXPECT_EQ(lines_starting(two.out, "# Ablation (full) of 2 configurations on 5 instances.").size(),
            1u);
}

TEST_F(AblationCli, BadInputIsAOneLineError) {
  EXPECT_TRUE(is_one_line_error(ablation({}), "--log-file"));
  EXPECT_TRUE(is_one_line_error(ablation({"-l", "/no/such/irace.Rdata"}),
                                "/no/such/irace.Rdata: cannot open the Rdata file (no such file)"));
  const std::string text = dir_->file("scenario.txt");
  EXPECT_TRUE(is_one_line_error(ablation({"-l", text, "-o", ""}), "not an R data file"));
  EXPECT_TRUE(is_one_line_error(ablation({"-l", log(), "-o", "", "--src", "999"}),
                                "source configuration ID (999) cannot be found in the log"));
  EXPECT_TRUE(is_one_line_error(ablation({"-l", log(), "-o", "", "-T", "999"}),
                                "target configuration ID (999) cannot be found in the log"));
  EXPECT_TRUE(is_one_line_error(ablation({"-l", log(), "-o", "", "-S", "0"}), "--src"));
  EXPECT_TRUE(is_one_line_error(ablation({"-l", log(), "-o", "", "-P", "x,nope,zz"}),
                                "parameters not in the parameter space: nope, zz"));
  EXPECT_TRUE(is_one_line_error(ablation({"-l", log(), "-o", "", "-P", "x,"}), "--params"));
  EXPECT_TRUE(is_one_line_error(ablation({"-l", log(), "-o", "", "-P", "x, n,x"}),
                                "ablation: --params: x is named twice"));
  EXPECT_TRUE(is_one_line_error(ablation({"-l", log(), "-o", "", "-P", "level", "-T", "1"}),
                                "the source and the target are equal on the parameters selected"));
  EXPECT_TRUE(is_one_line_error(ablation({"-l", log(), "-t", "fast"}),
                                "--type must be full or racing, not \"fast\""));
  EXPECT_TRUE(is_one_line_error(ablation({"-l", log(), "-o", "", "-t", "racing", "-n", "2"}),
                                "--n-instances has no effect with --type racing"));
  EXPECT_TRUE(is_one_line_error(ablation({"-l", log(), "--plot", "a.pdf"}), "irace::plotAblation"));
  EXPECT_TRUE(is_one_line_error(ablation({"-l", log(), "--old-path", "/a", "--new-path", "/b"}),
                                "--old-path/--new-path are not supported"));
  EXPECT_TRUE(is_one_line_error(ablation({"-l", log(), "-s", "scenario.txt"}),
                                "--scenario is not supported"));
  EXPECT_TRUE(is_one_line_error(ablation({"-l", log(), "-o", "/no/such/dir/ablog.Rdata"}),
                                "--output-file /no/such/dir/ablog.Rdata"));
  EXPECT_TRUE(is_one_line_error(ablation({"-l", log(), "-o", "", "-e", "/no/such/dir"}),
                                "with the command line's --exec-dir /no/such/dir: execDir"));
  EXPECT_TRUE(is_one_line_error(ablation({"-l", log(), "--bogus"}), "--bogus"));
}

// A space with negative bounds (tests/data/race/synthetic: y in [-5, 5]) reads back from its log:
// the ablation runs to the target.
TEST(AblationCliSpaces, NegativeBoundsReadBack) {
  const TempDir dir("ablation-negative");
  const std::string log = dir.file("irace.Rdata");
  const CliResult race =
      run_cli({"race", "--scenario",
               std::string(AUTOMODE_SOURCE_DIR) + "/tests/data/race/synthetic/scenario.txt",
               "--max-experiments", "300", "--seed", "2", "--log-file", log});
  ASSERT_EQ(race.status, 0) << race.err;
  RunOptions options;
  options.cwd = dir.path();
  const CliResult r = run_program(AUTOMODE_BINARY, {"ablation", "-l", log, "-o", ""}, options);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(lines_starting(r.out, "# Trajectory (configuration IDs): 1 -> ").size(), 1u) << r.out;
}

// Ctrl-C during a step: the ablation log written after the source and target ran stays, marked
// incomplete (complete = FALSE, as irace's), and the message says where it is. The log's
// target-runner is tests/data/race/blocking-target-runner, which passes the race's calls and
// the ablation's first 10 (the source and the target on 5 instances) and blocks later ones.
TEST(AblationCliInterrupt, KeepsTheAblationLogSoFar) {
  const TempDir dir("ablation-interrupt");
  const std::string data = std::string(AUTOMODE_SOURCE_DIR) + "/tests/data/race";
  for (const char* f : {"scenario.txt", "parameters.txt", "instances.txt", "target-runner"})
    std::filesystem::copy_file(data + "/irace-log/" + f, dir.file(f));
  std::filesystem::create_directory(dir.file("block"));
  const std::vector<std::pair<std::string, std::string>> block = {
      {"AUTOMODE_TEST_BLOCK_DIR", dir.file("block")},
      {"AUTOMODE_TEST_BLOCK_TARGET", dir.file("target-runner")}};
  RunOptions race_options;
  race_options.cwd = dir.path();
  race_options.env = block;
  race_options.env.emplace_back("AUTOMODE_TEST_BLOCK_AFTER", "1000000");
  const CliResult race =
      run_program(AUTOMODE_BINARY,
                  {"race", "--scenario", "scenario.txt", "--evaluator", "process",
                   "--target-runner", data + "/blocking-target-runner"},
                  race_options);
  ASSERT_EQ(race.status, 0) << race.err;
  std::filesystem::remove_all(dir.file("block"));
  std::filesystem::create_directory(dir.file("block"));
  std::vector<std::pair<std::string, std::string>> env = block;
  env.emplace_back("AUTOMODE_TEST_BLOCK_AFTER", "10");
  const std::string ablog = dir.file("ablog.Rdata"), err = dir.file("ablation.err");
  const pid_t pid = start_cli({"ablation", "-l", dir.file("irace.Rdata"), "-o", ablog}, err, env);
  ASSERT_GT(pid, 0);
  int wstatus = 0;
  const bool ready = wait_while_running(
      pid, [&] { return !read_all(dir.file("block/blocked")).empty() && !read_all(ablog).empty(); },
      &wstatus);
  ASSERT_TRUE(ready) << read_all(err);
  ::kill(pid, SIGINT);
  ASSERT_EQ(waitpid(pid, &wstatus, 0), pid);
  ASSERT_TRUE(WIFEXITED(wstatus));
  EXPECT_EQ(WEXITSTATUS(wstatus), 130) << read_all(err);
  EXPECT_NE(read_all(err).find("the ablation so far is in " + ablog + " (complete = FALSE)"),
            std::string::npos)
      << read_all(err);
  // `complete`, the list's last element, is FALSE: LGLSXP, length 1, 0, then the names.
  const std::string text = read_all(ablog);
  EXPECT_EQ(text.substr(0, 7), "RDX2\nX\n");
  EXPECT_NE(text.find(std::string("\0\0\0\x0a\0\0\0\x01\0\0\0\0\0\0\x04\x02", 16)),
            std::string::npos);
}

}  // namespace
}  // namespace automode::testing
