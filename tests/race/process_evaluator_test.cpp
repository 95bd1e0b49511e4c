// The process evaluator: irace's target-runner call (reference I§3), stdout-only parsing,
// failures explained with argv, cwd, status and stderr (I§6.1-3), retries, timeout, parallel.
#include "race/process_evaluator.hpp"

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "race/error.hpp"

namespace automode::race {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

fs::path temp_dir() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const fs::path dir =
      fs::temp_directory_path() /
      (std::string("automode-process-") + info->name() + "-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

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

std::string error_of(ProcessEvaluator& evaluator, const std::vector<Experiment>& batch) {
  try {
    evaluator.evaluate(batch);
  } catch (const RaceError& e) {
    return e.what();
  }
  return "no error";
}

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
  EXPECT_THROW(parse_runner_output(""), RaceError);
  EXPECT_THROW(parse_runner_output("1 2 3"), RaceError);
  EXPECT_THROW(parse_runner_output("NaN"), RaceError);
  EXPECT_THROW(parse_runner_output("1 -1"), RaceError);
  EXPECT_THROW(parse_runner_output("1", /*require_time=*/true), RaceError);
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
  const std::string runner = script(dir / "runner", "echo call >> calls\nsleep 30\necho 1");
  auto options = options_for(runner, dir);
  options.retries = 1;
  options.timeout_seconds = 0.3;
  ProcessEvaluator evaluator(options);
  const auto start = Clock::now();
  const std::string error = error_of(evaluator, {experiment(2, 1, 1, "i", "")});
  EXPECT_LT(Clock::now() - start, std::chrono::seconds(5));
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
  // The grandchild keeps stdout open; the result is known when the runner exits.
  const std::string runner = script(dir / "runner", "echo 2\nsleep 3 &");
  ProcessEvaluator evaluator(options_for(runner, dir));
  const auto start = Clock::now();
  EXPECT_EQ(evaluator.evaluate({experiment(1, 1, 1, "i", "")})[0].cost, 2.0);
  EXPECT_LT(Clock::now() - start, std::chrono::milliseconds(2500));
}

TEST(ProcessEvaluator, ParallelResultsInBatchOrder) {
  const fs::path dir = temp_dir();
  // Later configurations finish first.
  const std::string runner = script(dir / "runner", "sleep 0.$(( 5 - $1 ))\necho $1 $2");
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
  const auto parallel = evaluator.evaluate(
      batch, [&](std::size_t index, const Result&) { completion.push_back(index); });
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
  const std::string runner = script(dir / "runner", "if [ $1 = 1 ]; then sleep 30; fi\nexit 3");
  auto options = options_for(runner, dir);
  options.parallel = 2;
  ProcessEvaluator evaluator(options);
  const auto start = Clock::now();
  const std::string error =
      error_of(evaluator, {experiment(1, 1, 1, "i", ""), experiment(2, 1, 1, "i", "")});
  EXPECT_LT(Clock::now() - start, std::chrono::seconds(5));
  EXPECT_NE(error.find("configuration 2"), std::string::npos) << error;
  expect_no_children();
}

TEST(ProcessEvaluator, StopFlagInterrupts) {
  const fs::path dir = temp_dir();
  const std::string runner = script(dir / "runner", "sleep 30\necho 1");
  ProcessEvaluator evaluator(options_for(runner, dir));
  std::atomic<bool> stop{false};
  evaluator.set_stop_flag(&stop);
  std::thread raiser([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
    stop = true;
  });
  const auto start = Clock::now();
  const std::string error = error_of(evaluator, {experiment(1, 1, 1, "i", "")});
  raiser.join();
  EXPECT_LT(Clock::now() - start, std::chrono::seconds(5));
  EXPECT_NE(error.find("interrupted"), std::string::npos) << error;
  expect_no_children();
}

TEST(ProcessEvaluator, RejectsMissingOrNonExecutableRunner) {
  const fs::path dir = temp_dir();
  EXPECT_THROW(ProcessEvaluator(options_for((dir / "missing").string(), dir)), RaceError);
  std::ofstream(dir / "plain") << "echo 1\n";
  fs::permissions(dir / "plain", fs::perms::owner_read | fs::perms::owner_write);
  try {
    ProcessEvaluator evaluator(options_for((dir / "plain").string(), dir));
    FAIL() << "accepted a non-executable runner";
  } catch (const RaceError& e) {
    EXPECT_NE(std::string(e.what()).find("not executable"), std::string::npos) << e.what();
  }
  const std::string runner = script(dir / "runner", "echo 1");
  EXPECT_THROW(ProcessEvaluator(options_for(runner, dir / "nodir")), RaceError);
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

}  // namespace
}  // namespace automode::race
