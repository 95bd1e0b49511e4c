// `automode race` end to end: F-Race on the aggregation scenario with the builtin evaluator,
// and the printed best PFSM runs with `automode run`.
#include <gtest/gtest.h>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <sstream>
#include <thread>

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
  std::vector<std::string> tokens = best_pfsm(r.out);
  ASSERT_GT(tokens.size(), 1u) << r.out;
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

// The "# Best configurations as commandlines" section of stdout (to the end).
std::string best_section(const std::string& out) {
  const std::size_t at = out.find("# Best configurations as commandlines");
  return at == std::string::npos ? std::string() : out.substr(at);
}

std::size_t count_lines(const std::string& text) {
  std::size_t n = 0;
  for (char c : text) n += c == '\n';
  return n;
}

// The integer of a top-level key of the summary (written with an indent of 2; -1 if absent).
long json_integer(const std::string& json, const std::string& key) {
  const std::string pattern = "\n  \"" + key + "\": ";
  const std::size_t at = json.find(pattern);
  if (at == std::string::npos) return -1;
  return std::strtol(json.c_str() + at + pattern.size(), nullptr, 10);
}

std::string temp_path(const std::string& name) {
  return "/tmp/automode-race-cli-" + std::to_string(getpid()) + "-" + name;
}

// A small F-Race of the aggregation scenario, with the builtin evaluator unless `extra` says.
std::vector<std::string> small_race(int budget, int seed, int parallel,
                                    const std::vector<std::string>& extra = {}) {
  std::vector<std::string> args = {"race",  "--scenario",        kScenario,
                                    "--mode", "frace",           "--max-experiments",
                                    std::to_string(budget),      "--seed",
                                    std::to_string(seed),        "--parallel",
                                    std::to_string(parallel)};
  if (std::find(extra.begin(), extra.end(), "--evaluator") == extra.end()) {
    args.push_back("--evaluator");
    args.push_back("builtin");
  }
  args.insert(args.end(), extra.begin(), extra.end());
  return args;
}

// The builtin result of small_race(120, 3, 2), computed once.
const CliResult& builtin_120() {
  static const CliResult r = run_cli(small_race(120, 3, 2));
  return r;
}

TEST(RaceCli, SameSeedGivesTheSameElitesWithOneOrTwoThreads) {
  const CliResult one = run_cli(small_race(120, 3, 1));
  ASSERT_EQ(one.status, 0) << one.err;
  const CliResult& two = builtin_120();
  ASSERT_EQ(two.status, 0) << two.err;
  ASSERT_FALSE(best_section(one.out).empty()) << one.out;
  EXPECT_EQ(best_section(one.out), best_section(two.out));
  // The costs too: the elites' mean cost lines on stderr are the same.
  const auto elite_lines = [](const std::string& err) {
    return err.substr(err.find("# elite "));
  };
  EXPECT_EQ(elite_lines(one.err), elite_lines(two.err));
}

TEST(RaceCli, ProcessEvaluatorGivesTheBuiltinElites) {
  ::setenv("AUTOMODE_BIN", AUTOMODE_BINARY, 1);
  const CliResult process = run_cli(small_race(120, 3, 2, {"--evaluator", "process"}));
  ::unsetenv("AUTOMODE_BIN");
  ASSERT_EQ(process.status, 0) << process.err;
  EXPECT_NE(process.err.find("process evaluator"), std::string::npos) << process.err;
  const CliResult& builtin = builtin_120();
  ASSERT_EQ(builtin.status, 0) << builtin.err;
  ASSERT_FALSE(best_section(process.out).empty()) << process.out;
  EXPECT_EQ(best_section(process.out), best_section(builtin.out));
  EXPECT_EQ(process.err.substr(process.err.find("# elite ")),
            builtin.err.substr(builtin.err.find("# elite ")));
}

TEST(RaceCli, InterruptedRunResumesFromItsJournalToTheSameElites) {
  const int budget = 240, seed = 5;
  const CliResult whole = run_cli(small_race(budget, seed, 2));
  ASSERT_EQ(whole.status, 0) << whole.err;

  const std::string journal = temp_path("journal.jsonl");
  const std::string summary = temp_path("summary.json");
  const std::string err_path = temp_path("interrupted.err");
  std::remove(journal.c_str());
  std::remove(summary.c_str());
  const std::vector<std::string> args =
      small_race(budget, seed, 2, {"--journal", journal, "--summary", summary});
  const pid_t pid = fork();
  if (pid == 0) {
    if (!std::freopen("/dev/null", "w", stdout)) _exit(127);
    if (!std::freopen(err_path.c_str(), "w", stderr)) _exit(127);
    std::vector<std::string> copy = args;
    std::string bin = AUTOMODE_BINARY;
    std::vector<char*> argv{bin.data()};
    for (auto& a : copy) argv.push_back(a.data());
    argv.push_back(nullptr);
    execv(bin.c_str(), argv.data());
    _exit(127);
  }
  ASSERT_GT(pid, 0);
  // Wait until some experiments are journaled (a header and at least 30 experiments).
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(30);
  while (count_lines(read_all(journal)) < 31 && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  ::kill(pid, SIGINT);
  int wstatus = 0;
  ASSERT_EQ(waitpid(pid, &wstatus, 0), pid);
  const std::string err = read_all(err_path);
  std::remove(err_path.c_str());
  ASSERT_TRUE(WIFEXITED(wstatus)) << err;
  EXPECT_EQ(WEXITSTATUS(wstatus), 130) << err;
  // One last line saying how to resume; no summary; the journal ends with a whole line.
  ASSERT_FALSE(err.empty());
  const std::string last = err.substr(err.rfind('\n', err.size() - 2) + 1);
  EXPECT_NE(last.find("interrupted"), std::string::npos) << err;
  EXPECT_NE(last.find("--resume " + journal), std::string::npos) << err;
  EXPECT_FALSE(std::ifstream(summary).good());
  const std::string text = read_all(journal);
  ASSERT_FALSE(text.empty());
  EXPECT_EQ(text.back(), '\n');
  const long journaled = static_cast<long>(count_lines(text)) - 1;  // minus the header
  EXPECT_GE(journaled, 30);
  EXPECT_LT(journaled, budget);

  const CliResult resumed =
      run_cli(small_race(budget, seed, 1, {"--resume", journal, "--summary", summary}));
  ASSERT_EQ(resumed.status, 0) << resumed.err;
  EXPECT_EQ(best_section(resumed.out), best_section(whole.out));
  EXPECT_EQ(resumed.err.substr(resumed.err.find("# elite ")),
            whole.err.substr(whole.err.find("# elite ")));
  const std::string json = read_all(summary);
  const long from_journal = json_integer(json, "from_journal");
  const long run = json_integer(json, "run");
  const long experiments = json_integer(json, "experiments");
  EXPECT_EQ(from_journal, journaled) << json;
  EXPECT_GT(run, 0);
  EXPECT_LT(run, experiments);
  EXPECT_EQ(from_journal + run, experiments);
  EXPECT_NE(resumed.err.find("answered from the journal"), std::string::npos);

  // A journal of another setup is refused, with one line.
  for (const auto& extra : std::vector<std::vector<std::string>>{
           {"--seed", "6"}, {"--first-test", "6"}, {"--max-experiments", "300"}}) {
    std::vector<std::string> other = small_race(budget, seed, 2, {"--resume", journal});
    other.insert(other.end(), extra.begin(), extra.end());
    const CliResult refused = run_cli(other);
    EXPECT_EQ(refused.status, 1) << refused.err;
    EXPECT_EQ(count_lines(refused.err), 1u) << refused.err;
    EXPECT_NE(refused.err.find("different setup"), std::string::npos) << refused.err;
  }
  // A fresh --journal never overwrites an existing one.
  const CliResult exists = run_cli(small_race(budget, seed, 2, {"--journal", journal}));
  EXPECT_EQ(exists.status, 1);
  EXPECT_NE(exists.err.find("--resume"), std::string::npos) << exists.err;
  std::remove(journal.c_str());
  std::remove(summary.c_str());
}

}  // namespace
}  // namespace automode::testing
