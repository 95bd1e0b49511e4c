// The process evaluator: irace's target-runner call, stdout-only parsing, failures explained
// with argv, cwd, status and stderr, retries, timeout, parallel (docs/target-runners.md).
#include "race/process_evaluator.hpp"

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <filesystem>
#include <fstream>
#include <limits>
#include <mutex>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "race/error.hpp"
#include "race/parameters.hpp"
#include "tests/support/temp_dir.hpp"

namespace automode::race {
namespace {

namespace fs = std::filesystem;

// The running test's own fresh folder (tests/support/temp_dir.hpp), removed when it ends.
fs::path temp_dir() { return testing::test_dir().path(); }

std::string read(const fs::path& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// Writes an executable bash script.
std::string script(const fs::path& path, const std::string& body) {
  std::ofstream(path) << "#!/bin/bash\n" << body << "\n";
  fs::permissions(path, fs::perms::owner_all);
  return path.string();
}

int lines_in(const fs::path& path) {
  std::ifstream in(path);
  int n = 0;
  for (std::string line; std::getline(in, line);) ++n;
  return n;
}

Experiment experiment(int id, int iid, std::uint32_t seed, std::string instance,
                      std::string command_line) {
  Experiment e;
  e.configuration_id = id;
  e.instance_index = iid;
  e.seed = seed;
  e.instance = std::move(instance);
  e.command_line = std::move(command_line);
  return e;
}

ProcessEvaluatorOptions options_for(const std::string& runner, const fs::path& dir) {
  ProcessEvaluatorOptions o;
  o.target_runner = runner;
  o.exec_dir = dir.string();
  return o;
}

std::string error_of(Evaluator& evaluator, const std::vector<Experiment>& batch) {
  try {
    evaluator.evaluate(batch);
  } catch (const RaceError& e) {
    return e.what();
  }
  return "no error";
}

// Kills the process whose pid is in `pid_file` (nothing if there is none).
void kill_pid_in(const fs::path& pid_file) {
  std::ifstream in(pid_file);
  pid_t pid = 0;
  if (in >> pid && pid > 0) ::kill(pid, SIGKILL);
}

// For a call that the code under test must end (kill, or not wait for): unless release() comes
// first, kills after 60 s the process whose pid the runner wrote to `pid_file`, and fired()
// then says so. Such a test fails instead of hanging, and no timing margin decides it: the
// call runs until killed, however fast or slow the machine.
class HangGuard {
 public:
  explicit HangGuard(fs::path pid_file) : pid_file_(std::move(pid_file)), thread_([this] {
    std::unique_lock<std::mutex> lock(mutex_);
    if (released_.wait_for(lock, std::chrono::seconds(60), [this] { return done_; })) return;
    fired_ = true;
    kill_pid_in(pid_file_);
  }) {}
  ~HangGuard() { release(); }
  void release() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      done_ = true;
    }
    released_.notify_all();
    if (thread_.joinable()) thread_.join();
  }
  bool fired() const { return fired_; }

 private:
  fs::path pid_file_;
  std::mutex mutex_;
  std::condition_variable released_;
  bool done_ = false;
  std::atomic<bool> fired_{false};
  std::thread thread_;  // last: it starts once the members above exist
};

// No child of this process is left, not even a zombie.
void expect_no_children() {
  int status = 0;
  EXPECT_EQ(::waitpid(-1, &status, WNOHANG), -1);
  EXPECT_EQ(errno, ECHILD);
}

TEST(RNumber, ParsesWhatRAsNumericParses) {
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_EQ(parse_r_number("1"), 1.0);
  EXPECT_EQ(parse_r_number("-2.5"), -2.5);
  EXPECT_EQ(parse_r_number("+.5"), 0.5);
  EXPECT_EQ(parse_r_number("5."), 5.0);
  EXPECT_EQ(parse_r_number("1e3"), 1000.0);
  EXPECT_EQ(parse_r_number("1E-2"), 0.01);
  EXPECT_EQ(parse_r_number("0x1A"), 26.0);
  EXPECT_EQ(parse_r_number("-0X1a"), -26.0);
  EXPECT_EQ(parse_r_number("0x1p3"), 8.0);
  EXPECT_EQ(parse_r_number("Inf"), inf);
  EXPECT_EQ(parse_r_number("-Inf"), -inf);
  EXPECT_EQ(parse_r_number("inf"), inf);
  EXPECT_EQ(parse_r_number("Infinity"), inf);
  EXPECT_EQ(parse_r_number("1e999"), inf);
  EXPECT_EQ(parse_r_number("1e-999"), 0.0);
  for (const char* bad :
       {"NaN", "NA", "nan", "", "-", "abc", "1.2.3", "1e", "0x", "1,5", "1L", "TRUE", "e5", "."}) {
    EXPECT_FALSE(parse_r_number(bad).has_value()) << bad;
  }
}

TEST(RunnerOutput, OneOrTwoNumbers) {
  const Result one = parse_runner_output("  0.25\n");
  EXPECT_EQ(one.cost, 0.25);
  EXPECT_FALSE(one.time.has_value());
  const Result two = parse_runner_output("3\n0.001\n");
  EXPECT_EQ(two.cost, 3.0);
  EXPECT_EQ(two.time, 0.01);  // raised to minMeasurableTime
  // Each refusal says what is wrong, not only that something is.
  const struct {
    const char* output;
    bool require_time;
    const char* message;
  } bad[] = {
      {"", false, "output should be one or two numbers (cost [time]), got nothing on stdout: "},
      {"1 2 3", false, "output should be one or two numbers (cost [time]), got 3 numbers"},
      {"NaN", false,
       "output should be one or two numbers (cost [time]), but 'NaN' is not a number"},
      {"1 -1", false, "the time printed by the target runner is negative: -1"},
      {"1", true,
       "output should be two numbers (cost time) because maxTime > 0 or capping = 1, got only "
       "one number"},
  };
  for (const auto& c : bad) {
    try {
      parse_runner_output(c.output, c.require_time);
      ADD_FAILURE() << "accepted \"" << c.output << "\"";
    } catch (const RaceError& e) {
      EXPECT_EQ(std::string(e.what()).rfind(c.message, 0), 0u) << e.what();
    }
  }
}

// With a targetEvaluator the runner prints nothing or its time (irace: "must be empty or just
// one number 'time'"); the cost comes from the evaluator.
TEST(RunnerOutput, TimeOnlyWhenATargetEvaluatorScoresTable) {
  const struct {
    const char* output;
    std::optional<double> time;
  } good[] = {{"", std::nullopt},
              {" \r\n", std::nullopt},
              {"2.5\n", 2.5},
              {"0.001", 0.01},  // raised to minMeasurableTime
              {"1e1\r\n", 10.0}};
  for (const auto& c : good) {
    const Result r = parse_time_only_output(c.output);
    EXPECT_TRUE(std::isnan(r.cost)) << c.output;
    EXPECT_EQ(r.time, c.time) << c.output;
  }
  const struct {
    const char* output;
    const char* message;
  } bad[] = {
      {"1 2",
       "output should be nothing or one number (the time: a targetEvaluator prints the cost), got "
       "2 words: \"1 2\""},
      {"abc",
       "output should be nothing or one number (the time: a targetEvaluator prints the cost), but "
       "'abc' is not a number"},
      {"NaN",
       "output should be nothing or one number (the time: a targetEvaluator prints the cost), but "
       "'NaN' is not a number"},
      {"-1", "the time printed by the target runner is negative: -1"},
      {"Inf", "the time printed by the target runner is not finite: Inf"},
      {"0.5\x01",
       "output should be nothing or one number (the time: a targetEvaluator prints the "
       "cost), but '0.5\\x01' is not a number"},
  };
  for (const auto& c : bad) {
    try {
      parse_time_only_output(c.output);
      ADD_FAILURE() << "accepted \"" << c.output << "\"";
    } catch (const RaceError& e) {
      EXPECT_EQ(std::string(e.what()), c.message);
    }
  }
}

// irace's targetEvaluator: `targetEvaluator ID IID SEED INSTANCE N ID1 ... IDN`, called after
// the runner, one call at a time, per instance and seed; its cost is the result's, its time
// (when printed) replaces the runner's, and a `known` experiment runs no target-runner.
TEST(ReevaluatingEvaluator, RunsTheRunnerThenTheEvaluatorPerInstance) {
  const fs::path dir = temp_dir();
  const std::string runner = script(dir / "runner",
                                    "printf '%s\\n' \"$*\" >> runs\n"
                                    "echo $(( $1 * 100 + $2 )) > \"out.$1.$2\"\n"
                                    "[ $1 = 3 ] && echo 0.5\nexit 0");
  const std::string scorer = script(dir / "scorer",
                                    "printf '%s\\n' \"$*\" >> scores\n"
                                    "if [ -f \"out.$1.$2\" ]; then c=$(cat \"out.$1.$2\"); "
                                    "else c=$(( $1 * 1000 )); fi\n"
                                    "[ $1 = 2 ] && echo \"$c 7\" || echo \"$c\"");
  ProcessEvaluatorOptions runner_options = options_for(runner, dir);
  runner_options.time_only = true;
  runner_options.parallel = 2;
  auto runner_evaluator = std::make_unique<ProcessEvaluator>(runner_options);
  auto scorer_evaluator =
      std::make_unique<ProcessEvaluator>(evaluator_options(runner_options, scorer));
  EXPECT_EQ(scorer_evaluator->options().parallel, 1);
  EXPECT_EQ(scorer_evaluator->options().retries, 0);
  ReevaluatingEvaluator evaluator(std::move(runner_evaluator), std::move(scorer_evaluator));
  EXPECT_TRUE(evaluator.reevaluates());

  std::vector<Experiment> batch{
      experiment(1, 4, 11, "i four", "--a 1"), experiment(2, 4, 11, "i four", "--a 2"),
      experiment(3, 4, 11, "i four", "--a 3"), experiment(1, 5, 12, "i5", "--a 1")};
  batch[0].known = true;  // the race has it: no runner call, but scored again
  std::vector<std::size_t> order;
  const auto results =
      evaluator.evaluate(batch, [&](std::size_t k, const Result&) { order.push_back(k); });
  ASSERT_EQ(results.size(), 4u);
  EXPECT_EQ(results[0].cost, 1000.0);  // no runner output for it: the scorer's fallback
  EXPECT_FALSE(results[0].time.has_value());
  EXPECT_EQ(results[1].cost, 204.0);
  EXPECT_EQ(results[1].time, 7.0);  // the evaluator's time
  EXPECT_EQ(results[2].cost, 304.0);
  EXPECT_EQ(results[2].time, 0.5);  // the runner's time
  EXPECT_EQ(results[3].cost, 105.0);
  EXPECT_EQ(order, (std::vector<std::size_t>{0, 1, 2, 3}));
  EXPECT_EQ(lines_in(dir / "runs"), 3);
  EXPECT_EQ(read(dir / "scores"),
            "1 4 11 i four 3 1 2 3\n2 4 11 i four 3 1 2 3\n3 4 11 i four 3 1 2 3\n"
            "1 5 12 i5 1 1\n");
  expect_no_children();
}

TEST(ReevaluatingEvaluator, FailuresNameTheTargetEvaluatorTable) {
  const fs::path dir = temp_dir();
  const std::string runner = script(dir / "runner", "exit 0");
  ProcessEvaluatorOptions runner_options = options_for(runner, dir);
  runner_options.time_only = true;
  const struct {
    const char* body;
    const char* start;
  } cases[] = {
      {"echo",
       "target evaluator failed for configuration 1 on instance 2 (seed 3): output should "
       "be one or two numbers (cost [time]), got only blanks on stdout"},
      {"echo x",
       "target evaluator failed for configuration 1 on instance 2 (seed 3): output "
       "should be one or two numbers (cost [time]), but 'x' is not a number"},
      {"echo 1 2 3",
       "target evaluator failed for configuration 1 on instance 2 (seed 3): output "
       "should be one or two numbers (cost [time]), got 3 numbers"},
      {"exit 4",
       "target evaluator failed for configuration 1 on instance 2 (seed 3): exit "
       "status 4"},
      {"kill -TERM $$",
       "target evaluator failed for configuration 1 on instance 2 (seed 3): "
       "killed by signal 15"},
  };
  for (const auto& c : cases) {
    const std::string scorer = script(dir / "scorer", c.body);
    ReevaluatingEvaluator evaluator(
        std::make_unique<ProcessEvaluator>(runner_options),
        std::make_unique<ProcessEvaluator>(evaluator_options(runner_options, scorer)));
    const std::string message = error_of(evaluator, {experiment(1, 2, 3, "i", "--a 1")});
    EXPECT_EQ(message.rfind(c.start, 0), 0u) << message;
    EXPECT_NE(message.find("  call: " + scorer + " 1 2 3 i 1 1\n"), std::string::npos) << message;
  }
  // A runner that prints a cost is refused, as irace refuses it.
  const std::string scorer = script(dir / "scorer", "echo 1");
  const std::string costly = script(dir / "costly", "echo 1 2");
  ProcessEvaluatorOptions costly_options = options_for(costly, dir);
  costly_options.time_only = true;
  ReevaluatingEvaluator evaluator(
      std::make_unique<ProcessEvaluator>(costly_options),
      std::make_unique<ProcessEvaluator>(evaluator_options(costly_options, scorer)));
  EXPECT_EQ(error_of(evaluator, {experiment(1, 2, 3, "i", "")})
                .rfind("target runner failed for configuration 1 on instance 2 (seed 3): output "
                       "should be nothing or one number",
                       0),
            0u);
  // The evaluator must exist and be executable; aclib and a targetEvaluator do not mix.
  EXPECT_THROW(ProcessEvaluator(evaluator_options(runner_options, (dir / "none").string())),
               RaceError);
  ProcessEvaluatorOptions aclib = runner_options;
  aclib.aclib = true;
  ParameterSpace space;
  aclib.aclib_space = &space;
  EXPECT_THROW(ProcessEvaluator{aclib}, RaceError);
}

TEST(SplitWords, LikeAnUnquotedShellString) {
  EXPECT_EQ(split_words("  a\tb\n c  "), (std::vector<std::string>{"a", "b", "c"}));
  EXPECT_TRUE(split_words(" \t").empty());
  EXPECT_EQ(shell_quote({"/bin/x", "a b", "it's", ""}), "/bin/x 'a b' 'it'\\''s' ''");
}

TEST(ProcessEvaluator, PassesIraceArgumentsWithoutBound) {
  const fs::path dir = temp_dir();
  const std::string runner = script(dir / "runner",
                                    "pwd > \"args.$1\"\nprintf '%s\\n' \"$@\" >> \"args.$1\"\n"
                                    "echo $(( $1 * 10 + $2 ))");
  ProcessEvaluator evaluator(options_for(runner, dir));
  const auto results = evaluator.evaluate(
      {experiment(7, 3, 1676536345, "/w/instances/inst2.txt", "--x 0.7652 --y -3 --z=0.0012"),
       experiment(8, 1, 5, "inst1 --extra  5", "")});
  ASSERT_EQ(results.size(), 2u);
  EXPECT_EQ(results[0].cost, 73.0);
  EXPECT_EQ(results[1].cost, 81.0);
  EXPECT_EQ(read(dir / "args.7"), dir.string() +
                                      "\n7\n3\n1676536345\n/w/instances/inst2.txt\n"
                                      "--x\n0.7652\n--y\n-3\n--z=0.0012\n");
  // The instance string is split into words as irace's shell splits it.
  EXPECT_EQ(read(dir / "args.8"), dir.string() + "\n8\n1\n5\ninst1\n--extra\n5\n");
  EXPECT_EQ(evaluator.arguments(experiment(1, 2, 3, "i", "--a b"))[0], runner);
  expect_no_children();
}

TEST(ProcessEvaluator, PassesBoundWhenBoundMaxIsPositive) {
  const fs::path dir = temp_dir();
  const std::string runner = script(dir / "runner", "printf '%s\\n' \"$@\" > args\necho 1 2");
  auto options = options_for(runner, dir);
  options.bound_max = 10;
  ProcessEvaluator evaluator(options);
  const auto results = evaluator.evaluate({experiment(1, 2, 3, "inst a", "--x 1")});
  EXPECT_EQ(results[0].cost, 1.0);
  EXPECT_EQ(results[0].time, 2.0);
  EXPECT_EQ(read(dir / "args"), "1\n2\n3\ninst\na\n10\n--x\n1\n");
}

// targetRunnerLauncher: the launcher runs with targetRunnerLauncherArgs, {targetRunner} and
// {targetRunnerArgs} replaced, split into words as irace's shell splits them.
TEST(ProcessEvaluator, LauncherRunsTheRunnerAsItsArgument) {
  const fs::path dir = temp_dir();
  const std::string launcher =
      script(dir / "launcher", "printf '%s\\n' \"$@\" > launched\nshift 2\nexec \"$@\"");
  const std::string runner = script(dir / "runner", "printf '%s\\n' \"$@\" > args\necho $1");
  // Not executable: with a launcher only the launcher must be (as irace).
  std::ofstream(dir / "plain") << "print(1)\n";
  auto options = options_for(runner, dir);
  options.launcher = launcher;
  options.launcher_args = "-m  module {targetRunner} {targetRunnerArgs}";
  options.bound_max = 7;
  ProcessEvaluator evaluator(options);
  const auto results = evaluator.evaluate({experiment(4, 2, 99, "inst a", "--x 1")});
  ASSERT_EQ(results.size(), 1u);
  EXPECT_EQ(results[0].cost, 4.0);
  EXPECT_EQ(read(dir / "launched"), "-m\nmodule\n" + runner + "\n4\n2\n99\ninst\na\n7\n--x\n1\n");
  EXPECT_EQ(read(dir / "args"), "4\n2\n99\ninst\na\n7\n--x\n1\n");
  EXPECT_EQ(evaluator.arguments(experiment(1, 2, 3, "i", ""))[0], launcher);
  // Every placeholder is replaced, inside a word too (irace's gsub), then split into words.
  options.launcher_args = "--exe={targetRunner} {targetRunnerArgs} -- {targetRunnerArgs}";
  EXPECT_EQ(ProcessEvaluator(options).arguments(experiment(1, 2, 3, "i j", "--x 1")),
            (std::vector<std::string>{launcher, "--exe=" + runner, "1", "2", "3", "i", "j", "7",
                                      "--x", "1", "--", "1", "2", "3", "i", "j", "7", "--x", "1"}));

  options.target_runner = (dir / "plain").string();
  EXPECT_NO_THROW(ProcessEvaluator{options});
  // Both placeholders are required; the launcher must be an executable file.
  for (const auto& [args, missing] :
       {std::pair<std::string, std::string>{"{targetRunnerArgs}", "{targetRunner}"},
        {"{targetRunner} --", "{targetRunnerArgs}"}}) {
    options.launcher_args = args;
    try {
      ProcessEvaluator bad(options);
      ADD_FAILURE() << "accepted " << args;
    } catch (const RaceError& e) {
      EXPECT_EQ(std::string(e.what()),
                "targetRunnerLauncherArgs '" + args + "' must contain '" + missing + "'");
    }
  }
  options.launcher_args = "{targetRunner} {targetRunnerArgs}";
  options.launcher = (dir / "plain").string();
  try {
    ProcessEvaluator bad(options);
    ADD_FAILURE() << "accepted a launcher that is not executable";
  } catch (const RaceError& e) {
    EXPECT_NE(std::string(e.what()).find("targetRunnerLauncher '"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("is not executable"), std::string::npos) << e.what();
  }
  expect_no_children();
}

// aclib = 1: GenericWrapper4AC's call (the parameters' switches after one dash each, inactive
// ones left out, --cutoff with boundMax) and its "Result of this algorithm run" line.
TEST(ProcessEvaluator, AclibCallAndOutput) {
  const fs::path dir = temp_dir();
  const std::string runner =
      script(dir / "runner",
             "printf '%s\\n' \"$@\" > args\necho 'some log'\n"
             "echo 'Result of this algorithm run: {\"status\": \"SUCCESS\", \"cost\": 0.25, "
             "\"runtime\": 0.001, \"misc\": \"\"}'");
  const ParameterSpace space = parse_parameters(
      "alpha \"alpha\" r (0, 5)\nants \"ants\" i (5, 100)\nmode \"mode\" c (as, acs)\n"
      "q \"q\" r (0, 1) | mode == \"acs\"\n",
      "aclib.txt", 15);
  Configuration config = space.empty_configuration();
  config[0] = Scalar{false, 1.5, ""};
  config[1] = Scalar{false, 20, ""};
  config[2] = Scalar{false, 0, "as"};
  Experiment e = experiment(3, 1, 42, "/i/x.cnf", space.command_line(config));
  e.configuration = &config;
  auto options = options_for(runner, dir);
  options.aclib = true;
  options.aclib_space = &space;
  options.bound_max = 60;
  ProcessEvaluator evaluator(options);
  const auto results = evaluator.evaluate({e});
  EXPECT_EQ(results[0].cost, 0.25);
  EXPECT_EQ(results[0].time, 0.01);  // raised to minMeasurableTime
  EXPECT_EQ(read(dir / "args"),
            "--cutoff\n60\n--instance\n/i/x.cnf\n--seed\n42\n--config\n-alpha\n1.5\n-ants\n20\n"
            "-mode\nas\n");
  expect_no_children();
}

TEST(AclibOutput, AsIraceReadsIt) {
  const Result timeout = parse_aclib_output(
      "x\nResult of this algorithm run:  {\"status\": \"TIMEOUT\", \"cost\": 1e3, "
      "\"runtime\": 60}  \n");
  EXPECT_EQ(timeout.cost, 1000.0);
  EXPECT_EQ(timeout.time, 60.0);
  // The text runs to the last '}' followed by a newline; keys may come in any order.
  const Result spaced = parse_aclib_output(
      "Result of this algorithm run: {\"runtime\": 2, \"misc\": {\"a\": 1}, \"cost\": -3, "
      "\"status\": \"SUCCESS\"}\r\n");
  EXPECT_EQ(spaced.cost, -3.0);
  EXPECT_EQ(spaced.time, 2.0);
  // The line may end the output; a marker without '{' is skipped for a later one.
  const Result last = parse_aclib_output(
      "Result of this algorithm run: none\nResult of this algorithm run: {\"status\": "
      "\"SUCCESS\", \"cost\": 7, \"runtime\": 1}");
  EXPECT_EQ(last.cost, 7.0);
  const struct {
    const char* output;
    const char* message;
  } bad[] = {
      {"0.5\n",
       "not valid AClib output (aclib = 1): no line 'Result of this algorithm run: {...}'"},
      {"Result of this algorithm run: {\"status\": \"SUCCESS\", \"cost\": 1, \"runtime\": 1} x\n",
       "not valid AClib output (aclib = 1): no line"},  // text after the '}'
      {"Result of this algorithm run: {}\n", "not valid AClib output (aclib = 1): no line"},
      {"Result of this algorithm run: {\"cost\": 1}\n",
       "not valid AClib output (aclib = 1): no \"status\""},
      {"Result of this algorithm run: {\"status\": \"CRASHED\"}\n",
       "the target runner returned AClib status CRASHED"},
      {"Result of this algorithm run: {\"status\": \"ABORT\"}\n",
       "the target runner returned AClib status ABORT"},
      {"Result of this algorithm run: {\"status\": \"SAT\", \"cost\": 1}\n",
       "not valid AClib output status \"SAT\""},
      {"Result of this algorithm run: {\"status\": \"SUCCESS\"}\n",
       "not valid cost or runtime in AClib output"},
      {"Result of this algorithm run: {\"status\": \"SUCCESS\", \"cost\": \"0.1\", \"runtime\": "
       "1}\n",
       "the AClib cost is not a number: \"0.1\""},
      {"Result of this algorithm run: {\"status\": \"SUCCESS\", \"cost\": 1}\n",
       "the AClib runtime is not a number: missing"},
      {"Result of this algorithm run: {\"status\": \"SUCCESS\", \"cost\": 1, \"runtime\": Inf}\n",
       "the AClib runtime is not finite: Inf"},
      {"Result of this algorithm run: {\"status\": \"SUCCESS\", \"cost\": 1, \"runtime\": -1}\n",
       "the AClib runtime is negative: -1"},
  };
  for (const auto& c : bad) {
    try {
      parse_aclib_output(c.output);
      ADD_FAILURE() << "accepted " << c.output;
    } catch (const RaceError& e) {
      EXPECT_EQ(std::string(e.what()).rfind(c.message, 0), 0u) << e.what();
    }
  }
}

TEST(ProcessEvaluator, WarningOnStderrIsNotParsed) {
  const fs::path dir = temp_dir();
  const std::string runner =
      script(dir / "runner", "echo 'Warning: library deprecated, 3 things' >&2\necho 4.5");
  ProcessEvaluator evaluator(options_for(runner, dir));
  EXPECT_EQ(evaluator.evaluate({experiment(1, 1, 1, "i", "")})[0].cost, 4.5);
}

TEST(ProcessEvaluator, ExitStatusThreeFailsAfterRetries) {
  const fs::path dir = temp_dir();
  const std::string runner = script(
      dir / "runner", "echo call >> calls\necho 'fatal: cannot open model' >&2\necho 1\nexit 3");
  auto options = options_for(runner, dir);
  options.retries = 2;
  ProcessEvaluator evaluator(options);
  const std::string error = error_of(evaluator, {experiment(4, 2, 99, "inst x", "--a 1")});
  EXPECT_EQ(lines_in(dir / "calls"), 3);  // the call and two retries
  EXPECT_NE(error.find("configuration 4 on instance 2 (seed 99) after 3 attempts"),
            std::string::npos)
      << error;
  EXPECT_NE(error.find("exit status 3"), std::string::npos) << error;
  EXPECT_NE(error.find("call: " + runner + " 4 2 99 inst x --a 1"), std::string::npos) << error;
  EXPECT_NE(error.find("cwd: " + dir.string()), std::string::npos) << error;
  EXPECT_NE(error.find("| fatal: cannot open model"), std::string::npos) << error;
  EXPECT_NE(error.find("stdout (last 20 lines):\n    | 1"), std::string::npos) << error;
  expect_no_children();
}

TEST(ProcessEvaluator, TextOutputFails) {
  const fs::path dir = temp_dir();
  const std::string runner =
      script(dir / "runner", "echo call >> calls\necho 'Error: simulation diverged'");
  auto options = options_for(runner, dir);
  options.retries = 1;
  ProcessEvaluator evaluator(options);
  const std::string error = error_of(evaluator, {experiment(1, 1, 1, "i", "")});
  EXPECT_EQ(lines_in(dir / "calls"), 2);
  EXPECT_NE(error.find("should be one or two numbers"), std::string::npos) << error;
  EXPECT_NE(error.find("'Error:' is not a number"), std::string::npos) << error;
  EXPECT_NE(error.find("| Error: simulation diverged"), std::string::npos) << error;
}

TEST(ProcessEvaluator, ThreeNumbersFail) {
  const fs::path dir = temp_dir();
  const std::string runner = script(dir / "runner", "echo call >> calls\necho 1 2 3");
  auto options = options_for(runner, dir);
  options.retries = 1;
  ProcessEvaluator evaluator(options);
  const std::string error = error_of(evaluator, {experiment(1, 1, 1, "i", "")});
  EXPECT_EQ(lines_in(dir / "calls"), 2);
  EXPECT_NE(error.find("should be one or two numbers (cost [time]), got 3 numbers"),
            std::string::npos)
      << error;
}

TEST(ProcessEvaluator, HangIsKilledAtTheTimeout) {
  const fs::path dir = temp_dir();
  // Each attempt runs until it is killed: by the timeout, or (a failure of the test) by the
  // guard. (Each must still write its line within the 0.3 s, which bash does in milliseconds.)
  const std::string runner =
      script(dir / "runner", "echo call >> calls\necho $$ > pid\nexec sleep 1000");
  auto options = options_for(runner, dir);
  options.retries = 1;
  options.timeout_seconds = 0.3;
  ProcessEvaluator evaluator(options);
  HangGuard guard(dir / "pid");
  const std::string error = error_of(evaluator, {experiment(2, 1, 1, "i", "")});
  guard.release();
  EXPECT_FALSE(guard.fired()) << "the timeout did not kill the call";
  EXPECT_EQ(lines_in(dir / "calls"), 2);
  EXPECT_NE(error.find("after 2 attempts: timed out after 0.3 s"), std::string::npos) << error;
  expect_no_children();
}

TEST(ProcessEvaluator, RetrySucceedsTheSecondTime) {
  const fs::path dir = temp_dir();
  const std::string runner = script(
      dir / "runner", "echo call >> calls\nif [ $(wc -l < calls) -lt 2 ]; then exit 1; fi\necho 7");
  auto options = options_for(runner, dir);
  options.retries = 3;
  ProcessEvaluator evaluator(options);
  EXPECT_EQ(evaluator.evaluate({experiment(1, 1, 1, "i", "")})[0].cost, 7.0);
  EXPECT_EQ(lines_in(dir / "calls"), 2);
}

TEST(ProcessEvaluator, SignalIsNamed) {
  const fs::path dir = temp_dir();
  const std::string runner = script(dir / "runner", "kill -9 $$");
  ProcessEvaluator evaluator(options_for(runner, dir));
  const std::string error = error_of(evaluator, {experiment(1, 1, 1, "i", "")});
  EXPECT_NE(error.find("killed by signal 9 (SIGKILL)"), std::string::npos) << error;
}

TEST(ProcessEvaluator, BackgroundGrandchildDoesNotBlock) {
  const fs::path dir = temp_dir();
  // The grandchild keeps stdout open until it is killed; the result is known when the runner
  // exits. (Were it not, evaluate() would wait until the guard kills the grandchild.)
  const std::string runner =
      script(dir / "runner", "echo 2\n(exec sleep 1000) &\necho $! > pid");
  ProcessEvaluator evaluator(options_for(runner, dir));
  HangGuard guard(dir / "pid");
  EXPECT_EQ(evaluator.evaluate({experiment(1, 1, 1, "i", "")})[0].cost, 2.0);
  guard.release();
  EXPECT_FALSE(guard.fired()) << "evaluate() waited for the grandchild's stdout";
  kill_pid_in(dir / "pid");  // nothing outlives the test
}

TEST(ProcessEvaluator, ParallelResultsInBatchOrder) {
  const fs::path dir = temp_dir();
  // In the parallel run a later configuration finishes first, whatever the machine's speed:
  // configuration 1 waits until the evaluator has reported batch index 1 (configuration 2)
  // done, which the completion callback below marks with a file.
  const std::string runner = script(
      dir / "runner",
      "if [ $1 = 1 ] && [ -e parallel ]; then\n"
      "  while [ ! -e reported.1 ]; do sleep 0.01; done\n"
      "fi\n"
      "echo $1 $2");
  std::vector<Experiment> batch;
  for (int id = 1; id <= 4; ++id) batch.push_back(experiment(id, id, 1, "i", ""));
  std::vector<Result> sequential;
  {
    ProcessEvaluator evaluator(options_for(runner, dir));
    sequential = evaluator.evaluate(batch);
  }
  auto options = options_for(runner, dir);
  options.parallel = 2;
  ProcessEvaluator evaluator(options);
  std::vector<std::size_t> completion;
  std::ofstream(dir / "parallel") << "\n";
  const auto parallel = evaluator.evaluate(batch, [&](std::size_t index, const Result&) {
    completion.push_back(index);
    std::ofstream(dir / ("reported." + std::to_string(index))) << "\n";
  });
  ASSERT_EQ(parallel.size(), 4u);
  for (std::size_t i = 0; i < 4; ++i) {
    EXPECT_EQ(parallel[i].cost, static_cast<double>(i + 1));
    EXPECT_EQ(parallel[i].cost, sequential[i].cost);
    EXPECT_EQ(parallel[i].time, sequential[i].time);
  }
  ASSERT_EQ(completion.size(), 4u);
  EXPECT_EQ(completion[0], 1u);  // 2 finishes before 1
  expect_no_children();
}

TEST(ProcessEvaluator, FailureKillsTheOtherRunningChildren) {
  const fs::path dir = temp_dir();
  // Configuration 1 runs until it is killed: by the evaluator when configuration 2 fails, or
  // (a failure of the test) by the guard.
  const std::string runner =
      script(dir / "runner", "if [ $1 = 1 ]; then echo $$ > pid; exec sleep 1000; fi\nexit 3");
  auto options = options_for(runner, dir);
  options.parallel = 2;
  ProcessEvaluator evaluator(options);
  HangGuard guard(dir / "pid");
  const std::string error =
      error_of(evaluator, {experiment(1, 1, 1, "i", ""), experiment(2, 1, 1, "i", "")});
  guard.release();
  EXPECT_FALSE(guard.fired()) << "the failure left configuration 1 running";
  EXPECT_NE(error.find("configuration 2"), std::string::npos) << error;
  expect_no_children();
}

TEST(ProcessEvaluator, StopFlagInterrupts) {
  const fs::path dir = temp_dir();
  // The flag is raised once the call has certainly started (its pid file appears), not after
  // a delay; the call then runs until it is killed: by the evaluator on the flag, or (a
  // failure of the test) by the guard.
  const std::string runner = script(dir / "runner", "echo $$ > pid.tmp\nmv pid.tmp pid\nexec sleep 1000");
  ProcessEvaluator evaluator(options_for(runner, dir));
  std::atomic<bool> stop{false}, ended{false};
  evaluator.set_stop_flag(&stop);
  std::thread raiser([&] {
    while (!fs::exists(dir / "pid") && !ended)
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    stop = true;
  });
  HangGuard guard(dir / "pid");
  const std::string error = error_of(evaluator, {experiment(1, 1, 1, "i", "")});
  ended = true;
  raiser.join();
  guard.release();
  EXPECT_FALSE(guard.fired()) << "the stop flag left the call running";
  EXPECT_NE(error.find("interrupted"), std::string::npos) << error;
  expect_no_children();
}

TEST(ProcessEvaluator, RejectsMissingOrNonExecutableRunner) {
  const fs::path dir = temp_dir();
  const auto error_making = [](const ProcessEvaluatorOptions& options) -> std::string {
    try {
      ProcessEvaluator evaluator(options);
    } catch (const RaceError& e) {
      return e.what();
    }
    return "no error";
  };
  EXPECT_EQ(error_making(options_for((dir / "missing").string(), dir)),
            "targetRunner '" + (dir / "missing").string() + "' is not a file");
  std::ofstream(dir / "plain") << "echo 1\n";
  fs::permissions(dir / "plain", fs::perms::owner_read | fs::perms::owner_write);
  try {
    ProcessEvaluator evaluator(options_for((dir / "plain").string(), dir));
    FAIL() << "accepted a non-executable runner";
  } catch (const RaceError& e) {
    EXPECT_NE(std::string(e.what()).find("not executable"), std::string::npos) << e.what();
  }
  const std::string runner = script(dir / "runner", "echo 1");
  EXPECT_EQ(error_making(options_for(runner, dir / "nodir")),
            "execDir '" + (dir / "nodir").string() + "' is not a directory");
}

TEST(ProcessEvaluator, OptionsFromScenario) {
  Scenario scenario;
  scenario.target_runner = "/x/runner";
  scenario.exec_dir = "/x";
  scenario.target_runner_retries = 2;
  scenario.parallel = 0;
  scenario.bound_max = 5;
  scenario.max_time = 100;
  const auto o = process_options(scenario, 1.5);
  EXPECT_EQ(o.target_runner, "/x/runner");
  EXPECT_EQ(o.exec_dir, "/x");
  EXPECT_EQ(o.retries, 2);
  EXPECT_EQ(o.parallel, 1);
  EXPECT_EQ(o.bound_max, 5);
  EXPECT_TRUE(o.require_time);
  EXPECT_EQ(o.timeout_seconds, 1.5);
}

// ---------------------------------------------------------------------------------------------
// Output as R irace reads it: any of R's blanks separate the numbers (Windows line endings
// included), and every error shows what the runner printed with its control characters
// escaped, an empty output in quotes.

struct OutputCase {
  const char* name;
  std::string output;
  std::optional<double> cost, time;  // expected when there is no error
  std::string error;                 // a part of the expected error, else ""
};

TEST(RunnerOutput, BlanksAndControlCharactersTable) {
  const std::vector<OutputCase> cases = {
      {"crlf", "0.5\r\n", 0.5, std::nullopt, ""},
      {"crlf_cost_and_time", "3\r\n0.25\r\n", 3.0, 0.25, ""},
      {"bare_cr_between", "1\r2", 1.0, 2.0, ""},
      {"vertical_tab_form_feed", "\v\f7\f", 7.0, std::nullopt, ""},
      {"tabs", "\t-2\t\n", -2.0, std::nullopt, ""},
      {"empty", "", std::nullopt, std::nullopt, "got nothing on stdout: \"\""},
      {"only_crlf", "\r\n", std::nullopt, std::nullopt, "got only blanks on stdout: \"\\r\\n\""},
      {"control_character", "1\x01", std::nullopt, std::nullopt, "but '1\\x01' is not a number"},
      {"ansi_colour", "\x1b[32m0.5\x1b[0m\n", std::nullopt, std::nullopt,
       "but '\\x1b[32m0.5\\x1b[0m' is not a number"},
      {"nul", std::string("4\0", 2), std::nullopt, std::nullopt, "but '4\\x00' is not a number"},
      {"del_in_time", "1 2\x7f", std::nullopt, std::nullopt, "but '2\\x7f' is not a number"},
  };
  for (const OutputCase& c : cases) {
    SCOPED_TRACE(c.name);
    try {
      const Result r = parse_runner_output(c.output);
      EXPECT_TRUE(c.error.empty()) << "accepted; expected: " << c.error;
      if (c.cost) {
        EXPECT_EQ(r.cost, *c.cost);
      }
      EXPECT_EQ(r.time, c.time);
    } catch (const RaceError& e) {
      const std::string what = e.what();
      EXPECT_FALSE(c.error.empty()) << what;
      if (!c.error.empty()) {
        EXPECT_NE(what.find(c.error), std::string::npos) << what;
      }
      // One line, nothing raw: no control character reaches the terminal.
      for (char ch : what)
        EXPECT_FALSE(static_cast<unsigned char>(ch) < 0x20 || ch == 0x7f) << what;
    }
  }
}

TEST(EscapeControlCharacters, NamedAndHexEscapes) {
  EXPECT_EQ(escape_control_characters("a\tb\r\n"), "a\\tb\\r\\n");
  EXPECT_EQ(escape_control_characters(std::string("\0\x01\x1f\x7f", 4)), "\\x00\\x01\\x1f\\x7f");
  EXPECT_EQ(escape_control_characters("C:\\runs\\é"), "C:\\runs\\é");  // kept as they are
  EXPECT_EQ(quoted_output(""), "\"\"");
  EXPECT_EQ(quoted_output("abcdef", 3), "\"abc...\"");
  EXPECT_EQ(shell_quote({"/bin/x", "inst\r", "a\tb'c"}), "/bin/x $'inst\\r' $'a\\tb\\'c'");
}

// What a runner prints reaches the error message escaped: stdout and stderr tails, the parse
// error and the call line.
struct RunnerErrorCase {
  const char* name;
  std::string body;                   // the runner's script after #!/bin/bash
  std::string instance;               // the experiment's instance string
  std::vector<std::string> expected;  // parts of the error, each must be there
};

TEST(ProcessEvaluator, ErrorsEscapeWhatTheRunnerPrintedTable) {
  const std::vector<RunnerErrorCase> cases = {
      {"control_character_on_stdout",
       "printf '\\001\\r\\n'",
       "i",
       {"but '\\x01' is not a number", "stdout (last 20 lines):\n    | \\x01\\r"}},
      {"crlf_but_exit_status_3",
       "printf '1\\r\\n'\nexit 3",
       "i",
       {"exit status 3", "stdout (last 20 lines):\n    | 1\\r"}},
      {"tab_and_cr_on_stderr",
       "printf 'bad\\tthing\\r\\n' >&2\nexit 1",
       "i",
       {"exit status 1", "stderr (last 20 lines):\n    | bad\\tthing\\r\n"}},
      {"empty_stdout",
       "true",
       "i",
       {"got nothing on stdout: \"\"", "stdout (last 20 lines):\n    (empty)"}},
      {"blank_lines_only",
       "printf '\\r\\n\\r\\n'",
       "i",
       {"got only blanks on stdout: \"\\r\\n\\r\\n\"", "    | \\r\n    | \\r"}},
      {"control_character_in_the_call", "exit 2", "inst\x01", {"exit status 2", "$'inst\\x01'"}},
  };
  for (const RunnerErrorCase& c : cases) {
    SCOPED_TRACE(c.name);
    const fs::path dir = temp_dir() / c.name;
    fs::create_directories(dir);
    ProcessEvaluator evaluator(options_for(script(dir / "runner", c.body), dir));
    const std::string error = error_of(evaluator, {experiment(1, 1, 1, c.instance, "")});
    for (const std::string& part : c.expected)
      EXPECT_NE(error.find(part), std::string::npos) << "missing: " << part << "\n" << error;
    for (char ch : error) EXPECT_FALSE(ch != '\n' && static_cast<unsigned char>(ch) < 0x20);
  }
  // A Windows line ending is no error at all.
  const fs::path dir = temp_dir();
  ProcessEvaluator crlf(options_for(script(dir / "runner", "printf '2.5\\r\\n'"), dir));
  EXPECT_EQ(crlf.evaluate({experiment(1, 1, 1, "i", "")})[0].cost, 2.5);
}

TEST(ProcessEvaluator, RetriesAreLogged) {
  const fs::path dir = temp_dir();
  const std::string runner = script(
      dir / "runner", "echo call >> calls\nif [ $(wc -l < calls) -lt 3 ]; then exit 4; fi\necho 7");
  auto options = options_for(runner, dir);
  options.retries = 3;
  std::vector<std::string> lines;
  options.log = [&](const std::string& line) { lines.push_back(line); };
  ProcessEvaluator evaluator(options);
  EXPECT_EQ(evaluator.evaluate({experiment(5, 2, 9, "i", "")})[0].cost, 7.0);
  ASSERT_EQ(lines.size(), 2u);
  EXPECT_EQ(lines[0],
            "target runner call failed for configuration 5 on instance 2 (seed 9): exit status "
            "4; retrying (retry 1 of 3, 2 left after it)");
  EXPECT_NE(lines[1].find("retrying (retry 2 of 3, 1 left after it)"), std::string::npos)
      << lines[1];
}

// ---------------------------------------------------------------------------------------------
// The heartbeat names the calls running long. The blocked calls wait until they are killed;
// the test raises the stop flag once a heartbeat names every one of them, so nothing depends
// on how fast the machine is.

struct HeartbeatCase {
  const char* name;
  int parallel;
  std::vector<int> ids;      // the batch's configurations (instance = id, seed = 10 * id)
  std::vector<int> blocked;  // those whose call blocks; as many as `parallel`
  std::string instance_prefix = "inst";
};

TEST(ProcessEvaluator, HeartbeatNamesTheBlockedCallsTable) {
  const std::vector<HeartbeatCase> cases = {
      {"single_call_nothing_finished", 1, {1}, {1}},
      {"second_call_blocks", 1, {1, 2}, {2}},
      {"two_of_four_in_parallel", 2, {1, 2, 3, 4}, {1, 3}},
      {"three_of_six_in_parallel", 3, {1, 2, 3, 4, 5, 6}, {2, 4, 6}},
      {"instance_with_spaces", 2, {1, 2, 3}, {2, 3}, "mission file "},
  };
  for (const HeartbeatCase& c : cases) {
    SCOPED_TRACE(c.name);
    const fs::path dir = temp_dir() / c.name;
    fs::create_directories(dir);
    for (int id : c.blocked) std::ofstream(dir / ("block." + std::to_string(id))) << "\n";
    const std::string runner =
        script(dir / "runner", "if [ -e \"block.$1\" ]; then exec sleep 1000; fi\necho $1");
    auto options = options_for(runner, dir);
    options.parallel = c.parallel;
    options.heartbeat_seconds = 0.05;
    std::atomic<bool> stop{false};
    std::vector<std::string> beats;
    const auto names = [](const std::string& line, int id, const std::string& instance) {
      return line.find("configuration " + std::to_string(id) + " on instance " +
                       std::to_string(id) + " (" + instance + std::to_string(id) + ", seed " +
                       std::to_string(10 * id) + ") for ") != std::string::npos;
    };
    options.log = [&](const std::string& line) {
      beats.push_back(line);
      bool all = true;
      for (int id : c.blocked) all = all && names(line, id, c.instance_prefix);
      if (all) stop = true;
    };
    ProcessEvaluator evaluator(options);
    evaluator.set_stop_flag(&stop);
    std::vector<Experiment> batch;
    for (int id : c.ids)
      batch.push_back(experiment(id, id, static_cast<std::uint32_t>(10 * id),
                                 c.instance_prefix + std::to_string(id), ""));
    const std::string error = error_of(evaluator, batch);
    EXPECT_NE(error.find("interrupted"), std::string::npos) << error;
    ASSERT_FALSE(beats.empty());
    // The line that named them all names nothing else: every slot holds a blocked call.
    const std::string& last = beats.back();
    EXPECT_EQ(
        last.rfind("heartbeat: " + std::to_string(c.blocked.size()) + " target-runner call", 0), 0u)
        << last;
    for (int id : c.ids) {
      const bool blocked = std::count(c.blocked.begin(), c.blocked.end(), id) > 0;
      EXPECT_EQ(names(last, id, c.instance_prefix), blocked) << id << ": " << last;
    }
    const bool finished_any = c.blocked.size() < c.ids.size();
    EXPECT_EQ(last.find("no call has finished yet") == std::string::npos, finished_any) << last;
    expect_no_children();
  }
}

TEST(ProcessEvaluator, NoHeartbeatWhenItIsOff) {
  // Off: a blocked call ends at its timeout without a single line.
  const fs::path dir = temp_dir();
  auto options = options_for(script(dir / "runner", "exec sleep 1000"), dir);
  options.timeout_seconds = 0.3;
  options.heartbeat_seconds = 0.0;
  std::vector<std::string> lines;
  options.log = [&](const std::string& line) { lines.push_back(line); };
  ProcessEvaluator evaluator(options);
  const std::string error = error_of(evaluator, {experiment(1, 1, 1, "i", "")});
  EXPECT_NE(error.find("timed out after 0.3 s"), std::string::npos) << error;
  EXPECT_TRUE(lines.empty()) << lines.front();
}

// ---------------------------------------------------------------------------------------------
// The open-file limit caps the calls at once instead of dying with "Too many open files".

TEST(OpenFileLimit, CallsThatFitTable) {
  struct Case {
    int requested;
    std::uint64_t limit, open;
    int expected;
  };
  const std::uint64_t unlimited = std::numeric_limits<std::uint64_t>::max();
  const std::vector<Case> cases = {
      {4, unlimited, 10, 4}, {100, 1024, 10, 100}, {1000, 1024, 10, 332}, {1000, 64, 5, 13},
      {5, 20, 10, 1},        {0, 1024, 10, 1},     {332, 1024, 10, 332},  {333, 1024, 10, 332},
  };
  for (const Case& c : cases)
    EXPECT_EQ(calls_within_open_file_limit(c.requested, c.limit, c.open), c.expected)
        << c.requested << " calls, limit " << c.limit << ", " << c.open << " open";
  EXPECT_EQ(open_files_needed(1000, 10), 10u + kFdsReserved + kFdsToStart + 3000u);
  EXPECT_GE(calls_within_open_file_limit(1000, open_files_needed(1000, 10), 10), 1000);
}

// Lowers this process's soft RLIMIT_NOFILE for its lifetime.
class SoftFileLimit {
 public:
  explicit SoftFileLimit(rlim_t soft) {
    ::getrlimit(RLIMIT_NOFILE, &old_);
    rlimit lowered = old_;
    lowered.rlim_cur = std::min<rlim_t>(soft, old_.rlim_max);
    ok_ = ::setrlimit(RLIMIT_NOFILE, &lowered) == 0;
  }
  ~SoftFileLimit() { ::setrlimit(RLIMIT_NOFILE, &old_); }
  bool ok() const { return ok_; }

 private:
  rlimit old_{};
  bool ok_ = false;
};

TEST(ProcessEvaluator, OpenFileLimitCapsTheCallsAtOnceTable) {
  struct Case {
    const char* name;
    rlim_t soft_limit;
    int parallel, batch;
    bool capped;
  };
  const std::vector<Case> cases = {
      {"far_beyond_the_limit", 64, 200, 60, true},       {"just_beyond", 48, 12, 20, true},
      {"batch_smaller_than_the_cap", 64, 200, 5, false}, {"within_the_limit", 64, 5, 30, false},
      {"tiny_limit_one_at_a_time", 24, 10, 6, true},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    const fs::path dir = temp_dir() / c.name;
    fs::create_directories(dir);
    const std::string runner = script(dir / "runner", "echo $1");
    auto options = options_for(runner, dir);
    options.parallel = c.parallel;
    std::vector<std::string> lines;
    options.log = [&](const std::string& line) { lines.push_back(line); };
    std::vector<Experiment> batch;
    for (int id = 1; id <= c.batch; ++id) batch.push_back(experiment(id, 1, 1, "i", ""));
    std::vector<Result> results;
    {
      SoftFileLimit limit(c.soft_limit);
      ASSERT_TRUE(limit.ok());
      ProcessEvaluator evaluator(options);
      ASSERT_NO_THROW(results = evaluator.evaluate(batch));
      ASSERT_NO_THROW(evaluator.evaluate(batch));  // said once only
    }
    ASSERT_EQ(results.size(), batch.size());
    for (int id = 1; id <= c.batch; ++id) EXPECT_EQ(results[id - 1].cost, id);
    if (c.capped) {
      ASSERT_EQ(lines.size(), 1u) << ::testing::PrintToString(lines);
      EXPECT_NE(lines[0].find("target-runner calls at once instead of " +
                              std::to_string(c.parallel) + " (parallel): the open-file limit is " +
                              std::to_string(c.soft_limit) + " (ulimit -n)"),
                std::string::npos)
          << lines[0];
      EXPECT_NE(lines[0].find("(ulimit -n "), std::string::npos) << lines[0];
    } else {
      EXPECT_TRUE(lines.empty()) << lines.front();
    }
    expect_no_children();
  }
}

}  // namespace
}  // namespace automode::race
