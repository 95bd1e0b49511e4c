// `automode race` end to end: F-Race on the aggregation scenario with the builtin evaluator,
// and the printed best PFSM runs with `automode run`; the iterated race on the synthetic bash
// target-runner of tests/data/race/synthetic (final table, interrupt and resume in a later
// iteration, closeness to the optimum). The interrupted runs go through a target-runner that
// blocks after a given number of calls, so they never depend on the speed of the simulator.
#include <gtest/gtest.h>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <sstream>
#include <utility>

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

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) out.push_back(line);
  return out;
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

// ---------------------------------------------------------------------------------------------
// Ctrl-C while calls are in flight, whatever the speed of the target: the race runs its calls
// through tests/data/race/blocking-target-runner, which passes the first `after` calls to the
// real target-runner and blocks every later one. Once `after` experiments are journaled and a
// call is blocked, the race cannot move on, so SIGINT certainly finds it running.

const std::string kBlockingRunner =
    std::string(AUTOMODE_SOURCE_DIR) + "/tests/data/race/blocking-target-runner";
const std::string kAggregationRunner =
    std::string(AUTOMODE_SOURCE_DIR) + "/irace_scenarios/vanilla-aggregation/target-runner";

long journaled_experiments(const std::string& journal_text) {
  long n = 0;
  for (std::size_t at = journal_text.find("\"type\":\"experiment\""); at != std::string::npos;
       at = journal_text.find("\"type\":\"experiment\"", at + 1))
    ++n;
  return n;
}

struct Interruption {
  int wstatus = 0;
  std::string err;             // the interrupted race's stderr
  std::string journal;         // its journal when it had ended
  std::vector<pid_t> blocked;  // the target-runner calls blocked when SIGINT was sent
};

// Runs `race` (which must give --journal `journal`) with the process evaluator and the blocking
// target-runner in front of `target` (the first `after` calls run, later ones block), sends
// SIGINT once `after` experiments are journaled and a call is blocked, and waits for the end.
void interrupt_blocked_race(std::vector<std::string> race, const std::string& journal,
                            const std::string& target, long after,
                            std::vector<std::pair<std::string, std::string>> env,
                            Interruption* result) {
  std::string dir = temp_path("block-XXXXXX");
  ASSERT_NE(mkdtemp(dir.data()), nullptr) << dir;
  env.emplace_back("AUTOMODE_TEST_BLOCK_DIR", dir);
  env.emplace_back("AUTOMODE_TEST_BLOCK_AFTER", std::to_string(after));
  env.emplace_back("AUTOMODE_TEST_BLOCK_TARGET", target);
  race.insert(race.end(), {"--evaluator", "process", "--target-runner", kBlockingRunner});
  const std::string err_path = dir + "/race.err";
  const pid_t pid = start_cli(race, err_path, env);
  ASSERT_GT(pid, 0);
  const std::string blocked_path = dir + "/blocked";
  const bool ready = wait_while_running(
      pid,
      [&] {
        return journaled_experiments(read_all(journal)) >= after && !read_all(blocked_path).empty();
      },
      &result->wstatus);
  if (ready) {
    // Nothing can finish now: every call in flight is blocked.
    EXPECT_EQ(journaled_experiments(read_all(journal)), after);
    ::kill(pid, SIGINT);
    EXPECT_EQ(waitpid(pid, &result->wstatus, 0), pid);
  }
  result->err = read_all(err_path);
  result->journal = read_all(journal);
  for (const std::string& line : lines_of(read_all(blocked_path)))
    result->blocked.push_back(static_cast<pid_t>(std::stol(line)));
  std::filesystem::remove_all(dir);
  ASSERT_TRUE(ready) << "the race ended (or hung) before " << after
                     << " experiments were journaled and a call was blocked: status "
                     << result->wstatus << "\n"
                     << result->err;
  // The interrupted race killed (and reaped) its blocked calls.
  ASSERT_FALSE(result->blocked.empty());
  for (const pid_t call : result->blocked) {
    errno = 0;
    EXPECT_TRUE(::kill(call, 0) != 0 && errno == ESRCH) << "call " << call << " still runs";
  }
}

TEST(RaceCli, InterruptedRunResumesFromItsJournalToTheSameElites) {
  const int budget = 240, seed = 5;
  const long after = 30;  // experiments finished when SIGINT comes
  const CliResult whole = run_cli(small_race(budget, seed, 2));
  ASSERT_EQ(whole.status, 0) << whole.err;

  const std::string journal = temp_path("journal.jsonl");
  const std::string summary = temp_path("summary.json");
  std::remove(journal.c_str());
  std::remove(summary.c_str());
  // Interrupted with the process evaluator (automode target-runner, the builtin's results),
  // resumed with the builtin one.
  Interruption stopped;
  ASSERT_NO_FATAL_FAILURE(interrupt_blocked_race(
      small_race(budget, seed, 2,
                 {"--evaluator", "process", "--journal", journal, "--summary", summary}),
      journal, kAggregationRunner, after, {{"AUTOMODE_BIN", AUTOMODE_BINARY}}, &stopped));
  const std::string& err = stopped.err;
  ASSERT_TRUE(WIFEXITED(stopped.wstatus)) << err;
  EXPECT_EQ(WEXITSTATUS(stopped.wstatus), 130) << err;
  // One last line saying how to resume; no summary; the journal ends with a whole line.
  ASSERT_FALSE(err.empty());
  const std::string last = err.substr(err.rfind('\n', err.size() - 2) + 1);
  EXPECT_NE(last.find("interrupted"), std::string::npos) << err;
  EXPECT_NE(last.find("; 30 finished experiments are in " + journal), std::string::npos) << err;
  EXPECT_NE(last.find("--resume " + journal), std::string::npos) << err;
  EXPECT_FALSE(std::ifstream(summary).good());
  const std::string& text = stopped.journal;
  ASSERT_FALSE(text.empty());
  EXPECT_EQ(text.back(), '\n');
  const long journaled = static_cast<long>(count_lines(text)) - 1;  // minus the header
  EXPECT_EQ(journaled, after) << text;
  EXPECT_EQ(journaled_experiments(text), after);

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

// ---------------------------------------------------------------------------------------------
// The synthetic target of tests/race/iterated_race_test.cpp as a bash + awk target-runner
// (tests/data/race/synthetic), raced by the binary with the process evaluator.

const std::string kSynthetic = std::string(AUTOMODE_SOURCE_DIR) + "/tests/data/race/synthetic";

std::vector<std::string> synthetic_race(int budget, int seed, int parallel,
                                        const std::vector<std::string>& extra = {}) {
  std::vector<std::string> args = {"race",
                                   "--scenario",
                                   kSynthetic + "/scenario.txt",
                                   "--max-experiments",
                                   std::to_string(budget),
                                   "--seed",
                                   std::to_string(seed),
                                   "--parallel",
                                   std::to_string(parallel)};
  args.insert(args.end(), extra.begin(), extra.end());
  return args;
}

// The noise-free cost of a command line, from the target-runner itself.
double true_cost(const std::vector<std::string>& command_line) {
  std::vector<std::string> args = {"--true-cost"};
  args.insert(args.end(), command_line.begin(), command_line.end());
  const CliResult r = run_program(kSynthetic + "/target-runner", args);
  EXPECT_EQ(r.status, 0) << r.err;
  return r.out.empty() ? NAN : std::stod(r.out);
}

// The integer value of "key": in a journal line (-1 if absent).
long line_integer(const std::string& line, const std::string& key) {
  const std::string pattern = "\"" + key + "\":";
  const std::size_t at = line.find(pattern);
  if (at == std::string::npos) return -1;
  return std::strtol(line.c_str() + at + pattern.size(), nullptr, 10);
}

bool is_iteration_record(const std::string& line) {
  return line.find("\"type\":\"iteration\"") != std::string::npos;
}

// Every iteration record is written when its iteration ends: after all experiments of its
// iteration and before any of the next. Returns the iterations recorded, in order.
std::vector<long> check_iteration_records(const std::string& journal) {
  const std::vector<std::string> lines = lines_of(journal);
  std::vector<long> recorded;
  long used = 0;
  for (std::size_t k = 0; k < lines.size(); ++k) {
    if (!is_iteration_record(lines[k])) continue;
    const long iteration = line_integer(lines[k], "iteration");
    recorded.push_back(iteration);
    EXPECT_EQ(iteration, static_cast<long>(recorded.size())) << lines[k];
    EXPECT_GE(line_integer(lines[k], "experiments_used"), used) << lines[k];
    used = line_integer(lines[k], "experiments_used");
    EXPECT_NE(lines[k].find("\"elite_means\":["), std::string::npos) << lines[k];
    for (std::size_t i = 0; i < lines.size(); ++i) {
      if (is_iteration_record(lines[i]) ||
          lines[i].find("\"type\":\"experiment\"") == std::string::npos)
        continue;
      const long of = line_integer(lines[i], "iteration");
      if (of <= iteration) {
        EXPECT_LT(i, k) << "experiment of iteration " << of << " after the record of iteration "
                        << iteration;
      } else {
        EXPECT_GT(i, k) << "experiment of iteration " << of << " before the record of iteration "
                        << iteration;
      }
    }
  }
  return recorded;
}

// The rows of the "# Best configurations (first number ..." table: the first word of each.
std::vector<std::string> table_ids(const std::string& out) {
  std::vector<std::string> ids;
  const std::vector<std::string> lines = lines_of(out);
  std::size_t k = 0;
  while (k < lines.size() && lines[k].rfind("# Best configurations (first number", 0) != 0) ++k;
  for (k += 2; k < lines.size() && lines[k].rfind("#", 0) != 0; ++k)
    ids.push_back(words(lines[k]).front());
  return ids;
}

std::vector<std::string> command_line_ids(const std::string& out) {
  std::vector<std::string> ids;
  const std::vector<std::string> lines = lines_of(best_section(out));
  for (std::size_t k = 1; k < lines.size(); ++k)
    if (!lines[k].empty()) ids.push_back(words(lines[k]).front());
  return ids;
}

// The issue's synthetic benchmark (true cost <= 1.05 within 3000 experiments on >= 8 of 10
// seeds, checked in process by IteratedRace.ReachesTheOptimumOnMostSeeds) through the binary,
// the process evaluator and a bash target-runner, with a smaller budget and fewer seeds so
// that it stays near 20 s: BUDGET experiments on seeds 1-3. A uniformly random configuration
// has an expected true cost of about 5.5; the tolerances below are stated on the noise-free
// cost that the target-runner recomputes for the final best (--true-cost).
constexpr int kSyntheticBudget = 800;
constexpr double kSyntheticEachTolerance = 1.25;    // every seed within 25% of the optimum
constexpr double kSyntheticMedianTolerance = 1.10;  // the median within 10%

TEST(RaceCli, SlowBashTargetRunnerNearsTheSyntheticOptimum) {
  std::vector<double> costs;
  std::string report;
  for (int seed = 1; seed <= 3; ++seed) {
    const CliResult r = run_cli(synthetic_race(kSyntheticBudget, seed, 2));
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_NE(r.err.find("process evaluator"), std::string::npos) << r.err;
    const std::vector<std::string> best = best_pfsm(r.out);  // the first command line
    ASSERT_FALSE(best.empty()) << r.out;
    const double cost = true_cost(best);
    costs.push_back(cost);
    report += " seed " + std::to_string(seed) + ": " + std::to_string(cost) + " (" +
              ::testing::PrintToString(best) + ")";
  }
  std::vector<double> sorted = costs;
  std::sort(sorted.begin(), sorted.end());
  EXPECT_LE(sorted.back(), kSyntheticEachTolerance) << report;
  EXPECT_LE(sorted[1], kSyntheticMedianTolerance) << report;
  EXPECT_GE(sorted.front(), 1.0) << report;  // the optimum is 1
}

TEST(RaceCli, PrintsIracesFinalTableBeforeTheCommandLines) {
  const CliResult r = run_cli(synthetic_race(200, 1, 2));
  ASSERT_EQ(r.status, 0) << r.err;
  const std::size_t table = r.out.find(
      "# Best configurations (first number is the configuration ID; listed from best "
      "to worst according to the sum of ranks):\n");
  ASSERT_NE(table, std::string::npos) << r.out;
  const std::size_t commands = r.out.find(
      "# Best configurations as commandlines (first number is the configuration ID; "
      "same order as above):\n");
  ASSERT_NE(commands, std::string::npos) << r.out;
  EXPECT_LT(table, commands);
  // The header row names the parameters; the rows are the elites, in the same order.
  const std::vector<std::string> lines = lines_of(r.out.substr(table));
  ASSERT_GE(lines.size(), 3u);
  EXPECT_EQ(words(lines[1]), (std::vector<std::string>{"x", "y", "algo", "z"})) << r.out;
  const std::vector<std::string> ids = table_ids(r.out);
  ASSERT_FALSE(ids.empty()) << r.out;
  EXPECT_EQ(ids, command_line_ids(r.out)) << r.out;
  // z is NA exactly where algo is not c.
  for (std::size_t k = 2; k < 2 + ids.size(); ++k) {
    const std::vector<std::string> row = words(lines[k]);
    ASSERT_EQ(row.size(), 5u) << lines[k];
    EXPECT_EQ(row[4] == "NA", row[3] != "c") << lines[k];
  }
  // A t-test orders by mean value, and says so (a small F-Race is enough to see it).
  const CliResult t =
      run_cli(synthetic_race(60, 1, 2, {"--mode", "frace", "--test-type", "t-test"}));
  ASSERT_EQ(t.status, 0) << t.err;
  EXPECT_NE(t.out.find("listed from best to worst according to the mean value):\n"),
            std::string::npos)
      << t.out;
  // Progress lines carry an ETA in the duration format.
  EXPECT_NE(r.err.find(", ETA "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("# iteration 1 ended: "), std::string::npos) << r.err;
}

// The experiments used when iteration `k` ended, from the "# iteration K ended: ..., used
// U/B; ..." line of a race's stderr (-1 if absent).
long used_after_iteration(const std::string& err, int k) {
  const std::size_t at = err.find("# iteration " + std::to_string(k) + " ended: ");
  if (at == std::string::npos) return -1;
  const std::size_t used = err.find(", used ", at);
  if (used == std::string::npos) return -1;
  return std::strtol(err.c_str() + used + 7, nullptr, 10);
}

TEST(RaceCli, InterruptedIteratedRaceResumesInALaterIteration) {
  const int budget = 240, seed = 5;
  const CliResult whole = run_cli(synthetic_race(budget, seed, 2));
  ASSERT_EQ(whole.status, 0) << whole.err;
  // Interrupted once iteration 1 is recorded and iteration 2 has journaled 10 experiments:
  // the race is the same whatever the evaluator's speed, so its first calls are too.
  const long first = used_after_iteration(whole.err, 1);
  const long second = used_after_iteration(whole.err, 2);
  ASSERT_GT(first, 0) << whole.err;
  ASSERT_GT(second, first + 10) << whole.err;
  const long finished = first + 10;

  const std::string journal = temp_path("iterated.jsonl");
  const std::string summary = temp_path("iterated-summary.json");
  std::remove(journal.c_str());
  std::remove(summary.c_str());
  Interruption stopped;
  ASSERT_NO_FATAL_FAILURE(interrupt_blocked_race(
      synthetic_race(budget, seed, 2, {"--journal", journal, "--summary", summary}), journal,
      kSynthetic + "/target-runner", finished, {}, &stopped));
  const std::string& err = stopped.err;
  ASSERT_TRUE(WIFEXITED(stopped.wstatus)) << err;
  ASSERT_EQ(WEXITSTATUS(stopped.wstatus), 130) << err;
  const std::string last = err.substr(err.rfind('\n', err.size() - 2) + 1);
  EXPECT_NE(last.find("interrupted in iteration 2; " + std::to_string(finished) +
                      " finished experiments are in " + journal),
            std::string::npos)
      << err;
  EXPECT_NE(last.find("--resume " + journal), std::string::npos) << err;
  const std::string& text = stopped.journal;
  ASSERT_FALSE(text.empty());
  EXPECT_EQ(text.back(), '\n');
  // Interrupted after iteration 1 ended: its record is already there, written in place.
  const std::vector<long> before = check_iteration_records(text);
  EXPECT_EQ(before, std::vector<long>{1}) << text;
  EXPECT_EQ(journaled_experiments(text), finished);
  long in_iteration_2 = 0;
  for (const std::string& line : lines_of(text))
    if (!is_iteration_record(line) && line_integer(line, "iteration") >= 2) ++in_iteration_2;
  EXPECT_EQ(in_iteration_2, 10) << text;

  const CliResult resumed =
      run_cli(synthetic_race(budget, seed, 2, {"--resume", journal, "--summary", summary}));
  ASSERT_EQ(resumed.status, 0) << resumed.err;
  EXPECT_EQ(best_section(resumed.out), best_section(whole.out));
  EXPECT_EQ(resumed.out, whole.out);  // the final table too
  EXPECT_EQ(resumed.err.substr(resumed.err.find("# elite ")),
            whole.err.substr(whole.err.find("# elite ")));
  // The iterations the journal recorded were replayed to the same ends.
  const std::string confirmed = "; " + std::to_string(before.size()) + " of its " +
                                std::to_string(before.size()) +
                                " iteration records confirmed by the replay";
  EXPECT_NE(resumed.err.find(confirmed), std::string::npos) << resumed.err;
  // The journal now records every iteration once, in order, each where it ended.
  const std::string final_text = read_all(journal);
  const std::vector<long> after = check_iteration_records(final_text);
  const std::string json = read_all(summary);
  long iterations = 0;
  for (std::size_t at = json.find("\"soft_restart\""); at != std::string::npos;
       at = json.find("\"soft_restart\"", at + 1))
    ++iterations;
  EXPECT_EQ(static_cast<long>(after.size()), iterations) << json;
  const std::vector<std::string> final_lines = lines_of(final_text);
  for (auto it = final_lines.rbegin(); it != final_lines.rend(); ++it) {
    if (!is_iteration_record(*it)) continue;
    EXPECT_EQ(line_integer(*it, "experiments_used"), json_integer(json, "experiments"));
    break;
  }
  std::remove(journal.c_str());
  std::remove(summary.c_str());
}

}  // namespace
}  // namespace automode::testing
