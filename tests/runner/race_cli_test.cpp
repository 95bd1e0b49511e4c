// `automode race` end to end: F-Race on the aggregation scenario with the builtin evaluator,
// and the printed best PFSM runs with `automode run`; the iterated race on the synthetic awk
// target-runner of tests/data/race/synthetic (final table, interrupt and resume in a later
// iteration, closeness to the optimum). The interrupted runs go through a target-runner that
// blocks after a given number of calls, so they never depend on the speed of the simulator.
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <nlohmann/json.hpp>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <string_view>
#include <tuple>
#include <utility>

#include "tests/support/cli.hpp"
#include "tests/support/race_output.hpp"
#include "tests/support/text.hpp"

namespace automode::testing {
namespace {

// The aggregation scenario as shipped, for the one race here that checks the designed PFSM on
// the real mission; every other race runs it on a 20-s mission (tests/data/race/README.md).
const std::string kAggregationScenario =
    std::string(AUTOMODE_SOURCE_DIR) + "/irace_scenarios/vanilla-aggregation/scenario.txt";
const std::string kScenario =
    std::string(AUTOMODE_SOURCE_DIR) + "/tests/data/race/short-aggregation/scenario.txt";
// Whether automode was built with the MPI evaluator (docs/mpi.md).
#ifdef AUTOMODE_TEST_HAVE_MPI
constexpr bool kHaveMpi = true;
#else
constexpr bool kHaveMpi = false;
#endif

TEST(RaceCli, FRaceOnAggregationPrintsABestPfsmThatRuns) {
  const std::string summary = test_dir().file("summary.json");
  const std::string journal = test_dir().file("journal.jsonl");
  const CliResult r =
      run_cli({"race", "--scenario", kAggregationScenario, "--max-experiments", "600", "--seed",
               "1", "--parallel", "2", "--summary", summary, "--journal", journal});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.err.find("# plan:"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("iteration 1 step 1:"), std::string::npos);
  EXPECT_NE(r.err.find("# Stop:"), std::string::npos);
  std::vector<std::string> tokens = best_pfsm(r.out);
  ASSERT_GT(tokens.size(), 1u) << r.out;
  const std::string json = read_all(summary);
  EXPECT_NE(json.find("\"stop_reason\""), std::string::npos);
  // Not any PFSM: the one the race ranked first among the candidates it evaluated.
  expect_printed_best_is_the_races_best(r.out, read_all(journal), json, true);

  std::vector<std::string> run = {
      "run",
      "--mission",
      std::string(AUTOMODE_SOURCE_DIR) + "/irace_scenarios/missions/aggregation.toml",
      "--seed",
      "3",
      "--fsm-config"};
  run.insert(run.end(), tokens.begin(), tokens.end());
  const CliResult score = run_cli(run);
  ASSERT_EQ(score.status, 0) << score.err;
  EXPECT_EQ(score.out.rfind("Score ", 0), 0u) << score.out;
}

TEST(RaceCli, ErrorsAreOneLine) {
  const CliResult r = run_cli({"race", "--scenario", kScenario, "--max-experiments", "10"});
  EXPECT_TRUE(is_one_line_error(r, "requires maxExperiments of at least 20")) << r.err;
  EXPECT_EQ(r.err.rfind("automode: ", 0), 0u) << r.err;
  EXPECT_NE(r.err.find("but it is 10\n"), std::string::npos) << r.err;
  EXPECT_TRUE(is_one_line_error(run_cli({"race"}), "automode: race: missing --scenario FILE"));
  EXPECT_TRUE(is_one_line_error(run_cli({"race", "--scenario", kScenario, "--mode", "nope"}),
                                "automode: race: mode \"nope\" is not irace or frace"));
}

// irace options automode race does not run are refused by name; those that only matter
// together with them are accepted (docs/race.md, "irace options"). An accepted one reaches
// the next check: the bad --mode.
TEST(RaceCli, IraceOptionsNotRunAreRefusedByName) {
  const std::vector<std::pair<std::vector<std::string>, std::string>> refused = {
      {{"--recovery-file", "x.Rdata"},
       "irace option recoveryFile (--recovery-file) is set: "
       "automode resumes from its journal instead"},
      {{"--target-evaluator", "./eval"},
       "race: targetEvaluator is set, but the builtin evaluator runs no programs: give "
       "--evaluator process"},
      {{"--mpi", "1"},
       kHaveMpi ? "race: mpi = 1: this process was not started by mpirun: run `mpirun -np N "
                  "automode race ...`"
                : "race: mpi = 1: this build of automode has no MPI"},
      {{"--batchmode", "slurm", "--target-evaluator", "./eval"},
       "irace option batchmode (--batchmode) is \"slurm\""},
  };
  for (const auto& [args, error] : refused) {
    std::vector<std::string> all = {"race", "--scenario", kScenario};
    all.insert(all.end(), args.begin(), args.end());
    EXPECT_TRUE(is_one_line_error(run_cli(all), error)) << args[0];
  }
  const std::vector<std::vector<std::string>> accepted = {
      {"--test-instances-file", "t.txt"},
      {"--postselection", "0.1"},
      {"--log-file", ""},
      {"--test-num-elites", "3"},
      {"--load-balancing", "0"},
      {"--bound-type", "instance"},
      {"--debug-level", "0"},
      {"--debug-level", "2"},
      {"--target-runner-launcher", "/bin/sh"},
      {"--aclib", "1"},
      {"--quiet", "1"},
      {"--bound-max", "10"},
      {"--budget-estimation", "0.5"},
  };
  for (const auto& args : accepted) {
    std::vector<std::string> all = {"race", "--scenario", kScenario};
    all.insert(all.end(), args.begin(), args.end());
    all.insert(all.end(), {"--mode", "nope"});
    EXPECT_TRUE(is_one_line_error(run_cli(all), "race: mode \"nope\" is not irace or frace"))
        << args[0];
  }
}

// irace's quiet: only the final sections (stdout); nothing on stderr.
TEST(RaceCli, QuietPrintsOnlyTheResult) {
  const CliResult r = run_cli(
      {"race", "--scenario", kScenario, "--max-experiments", "60", "--seed", "3", "--quiet", "1"});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.err, "");
  EXPECT_EQ(r.out.rfind("# Best configurations (first number", 0), 0u) << r.out;
  EXPECT_NE(r.out.find("# Best configurations as commandlines"), std::string::npos);
  // One row per configuration however many parameters (irace prints with width 9999): the
  // header, the column names, the rows, then as many command lines.
  const std::vector<std::string> lines = lines_of(r.out);
  std::size_t commands = 0;
  while (commands < lines.size() && lines[commands].rfind("# Best configurations as", 0) != 0)
    ++commands;
  ASSERT_LT(commands, lines.size());
  EXPECT_EQ(commands - 2, lines.size() - commands - 1) << r.out;
  EXPECT_NE(lines[1].find(" NumStates "), std::string::npos);
}

// As irace: without --scenario, ./scenario.txt of the current folder.
TEST(RaceCli, ScenarioDefaultsToTheCurrentFolders) {
  const TempDir dir("race-default-scenario");
  RunOptions here;
  here.cwd = dir.path();
  EXPECT_TRUE(is_one_line_error(run_program(AUTOMODE_BINARY, {"race"}, here),
                                "race: missing --scenario FILE (and no ./scenario.txt here)"));
  std::ofstream(dir.file("scenario.txt")) << "maxExperiments = 5\n";
  // Read: its (default) parameterFile is looked for next to it.
  EXPECT_TRUE(is_one_line_error(run_program(AUTOMODE_BINARY, {"race"}, here),
                                dir.path() + "/parameters.txt: cannot open the parameter file"));
}

TEST(RaceCli, Help) {
  const CliResult r = run_cli({"race", "--help"});
  EXPECT_EQ(r.status, 0);
  EXPECT_NE(r.out.find("--scenario"), std::string::npos);
  // Every irace scenario flag is listed, with its short form where irace has one.
  for (const char* flag :
       {"--max-experiments VALUE", "--confidence VALUE", "-p,--parameter-file VALUE",
        "-e,--elitist VALUE", "--seed VALUE", "--target-runner-retries VALUE", "-v,--version"})
    EXPECT_NE(r.out.find(flag), std::string::npos) << flag;
}

// The command line (runner/race_options.cpp, docs/race.md "The command line"): irace's -v is
// the version; unknown and stray arguments are refused by name.
TEST(RaceCli, CommandLineAsIraceUsersTypeIt) {
  for (const char* v : {"-v", "--version"}) {
    const CliResult r = run_cli({"race", v});
    EXPECT_EQ(r.status, 0) << v;
    EXPECT_EQ(r.out.rfind("automode ", 0), 0u) << r.out;
    EXPECT_NE(r.out.find(" (commit "), std::string::npos) << r.out;
    EXPECT_EQ(r.err, "");
  }
  const std::vector<std::pair<std::vector<std::string>, std::string>> refused = {
      {{"--bogus", "1"},
       "automode: race: unknown option --bogus (neither automode's nor an "
       "irace 3.5 scenario flag: automode race --help lists them)"},
      {{"--bogus=1"}, "automode: race: unknown option --bogus ("},
      {{"stray"}, "automode: race: unexpected argument \"stray\""},
      {{"--seed"}, "automode: race: --seed: 1 required VALUE missing"},
      {{"--scenario"}, "automode: race: --scenario: 1 required FILE missing"},
      {{"--init"}, "automode: race: --init takes no other option"},
      {{"--timeout", "1e3x"}, "automode: race: --timeout: \"1e3x\" is not a number"},
  };
  for (const auto& [args, error] : refused) {
    std::vector<std::string> all = {"race", "--scenario", kScenario};
    if (args[0] == "--scenario") all = {"race"};
    all.insert(all.end(), args.begin(), args.end());
    EXPECT_TRUE(is_one_line_error(run_cli(all), error)) << args[0];
  }
  // A flag given twice takes its last value; irace flags take --opt value and --opt=value.
  const CliResult twice = run_cli({"race", "--scenario", kScenario, "--max-experiments", "5000",
                                   "--max-experiments=7", "--mode", "nope", "--mode", "frace"});
  EXPECT_TRUE(is_one_line_error(twice, "maxExperiments of at least")) << twice.err;
  EXPECT_NE(twice.err.find("but it is 7\n"), std::string::npos) << twice.err;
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

// `name` in the running test's own fresh folder (tests/support/temp_dir.hpp).
std::string temp_path(const std::string& name) { return test_dir().file(name); }

// A small F-Race of the aggregation scenario, with the builtin evaluator unless `extra` says.
std::vector<std::string> small_race(int budget, int seed, int parallel,
                                    const std::vector<std::string>& extra = {}) {
  std::vector<std::string> args = {"race",
                                   "--scenario",
                                   kScenario,
                                   "--mode",
                                   "frace",
                                   "--max-experiments",
                                   std::to_string(budget),
                                   "--seed",
                                   std::to_string(seed),
                                   "--parallel",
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
  const auto elite_lines = [](const std::string& err) { return err.substr(err.find("# elite ")); };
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
  std::vector<pid_t> blocked;  // the target-runner calls blocked when the signal was sent
  std::vector<std::string> blocked_calls;  // "ID IID" of each blocked call
};

// Runs `race` (which must give --journal `journal`) with the process evaluator and the blocking
// target-runner in front of `target` (the first `after` calls run, later ones block), sends
// `signal` once `after` experiments are journaled and a call is blocked (and `ready`, when
// given, holds for the race's stderr and the blocked calls), and waits for the end.
void interrupt_blocked_race(
    std::vector<std::string> race, const std::string& journal, const std::string& target,
    long after, std::vector<std::pair<std::string, std::string>> env, Interruption* result,
    int signal = SIGINT,
    const std::function<bool(const std::string& err, const std::vector<std::string>& calls)>&
        ready_too = {}) {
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
  const std::string calls_path = dir + "/blocked-calls";
  const bool ready = wait_while_running(
      pid,
      [&] {
        return journaled_experiments(read_all(journal)) >= after &&
               !read_all(blocked_path).empty() &&
               (!ready_too || ready_too(read_all(err_path), lines_of(read_all(calls_path))));
      },
      &result->wstatus);
  if (ready) {
    // Nothing can finish now: every call in flight is blocked.
    EXPECT_EQ(journaled_experiments(read_all(journal)), after);
    ::kill(pid, signal);
    EXPECT_EQ(waitpid(pid, &result->wstatus, 0), pid);
  }
  result->err = read_all(err_path);
  result->journal = read_all(journal);
  for (const std::string& line : lines_of(read_all(blocked_path)))
    result->blocked.push_back(static_cast<pid_t>(std::stol(line)));
  result->blocked_calls = lines_of(read_all(calls_path));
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
  EXPECT_TRUE(is_one_line_error(exists, journal));
  EXPECT_NE(exists.err.find("--resume"), std::string::npos) << exists.err;
  std::remove(journal.c_str());
  std::remove(summary.c_str());
}

// ---------------------------------------------------------------------------------------------
// The synthetic target of tests/race/iterated_race_test.cpp as an awk target-runner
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
  std::vector<std::string> args = {"true-cost"};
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
// the process evaluator and an awk target-runner, with a smaller budget and fewer seeds so
// that it stays near 20 s: BUDGET experiments on seeds 1-3. A uniformly random configuration
// has an expected true cost of about 5.5; the tolerances below are stated on the noise-free
// cost that the target-runner recomputes for the final best (`target-runner true-cost`).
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
  // Beside the journal, the experiments table holds the same experiments in the same order,
  // those answered from the journal and those run after the resume (docs/journals.md).
  const std::string table = temp_path("iterated.experiments.csv");
  const std::vector<std::string> rows = lines_of(read_all(table));
  ASSERT_FALSE(rows.empty()) << table;
  EXPECT_EQ(rows[0], "iteration,step,configuration,instance_index,instance,seed,cost,time");
  std::size_t row = 1;
  for (const std::string& line : final_lines) {
    if (line.find("\"type\":\"experiment\"") == std::string::npos) continue;
    ASSERT_LT(row, rows.size()) << "the table stops before the journal's experiment " << line;
    const std::vector<std::string> f = testing::csv_fields(rows[row++]);
    ASSERT_EQ(f.size(), 8u) << rows[row - 1];
    EXPECT_EQ(std::stol(f[0]), line_integer(line, "iteration")) << line;
    EXPECT_EQ(std::stol(f[1]), line_integer(line, "step")) << line;
    EXPECT_EQ(std::stol(f[2]), line_integer(line, "configuration_id")) << line;
    EXPECT_EQ(std::stol(f[3]), line_integer(line, "instance_index")) << line;
    EXPECT_EQ(std::stol(f[5]), line_integer(line, "seed")) << line;
  }
  EXPECT_EQ(row, rows.size());
  EXPECT_NE(resumed.err.find("every experiment as CSV in " + table), std::string::npos)
      << resumed.err;
  std::remove(journal.c_str());
  std::remove(summary.c_str());
  std::remove(table.c_str());
}

// What tests/data/race/irace-log/contents.R prints about an irace log (R loads it).
std::vector<std::string> r_log_contents(const std::string& log) {
  RunOptions options;
  options.merge_stderr = true;
  const CliResult r = run_program(
      "/usr/bin/Rscript",
      {std::string(AUTOMODE_SOURCE_DIR) + "/tests/data/race/irace-log/contents.R", log}, options);
  EXPECT_EQ(r.status, 0) << r.out;
  return lines_of(r.out);
}

// irace's log (--log-file) is rewritten after every iteration (docs/race.md, "The irace log"):
// a race interrupted in iteration 2 leaves the log of iteration 1 (its elites those of the
// whole run's iteration 1, its experiments those used by then), and the resumed race ends with
// the log the uninterrupted run wrote. R reads each log (tests/data/race/irace-log/contents.R).
TEST(RIrace, LogOfAnInterruptedRaceHoldsItsFinishedIterations) {
  AUTOMODE_REQUIRE_TOOL("/usr/bin/Rscript", "R");
  AUTOMODE_REQUIRE_TOOL("/usr/lib/R/site-library/irace/bin/irace", "R irace");
  const int budget = 240, seed = 5;
  const std::string whole_log = temp_path("whole-irace.Rdata");
  const std::string log = temp_path("interrupted-irace.Rdata");
  const std::string journal = temp_path("interrupted-irace.jsonl");
  for (const std::string& f : {whole_log, log, journal}) std::remove(f.c_str());
  const CliResult whole = run_cli(synthetic_race(budget, seed, 2, {"--log-file", whole_log}));
  ASSERT_EQ(whole.status, 0) << whole.err;
  const long first = used_after_iteration(whole.err, 1);
  ASSERT_GT(first, 0) << whole.err;
  const std::vector<std::string> all = r_log_contents(whole_log);
  ASSERT_GE(all.size(), 7u);  // at least two iterations
  EXPECT_NE(all[0], "iterations 1 ") << ::testing::PrintToString(all);

  Interruption stopped;
  ASSERT_NO_FATAL_FAILURE(interrupt_blocked_race(
      synthetic_race(budget, seed, 2, {"--journal", journal, "--log-file", log}), journal,
      kSynthetic + "/target-runner", first + 10, {}, &stopped));
  ASSERT_TRUE(WIFEXITED(stopped.wstatus)) << stopped.err;
  ASSERT_EQ(WEXITSTATUS(stopped.wstatus), 130) << stopped.err;
  const std::vector<std::string> part = r_log_contents(log);
  ASSERT_EQ(part.size(), 6u) << ::testing::PrintToString(part);
  EXPECT_EQ(part[0], "iterations 1 ");
  EXPECT_EQ(part[1], "experimentLog " + std::to_string(first) + " ");
  EXPECT_EQ(part[2], "experiments " + std::to_string(first) + " ");
  const auto elites_1 = std::find_if(all.begin(), all.end(), [](const std::string& line) {
    return line.rfind("elites 1:", 0) == 0;
  });
  ASSERT_NE(elites_1, all.end());
  EXPECT_EQ(part[4], *elites_1);

  const CliResult resumed =
      run_cli(synthetic_race(budget, seed, 2, {"--resume", journal, "--log-file", log}));
  ASSERT_EQ(resumed.status, 0) << resumed.err;
  EXPECT_EQ(r_log_contents(log), all);
  for (const std::string& f : {whole_log, log, journal}) std::remove(f.c_str());
}

// ---------------------------------------------------------------------------------------------
// Issue 17, class 4: target-runners. Every test below waits on a blocking target-runner or on
// the race's own output, never on a sleep.

// SIGTERM and SIGHUP (what schedulers and a closed terminal send) stop the race as Ctrl-C
// does: the blocked calls' process groups are killed, the journal keeps what finished, the
// last line says how to resume, and the exit status is 128 + the signal.
TEST(RaceCli, StopSignalsKillTheCallsAndPrintTheResumeCommandTable) {
  struct Case {
    const char* name;
    int signal;
    int parallel;
    long after;
  };
  const std::vector<Case> cases = {
      {"sigint_one_call", SIGINT, 1, 6},    {"sigterm_one_call", SIGTERM, 1, 6},
      {"sighup_one_call", SIGHUP, 1, 6},    {"sigint_two_calls", SIGINT, 2, 9},
      {"sigterm_two_calls", SIGTERM, 2, 9}, {"sighup_two_calls", SIGHUP, 2, 9},
  };
  const int budget = 240, seed = 5;
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    const std::string journal = temp_path(std::string(c.name) + ".jsonl");
    std::remove(journal.c_str());
    Interruption stopped;
    ASSERT_NO_FATAL_FAILURE(interrupt_blocked_race(
        synthetic_race(budget, seed, c.parallel, {"--journal", journal}), journal,
        kSynthetic + "/target-runner", c.after, {}, &stopped, c.signal));
    const std::string& err = stopped.err;
    ASSERT_TRUE(WIFEXITED(stopped.wstatus)) << err;
    EXPECT_EQ(WEXITSTATUS(stopped.wstatus), 128 + c.signal) << err;
    const std::vector<std::string> lines = lines_of(err);
    ASSERT_GE(lines.size(), 2u) << err;
    const std::string& last = lines.back();
    EXPECT_NE(last.find("interrupted in iteration 1; " + std::to_string(c.after) +
                        " finished experiments are in " + journal + "; resume with: "),
              std::string::npos)
        << err;
    EXPECT_NE(last.find("--resume " + journal), std::string::npos) << err;
    const std::string signal_name = std::string("SIG") + sigabbrev_np(c.signal);
    EXPECT_EQ(lines[lines.size() - 2].rfind("automode race: " + signal_name + " received: ", 0), 0u)
        << err;
    EXPECT_EQ(journaled_experiments(stopped.journal), c.after);
    if (c.signal == SIGTERM && c.parallel == 2) {
      // The printed command resumes the run to the end an uninterrupted run reaches.
      const CliResult whole = run_cli(synthetic_race(budget, seed, 2));
      ASSERT_EQ(whole.status, 0) << whole.err;
      const CliResult resumed = run_cli(synthetic_race(budget, seed, 2, {"--resume", journal}));
      ASSERT_EQ(resumed.status, 0) << resumed.err;
      EXPECT_EQ(resumed.out, whole.out);
    }
    std::remove(journal.c_str());
  }
}

// A scenario file with the synthetic target's parameters and instances (absolute paths),
// `target_runner` as its runner and `extra` lines appended.
std::string synthetic_scenario_file(const std::string& name, const std::string& target_runner,
                                    const std::string& extra) {
  const std::string path = temp_path(name + "-scenario.txt");
  std::ofstream(path) << "parameterFile = \"" << kSynthetic << "/parameters.txt\"\n"
                      << "trainInstancesDir = \"\"\n"
                      << "trainInstancesFile = \"" << kSynthetic << "/instances.txt\"\n"
                      << "targetRunner = \"" << target_runner << "\"\n"
                      << "maxExperiments = 200\n"
                      << extra;
  return path;
}

// The target-runner timeout comes from --timeout, else from the scenario's .automode_timeout
// (a dot name: irace 3.5 ignores it; without the dot it would reject the file). Every call
// blocks, so each race ends at its first timeout, whatever the machine's speed.
TEST(RaceCli, TimeoutFromTheScenarioOrTheCommandLineTable) {
  struct Case {
    const char* name;
    std::string scenario_lines;
    std::vector<std::string> flags;
    std::vector<std::string> expected;  // parts of stderr
  };
  const std::vector<Case> cases = {
      {"scenario_only",
       ".automode_timeout = 0.5\n",
       {},
       {"# target-runner: " + kBlockingRunner + ", timeout 0.5 s per call, 0 retries",
        "timed out after 0.5 s (process group killed)"}},
      {"command_line_wins",
       ".automode_timeout = 30\n",
       {"--timeout", "0.3"},
       {"timeout 0.3 s per call", "timed out after 0.3 s"}},
      {"command_line_only",
       "",
       {"--timeout", "0.4"},
       {"timeout 0.4 s per call", "timed out after 0.4 s"}},
      {"scenario_string",
       ".automode_timeout = \"0.2\"\n",
       {},
       {"timeout 0.2 s per call", "timed out after 0.2 s"}},
      {"scenario_with_a_retry",
       ".automode_timeout = 0.25\ntargetRunnerRetries = 1\n",
       {},
       {"timeout 0.25 s per call, 1 retry,",
        "automode race: target runner call failed for configuration 1 on instance ",
        "timed out after 0.25 s (process group killed); retrying (retry 1 of 1, 0 left after "
        "it)",
        "after 2 attempts: timed out after 0.25 s"}},
      {"scenario_negative",
       ".automode_timeout = -1\n",
       {},
       {".automode_timeout must be a number of seconds >= 0, not \"-1\""}},
      {"command_line_not_a_number",
       "",
       {"--timeout", "soon"},
       {"race: --timeout: \"soon\" is not a number"}},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    std::string dir = temp_path("timeout-XXXXXX");
    ASSERT_NE(mkdtemp(dir.data()), nullptr);
    const std::string scenario = synthetic_scenario_file(c.name, kBlockingRunner, c.scenario_lines);
    std::vector<std::string> args = {"race", "--scenario", scenario, "--seed", "1"};
    args.insert(args.end(), c.flags.begin(), c.flags.end());
    RunOptions options;
    options.env = {{"AUTOMODE_TEST_BLOCK_DIR", dir},
                   {"AUTOMODE_TEST_BLOCK_AFTER", "0"},
                   {"AUTOMODE_TEST_BLOCK_TARGET", kSynthetic + "/target-runner"}};
    const CliResult r = run_program(AUTOMODE_BINARY, args, options);
    EXPECT_EQ(r.status, 1) << r.err;
    for (const std::string& part : c.expected)
      EXPECT_NE(r.err.find(part), std::string::npos) << "missing: " << part << "\n" << r.err;
    // Every blocked call was killed with its process group.
    for (const std::string& line : lines_of(read_all(dir + "/blocked"))) {
      errno = 0;
      EXPECT_TRUE(::kill(static_cast<pid_t>(std::stol(line)), 0) != 0 && errno == ESRCH) << line;
    }
    std::filesystem::remove_all(dir);
    std::remove(scenario.c_str());
  }
}

// With no timeout a hanging call blocks the race, but not silently: a heartbeat line names
// every call running longer than 10x the median call (and the heartbeat period), with its
// configuration, instance and time. The race is signalled once the heartbeat has named all
// the blocked calls.
TEST(RaceCli, HeartbeatNamesTheBlockedCallsTable) {
  struct Case {
    const char* name;
    int parallel;
    long after;
  };
  const std::vector<Case> cases = {
      {"first_call_blocks", 1, 0}, {"after_four_calls", 1, 4}, {"two_blocked_at_once", 2, 0},
      {"two_after_seven", 2, 7},   {"three_after_five", 3, 5},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    const std::string journal = temp_path(std::string(c.name) + "-heartbeat.jsonl");
    std::remove(journal.c_str());
    const auto named = [](const std::string& line, const std::string& call) {
      const std::vector<std::string> id_iid = words(call);
      return id_iid.size() == 2 &&
             line.find("configuration " + id_iid[0] + " on instance " + id_iid[1] + " (inst" +
                       id_iid[1] + ", seed ") != std::string::npos;
    };
    // Ready once all `parallel` calls are blocked and one heartbeat line names them all.
    const auto all_named = [&](const std::string& err, const std::vector<std::string>& calls) {
      if (calls.size() < static_cast<std::size_t>(c.parallel)) return false;
      for (const std::string& line : lines_of(err)) {
        if (line.rfind("automode race: heartbeat: ", 0) != 0) continue;
        if (std::all_of(calls.begin(), calls.end(),
                        [&](const std::string& call) { return named(line, call); }))
          return true;
      }
      return false;
    };
    Interruption stopped;
    ASSERT_NO_FATAL_FAILURE(interrupt_blocked_race(
        synthetic_race(240, 5, c.parallel, {"--journal", journal, "--heartbeat", "0.1"}), journal,
        kSynthetic + "/target-runner", c.after, {}, &stopped, SIGTERM, all_named));
    ASSERT_EQ(stopped.blocked_calls.size(), static_cast<std::size_t>(c.parallel));
    EXPECT_NE(stopped.err.find("# target-runner: " + kBlockingRunner +
                               ", timeout none, 0 retries, heartbeat every 0.1 s"),
              std::string::npos)
        << stopped.err;
    // The heartbeat line says how long the call has run and how long calls usually take.
    std::string beat;
    for (const std::string& line : lines_of(stopped.err))
      if (line.rfind("automode race: heartbeat: ", 0) == 0) beat = line;
    EXPECT_NE(beat.find(std::to_string(c.parallel) + " target-runner call"), std::string::npos)
        << beat;
    EXPECT_NE(beat.find(c.after > 0 ? "the median call took " : "no call has finished yet"),
              std::string::npos)
        << beat;
    EXPECT_NE(beat.find(") for "), std::string::npos) << beat;
    EXPECT_EQ(WEXITSTATUS(stopped.wstatus), 128 + SIGTERM) << stopped.err;
    std::remove(journal.c_str());
  }
}

// A target-runner printing Inf, -Inf or 1e309 (R reads it as Inf) rejects that configuration
// at once, as irace 3.5 does, with a warning naming it and the instance; a rejected
// configuration is never an elite. The race is the same for all four outputs (Windows line
// endings included), and when every configuration is rejected the race stops with one error.
const std::string kInfiniteRunner =
    std::string(AUTOMODE_SOURCE_DIR) + "/tests/data/race/infinite-target-runner";

// `budget` experiments of the iterated race (or of F-Race with "--mode frace" in `extra`).
CliResult infinite_race(const std::string& token, const std::string& above, bool crlf,
                        const std::vector<std::string>& extra = {}, int budget = 200) {
  std::vector<std::string> args =
      synthetic_race(budget, 2, 2, {"--target-runner", kInfiniteRunner});
  args.insert(args.end(), extra.begin(), extra.end());
  RunOptions options;
  options.env = {{"AUTOMODE_TEST_INF_TOKEN", token},
                 {"AUTOMODE_TEST_INF_ABOVE", above},
                 {"AUTOMODE_TEST_CRLF", crlf ? "1" : "0"}};
  return run_program(AUTOMODE_BINARY, args, options);
}

std::vector<std::string> rejection_warnings(const std::string& err) {
  std::vector<std::string> out;
  for (const std::string& line : lines_of(err))
    if (line.rfind("automode race: warning: configuration ", 0) == 0) out.push_back(line);
  return out;
}

TEST(RaceCli, InfiniteCostsRejectAsIraceDoesTable) {
  struct Case {
    const char* name;
    std::string token;
    bool crlf;
    const char* shown;  // the cost in the warning
  };
  const std::vector<Case> cases = {
      {"inf", "Inf", false, "Inf"},
      {"minus_inf", "-Inf", false, "-Inf"},
      {"beyond_double", "1e309", false, "Inf"},
      {"inf_crlf", "Inf", true, "Inf"},
      {"minus_beyond_double_crlf", "-1e309", true, "-Inf"},
  };
  std::string first_out;
  std::size_t first_warnings = 0;
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    const std::string summary = temp_path(std::string(c.name) + "-summary.json");
    // F-Race keeps it short: 15 configurations, about a third of them above x = 2.
    const CliResult r =
        infinite_race(c.token, "2", c.crlf, {"--summary", summary, "--mode", "frace"}, 90);
    ASSERT_EQ(r.status, 0) << r.err;
    const std::vector<std::string> warnings = rejection_warnings(r.err);
    ASSERT_FALSE(warnings.empty()) << r.err;
    for (const std::string& w : warnings) {
      EXPECT_NE(w.find(std::string(" rejected: cost ") + c.shown + " on instance "),
                std::string::npos)
          << w;
      EXPECT_NE(w.find(", seed "), std::string::npos) << w;
      EXPECT_NE(w.find("never sampled again"), std::string::npos) << w;
    }
    // No elite has x above 2, and the summary lists the rejected IDs.
    const std::vector<std::string> best = lines_of(best_section(r.out));
    ASSERT_GT(best.size(), 1u) << r.out;
    for (std::size_t k = 1; k < best.size(); ++k) {
      const std::vector<std::string> w = words(best[k]);
      const auto x = std::find(w.begin(), w.end(), "--x");
      ASSERT_TRUE(x != w.end() && x + 1 != w.end()) << best[k];
      EXPECT_LE(std::stod(*(x + 1)), 2.0) << best[k];
    }
    const std::string json = read_all(summary);
    EXPECT_NE(json.find("\"rejected\": ["), std::string::npos) << json;
    std::remove(summary.c_str());
    // The same race whatever the token: the same rejections and the same elites.
    if (first_out.empty()) {
      first_out = r.out;
      first_warnings = warnings.size();
    } else {
      EXPECT_EQ(r.out, first_out);
      EXPECT_EQ(warnings.size(), first_warnings);
    }
  }
  // Everything rejected: one error, exit status 1.
  const CliResult all = infinite_race("Inf", "all", false, {"--mode", "frace"}, 90);
  EXPECT_EQ(all.status, 1) << all.err;
  const std::vector<std::string> lines = lines_of(all.err);
  ASSERT_FALSE(lines.empty());
  EXPECT_EQ(lines.back().rfind("automode: race: every configuration raced was rejected for an "
                               "infinite cost",
                               0),
            0u)
      << all.err;
}

// A resumed race replays the journal's Inf results and so the same rejections: the same
// warnings, the same elites, from a journal cut anywhere after a rejection.
TEST(RaceCli, ResumedRaceRejectsTheSameConfigurations) {
  const std::string journal = temp_path("inf-journal.jsonl");
  const std::string cut = temp_path("inf-journal-cut.jsonl");
  std::remove(journal.c_str());
  std::remove(cut.c_str());
  const CliResult whole = infinite_race("Inf", "2", false, {"--journal", journal});
  ASSERT_EQ(whole.status, 0) << whole.err;
  const std::vector<std::string> warnings = rejection_warnings(whole.err);
  ASSERT_FALSE(warnings.empty());
  // Keep the header and the experiments up to a little after the first infinite cost.
  const std::vector<std::string> lines = lines_of(read_all(journal));
  std::size_t first_inf = 0;
  while (first_inf < lines.size() && lines[first_inf].find("\"cost\":\"Inf\"") == std::string::npos)
    ++first_inf;
  ASSERT_LT(first_inf, lines.size()) << "no Inf in the journal";
  {
    std::ofstream out(cut);
    for (std::size_t k = 0; k <= first_inf + 5 && k < lines.size(); ++k) out << lines[k] << "\n";
  }
  const CliResult resumed = infinite_race("Inf", "2", false, {"--resume", cut});
  ASSERT_EQ(resumed.status, 0) << resumed.err;
  EXPECT_EQ(resumed.out, whole.out);
  EXPECT_EQ(rejection_warnings(resumed.err), warnings);
  std::remove(journal.c_str());
  std::remove(cut.c_str());
}

// --parallel beyond what the open-file limit allows runs as many calls at once as fit, says
// so once with the limit to raise, and gives the race it would give with any parallelism.
TEST(RaceCli, OpenFileLimitCapsTheCallsAtOnceTable) {
  struct Case {
    const char* name;
    int soft_limit;
    int parallel;
    bool capped;
  };
  const std::vector<Case> cases = {
      {"far_beyond", 64, 100, true},        {"beyond", 48, 18, true},
      {"tiny_limit", 32, 50, true},         {"within", 256, 4, false},
      {"within_a_low_limit", 64, 6, false},
  };
  // F-Race: its first step runs B/6 = 20 configurations at once.
  const std::vector<std::string> frace = {"--mode", "frace"};
  const CliResult reference = run_cli(synthetic_race(120, 3, 2, frace));
  ASSERT_EQ(reference.status, 0) << reference.err;
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    std::vector<std::string> args = {
        "-c", "ulimit -Sn " + std::to_string(c.soft_limit) + " && exec \"$0\" \"$@\"",
        AUTOMODE_BINARY};
    const std::vector<std::string> race = synthetic_race(120, 3, c.parallel, frace);
    args.insert(args.end(), race.begin(), race.end());
    const CliResult r = run_program("/bin/bash", args);
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_EQ(r.out, reference.out);
    std::size_t caps = 0;
    for (const std::string& line : lines_of(r.err)) {
      if (line.find("target-runner calls at once instead of") == std::string::npos) continue;
      ++caps;
      EXPECT_NE(line.find("instead of " + std::to_string(c.parallel) +
                          " (parallel): the open-file limit is " + std::to_string(c.soft_limit) +
                          " (ulimit -n)"),
                std::string::npos)
          << line;
      EXPECT_NE(line.find("; raise it to "), std::string::npos) << line;
    }
    EXPECT_EQ(caps, c.capped ? 1u : 0u) << r.err;
  }
}

// irace's --check: the target-runner once per configuration, IDs testConfig1 and testConfig2
// for two uniform samples then 1, 2, ... for configurationsFile's rows, on the first instance
// (sampleInstances = 0) with seed 1234567 and boundMax as the bound; no race, no journal.
TEST(RaceCli, CheckRunsTheTargetRunnerOnSampledAndGivenConfigurations) {
  const std::string calls = temp_path("check-calls.txt");
  const std::string runner = temp_path("check-runner.sh");
  std::ofstream(runner) << "#!/bin/sh\necho \"$*\" >> " << calls << "\necho 2.5\n";
  std::filesystem::permissions(runner, std::filesystem::perms::owner_all);
  const std::string configurations = temp_path("check-configurations.txt");
  std::ofstream(configurations) << "x y algo z\n1 -2 c 0.1\n";
  const std::string scenario = synthetic_scenario_file(
      "check", runner,
      "sampleInstances = 0\nboundMax = 7\nconfigurationsFile = \"" + configurations + "\"\n");
  const CliResult r = run_cli({"race", "--scenario", scenario, "--check", "--seed", "5"});
  ASSERT_EQ(r.status, 0) << r.err;
  const std::vector<std::string> out = lines_of(r.out);
  ASSERT_EQ(out.size(), 6u) << r.out;
  EXPECT_EQ(out[0].rfind("# Checking scenario " + scenario +
                             ": 4 parameters, 20 instances; "
                             "executing the process evaluator (3 times) on instance 1 (inst1), "
                             "seed 1234567",
                         0),
            0u)
      << out[0];
  EXPECT_EQ(out[2].rfind("testConfig1  2.5  NA  --x ", 0), 0u) << out[2];
  EXPECT_EQ(out[3].rfind("testConfig2  2.5  NA  --x ", 0), 0u) << out[3];
  EXPECT_EQ(out[4], "1  2.5  NA  --x 1 --y -2 --algo c --z 0.1");
  EXPECT_EQ(out[5], "# Check successful.");
  const std::vector<std::string> argv = lines_of(read_all(calls));
  ASSERT_EQ(argv.size(), 3u);
  EXPECT_EQ(argv[0].rfind("testConfig1 1 1234567 inst1 7 --x ", 0), 0u) << argv[0];
  EXPECT_EQ(argv[1].rfind("testConfig2 1 1234567 inst1 7 --x ", 0), 0u) << argv[1];
  EXPECT_EQ(argv[2], "1 1 1234567 inst1 7 --x 1 --y -2 --algo c --z 0.1");

  // A target-runner that fails makes the check fail (the process evaluator's failure block:
  // the call, its folder and output); --check runs no race, so a journal is refused.
  const std::string failing = temp_path("check-failing.sh");
  std::ofstream(failing) << "#!/bin/sh\necho broken >&2\nexit 3\n";
  std::filesystem::permissions(failing, std::filesystem::perms::owner_all);
  const CliResult failed = run_cli(
      {"race", "--scenario", synthetic_scenario_file("check-failing", failing, ""), "--check"});
  EXPECT_EQ(failed.status, 1);
  EXPECT_EQ(failed.out, "");
  EXPECT_EQ(failed.err.rfind("automode: race: --check: check unsuccessful: target runner failed "
                             "for configuration testConfig1 on instance ",
                             0),
            0u)
      << failed.err;
  EXPECT_NE(failed.err.find("    | broken\n"), std::string::npos) << failed.err;
  EXPECT_TRUE(is_one_line_error(
      run_cli({"race", "--scenario", scenario, "--check", "--journal", temp_path("check.jsonl")}),
      "race: --check runs no race: give it without --journal"));
  EXPECT_TRUE(is_one_line_error(
      run_cli({"race", "--scenario", scenario, "--check", "--irace-output"}),
      "race: --irace-output lays out a race's output, and --check runs no race: give it "
      "without --irace-output"));
}

// irace's testing (docs/race.md, "Testing"): with testIterationElites the first testNbElites
// elites of every iteration, duplicates dropped, each run once on every test instance (IID
// "1t", "2t", ...; one seed per instance for every configuration), printed as irace prints it
// and kept in the summary.
TEST(RaceCli, TestingRunsTheElitesOnTheTestInstancesAsIrace) {
  const std::string calls = temp_path("testing-calls.txt");
  const std::string runner = temp_path("testing-runner.sh");
  std::ofstream(runner) << "#!/bin/sh\necho \"$1 $2 $3 $4\" >> " << calls << "\nexec " << kSynthetic
                        << "/target-runner \"$@\"\n";
  std::filesystem::permissions(runner, std::filesystem::perms::owner_all);
  const std::string tests = temp_path("test-instances.txt");
  std::ofstream(tests) << "t1\nt2\nt3\n";
  const std::string scenario =
      synthetic_scenario_file("testing", runner,
                              "maxExperiments = 400\ntestInstancesFile = \"" + tests +
                                  "\"\ntestNbElites = 2\ntestIterationElites = 1\n");
  const std::string summary = temp_path("testing-summary.json");
  const CliResult r =
      run_cli({"race", "--scenario", scenario, "--seed", "3", "--summary", summary});
  ASSERT_EQ(r.status, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(read_all(summary));
  std::vector<int> expected;
  for (const auto& it : j["iterations"]) {
    const std::vector<int> elites = it["elites"].get<std::vector<int>>();
    for (std::size_t k = 0; k < elites.size() && k < 2; ++k)
      if (std::find(expected.begin(), expected.end(), elites[k]) == expected.end())
        expected.push_back(elites[k]);
  }
  ASSERT_GE(j["iterations"].size(), 2u);
  const auto& testing = j["testing"];
  const std::vector<int> ids = testing["configurations"].get<std::vector<int>>();
  EXPECT_EQ(ids, expected);
  EXPECT_EQ(testing["instances"], (nlohmann::json{"t1", "t2", "t3"}));
  const std::vector<std::uint32_t> seeds = testing["seeds"].get<std::vector<std::uint32_t>>();
  ASSERT_EQ(seeds.size(), 3u);
  ASSERT_EQ(testing["costs"].size(), 3u);
  for (const auto& row : testing["costs"]) EXPECT_EQ(row.size(), ids.size());

  // The calls on test instances: every tested ID once per instance, with that instance's seed.
  std::multiset<std::string> test_calls;
  for (const std::string& line : lines_of(read_all(calls))) {
    const std::size_t a = line.find(' '), b = line.find(' ', a + 1);
    if (b != std::string::npos && line[b - 1] == 't') test_calls.insert(line);  // IID "kt"
  }
  std::multiset<std::string> expected_calls;
  for (std::size_t i = 0; i < 3; ++i)
    for (int id : ids)
      expected_calls.insert(fmt::format("{} {}t {} t{}", id, i + 1, seeds[i], i + 1));
  EXPECT_EQ(test_calls, expected_calls);

  std::string id_list;
  for (int id : ids) id_list += fmt::format("{}{}", id_list.empty() ? "" : " ", id);
  const std::size_t at = r.out.find("\n\n# Testing of elite configurations: 2 \n");
  ASSERT_NE(at, std::string::npos) << r.out;
  const std::vector<std::string> out = lines_of(r.out.substr(at + 2));
  EXPECT_EQ(out[1], "# Testing iteration configurations: TRUE ");
  EXPECT_EQ(out[2], "# Testing configurations (in no particular order): " + id_list);
  ASSERT_EQ(out.size(), 3 + (ids.size() + 1) + 1 + 4 + 1);
  EXPECT_EQ(out[4 + ids.size()],
            "# Testing results (column number is configuration ID in no particular order):");
  EXPECT_EQ(out[5 + ids.size()].find(std::to_string(ids[0])) != std::string::npos, true);
  for (int i = 0; i < 3; ++i)
    EXPECT_EQ(
        out[6 + ids.size() + static_cast<std::size_t>(i)].rfind(std::to_string(i + 1) + "t ", 0),
        0u);
  EXPECT_EQ(out.back(), "# Finished testing");

  // testNbElites = 0: the two settings lines, nothing tested.
  std::remove(calls.c_str());
  const CliResult none =
      run_cli({"race", "--scenario", scenario, "--seed", "3", "--test-num-elites", "0"});
  ASSERT_EQ(none.status, 0) << none.err;
  EXPECT_NE(none.out.find("\n\n# Testing of elite configurations: 0 \n# Testing iteration "
                          "configurations: TRUE \n"),
            std::string::npos)
      << none.out;
  EXPECT_EQ(none.out.find("# Testing configurations"), std::string::npos);
}

// irace's post-selection (docs/race.md, "Post-selection"): a race of every iteration's elites,
// duplicates dropped, with ceiling(postselection x maxExperiments) more experiments, printed as
// irace prints it; fewer than two elites in all is irace's error.
TEST(RaceCli, PostselectionRacesTheIterationElites) {
  const std::string summary = temp_path("postselection-summary.json");
  const CliResult r = run_cli(synthetic_race(
      300, 4, 2, {"--postselection", "0.1", "--summary", summary, "--min-survival", "2"}));
  ASSERT_EQ(r.status, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(read_all(summary));
  std::vector<int> expected;
  for (const auto& it : j["iterations"])
    for (int id : it["elites"].get<std::vector<int>>())
      if (std::find(expected.begin(), expected.end(), id) == expected.end()) expected.push_back(id);
  const auto& ps = j["postselection"];
  EXPECT_EQ(ps["candidates"].get<std::vector<int>>(), expected);
  ASSERT_GE(expected.size(), 2u);
  EXPECT_EQ(ps["budget"], 30);  // ceiling(0.1 x 300)
  EXPECT_LE(ps["experiments"].get<int>(), 30);
  EXPECT_GE(ps["experiments"].get<int>(), 5 * static_cast<int>(expected.size()) <= 30
                                              ? 5 * static_cast<int>(expected.size())
                                              : 0);
  const int best = ps["best"].get<int>();
  EXPECT_NE(std::find(expected.begin(), expected.end(), best), expected.end());
  const std::size_t at = r.out.find("# Starting post-selection:\n");
  ASSERT_NE(at, std::string::npos) << r.out;
  const std::vector<std::string> out = lines_of(r.out.substr(at));
  ASSERT_GE(out.size(), 10u);
  EXPECT_EQ(out[1], "# Seed:1234567");
  EXPECT_EQ(out[2], fmt::format("# configurations: {} ", expected.size()));
  EXPECT_EQ(out[3], "# postselection % 0.1 ");
  EXPECT_EQ(out[4], "# scenario experiments: 300 ");
  EXPECT_EQ(out[5], "# available experiments: 30 ");
  EXPECT_EQ(out[6], "# minSurvival: 1");
  EXPECT_EQ(out[7].rfind("# Elite configurations (first number is the configuration ID;", 0), 0u);
  EXPECT_EQ(out[9].rfind(std::to_string(best) + " ", 0), 0u) << out[9];
  EXPECT_NE(r.err.find("post-selection step 1: "), std::string::npos) << r.err;

  // After the final sections (irace prints them, then stops with its error).
  const CliResult one = run_cli(synthetic_race(
      200, 4, 2, {"--postselection", "0.1", "--min-survival", "1", "--iterations", "1"}));
  EXPECT_EQ(one.status, 1);
  EXPECT_NE(one.out.find("# Best configurations as commandlines"), std::string::npos);
  EXPECT_EQ(lines_of(one.err).back(),
            "automode: postselection: the number of configurations should be > 1, but the "
            "iterations had 1 elite in all (as irace 3.5, which stops with this error)");
}

// ---------------------------------------------------------------------------------------------
// Log levels (docs/outputs.md, "Log levels").

// The number N of "# Experiments used: N of B".
long experiments_used(const std::string& err) {
  const std::string key = "# Experiments used: ";
  const std::size_t at = err.find(key);
  return at == std::string::npos ? -1 : std::strtol(err.c_str() + at + key.size(), nullptr, 10);
}

std::vector<std::string> lines_starting(const std::string& text, const std::string& prefix) {
  std::vector<std::string> found;
  for (const std::string& line : lines_of(text))
    if (line.rfind(prefix, 0) == 0) found.push_back(line);
  return found;
}

// debug: one line per experiment run, each cost the one the journal records; the result on
// stdout is the same at every level.
TEST(RaceCli, DebugLevelPrintsOneLinePerExperiment) {
  const std::string journal = test_dir().file("debug.jsonl");
  const std::vector<std::string> base = {
      "race", "--scenario", kScenario, "--max-experiments", "60", "--seed", "5", "--parallel", "2"};
  std::vector<std::string> args = base;
  args.insert(args.end(), {"--log-level", "debug", "--journal", journal});
  const CliResult debug = run_cli(args);
  ASSERT_EQ(debug.status, 0) << debug.err;
  const std::vector<std::string> lines = lines_starting(debug.err, "experiment: configuration ");
  EXPECT_EQ(static_cast<long>(lines.size()), experiments_used(debug.err)) << debug.err;
  const std::vector<JournalRow> rows = journal_experiments(read_all(journal));
  ASSERT_EQ(rows.size(), lines.size());
  // Each line as (configuration, instance, seed, cost), against the journal's rows.
  std::multiset<std::tuple<long, long, long, double>> expected, printed;
  for (const JournalRow& row : rows) expected.emplace(row.id, row.instance, row.seed, row.cost);
  for (const std::string& line : lines) {
    long id = 0, instance = 0;
    ASSERT_EQ(std::sscanf(line.c_str(), "experiment: configuration %ld on instance %ld (", &id,
                          &instance),
              2)
        << line;
    const std::size_t seed_at = line.rfind(", seed "), cost_at = line.rfind("): cost ");
    ASSERT_TRUE(seed_at != std::string::npos && cost_at != std::string::npos) << line;
    printed.emplace(id, instance, std::strtol(line.c_str() + seed_at + 7, nullptr, 10),
                    std::strtod(line.c_str() + cost_at + 8, nullptr));
  }
  EXPECT_EQ(printed, expected);
  EXPECT_NE(debug.err.find("# plan:"), std::string::npos);

  // warn: nothing on stderr for a race without warnings; the same result.
  args = base;
  args.insert(args.end(), {"--log-level", "warn"});
  const CliResult warn = run_cli(args);
  ASSERT_EQ(warn.status, 0) << warn.err;
  EXPECT_EQ(warn.err, "");
  EXPECT_EQ(warn.out, debug.out);
  // quiet lowers the level to warn; --log-level raises it again, without the plan.
  args = base;
  args.insert(args.end(), {"--quiet", "1", "--log-level", "debug"});
  const CliResult quiet_debug = run_cli(args);
  ASSERT_EQ(quiet_debug.status, 0) << quiet_debug.err;
  EXPECT_EQ(lines_starting(quiet_debug.err, "experiment: configuration ").size(), lines.size());
  EXPECT_EQ(quiet_debug.err.find("# plan:"), std::string::npos) << quiet_debug.err;
  // quiet alone lowers AUTOMODE_LOG_LEVEL=debug to warn: no experiment lines.
  args = base;
  args.insert(args.end(), {"--quiet", "1"});
  RunOptions debug_env;
  debug_env.env = {{"AUTOMODE_LOG_LEVEL", "debug"}};
  const CliResult quiet_env = run_program(AUTOMODE_BINARY, args, debug_env);
  ASSERT_EQ(quiet_env.status, 0) << quiet_env.err;
  EXPECT_EQ(quiet_env.err, "");
  // info, the default: no experiment lines.
  const CliResult info = run_cli(base);
  ASSERT_EQ(info.status, 0) << info.err;
  EXPECT_TRUE(lines_starting(info.err, "experiment: ").empty()) << info.err;
  EXPECT_EQ(info.out, debug.out);
}

// trace adds each target-runner command line; irace's debugLevel picks the level unless
// --log-level is given; AUTOMODE_LOG_LEVEL sets it for every command.
TEST(RaceCli, TraceLevelPrintsTheTargetRunnerCommands) {
  const CliResult trace = run_cli(synthetic_race(200, 2, 2, {"--log-level", "trace"}));
  ASSERT_EQ(trace.status, 0) << trace.err;
  const long used = experiments_used(trace.err);
  ASSERT_GT(used, 0) << trace.err;
  const std::vector<std::string> commands = lines_starting(trace.err, "target-runner: ");
  ASSERT_EQ(static_cast<long>(commands.size()), used);
  for (const std::string& c : commands)
    EXPECT_EQ(c.rfind("target-runner: " + kSynthetic + "/target-runner ", 0), 0u) << c;
  EXPECT_EQ(static_cast<long>(lines_starting(trace.err, "experiment: ").size()), used);

  const CliResult level1 = run_cli(synthetic_race(200, 2, 2, {"--debug-level", "1"}));
  ASSERT_EQ(level1.status, 0) << level1.err;
  EXPECT_EQ(static_cast<long>(lines_starting(level1.err, "experiment: ").size()), used);
  EXPECT_TRUE(lines_starting(level1.err, "target-runner: ").empty());
  const CliResult level2 = run_cli(synthetic_race(200, 2, 2, {"--debug-level", "2"}));
  ASSERT_EQ(level2.status, 0) << level2.err;
  EXPECT_EQ(static_cast<long>(lines_starting(level2.err, "target-runner: ").size()), used);
  const CliResult given =
      run_cli(synthetic_race(200, 2, 2, {"--debug-level", "2", "--log-level", "info"}));
  ASSERT_EQ(given.status, 0) << given.err;
  EXPECT_TRUE(lines_starting(given.err, "experiment: ").empty()) << given.err;
  EXPECT_EQ(given.out, trace.out);

  RunOptions env;
  env.env = {{"AUTOMODE_LOG_LEVEL", "debug"}};
  const CliResult from_env = run_program(AUTOMODE_BINARY, synthetic_race(200, 2, 2), env);
  ASSERT_EQ(from_env.status, 0) << from_env.err;
  EXPECT_EQ(static_cast<long>(lines_starting(from_env.err, "experiment: ").size()), used);
  env.env = {{"AUTOMODE_LOG_LEVEL", "error"}};
  const CliResult quiet = run_program(AUTOMODE_BINARY, synthetic_race(200, 2, 2), env);
  ASSERT_EQ(quiet.status, 0) << quiet.err;
  EXPECT_EQ(quiet.err, "");
  EXPECT_EQ(quiet.out, trace.out);
}

TEST(RaceCli, BadLogLevelsAreOneLineErrors) {
  EXPECT_TRUE(is_one_line_error(
      run_cli({"race", "--scenario", kScenario, "--log-level", "loud"}),
      "automode: race: --log-level: unknown log level \"loud\" (error, warn, info, debug or "
      "trace)"));
  EXPECT_TRUE(is_one_line_error(run_cli({"race", "--scenario", kScenario, "--log-level", ""}),
                                "automode: race: --log-level: empty level"));
  EXPECT_TRUE(
      is_one_line_error(run_cli({"race", "--scenario", kScenario, "--log-level"}), "--log-level"));
  RunOptions env;
  env.env = {{"AUTOMODE_LOG_LEVEL", "Info"}};
  EXPECT_TRUE(is_one_line_error(
      run_program(AUTOMODE_BINARY, {"grammar"}, env),
      "automode: AUTOMODE_LOG_LEVEL: unknown log level \"Info\" (error, warn, info, debug or "
      "trace)"));
}

// ---------------------------------------------------------------------------------------------
// targetRunnerLauncher and aclib (docs/target-runners.md).

// The part of the output before the command lines: the final table of the elites' values.
std::string final_table(const std::string& out) {
  return out.substr(0, out.find("# Best configurations as commandlines"));
}

TEST(RaceCli, LauncherRunsTheTargetRunnerWithTheSameResult) {
  const CliResult plain = run_cli(synthetic_race(200, 6, 2));
  ASSERT_EQ(plain.status, 0) << plain.err;
  const std::string launcher = temp_path("launcher");
  {
    std::ofstream(launcher) << "#!/bin/bash\necho \"$@\" >> \"" << launcher
                            << ".calls\"\nshift\nexec \"$@\"\n";
  }
  std::filesystem::permissions(launcher, std::filesystem::perms::owner_all);
  const CliResult launched = run_cli(
      synthetic_race(200, 6, 2,
                     {"--target-runner-launcher", launcher, "--target-runner-args",
                      "--through {targetRunner} {targetRunnerArgs}", "--log-level", "trace"}));
  ASSERT_EQ(launched.status, 0) << launched.err;
  EXPECT_EQ(launched.out, plain.out);
  const std::vector<std::string> calls = lines_of(read_all(launcher + ".calls"));
  EXPECT_EQ(static_cast<long>(calls.size()), experiments_used(launched.err));
  ASSERT_FALSE(calls.empty());
  EXPECT_EQ(calls[0].rfind("--through " + kSynthetic + "/target-runner ", 0), 0u) << calls[0];
  EXPECT_EQ(lines_starting(launched.err, "target-runner: " + launcher + " --through ").size(),
            calls.size());
  // Both placeholders are required, as irace requires them.
  EXPECT_TRUE(is_one_line_error(
      run_cli(synthetic_race(
          200, 6, 2,
          {"--target-runner-launcher", launcher, "--target-runner-args", "{targetRunner}"})),
      "targetRunnerLauncherArgs '{targetRunner}' must contain '{targetRunnerArgs}'"));
}

TEST(RaceCli, AclibRaceIsTheSyntheticRaceWith15Digits) {
  const std::vector<std::string> limits = {"--max-experiments", "200", "--seed", "8",
                                           "--parallel",        "2"};
  std::vector<std::string> args = synthetic_race(200, 8, 2, {"--digits", "15"});
  const CliResult plain = run_cli(args);
  ASSERT_EQ(plain.status, 0) << plain.err;
  args = {"race", "--scenario",
          std::string(AUTOMODE_SOURCE_DIR) + "/tests/data/race/aclib/scenario.txt"};
  args.insert(args.end(), limits.begin(), limits.end());
  const std::string journal = test_dir().file("aclib.jsonl");
  args.insert(args.end(), {"--journal", journal});
  const CliResult aclib = run_cli(args);
  ASSERT_EQ(aclib.status, 0) << aclib.err;
  EXPECT_EQ(final_table(aclib.out), final_table(plain.out));
  // The runner's "runtime" reaches the journal as the time.
  const std::string text = read_all(journal);
  EXPECT_NE(text.find("\"time\":0.5"), std::string::npos) << text.substr(0, 400);
}

// irace's --only-test: the file's configurations (IDs 1, 2, ... in file order, forbidden ones
// dropped with a warning) once on every test instance, irace's report on stdout, no race.
TEST(RaceCli, OnlyTestRunsTheFilesConfigurationsOnTheTestInstances) {
  const std::string calls = temp_path("only-test-calls.txt");
  const std::string runner = temp_path("only-test-runner.sh");
  std::ofstream(runner) << "#!/bin/sh\necho \"$@\" >> " << calls << "\nexec " << kSynthetic
                        << "/target-runner \"$@\"\n";
  std::filesystem::permissions(runner, std::filesystem::perms::owner_all);
  const std::string tests = temp_path("only-test-instances.txt");
  std::ofstream(tests) << "t1\nt2\n";
  const std::string forbidden = temp_path("only-test-forbidden.txt");
  std::ofstream(forbidden) << "x > 4\n";
  const std::string scenario = synthetic_scenario_file(
      "only-test", runner,
      "testInstancesFile = \"" + tests + "\"\nforbiddenFile = \"" + forbidden + "\"\n");
  const std::string file = temp_path("only-test-configurations.txt");
  std::ofstream(file) << "x y algo z\n1 -2 c 0.1\n4.5 0 a NA\n-1 1 b NA\n";
  const CliResult r = run_cli({"race", "--scenario", scenario, "--seed", "5", "--only-test", file});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.err, "automode race: warning: " + file + ":3: forbidden configuration dropped\n");
  const std::vector<std::string> out = lines_of(r.out);
  ASSERT_EQ(out.size(), 1u + 3u + 1u + 3u + 1u) << r.out;
  EXPECT_EQ(out[0], "# Testing configurations (in the order given as input): ");
  EXPECT_EQ(words(out[1]), (std::vector<std::string>{"x", "y", "algo", "z"}));
  EXPECT_EQ(words(out[2]), (std::vector<std::string>{"1", "1", "-2", "c", "0.1"}));
  EXPECT_EQ(words(out[3]), (std::vector<std::string>{"3", "-1", "1", "b", "NA"}));
  EXPECT_EQ(out[4],
            "# Testing results (column number is configuration ID in no particular order):");
  EXPECT_EQ(words(out[5]), (std::vector<std::string>{"1", "3"}));
  EXPECT_EQ(out.back(), "# Finished testing");

  // Every call once: IDs 1 and 3 on "1t" and "2t", one seed per instance; the matrix holds the
  // costs the target-runner prints for them.
  const std::vector<std::string> made = lines_of(read_all(calls));
  ASSERT_EQ(made.size(), 4u);
  std::map<std::string, std::string> seed_of;  // "1t" -> seed
  std::map<std::pair<std::string, std::string>, double> cost;
  for (const std::string& call : made) {
    const std::vector<std::string> w = words(call);
    ASSERT_GE(w.size(), 4u);
    EXPECT_TRUE(seed_of.emplace(w[1], w[2]).second || seed_of[w[1]] == w[2]) << call;
    const CliResult c = run_program(kSynthetic + "/target-runner", w);
    ASSERT_EQ(c.status, 0) << c.err;
    cost[{w[1], w[0]}] = std::stod(c.out);
  }
  EXPECT_EQ(seed_of.size(), 2u);
  EXPECT_NE(seed_of["1t"], seed_of["2t"]);
  for (int i = 0; i < 2; ++i) {
    const std::vector<std::string> row = words(out[6 + static_cast<std::size_t>(i)]);
    const std::string iid = std::to_string(i + 1) + "t";
    ASSERT_EQ(row.size(), 3u) << out[6 + static_cast<std::size_t>(i)];
    EXPECT_EQ(row[0], iid);
    for (int j = 0; j < 2; ++j) {
      const double expected = cost.at({iid, j == 0 ? "1" : "3"});
      EXPECT_NEAR(std::stod(row[1 + static_cast<std::size_t>(j)]), expected,
                  1e-6 * std::abs(expected))
          << out[6 + static_cast<std::size_t>(i)];
    }
  }
  // Same seed, same test: the instances' seeds come from the race seed.
  std::remove(calls.c_str());
  const CliResult again =
      run_cli({"race", "--scenario", scenario, "--seed", "5", "--only-test", file});
  EXPECT_EQ(again.out, r.out);

  EXPECT_TRUE(is_one_line_error(
      run_cli({"race", "--scenario", synthetic_scenario_file("only-test-none", runner, ""),
               "--only-test", file}),
      "race: --only-test " + file + ": the scenario has no test instances"));
  EXPECT_TRUE(is_one_line_error(
      run_cli({"race", "--scenario", scenario, "--only-test", file, "--journal",
               temp_path("only-test.jsonl")}),
      "race: --only-test runs no race: give it without --journal, --resume and --summary"));
  EXPECT_TRUE(is_one_line_error(
      run_cli({"race", "--scenario", scenario, "--only-test", file, "--irace-output"}),
      "race: --irace-output lays out a race's output, and --only-test runs no race: give it "
      "without --irace-output"));
  EXPECT_TRUE(
      is_one_line_error(run_cli({"race", "--scenario", scenario, "--only-test", file, "--check"}),
                        "race: give --check or --only-test, not both"));
  EXPECT_TRUE(is_one_line_error(
      run_cli({"race", "--scenario", scenario, "--only-test", temp_path("absent.txt")}),
      "absent.txt"));
  const std::string all_forbidden = temp_path("only-test-forbidden-rows.txt");
  std::ofstream(all_forbidden) << "x y algo z\n4.5 0 a NA\n";
  const CliResult none = run_cli({"race", "--scenario", scenario, "--only-test", all_forbidden});
  EXPECT_EQ(none.status, 1);
  EXPECT_NE(none.err.find("race: --only-test " + all_forbidden + ": no configuration to test"),
            std::string::npos)
      << none.err;
}

// irace's --init: a scenario ready to run in the current folder, existing files kept; the
// race it sets up runs with automode (builtin and process evaluators) from that folder alone.
TEST(RaceCli, InitWritesAScenarioThatRunsHere) {
  const std::string dir = test_dir().file("init");
  std::filesystem::create_directories(dir);
  RunOptions here;
  here.cwd = dir;
  const CliResult init = run_program(AUTOMODE_BINARY, {"race", "--init"}, here);
  ASSERT_EQ(init.status, 0) << init.err;
  EXPECT_EQ(init.out, "");
  ASSERT_FALSE(lines_of(init.err).empty());
  EXPECT_EQ(lines_of(init.err)[0],
            "race --init: wrote scenario.txt, parameters.txt, instances.txt, aggregation.toml, "
            "target-runner in .");
  for (const char* name :
       {"scenario.txt", "parameters.txt", "instances.txt", "aggregation.toml", "target-runner"})
    EXPECT_TRUE(std::filesystem::is_regular_file(dir + "/" + name)) << name;
  EXPECT_EQ(::access((dir + "/target-runner").c_str(), X_OK), 0);
  EXPECT_EQ(read_all(dir + "/parameters.txt"), run_cli({"grammar"}).out);
  EXPECT_EQ(
      read_all(dir + "/aggregation.toml"),
      read_all(std::string(AUTOMODE_SOURCE_DIR) + "/irace_scenarios/missions/aggregation.toml"));

  // The race reads ./scenario.txt; the process evaluator calls ./target-runner, which runs
  // this binary: both give the same elites. The mission cut to 20 s: its length is not what
  // this checks (tests/data/race/README.md, short-aggregation).
  {
    std::string mission = read_all(dir + "/aggregation.toml");
    const std::size_t at = mission.find("duration = 250.0");
    ASSERT_NE(at, std::string::npos) << mission;
    mission.replace(at, 16, "duration = 20.0");
    std::ofstream(dir + "/aggregation.toml") << mission;
  }
  const CliResult builtin = run_program(
      AUTOMODE_BINARY, {"race", "--max-experiments", "60", "--seed", "2", "--parallel", "2"}, here);
  ASSERT_EQ(builtin.status, 0) << builtin.err;
  const CliResult process = run_program(AUTOMODE_BINARY,
                                        {"race", "--max-experiments", "60", "--seed", "2",
                                         "--parallel", "2", "--evaluator", "process"},
                                        here);
  ASSERT_EQ(process.status, 0) << process.err;
  EXPECT_EQ(process.out, builtin.out);
  EXPECT_GT(best_pfsm(builtin.out).size(), 1u) << builtin.out;

  // A second --init keeps what is there, edits included.
  std::ofstream(dir + "/instances.txt") << "aggregation.toml\naggregation.toml\n";
  std::filesystem::remove(dir + "/parameters.txt");
  const CliResult again = run_program(AUTOMODE_BINARY, {"race", "-i"}, here);
  ASSERT_EQ(again.status, 0) << again.err;
  ASSERT_FALSE(lines_of(again.err).empty());
  EXPECT_EQ(lines_of(again.err)[0],
            "race --init: wrote parameters.txt in .; kept scenario.txt, instances.txt, "
            "aggregation.toml, target-runner (already there)");
  EXPECT_EQ(read_all(dir + "/instances.txt"), "aggregation.toml\naggregation.toml\n");
  // A name taken by a folder is an error, not a kept file.
  std::filesystem::remove(dir + "/parameters.txt");
  std::filesystem::create_directory(dir + "/parameters.txt");
  EXPECT_TRUE(is_one_line_error(run_program(AUTOMODE_BINARY, {"race", "--init"}, here),
                                "race --init: ./parameters.txt is a directory, not a file"));
  // The target-runner falls back to automode on PATH when the binary it names is gone.
  const std::string script = read_all(dir + "/target-runner");
  EXPECT_NE(script.find("command -v automode"), std::string::npos) << script;
  const CliResult syntax = run_program("/bin/sh", {"-n", dir + "/target-runner"});
  EXPECT_EQ(syntax.status, 0) << syntax.err;
}

// The debug level's line per experiment does not hold results back: the journal still gets
// each experiment as it finishes, so an interrupted step loses none that finished.
TEST(RaceCli, DebugLevelStillJournalsEachExperimentAsItFinishes) {
  const long after = 30;
  const std::string journal = temp_path("debug-interrupted.jsonl");
  std::remove(journal.c_str());
  Interruption stopped;
  ASSERT_NO_FATAL_FAILURE(interrupt_blocked_race(
      small_race(240, 5, 2, {"--journal", journal, "--log-level", "debug"}), journal,
      kAggregationRunner, after, {{"AUTOMODE_BIN", AUTOMODE_BINARY}}, &stopped));
  ASSERT_TRUE(WIFEXITED(stopped.wstatus)) << stopped.err;
  EXPECT_EQ(WEXITSTATUS(stopped.wstatus), 130) << stopped.err;
  EXPECT_EQ(journaled_experiments(stopped.journal), after);
  EXPECT_EQ(static_cast<long>(lines_starting(stopped.err, "experiment: configuration ").size()),
            after)
      << stopped.err;
  EXPECT_NE(stopped.err.find("; 30 finished experiments are in " + journal), std::string::npos)
      << stopped.err;
  std::remove(journal.c_str());
}

// With the builtin evaluator no target-runner is called: a launcher or aclib is said to have no
// effect, and the race runs.
TEST(RaceCli, LauncherAndAclibWithTheBuiltinEvaluatorAreNamed) {
  const CliResult r = run_cli({"race", "--scenario", kScenario, "--max-experiments", "60", "--seed",
                               "3", "--target-runner-launcher", "/bin/sh"});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.err.find("automode race: warning: targetRunnerLauncher and aclib change how the "
                       "target-runner is called; the builtin evaluator calls none"),
            std::string::npos)
      << r.err;
}

// Ctrl-C during --only-test: the running calls are killed, and the exit status is the signal's.
TEST(RaceCli, InterruptedOnlyTestExitsWithTheSignalsStatus) {
  const std::string marker = temp_path("only-test-started");
  const std::string runner = temp_path("only-test-sleeper.sh");
  std::ofstream(runner) << "#!/bin/sh\necho started >> " << marker << "\nexec sleep 600\n";
  std::filesystem::permissions(runner, std::filesystem::perms::owner_all);
  const std::string tests = temp_path("only-test-sleeper-instances.txt");
  std::ofstream(tests) << "t1\n";
  const std::string scenario = synthetic_scenario_file("only-test-sleeper", runner,
                                                       "testInstancesFile = \"" + tests + "\"\n");
  const std::string file = temp_path("only-test-sleeper-configurations.txt");
  std::ofstream(file) << "x y algo z\n1 -2 c 0.1\n";
  const std::string err = temp_path("only-test-sleeper.err");
  const pid_t pid =
      start_cli({"race", "--scenario", scenario, "--seed", "1", "--only-test", file}, err);
  ASSERT_GT(pid, 0);
  int wstatus = 0;
  ASSERT_TRUE(wait_while_running(
      pid, [&] { return !read_all(marker).empty(); }, &wstatus))
      << read_all(err);
  ::kill(pid, SIGINT);
  ASSERT_EQ(waitpid(pid, &wstatus, 0), pid);
  ASSERT_TRUE(WIFEXITED(wstatus)) << read_all(err);
  EXPECT_EQ(WEXITSTATUS(wstatus), 130) << read_all(err);
  const std::vector<std::string> lines = lines_of(read_all(err));
  ASSERT_FALSE(lines.empty());
  EXPECT_EQ(lines.back().rfind("automode race: SIGINT received: ", 0), 0u) << lines.back();
  EXPECT_NE(lines.back().find("; --only-test runs no race: nothing to resume"), std::string::npos)
      << lines.back();
}

// A target-runner that keeps the synthetic runner's cost in execDir and prints nothing, and a
// targetEvaluator that prints the kept cost and logs its arguments: the race they make is the
// plain synthetic race, experiment for experiment.
struct SplitRunner {
  std::string dir = temp_path("split");
  std::string runner = dir + "/runner";
  std::string evaluator = dir + "/evaluator";
  std::string calls = dir + "/evaluator.calls";
  SplitRunner() {
    std::filesystem::create_directories(dir + "/exec");
    std::ofstream(dir + "/tests.txt") << "t1\nt2\n";
    std::ofstream(runner) << "#!/bin/bash\nset -e\n"
                          << kSynthetic << "/target-runner \"$@\" > \"cost.$1.$2.$3\"\n";
    std::ofstream(evaluator) << "#!/bin/bash\necho \"$@\" >> \"" << calls
                             << "\"\ncat \"cost.$1.$2.$3\"\n";
    for (const std::string& f : {runner, evaluator})
      std::filesystem::permissions(f, std::filesystem::perms::owner_all);
  }
  std::vector<std::string> flags(bool split) const {
    std::vector<std::string> f = {"--exec-dir", dir + "/exec", "--evaluator", "process"};
    if (split) f.insert(f.end(), {"--target-runner", runner, "--target-evaluator", evaluator});
    return f;
  }
};

// "# Journal J: A experiments answered from the journal, R run..." as {A, R} ({-1, -1} if absent).
std::pair<long, long> journal_counts(const std::string& err) {
  const std::string key = " experiments answered from the journal, ";
  const std::size_t at = err.find(key);
  if (at == std::string::npos) return {-1, -1};
  const std::size_t start = err.rfind(' ', at - 1) + 1;
  return {std::strtol(err.c_str() + start, nullptr, 10),
          std::strtol(err.c_str() + at + key.size(), nullptr, 10)};
}

// A targetEvaluator race journals every score with the iteration and step that gave it
// (docs/journals.md): resumed from its whole journal it runs nothing, neither the runner nor
// the evaluator, and ends as it did; cut after 40 experiments (what a kill leaves) and resumed,
// it ends the same way again, running only what the journal lacks (a step held in part runs
// again whole): the experiments answered and run add up to the budget used.
TEST(RaceCli, TargetEvaluatorRaceResumesFromItsJournal) {
  const SplitRunner split;
  const std::string journal = split.dir + "/j.jsonl";
  std::vector<std::string> args = split.flags(true);
  args.insert(args.end(), {"--journal", journal, "--log-level", "trace"});
  const CliResult whole = run_cli(synthetic_race(240, 6, 1, args));
  ASSERT_EQ(whole.status, 0) << whole.err;
  const long used = experiments_used(whole.err);
  ASSERT_GT(used, 40);
  const std::string full = read_all(journal);
  std::vector<std::string> resume = split.flags(true);
  resume.insert(resume.end(), {"--resume", journal, "--log-level", "trace"});
  const std::string runner_line = "target-runner: " + split.runner + " ";
  const std::size_t calls = lines_of(read_all(split.calls)).size();
  const CliResult again = run_cli(synthetic_race(240, 6, 1, resume));
  ASSERT_EQ(again.status, 0) << again.err;
  EXPECT_EQ(again.out, whole.out);
  EXPECT_TRUE(lines_starting(again.err, runner_line).empty());
  EXPECT_EQ(lines_of(read_all(split.calls)).size(), calls);
  EXPECT_EQ(journal_counts(again.err), std::make_pair(used, 0L));
  EXPECT_EQ(read_all(journal), full);
  // Cut after 40 experiments.
  std::istringstream in(full);
  std::string kept, line;
  int experiments = 0;
  while (std::getline(in, line)) {
    const bool experiment = line.find("\"type\":\"experiment\"") != std::string::npos;
    if (experiment && experiments == 40) break;
    if (experiment) ++experiments;
    kept.append(line).append("\n");
  }
  std::ofstream(journal, std::ios::trunc) << kept;
  const CliResult resumed = run_cli(synthetic_race(240, 6, 1, resume));
  ASSERT_EQ(resumed.status, 0) << resumed.err;
  EXPECT_EQ(resumed.out, whole.out);
  EXPECT_EQ(experiments_used(resumed.err), used);
  const auto [answered, run] = journal_counts(resumed.err);
  EXPECT_EQ(answered + run, used);
  EXPECT_GT(answered, 0);
  EXPECT_LE(answered, 40);
  EXPECT_EQ(static_cast<long>(lines_starting(resumed.err, runner_line).size()), run);
}

// irace's targetEvaluator: the runner runs, the evaluator scores every alive configuration of
// each step again (N and the IDs of the step's configurations after the instance).
TEST(RaceCli, TargetEvaluatorScoresTheStepsAsTheRunnerWould) {
  const SplitRunner split;
  // With testing: the evaluator scores each test instance's configurations together.
  const std::vector<std::string> testing = {"--test-instances-file", split.dir + "/tests.txt",
                                            "--test-num-elites", "2"};
  std::vector<std::string> args = split.flags(false);
  args.insert(args.end(), testing.begin(), testing.end());
  const CliResult plain = run_cli(synthetic_race(240, 6, 2, args));
  ASSERT_EQ(plain.status, 0) << plain.err;
  ASSERT_NE(plain.out.find("# Testing results"), std::string::npos) << plain.out;
  args = split.flags(true);
  args.insert(args.end(), testing.begin(), testing.end());
  args.insert(args.end(), {"--log-level", "trace"});
  const CliResult scored = run_cli(synthetic_race(240, 6, 2, args));
  ASSERT_EQ(scored.status, 0) << scored.err;
  EXPECT_EQ(scored.out, plain.out);
  EXPECT_EQ(experiments_used(scored.err), experiments_used(plain.err));
  const std::vector<std::string> calls = lines_of(read_all(split.calls));
  const auto runs = lines_starting(scored.err, "target-runner: " + split.runner + " ");
  EXPECT_EQ(static_cast<long>(runs.size()), experiments_used(scored.err) + 4);  // + 2 x 2 tests
  EXPECT_EQ(lines_starting(scored.err, "target-evaluator: " + split.evaluator + " ").size(),
            calls.size());
  // Elites are scored again on the instances where they have a result: more calls than runs.
  EXPECT_GT(calls.size(), runs.size());
  std::size_t test_calls = 0;
  for (const std::string& call : calls) {
    std::istringstream in(call);
    std::string id, iid, seed, instance;
    std::size_t n = 0;
    in >> id >> iid >> seed >> instance >> n;
    std::vector<std::string> ids;
    for (std::string w; in >> w;) ids.push_back(w);
    EXPECT_EQ(ids.size(), n) << call;
    EXPECT_NE(std::find(ids.begin(), ids.end(), id), ids.end()) << call;
    if (iid.back() == 't') {
      ++test_calls;
      EXPECT_EQ(n, 2u) << call;  // the two tested elites, per test instance
    }
  }
  EXPECT_EQ(test_calls, 4u);
  // irace's --check runs the evaluator after the runner too.
  std::vector<std::string> check = split.flags(true);
  check.push_back("--check");
  std::vector<std::string> plain_check = split.flags(false);
  plain_check.push_back("--check");
  const CliResult checked = run_cli(synthetic_race(240, 6, 1, check));
  ASSERT_EQ(checked.status, 0) << checked.err;
  EXPECT_EQ(checked.out, run_cli(synthetic_race(240, 6, 1, plain_check)).out);
  // The builtin evaluator runs no programs.
  // A runner that prints a cost and a time is refused, as irace refuses it (one number would
  // be its time).
  const std::string costly_runner = split.dir + "/costly";
  std::ofstream(costly_runner) << "#!/bin/bash\necho 1 2\n";
  std::filesystem::permissions(costly_runner, std::filesystem::perms::owner_all);
  const CliResult costly = run_cli(
      synthetic_race(240, 6, 1,
                     {"--exec-dir", split.dir + "/exec", "--evaluator", "process",
                      "--target-runner", costly_runner, "--target-evaluator", split.evaluator}));
  EXPECT_EQ(costly.status, 1);
  EXPECT_NE(costly.err.find("output should be nothing or one number (the time: a "
                            "targetEvaluator prints the cost)"),
            std::string::npos)
      << costly.err;
}

// A run that printed its plan (and, with `debug_lines`, its experiments' debug lines), then
// failed with one error line holding `needle`: the time-budget errors come after the
// estimation has run.
::testing::AssertionResult ends_with_error(const CliResult& r, const std::string& needle,
                                           bool debug_lines = false) {
  const std::vector<std::string> lines = lines_of(r.err);
  if (r.status != 1) return ::testing::AssertionFailure() << "status " << r.status;
  if (lines.empty() || lines.back().find(needle) == std::string::npos)
    return ::testing::AssertionFailure() << "last line is not the error: " << r.err;
  for (std::size_t k = 0; k + 1 < lines.size(); ++k)
    if (lines[k].rfind("# ", 0) != 0 && !(debug_lines && lines[k].rfind("experiment: ", 0) == 0))
      return ::testing::AssertionFailure() << "not a plan line: " << lines[k];
  return ::testing::AssertionSuccess();
}

// The r-values.tsv of an R comparison (columns case, key, value): case -> key -> value.
std::map<std::string, std::map<std::string, std::string>> read_r_values(const std::string& path) {
  std::map<std::string, std::map<std::string, std::string>> values;
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);  // header
  while (std::getline(in, line)) {
    const std::size_t a = line.find('\t'), b = line.find('\t', a + 1);
    values[line.substr(0, a)][line.substr(a + 1, b - a - 1)] = line.substr(b + 1);
  }
  return values;
}

// A cases.tsv scenario column: "\n" in it is a newline.
std::string unescape_newlines(std::string_view text) {
  std::string out;
  for (std::size_t k = 0; k < text.size(); ++k) {
    if (text[k] == '\\' && k + 1 < text.size() && text[k + 1] == 'n') {
      out.push_back('\n');
      ++k;
    } else {
      out.push_back(text[k]);
    }
  }
  return out;
}

// The rows of a two-column cases.tsv (case, scenario) after its header: each case's name and
// its scenario lines.
std::vector<std::pair<std::string, std::string>> read_cases(const std::string& path) {
  std::vector<std::pair<std::string, std::string>> cases;
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);  // header
  while (std::getline(in, line)) {
    const std::size_t a = line.find('\t');
    cases.emplace_back(line.substr(0, a), unescape_newlines(std::string_view(line).substr(a + 1)));
  }
  return cases;
}

// irace's time budgets (docs/race.md, "Time budgets") against R irace 3.5: every case of
// tests/data/race/maxtime/cases.tsv (a target whose runs cost 1 and take a fixed time, so
// the counts follow from the arithmetic alone) gives the time estimation, each iteration's
// header values, the final state and the stop reason that tests/data/race/maxtime/make.R
// recorded from R in r-values.tsv (numbers as R's cat prints them, 7 significant digits).
TEST(RaceCli, TimeBudgetsAsIrace) {
  const std::string data = std::string(AUTOMODE_SOURCE_DIR) + "/tests/data/race/maxtime";
  const auto r_values = read_r_values(data + "/r-values.tsv");
  std::ifstream cases(data + "/cases.tsv");
  std::string line;
  std::getline(cases, line);  // header
  int n_cases = 0;
  const auto r_number = [](double v) { return fmt::format("{:.7g}", v); };
  while (std::getline(cases, line)) {
    ++n_cases;
    const std::size_t a = line.find('\t'), b = line.find('\t', a + 1);
    const std::string name = line.substr(0, a), run_time = line.substr(a + 1, b - a - 1);
    const std::string options = unescape_newlines(std::string_view(line).substr(b + 1));
    SCOPED_TRACE(name);
    const std::string dir = temp_path("maxtime-" + name);
    std::filesystem::create_directories(dir);
    {
      std::ofstream instances(dir + "/instances.txt");
      for (char c = 'a'; c <= 'g'; ++c) instances << c << ':' << run_time << '\n';
      std::ofstream(dir + "/scenario.txt")
          << "targetRunner = \"" << data << "/target-runner\"\nparameterFile = \"" << data
          << "/parameters.txt\"\ntrainInstancesFile = \"instances.txt\"\n"
          << "trainInstancesDir = \"\"\nseed = 1\n"
          << options << "\n";
    }
    const std::map<std::string, std::string>& r = r_values.at(name);
    const CliResult run = run_cli({"race", "--scenario", dir + "/scenario.txt", "--evaluator",
                                   "process", "--summary", dir + "/summary.json"});
    if (r.count("error")) {
      // R: "... estimated time per run (1) irace will require a value of 'maxTime' of at
      // least '34'."; the same bound and time here.
      const std::string& message = r.at("error");
      const std::string bound = message.substr(message.find("per run (") + 9);
      const std::string least = message.substr(message.find("at least '") + 10);
      EXPECT_TRUE(ends_with_error(
          run, fmt::format("Insufficient budget: with the current settings and estimated time "
                           "per run ({}) the race requires maxTime of at least {}",
                           bound.substr(0, bound.find(')')), least.substr(0, least.find('\'')))))
          << run.err;
      continue;
    }
    ASSERT_EQ(run.status, 0) << run.err;
    const nlohmann::json j = nlohmann::json::parse(read_all(dir + "/summary.json"));
    const nlohmann::json& e = j.at("estimation");
    EXPECT_EQ(r_number(e.at("bound_estimate")), r.at("est_bound"));
    EXPECT_EQ(std::to_string(e.at("configurations").get<long>()), r.at("est_configurations"));
    EXPECT_EQ(std::to_string(e.at("instances").get<long>()), r.at("est_instances"));
    EXPECT_EQ(r_number(e.at("time_used")), r.at("est_time_used"));
    EXPECT_EQ(std::to_string(e.at("remaining").get<long>()), r.at("est_remaining"));
    // Iteration j starts from what iteration j - 1 (or the estimation) left.
    const nlohmann::json& iterations = j.at("iterations");
    long used = e.at("experiments"), remaining = e.at("remaining");
    double time_used = e.at("time_used"), bound = e.at("bound_estimate");
    std::size_t n_r = 0;
    while (r.count(fmt::format("iter{}_currentBudget", n_r + 1))) ++n_r;
    ASSERT_EQ(iterations.size(), n_r);
    for (std::size_t k = 0; k < iterations.size(); ++k) {
      const auto key = [&](const char* what) { return fmt::format("iter{}_{}", k + 1, what); };
      const nlohmann::json& it = iterations[k];
      EXPECT_EQ(std::to_string(used), r.at(key("experimentsUsedSoFar"))) << k;
      EXPECT_EQ(r_number(time_used), r.at(key("timeUsed"))) << k;
      EXPECT_EQ(r_number(bound), r.at(key("boundEstimate"))) << k;
      EXPECT_EQ(std::to_string(remaining), r.at(key("remainingBudget"))) << k;
      EXPECT_EQ(std::to_string(it.at("budget").get<long>()), r.at(key("currentBudget"))) << k;
      EXPECT_EQ(std::to_string(it.at("configurations").get<long>()), r.at(key("nbConfigurations")))
          << k;
      used = it.at("experiments_used");
      time_used = it.at("time_used");
      bound = it.at("bound_estimate");
      remaining = it.at("remaining");
    }
    EXPECT_EQ(std::to_string(iterations.size() + 1), r.at("final_indexIteration"));
    EXPECT_EQ(std::to_string(j.at("experiments").get<long>()), r.at("final_experimentsUsedSoFar"));
    EXPECT_EQ(r_number(time_used), r.at("final_timeUsed"));
    EXPECT_EQ(std::to_string(remaining), r.at("final_remainingBudget"));
    EXPECT_EQ(j.at("stop_reason").get<std::string>(), r.at("stop"));
    // irace's warning when the iterations had to be fewer than planned.
    EXPECT_EQ(run.err.find("the budget is too small for") != std::string::npos,
              r.at("fewer_iterations_warning") == "TRUE")
        << run.err;
    if (name != "fewer-iterations") continue;
    // A journal keeps the times: resuming replays the same estimation and budgets.
    const std::vector<std::string> race = {"race", "--scenario", dir + "/scenario.txt",
                                           "--evaluator", "process"};
    std::vector<std::string> journaled = race;
    journaled.insert(journaled.end(), {"--journal", dir + "/j.jsonl"});
    ASSERT_EQ(run_cli(journaled).status, 0);
    std::vector<std::string> resumed = race;
    resumed.insert(resumed.end(), {"--resume", dir + "/j.jsonl", "--summary", dir + "/r.json"});
    const CliResult again = run_cli(resumed);
    ASSERT_EQ(again.status, 0) << again.err;
    const nlohmann::json k = nlohmann::json::parse(read_all(dir + "/r.json"));
    EXPECT_EQ(k.at("estimation"), j.at("estimation"));
    EXPECT_EQ(k.at("iterations"), j.at("iterations"));
    EXPECT_EQ(k.at("run"), 0);
    EXPECT_EQ(k.at("from_journal"), j.at("experiments"));
  }
  EXPECT_GE(n_cases, 8);
}

// The builtin evaluator reports each run's CPU time under maxTime (every experiment's debug
// line has one); whether 2 s are enough for an iteration depends on the machine's speed, so
// either the race ends or the error names the maxTime it would need. F-Race mode needs
// maxExperiments.
TEST(RaceCli, TimeBudgetWithTheBuiltinEvaluator) {
  const CliResult timed =
      run_cli({"race", "--scenario", kScenario, "--mode", "irace", "--max-experiments", "0",
               "--max-time", "2", "--log-level", "debug"});
  const std::vector<std::string> experiments = lines_starting(timed.err, "experiment: ");
  ASSERT_GE(experiments.size(), 10u) << timed.err;  // the estimation: 2 configurations x 5
  for (const std::string& line : experiments) {
    const std::size_t at = line.find(", time ");
    ASSERT_NE(at, std::string::npos) << line;
    EXPECT_GT(std::stod(line.substr(at + 7)), 0.0) << line;
  }
  // A slow machine (or a sanitizer build) cannot race within 2 s: then the error, after the
  // estimation's debug lines.
  if (timed.status != 0)
    EXPECT_TRUE(ends_with_error(timed, ") the race requires maxTime of at least ", true));
  else
    EXPECT_NE(timed.err.find("# time estimation: "), std::string::npos) << timed.err;
  // Without maxTime the builtin evaluator reports no time (results do not depend on speed).
  const CliResult counted =
      run_cli({"race", "--scenario", kScenario, "--mode", "irace", "--max-experiments", "30",
               "--iterations", "1", "--min-survival", "1", "--log-level", "debug"});
  ASSERT_EQ(counted.status, 0) << counted.err;
  ASSERT_FALSE(lines_starting(counted.err, "experiment: ").empty());
  for (const std::string& line : lines_starting(counted.err, "experiment: "))
    EXPECT_EQ(line.find(", time "), std::string::npos) << line;
  EXPECT_TRUE(is_one_line_error(
      run_cli({"race", "--scenario", kScenario, "--mode", "frace", "--max-experiments", "0",
               "--max-time", "100"}),
      "F-Race mode needs maxExperiments (its candidates are a sixth of it), not maxTime"));
}

// --log-file (irace's logFile) writes R's .Rdata format (RIrace.LogFileIsReadByIracesFunctions
// loads it in R); a path that cannot be written is a one-line error.
TEST(RaceCli, LogFileIsAnRdataFile) {
  const std::string log = temp_path("race-log.Rdata");
  std::remove(log.c_str());
  const CliResult r = run_cli({"race", "--scenario", kScenario, "--max-experiments", "60", "--seed",
                               "3", "--log-file", log});
  ASSERT_EQ(r.status, 0) << r.err;
  const std::string text = read_all(log);
  EXPECT_EQ(text.substr(0, 7), "RDX2\nX\n");
  EXPECT_NE(text.find("iraceResults"), std::string::npos);
  EXPECT_NE(text.find("allConfigurations"), std::string::npos);
  EXPECT_TRUE(is_one_line_error(run_cli({"race", "--scenario", kScenario, "--max-experiments", "60",
                                         "--seed", "3", "-l", "/no/such/dir/x.Rdata"}),
                                "race: logFile (--log-file) /no/such/dir/x.Rdata: cannot write"));
}

// A fresh folder holding tests/data/race/capping's scenario (as make.R writes it for R) plus
// `options`, with instances 1..20 and itself as execDir; returns its path.
std::string capping_scenario(const std::string& name, const std::string& options) {
  const std::string data = std::string(AUTOMODE_SOURCE_DIR) + "/tests/data/race/capping";
  const std::string dir = temp_path(name);
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  std::ofstream instances(dir + "/instances.txt");
  for (int i = 1; i <= 20; ++i) instances << i << '\n';
  std::ofstream(dir + "/scenario.txt")
      << "targetRunner = \"" << data << "/target-runner\"\nparameterFile = \"" << data
      << "/parameters.txt\"\ntrainInstancesFile = \"instances.txt\"\n"
      << "trainInstancesDir = \"\"\nexecDir = \"" << dir << "\"\nseed = 1\n"
      << "maxExperiments = 300\nnbIterations = 3\ndeterministic = 1\nsampleInstances = 0\n"
      << "softRestart = 0\ncapping = 1\n"
      << options << "\n";
  return dir;
}

// Capping as irace 3.5 caps (docs/race.md, "Capping"): tests/data/race/capping's cases race a
// runtime-minimising toy whose run times depend on the configuration ID and the instance only,
// deterministic on 20 instances in file order, so that R's random numbers cannot matter. Every
// call of the target-runner, with the BOUND it gets as text, is the one R irace made (in the same
// order), and so are the experiments used, each iteration's elites and the race table's markers
// (c: discarded by capping alone) and last columns (rho, KenW, Qvar). Values from
// tests/data/race/capping/make.R.
TEST(RaceCli, CappingAsIrace) {
  const std::string data = std::string(AUTOMODE_SOURCE_DIR) + "/tests/data/race/capping";
  const auto r_values = read_r_values(data + "/r-values.tsv");
  int n_cases = 0;
  for (const auto& [name, options] : read_cases(data + "/cases.tsv")) {
    ++n_cases;
    SCOPED_TRACE(name);
    const std::string dir = capping_scenario("capping-" + name, options);
    const CliResult run = run_cli({"race", "--scenario", dir + "/scenario.txt", "--evaluator",
                                   "process", "--verbose", "--summary", dir + "/summary.json"});
    ASSERT_EQ(run.status, 0) << run.err;
    EXPECT_EQ(read_all(dir + "/calls.txt"), read_all(data + "/r-calls/" + name + ".txt"));
    const std::map<std::string, std::string>& r = r_values.at(name);
    const nlohmann::json j = nlohmann::json::parse(read_all(dir + "/summary.json"));
    EXPECT_EQ(std::to_string(j.at("experiments").get<long>()), r.at("experiments"));
    const nlohmann::json& iterations = j.at("iterations");
    ASSERT_EQ(iterations.size(), 3u);
    for (std::size_t k = 0; k < iterations.size(); ++k) {
      std::vector<int> ids;
      for (const auto& id : iterations[k].at("elites")) ids.push_back(id.get<int>());
      const std::string elites = fmt::format("{}", fmt::join(ids, " "));
      EXPECT_EQ(elites, r.at(fmt::format("elites{}", k + 1))) << k;
    }
    // The markers of the verbose table ("|  1|    3|c|..."), a space before each race (the
    // marker of R's header row), and its last three columns (rho, KenW, Qvar), R's header
    // before each race.
    std::string markers, concordance;
    std::string iteration;
    for (const std::string& row : lines_starting(run.err, "|")) {
      const std::string it = row.substr(1, row.find('|', 1) - 1);
      const std::string last = row.substr(0, row.size() - 1);  // without the final '|'
      std::size_t at = last.size();
      for (int k = 0; k < 3; ++k) at = last.rfind('|', at - 1);
      if (it != iteration) {
        markers += ' ';
        if (!concordance.empty()) concordance.append(";");
        concordance.append("  rho|KenW|  Qvar");
      }
      iteration = it;
      markers += row.at(row.find('|', row.find('|', 1) + 1) + 1);
      concordance.append(";").append(last, at + 1);
    }
    EXPECT_EQ(markers, r.at("markers"));
    EXPECT_EQ(concordance, r.at("concordance"));
  }
  EXPECT_GE(n_cases, 7);
}

// One case of tests/data/race/irace-output, in its own folder, as make.R writes it.
std::string irace_output_scenario(const std::string& name, const std::string& options) {
  const std::string data = std::string(AUTOMODE_SOURCE_DIR) + "/tests/data/race/irace-output";
  const std::string dir = temp_path("irace-output-" + name);
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  std::ofstream instances(dir + "/instances.txt");
  for (int i = 1; i <= 20; ++i) instances << i << '\n';
  std::filesystem::copy_file(data + "/configurations.txt", dir + "/configurations.txt");
  std::ofstream(dir + "/scenario.txt")
      << "targetRunner = \"" << data << "/target-runner\"\nparameterFile = \""
      << AUTOMODE_SOURCE_DIR << "/tests/data/race/capping/parameters.txt\"\n"
      << "trainInstancesFile = \"instances.txt\"\ntrainInstancesDir = \"\"\nexecDir = \"" << dir
      << "\"\nseed = 1\nlogFile = \"\"\nmaxExperiments = 300\ndeterministic = 1\n"
      << "sampleInstances = 0\nsoftRestart = 0\n"
      << options << "\n";
  return dir;
}

// irace's standard output with what its random numbers, its clock and its machine decide
// taken out: dates, the race table's wall-clock column and the CPU-time line's numbers; in the
// tables of configurations (and their command lines), which hold sampled values and parents,
// only the row names (configuration IDs) and the column names stay.
std::vector<std::string> irace_output_layout(const std::string& text) {
  static const std::regex date(R"(^# \d{4}-\d\d-\d\d \d\d:\d\d:\d\d [A-Z]+: )");
  static const std::regex wall_time(R"(\|\d\d:\d\d:\d\d\|)");
  static const std::regex cpu(
      R"(^# Total CPU user time: [0-9.e+-]+, CPU sys time: [0-9.e+-]+, Wall-clock time: [0-9.e+-]+$)");
  std::vector<std::string> out;
  int table = 0;  // lines of a table of configurations still to come (-1: up to the next '#')
  for (std::string line : lines_of(text)) {
    line = std::regex_replace(line, date, "# DATE: ");
    line = std::regex_replace(line, wall_time, "|TIME|");
    if (std::regex_match(line, cpu))
      line = "# Total CPU user time: U, CPU sys time: S, Wall-clock time: W";
    if (table == -1 && (line.empty() || line[0] == '#')) table = 0;
    if (table != 0) {
      std::istringstream words(line);
      std::string first, names;
      words >> first;
      if (line[0] == ' ') {  // a header: the column names
        names = first;
        for (std::string w; words >> w;) names += " " + w;
        line = "(columns) " + names;
      } else {
        line = "(row) " + first;
      }
      if (table > 0) --table;
    }
    out.push_back(line);
    if (line == "Description of the best-so-far configuration:") table = 2;
    if (line.find("(first number is the configuration ID") != std::string::npos) table = -1;
  }
  return out;
}

// --irace-output: stdout laid out line by line as R irace 3.5's (its banner aside) on the
// cases of tests/data/race/irace-output (capping, Friedman, a non-elitist t-test race, a
// configurations file, an iteration skipped for nbConfigurations, maxTime, post-selection;
// stops with and without "Stopped because"), whose toy target makes every row of the race tables
// independent of R's random numbers: the Initialization block, each iteration's header, the race
// tables with their footers, the elites, the stop block and the final sections. Values from
// tests/data/race/irace-output/make.R.
TEST(RaceCli, IraceOutputAsR) {
  const std::string data = std::string(AUTOMODE_SOURCE_DIR) + "/tests/data/race/irace-output";
  int n_cases = 0;
  for (const auto& [name, options] : read_cases(data + "/cases.tsv")) {
    ++n_cases;
    SCOPED_TRACE(name);
    const std::string dir = irace_output_scenario(name, options);
    const CliResult run = run_cli({"race", "--scenario", dir + "/scenario.txt", "--irace-output"});
    ASSERT_EQ(run.status, 0) << run.err;
    std::string ours = run.out;
    for (std::size_t at; (at = ours.find(dir)) != std::string::npos;)
      ours.replace(at, dir.size(), "EXECDIR");
    const std::vector<std::string> got = irace_output_layout(ours);
    const std::vector<std::string> want =
        irace_output_layout(read_all(data + "/r-stdout/" + name + ".txt"));
    for (std::size_t k = 0; k < std::min(got.size(), want.size()); ++k)
      ASSERT_EQ(got[k], want[k]) << "line " << k + 1;
    EXPECT_EQ(got.size(), want.size());
  }
  EXPECT_GE(n_cases, 8);
}

// A capped race resumed from a cut journal (what an interruption leaves) runs exactly the calls
// R irace made after those journaled, each with its BOUND: the replayed times make the same
// bounds. digits = 8 keeps the sampled configurations apart (the journal answers a configuration
// sampled twice from its first run, and this toy's times depend on the ID); R's calls depend on
// the IDs alone, so they are those of the median case.
TEST(RaceCli, CappingResumesFromAJournalWithTheSameBounds) {
  const std::string data = std::string(AUTOMODE_SOURCE_DIR) + "/tests/data/race/capping";
  const std::string dir = capping_scenario("capping-journal", "boundMax = 15\ndigits = 8");
  const std::string journal = dir + "/journal.jsonl";
  const CliResult whole = run_cli({"race", "--scenario", dir + "/scenario.txt", "--evaluator",
                                   "process", "--journal", journal});
  ASSERT_EQ(whole.status, 0) << whole.err;
  const std::string r_calls = read_all(data + "/r-calls/median.txt");
  ASSERT_EQ(read_all(dir + "/calls.txt"), r_calls);
  // Keep the header and the first 45 experiments (iteration 2's fourth step on).
  std::istringstream in(read_all(journal));
  std::string kept, line;
  int experiments = 0;
  while (std::getline(in, line)) {
    const bool experiment = line.find("\"type\":\"experiment\"") != std::string::npos;
    if (experiment && experiments == 45) break;
    if (experiment) ++experiments;
    kept.append(line).append("\n");
  }
  ASSERT_EQ(experiments, 45);
  std::ofstream(journal, std::ios::trunc) << kept;
  std::filesystem::remove(dir + "/calls.txt");
  const CliResult resumed = run_cli(
      {"race", "--scenario", dir + "/scenario.txt", "--evaluator", "process", "--resume", journal});
  ASSERT_EQ(resumed.status, 0) << resumed.err;
  std::istringstream r_lines(r_calls);
  std::string after;
  for (int k = 0; std::getline(r_lines, line); ++k)
    if (k >= 45) after.append(line).append("\n");
  EXPECT_EQ(read_all(dir + "/calls.txt"), after);
}

// Capping needs a target-runner and elites: the builtin evaluator, a targetEvaluator and F-Race
// are refused by name; without a time the runner's output is an error.
TEST(RaceCli, CappingRefusals) {
  EXPECT_TRUE(is_one_line_error(
      run_cli({"race", "--scenario", kScenario, "--mode", "irace", "--capping", "1", "--elitist",
               "1", "--bound-max", "10"}),
      "race: capping = 1 bounds a target-runner's time, but the builtin evaluator runs "
      "simulations of a fixed length: give --evaluator process (or set capping = 0)"));
  EXPECT_TRUE(is_one_line_error(
      run_cli({"race", "--scenario", kScenario, "--mode", "irace", "--capping", "1", "--elitist",
               "1", "--bound-max", "10", "--evaluator", "process", "--target-evaluator", "./eval"}),
      "race: capping with a targetEvaluator is not supported: remove one of the two"));
  EXPECT_TRUE(is_one_line_error(
      run_cli({"race", "--scenario", kScenario, "--mode", "frace", "--capping", "1", "--elitist",
               "1", "--bound-max", "10", "--evaluator", "process"}),
      "F-Race mode races without elites, and capping needs them: set capping = 0 or --mode "
      "irace"));
  EXPECT_TRUE(is_one_line_error(
      run_cli({"race", "--scenario", kScenario, "--mode", "irace", "--capping", "1", "--elitist",
               "0", "--bound-max", "10", "--evaluator", "process"}),
      "capping needs elitist = 1 and boundMax > 0"));
}

}  // namespace
}  // namespace automode::testing
