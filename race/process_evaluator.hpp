#pragma once
// The `process` evaluator: runs an irace target-runner (docs/target-runners.md) once per
// experiment.
//
// The call is irace's, argument for argument: `targetRunner ID IID SEED INSTANCE [BOUND]
// <command line>`. irace builds one string and hands it to /bin/sh unquoted, so the shell
// splits the instance string and the command line into words; we split them the same way (on
// spaces, tabs and newlines) but execute the runner directly, without a shell, so no quoting,
// globbing or variable expansion happens. BOUND (boundMax) is present only when boundMax > 0.
// The runner runs in execDir, with stdin from /dev/null, in its own process group.
//
// Unlike irace (where one warning on stderr kills the run), only stdout is parsed: one number =
// cost, two = cost and time (seconds), anything else is an error; numbers use R's syntax (Inf,
// -Inf, 1e3, 0x1A), and blanks are R's [[:space:]] (space, \t, \n, \r, \v, \f), so Windows line
// endings pass as they do in R irace. stderr is kept (its tail) and shown only when the call fails.
// A failure is a non-zero exit status, a signal, a timeout or unparsable output; the call is
// retried targetRunnerRetries times (each retry is logged), then evaluate() throws a RaceError with
// the exact argv, cwd, exit status or signal and the last lines of stderr and stdout, control
// characters escaped (\r, \t, \x01). docs/target-runners.md tells the whole story.
#include <atomic>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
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
  // What the executable is. irace's targetEvaluator is called `targetEvaluator ID IID SEED
  // INSTANCE N ID1 ... IDN` (N: the configurations of the batch, their IDs) and prints cost
  // [time]; messages call it "target evaluator". evaluator_options() sets the rest.
  bool is_target_evaluator = false;
  // The runner of a scenario with a targetEvaluator: it prints nothing or its time (irace:
  // "must be empty or just one number 'time'"); the result's cost is NaN.
  bool time_only = false;
  std::string exec_dir = ".";  // working directory of every run
  int retries = 0;             // extra attempts after a failed call (targetRunnerRetries)
  int parallel = 1;            // runs at once (<= 1: one at a time)
  std::int64_t bound_max = 0;  // > 0: passed as BOUND after the instance
  // irace's targetRunnerLauncher: when set, this program runs instead of the runner, with
  // launcher_args split into words after {targetRunner} is replaced by the runner and
  // {targetRunnerArgs} by the runner's arguments (targetRunnerLauncherArgs).
  std::string launcher;
  std::string launcher_args = "{targetRunner} {targetRunnerArgs}";
  // irace's aclib = 1 (GenericWrapper4AC runners): the call is `targetRunner [--cutoff BOUND]
  // --instance INSTANCE --seed SEED --config -SWITCH VALUE ...`, with the switches of
  // aclib_space (required then), and the output is read by parse_aclib_output.
  bool aclib = false;
  const ParameterSpace* aclib_space = nullptr;
  // Seconds per attempt; 0 = none. On timeout the runner's process group is killed.
  double timeout_seconds = 0.0;
  bool require_time = false;               // maxTime > 0: the runner must print cost and time
  double min_measurable_time = 0.01;       // a reported time is raised to this (seconds)
  std::size_t stderr_limit = 64 * 1024;    // bytes of stderr kept per run (the tail)
  std::size_t stdout_limit = 1024 * 1024;  // more stdout than this is an error
  int tail_lines = 20;                     // lines of stderr / stdout shown in an error
  // Seconds between two heartbeat lines; 0 = none. A heartbeat names the calls that have run
  // longer than this period and than kLongCallFactor times the median successful call.
  double heartbeat_seconds = 0.0;
  // Where the evaluator says what the user should know while it runs: heartbeats, retries,
  // the cap on calls at once. One line each, without the newline; empty = silent.
  std::function<void(const std::string&)> log;
  // Called with each call's command line (shell-quoted, as a shell would run it) before it
  // starts, retries included; empty = not called.
  std::function<void(const std::string&)> trace;
};

// A running call is "long" once it has run this many times the median successful call.
inline constexpr double kLongCallFactor = 10.0;
// Descriptors a running call holds (stdout and stderr pipes, a pidfd), the extra ones while
// it starts (the pipes' write ends), and those kept free for the rest of the program.
inline constexpr int kFdsPerCall = 3;
inline constexpr int kFdsToStart = 2;
inline constexpr int kFdsReserved = 16;

// How many calls fit at once in an open-file limit of `limit` descriptors with `open` in use:
// `requested` if they all fit, else as many as fit (at least 1). limit = UINT64_MAX: none.
int calls_within_open_file_limit(int requested, std::uint64_t limit, std::uint64_t open);
// The open-file limit that `calls` calls at once need with `open` descriptors in use.
std::uint64_t open_files_needed(int calls, std::uint64_t open);

// The options a scenario implies (targetRunner, execDir, targetRunnerRetries, parallel,
// boundMax, targetRunnerLauncher and its arguments, aclib, maxTime > 0, minMeasurableTime;
// with aclib the caller sets aclib_space); the timeout is automode's own (`--timeout`, else
// the scenario's `.automode_timeout`: the caller resolves which), as is the heartbeat.
ProcessEvaluatorOptions process_options(const Scenario& scenario, double timeout_seconds = 0.0);

// The options of a scenario's targetEvaluator, from its runner's: the same execDir, timeout,
// log and trace; one call at a time and no retry, as irace calls it; no launcher.
ProcessEvaluatorOptions evaluator_options(const ProcessEvaluatorOptions& runner,
                                          const std::string& target_evaluator);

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
  // The argv of one target evaluator call: the experiment's, then the batch's size and IDs.
  std::vector<std::string> evaluator_arguments(const Experiment& experiment,
                                               const std::vector<Experiment>& batch) const;

  const ProcessEvaluatorOptions& options() const { return options_; }

 private:
  // The BOUND argument (and AClib's --cutoff): the experiment's bound under capping, else
  // boundMax.
  std::string bound_text(const Experiment& experiment) const;

 public:
 private:
  void log(const std::string& line) const {
    if (options_.log) options_.log(line);
  }
  // Seconds after which a running call is long (see heartbeat_seconds).
  double long_call_seconds();

  ProcessEvaluatorOptions options_;
  const std::atomic<bool>* stop_ = nullptr;
  // Durations of the successful calls so far (seconds), and their median when known.
  std::vector<double> durations_;
  std::optional<double> median_;
  std::optional<std::chrono::steady_clock::time_point> last_heartbeat_;
  bool cap_reported_ = false;
};

// R's as.numeric() for one token, R's grammar of docs/numbers.md: decimal (1, -2.5, .5, 1.,
// 01, 1e3), hexadecimal (0x1A, 0x1p3), Inf / -Inf / infinity (any case). nullopt for NA, NaN
// (irace takes it for NA) and anything else.
std::optional<double> parse_r_number(std::string_view token);

// Parses a runner's stdout: one number (cost) or two (cost, time), separated by any of R's
// blanks (\r included). Throws RaceError with the problem ("should be one or two numbers, got
// 3", "'abc' is not a number"), the text shown with its control characters escaped.
Result parse_runner_output(std::string_view output, bool require_time = false,
                           double min_measurable_time = 0.01);

// An AClib runner's stdout, as irace 3.5 reads it: the line `Result of this algorithm run:
// {"status": "SUCCESS", "cost": C, "runtime": T, ...}`; status SUCCESS or TIMEOUT gives cost C
// and time T (both R numbers, unquoted; T raised to min_measurable_time); CRASHED, ABORT,
// another status, no such line, a cost or runtime missing or not a number, or a negative or
// infinite runtime throw RaceError saying which.
Result parse_aclib_output(std::string_view output, double min_measurable_time = 0.01);

// The runner's stdout when a targetEvaluator gives the cost: nothing (time unknown) or one
// number, the time (raised to min_measurable_time); the cost is NaN. Throws RaceError like
// parse_runner_output.
Result parse_time_only_output(std::string_view output, double min_measurable_time = 0.01);

// irace's targetEvaluator behind the race: the runner runs the experiments that are not
// `known` (all at once, as `runner` runs them), then the target evaluator is called for every
// experiment of the batch, one after the other, grouped by instance and seed in batch order
// (each group's configurations are the N IDs it is given). Its cost is the result's; its time,
// when it prints one, replaces the runner's. Results reach on_result as the evaluator's calls
// finish.
class ReevaluatingEvaluator final : public StreamingEvaluator {
 public:
  ReevaluatingEvaluator(std::unique_ptr<ProcessEvaluator> runner,
                        std::unique_ptr<ProcessEvaluator> target_evaluator);
  using StreamingEvaluator::evaluate;
  std::vector<Result> evaluate(const std::vector<Experiment>& batch,
                               const Listener& on_result) override;
  bool reevaluates() const override { return true; }

 private:
  std::unique_ptr<ProcessEvaluator> runner_;
  std::unique_ptr<ProcessEvaluator> evaluator_;
};

// Splits on spaces, tabs and newlines as sh does for an unquoted string (no quoting rules).
std::vector<std::string> split_words(std::string_view text);

// argv as one copy-pasteable shell line (words quoted only when needed; a word with control
// characters as bash's $'...' with them escaped).
std::string shell_quote(const std::vector<std::string>& argv);

// `text` with every control character escaped so that it shows on one line: \t, \r, \n, and
// \xNN for the others (and DEL). Other bytes, backslashes included, are kept.
std::string escape_control_characters(std::string_view text);
// `text` escaped and in double quotes, cut to `limit` characters of text ("..." marks a cut).
std::string quoted_output(std::string_view text, std::size_t limit = 80);

}  // namespace automode::race
