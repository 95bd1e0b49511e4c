#pragma once
// The `process` evaluator: runs an irace target-runner (reference I§3) once per experiment.
//
// The call is irace's, argument for argument: `targetRunner ID IID SEED INSTANCE [BOUND]
// <command line>`. irace builds one string and hands it to /bin/sh unquoted, so the shell
// splits the instance string and the command line into words; we split them the same way (on
// spaces, tabs and newlines) but execute the runner directly, without a shell, so no quoting,
// globbing or variable expansion happens. BOUND (boundMax) is present only when boundMax > 0.
// The runner runs in execDir, with stdin from /dev/null, in its own process group.
//
// Unlike irace (pain point I§6.1), only stdout is parsed: one number = cost, two = cost and
// time (seconds), anything else is an error; numbers use R's syntax (Inf, -Inf, 1e3, 0x1A).
// stderr is kept (its tail) and shown only when the call fails. A failure is a non-zero exit
// status, a signal, a timeout or unparsable output; the call is retried targetRunnerRetries
// times, then evaluate() throws a RaceError with the exact argv, cwd, exit status or signal
// and the last lines of stderr and stdout.
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "race/evaluator.hpp"
#include "race/scenario.hpp"

namespace automode::race {

// An evaluator that reports each result as soon as it is known, in completion order (the
// journal records experiments this way, so an interrupted step loses none that finished).
class StreamingEvaluator : public Evaluator {
 public:
  // Called from the thread that called evaluate(); `index` is the position in the batch.
  using Listener = std::function<void(std::size_t index, const Result& result)>;
  virtual std::vector<Result> evaluate(const std::vector<Experiment>& batch,
                                       const Listener& on_result) = 0;
  std::vector<Result> evaluate(const std::vector<Experiment>& batch) override {
    return evaluate(batch, Listener{});
  }
};

struct ProcessEvaluatorOptions {
  // The executable; a relative path is taken from the current directory (made absolute at
  // construction), not from execDir.
  std::string target_runner;
  std::string exec_dir = ".";  // working directory of every run
  int retries = 0;             // extra attempts after a failed call (targetRunnerRetries)
  int parallel = 1;            // runs at once (<= 1: one at a time)
  std::int64_t bound_max = 0;  // > 0: passed as BOUND after the instance
  // Seconds per attempt; 0 = none. On timeout the runner's process group is killed.
  double timeout_seconds = 0.0;
  bool require_time = false;               // maxTime > 0: the runner must print cost and time
  double min_measurable_time = 0.01;       // a reported time is raised to this (seconds)
  std::size_t stderr_limit = 64 * 1024;    // bytes of stderr kept per run (the tail)
  std::size_t stdout_limit = 1024 * 1024;  // more stdout than this is an error
  int tail_lines = 20;                     // lines of stderr / stdout shown in an error
};

// The options a scenario implies (targetRunner, execDir, targetRunnerRetries, parallel,
// boundMax, maxTime > 0, minMeasurableTime); the timeout is automode's own option.
ProcessEvaluatorOptions process_options(const Scenario& scenario, double timeout_seconds = 0.0);

class ProcessEvaluator final : public StreamingEvaluator {
 public:
  // Throws RaceError when the runner is not an executable file or execDir is not a directory.
  explicit ProcessEvaluator(ProcessEvaluatorOptions options);

  using StreamingEvaluator::evaluate;
  // Runs the batch with up to `parallel` children at once; results in batch order. On the
  // first call that still fails after its retries (or when the stop flag is raised) every
  // running child is killed and reaped, then RaceError is thrown.
  std::vector<Result> evaluate(const std::vector<Experiment>& batch,
                               const Listener& on_result) override;

  // When set and raised (e.g. by the caller's SIGINT handler), evaluate() kills its children
  // and throws RaceError("interrupted ..."). The flag must outlive the evaluator's use.
  void set_stop_flag(const std::atomic<bool>* stop) { stop_ = stop; }

  // The argv of one experiment, as irace's shell would split it (argv[0] = the runner).
  std::vector<std::string> arguments(const Experiment& experiment) const;

  const ProcessEvaluatorOptions& options() const { return options_; }

 private:
  ProcessEvaluatorOptions options_;
  const std::atomic<bool>* stop_ = nullptr;
};

// R's as.numeric() for one token: decimal (1, -2.5, .5, 1e3), hexadecimal (0x1A, 0x1p3),
// Inf / -Inf / infinity (any case). nullopt for NA, NaN and anything else.
std::optional<double> parse_r_number(std::string_view token);

// Parses a runner's stdout: one number (cost) or two (cost, time). Throws RaceError with the
// problem ("should be one or two numbers, got 3", "'abc' is not a number").
Result parse_runner_output(std::string_view output, bool require_time = false,
                           double min_measurable_time = 0.01);

// Splits on spaces, tabs and newlines as sh does for an unquoted string (no quoting rules).
std::vector<std::string> split_words(std::string_view text);

// argv as one copy-pasteable shell line (words quoted only when needed).
std::string shell_quote(const std::vector<std::string>& argv);

}  // namespace automode::race
