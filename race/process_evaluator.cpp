#include "race/process_evaluator.hpp"

#include <dirent.h>
#include <fcntl.h>
#include <fmt/format.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/resource.h>
#include <sys/syscall.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <deque>
#include <filesystem>
#include <functional>
#include <limits>
#include <memory>

#include "base/numbers.hpp"
#include "race/error.hpp"
#include "race/expression.hpp"
#include "race/progress.hpp"

namespace automode::race {
namespace {

using Clock = std::chrono::steady_clock;

// The blanks of an unquoted sh word list (IFS) and of R's [[:space:]], which splits output.
bool is_blank(char c) { return c == ' ' || c == '\t' || c == '\n'; }
bool is_r_space(char c) { return is_blank(c) || c == '\r' || c == '\v' || c == '\f'; }

bool is_control(unsigned char c) { return c < 0x20 || c == 0x7f; }

std::vector<std::string> split_on(std::string_view text, bool (*blank)(char)) {
  std::vector<std::string> words;
  std::size_t i = 0;
  while (i < text.size()) {
    while (i < text.size() && blank(text[i])) ++i;
    const std::size_t start = i;
    while (i < text.size() && !blank(text[i])) ++i;
    if (i > start) words.emplace_back(text.substr(start, i - start));
  }
  return words;
}

bool is_digit(char c) { return c >= '0' && c <= '9'; }

// The last `n` lines of `text`, each indented and with its control characters escaped (a
// Windows line ending shows as \r), or "(empty)".
std::string tail_lines(const std::string& text, int n, bool cut) {
  std::vector<std::string_view> lines;
  std::string_view t = text;
  while (!t.empty() && t.back() == '\n') t.remove_suffix(1);
  if (t.empty()) return text.empty() ? "    (empty)\n" : "    (empty lines only)\n";
  for (std::size_t pos = 0;;) {
    const std::size_t nl = t.find('\n', pos);
    lines.push_back(
        t.substr(pos, nl == std::string_view::npos ? std::string_view::npos : nl - pos));
    if (nl == std::string_view::npos) break;
    pos = nl + 1;
  }
  const std::size_t first = lines.size() > static_cast<std::size_t>(n) ? lines.size() - n : 0;
  std::string out = first > 0 || cut ? "    ...\n" : "";
  for (std::size_t i = first; i < lines.size(); ++i) {
    out += "    | ";
    out += escape_control_characters(lines[i]);
    out += '\n';
  }
  return out;
}

std::string describe_status(int status) {
  if (WIFEXITED(status)) return fmt::format("exit status {}", WEXITSTATUS(status));
  if (WIFSIGNALED(status)) {
    const int sig = WTERMSIG(status);
    const char* name = sigabbrev_np(sig);
    return fmt::format("killed by signal {}{}", sig, name ? fmt::format(" (SIG{})", name) : "");
  }
  return fmt::format("wait status {}", status);
}

void close_fd(int& fd) {
  if (fd >= 0) ::close(fd);
  fd = -1;
}

// One attempt of one experiment.
struct Child {
  std::size_t index = 0;
  int attempt = 0;  // 0 = first call
  Clock::time_point started;
  pid_t pid = -1;
  int out = -1, err = -1, pidfd = -1;
  std::string out_text, err_text;
  bool out_overflow = false, err_cut = false;
  bool has_deadline = false, timed_out = false;
  Clock::time_point deadline;
};

// The running children; the destructor kills and reaps whatever is still running, so an
// exception (a failed call, an interruption) never leaves a child or a zombie behind.
class Pool {
 public:
  explicit Pool(const ProcessEvaluatorOptions& options) : options_(options) {}
  Pool(const Pool&) = delete;
  Pool& operator=(const Pool&) = delete;
  ~Pool() {
    for (auto& c : children) {
      if (c->pid > 0) {
        ::kill(-c->pid, SIGKILL);
        int status = 0;
        while (::waitpid(c->pid, &status, 0) < 0 && errno == EINTR) {
        }
      }
      close_fd(c->out);
      close_fd(c->err);
      close_fd(c->pidfd);
    }
  }

  // Reads what is available; closes the descriptor at end of file.
  void drain(Child& c, int& fd, bool is_stdout) {
    char buffer[65536];
    while (fd >= 0) {
      const ssize_t got = ::read(fd, buffer, sizeof buffer);
      if (got > 0) {
        if (is_stdout) {
          if (c.out_text.size() + static_cast<std::size_t>(got) > options_.stdout_limit) {
            c.out_overflow = true;
          } else {
            c.out_text.append(buffer, static_cast<std::size_t>(got));
          }
        } else {
          c.err_text.append(buffer, static_cast<std::size_t>(got));
          // Keep only the tail, trimming in large steps to stay linear.
          if (c.err_text.size() > 2 * options_.stderr_limit) {
            c.err_text.erase(0, c.err_text.size() - options_.stderr_limit);
            c.err_cut = true;
          }
        }
        continue;
      }
      if (got < 0 && errno == EINTR) continue;
      if (got < 0 && (errno == EAGAIN || errno == EWOULDBLOCK)) return;
      close_fd(fd);  // end of file or a read error
    }
  }

  std::vector<std::unique_ptr<Child>> children;

 private:
  const ProcessEvaluatorOptions& options_;
};

// The descriptors this process has open (/proc/self/fd); a guess when /proc is missing.
std::uint64_t open_descriptors() {
  DIR* dir = ::opendir("/proc/self/fd");
  if (!dir) return 32;
  std::uint64_t n = 0;
  while (const dirent* entry = ::readdir(dir))
    if (entry->d_name[0] != '.') ++n;
  ::closedir(dir);
  return n > 0 ? n - 1 : 0;  // minus the directory's own descriptor
}

// The soft RLIMIT_NOFILE; UINT64_MAX when unlimited or unknown.
std::uint64_t open_file_limit() {
  rlimit limit{};
  if (::getrlimit(RLIMIT_NOFILE, &limit) != 0 || limit.rlim_cur == RLIM_INFINITY)
    return std::numeric_limits<std::uint64_t>::max();
  return static_cast<std::uint64_t>(limit.rlim_cur);
}

}  // namespace

std::vector<std::string> split_words(std::string_view text) { return split_on(text, is_blank); }

std::string escape_control_characters(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (const char ch : text) {
    const auto c = static_cast<unsigned char>(ch);
    if (!is_control(c)) {
      out += ch;
    } else if (c == '\t') {
      out += "\\t";
    } else if (c == '\r') {
      out += "\\r";
    } else if (c == '\n') {
      out += "\\n";
    } else {
      out += fmt::format("\\x{:02x}", c);
    }
  }
  return out;
}

std::string quoted_output(std::string_view text, std::size_t limit) {
  std::string out(1, '"');
  out += escape_control_characters(text.substr(0, limit));
  out += text.size() > limit ? "...\"" : "\"";
  return out;
}

int calls_within_open_file_limit(int requested, std::uint64_t limit, std::uint64_t open) {
  requested = std::max(1, requested);
  if (limit == std::numeric_limits<std::uint64_t>::max()) return requested;
  const std::uint64_t fixed = open + kFdsReserved + kFdsToStart;
  if (limit <= fixed + kFdsPerCall) return 1;
  const std::uint64_t fit = (limit - fixed) / kFdsPerCall;
  return fit >= static_cast<std::uint64_t>(requested) ? requested : static_cast<int>(fit);
}

std::uint64_t open_files_needed(int calls, std::uint64_t open) {
  return open + kFdsReserved + kFdsToStart +
         static_cast<std::uint64_t>(std::max(1, calls)) * kFdsPerCall;
}

std::string shell_quote(const std::vector<std::string>& argv) {
  std::string out;
  for (const auto& word : argv) {
    if (!out.empty()) out += ' ';
    const bool safe = !word.empty() && std::all_of(word.begin(), word.end(), [](char c) {
      return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || is_digit(c) ||
             std::string_view("_./=:,+-@%").find(c) != std::string_view::npos;
    });
    if (safe) {
      out += word;
      continue;
    }
    if (std::any_of(word.begin(), word.end(),
                    [](char c) { return is_control(static_cast<unsigned char>(c)); })) {
      // bash's $'...' keeps the word copy-pasteable and on one line.
      out += "$'";
      for (char c : word) {
        if (c == '\\' || c == '\'') out += '\\';
        if (is_control(static_cast<unsigned char>(c))) {
          out += escape_control_characters(std::string_view(&c, 1));
        } else {
          out += c;
        }
      }
      out += '\'';
      continue;
    }
    out += '\'';
    for (char c : word) {
      if (c == '\'') {
        out += "'\\''";
      } else {
        out += c;
      }
    }
    out += '\'';
  }
  return out;
}

std::optional<double> parse_r_number(std::string_view token) {
  // R's grammar as as.numeric() reads it (docs/numbers.md); irace takes NaN for NA.
  const auto value = base::parse_r_as_numeric(token);
  if (!value || std::isnan(*value)) return std::nullopt;
  return value;
}

Result parse_runner_output(std::string_view output, bool require_time, double min_measurable_time) {
  const auto words = split_on(output, is_r_space);
  if (words.empty()) {
    throw RaceError(
        fmt::format("output should be one or two numbers (cost [time]), got {} on stdout: {}",
                    output.empty() ? "nothing" : "only blanks", quoted_output(output)));
  }
  std::vector<double> numbers;
  for (const auto& word : words) {
    const auto number = parse_r_number(word);
    if (!number) {
      throw RaceError(
          fmt::format("output should be one or two numbers (cost [time]), but '{}' is not a number",
                      escape_control_characters(word)));
    }
    numbers.push_back(*number);
  }
  if (numbers.size() > 2) {
    throw RaceError(fmt::format("output should be one or two numbers (cost [time]), got {} numbers",
                                numbers.size()));
  }
  Result result;
  result.cost = numbers[0];
  if (numbers.size() == 2) {
    if (numbers[1] < 0) {
      throw RaceError(fmt::format("the time printed by the target runner is negative: {}",
                                  escape_control_characters(words[1])));
    }
    result.time = std::max(numbers[1], min_measurable_time);
  } else if (require_time) {
    throw RaceError(
        "output should be two numbers (cost time) because maxTime > 0 or capping = 1, got only "
        "one number");
  }
  return result;
}

Result parse_time_only_output(std::string_view output, double min_measurable_time) {
  const auto words = split_on(output, is_r_space);
  Result result;
  result.cost = std::numeric_limits<double>::quiet_NaN();
  if (words.empty()) return result;
  if (words.size() > 1) {
    throw RaceError(fmt::format(
        "output should be nothing or one number (the time: a targetEvaluator prints the cost), "
        "got {} words: {}",
        words.size(), quoted_output(output)));
  }
  const auto time = parse_r_number(words[0]);
  if (!time) {
    throw RaceError(fmt::format(
        "output should be nothing or one number (the time: a targetEvaluator prints the cost), "
        "but '{}' is not a number",
        escape_control_characters(words[0])));
  }
  if (*time < 0 || std::isinf(*time)) {
    throw RaceError(fmt::format("the time printed by the target runner is {}: {}",
                                *time < 0 ? "negative" : "not finite",
                                escape_control_characters(words[0])));
  }
  result.time = std::max(*time, min_measurable_time);
  return result;
}

namespace {

// The text of `"key": VALUE` in `text` where VALUE matches irace's pattern: a double-quoted
// string without quotes (`quoted`) or a run of characters up to a blank, ',' or '}'; nullopt
// when the key is not there or its value does not match (R's regmatches gives NA).
std::optional<std::string> aclib_value(std::string_view text, std::string_view key, bool quoted) {
  const std::string pattern = fmt::format("\"{}\":", key);
  for (std::size_t at = text.find(pattern); at != std::string_view::npos;
       at = text.find(pattern, at + 1)) {
    std::size_t v = at + pattern.size();
    while (v < text.size() && is_r_space(text[v])) ++v;
    if (quoted) {
      if (v >= text.size() || text[v] != '"') continue;
      const std::size_t end = text.find('"', v + 1);
      if (end == std::string_view::npos || end == v + 1) continue;
      return std::string(text.substr(v + 1, end - v - 1));
    }
    std::size_t end = v;
    while (end < text.size() && !is_r_space(text[end]) && text[end] != ',' && text[end] != '}')
      ++end;
    if (end > v) return std::string(text.substr(v, end - v));
  }
  return std::nullopt;
}

}  // namespace

Result parse_aclib_output(std::string_view output, double min_measurable_time) {
  // irace's regular expression "Result of this algorithm run:\\s*\\{(.+)\\}\\s*\n": from the
  // first marker followed by '{', the text up to the last '}' followed by blanks that hold a
  // newline. The end of the output counts as a newline here (irace joins the output's lines
  // without a final one, so there the line cannot be the last).
  constexpr std::string_view kMarker = "Result of this algorithm run:";
  std::string_view text;
  bool found = false;
  for (std::size_t marker = output.find(kMarker); marker != std::string_view::npos && !found;
       marker = output.find(kMarker, marker + 1)) {
    std::size_t open = marker + kMarker.size();
    while (open < output.size() && is_r_space(output[open])) ++open;
    if (open >= output.size() || output[open] != '{') continue;
    for (std::size_t k = output.size(); k-- > open + 2;) {
      if (output[k] != '}') continue;
      std::size_t after = k + 1;
      bool newline = false;
      while (after < output.size() && is_r_space(output[after]) && !newline)
        newline = output[after++] == '\n';
      if (newline || after == output.size()) {
        text = output.substr(open + 1, k - open - 1);
        found = true;
        break;
      }
    }
  }
  if (!found)
    throw RaceError(
        "not valid AClib output (aclib = 1): no line 'Result of this algorithm run: {...}' on "
        "stdout");

  const std::optional<std::string> status = aclib_value(text, "status", true);
  if (!status)
    throw RaceError(fmt::format("not valid AClib output (aclib = 1): no \"status\" in {}",
                                quoted_output(text)));
  if (*status == "CRASHED" || *status == "ABORT")
    throw RaceError(fmt::format("the target runner returned AClib status {}",
                                escape_control_characters(*status)));
  if (*status != "SUCCESS" && *status != "TIMEOUT")
    throw RaceError(
        fmt::format("not valid AClib output status {} (SUCCESS, TIMEOUT, CRASHED or ABORT)",
                    quoted_output(*status)));
  const std::optional<std::string> cost_text = aclib_value(text, "cost", false);
  const std::optional<std::string> time_text = aclib_value(text, "runtime", false);
  const std::optional<double> cost = cost_text ? parse_r_number(*cost_text) : std::nullopt;
  const std::optional<double> time = time_text ? parse_r_number(*time_text) : std::nullopt;
  if (!cost && !time)
    throw RaceError(
        fmt::format("not valid cost or runtime in AClib output: {}", quoted_output(text)));
  if (!cost)
    throw RaceError(
        fmt::format("the AClib cost is not a number: {}",
                    cost_text ? escape_control_characters(*cost_text) : std::string("missing")));
  if (!time)
    throw RaceError(
        fmt::format("the AClib runtime is not a number: {}",
                    time_text ? escape_control_characters(*time_text) : std::string("missing")));
  if (std::isinf(*time))
    throw RaceError(
        fmt::format("the AClib runtime is not finite: {}", escape_control_characters(*time_text)));
  if (*time < 0)
    throw RaceError(
        fmt::format("the AClib runtime is negative: {}", escape_control_characters(*time_text)));
  Result result;
  result.cost = *cost;
  result.time = std::max(*time, min_measurable_time);
  return result;
}

ProcessEvaluatorOptions process_options(const Scenario& scenario, double timeout_seconds) {
  ProcessEvaluatorOptions options;
  options.target_runner = scenario.target_runner;
  options.exec_dir = scenario.exec_dir;
  options.retries = scenario.target_runner_retries;
  options.parallel = std::max(1, scenario.parallel);
  options.bound_max = scenario.bound_max;
  options.launcher = scenario.target_runner_launcher;
  options.launcher_args = scenario.target_runner_args;
  options.aclib = scenario.aclib;
  options.timeout_seconds = timeout_seconds;
  options.require_time = scenario.max_time > 0 || scenario.capping;
  options.min_measurable_time = scenario.min_measurable_time;
  options.time_only = !scenario.target_evaluator.empty();
  return options;
}

ProcessEvaluatorOptions evaluator_options(const ProcessEvaluatorOptions& runner,
                                          const std::string& target_evaluator) {
  ProcessEvaluatorOptions options;
  options.target_runner = target_evaluator;
  options.is_target_evaluator = true;
  options.exec_dir = runner.exec_dir;
  options.timeout_seconds = runner.timeout_seconds;
  options.min_measurable_time = runner.min_measurable_time;
  options.stderr_limit = runner.stderr_limit;
  options.stdout_limit = runner.stdout_limit;
  options.tail_lines = runner.tail_lines;
  options.log = runner.log;
  options.trace = runner.trace;
  return options;
}

ProcessEvaluator::ProcessEvaluator(ProcessEvaluatorOptions options) : options_(std::move(options)) {
  namespace fs = std::filesystem;
  std::error_code ec;
  // An executable file, made absolute; `name` is the scenario option it comes from.
  const auto program = [&](const std::string& path, const char* name) {
    const fs::path absolute = fs::absolute(path, ec);
    if (ec || !fs::is_regular_file(absolute, ec))
      throw RaceError(fmt::format("{} '{}' is not a file", name, path));
    if (::access(absolute.c_str(), X_OK) != 0)
      throw RaceError(
          fmt::format("{} '{}' is not executable (chmod +x it)", name, absolute.string()));
    return absolute.lexically_normal().string();
  };
  const char* const name = options_.is_target_evaluator ? "targetEvaluator" : "targetRunner";
  if (options_.target_runner.empty()) throw RaceError(fmt::format("{} is empty", name));
  if (options_.is_target_evaluator && (options_.aclib || !options_.launcher.empty()))
    throw RaceError("a targetEvaluator is called directly: no aclib, no launcher");
  if (options_.aclib && options_.time_only)
    throw RaceError(
        "aclib = 1 and a targetEvaluator do not go together: an AClib runner prints its cost, "
        "and with a targetEvaluator the runner must print nothing or its time (as irace)");
  if (options_.aclib && options_.aclib_space == nullptr)
    throw RaceError("aclib = 1 needs the parameter space (its switches make the call)");
  if (options_.launcher.empty()) {
    options_.target_runner = program(options_.target_runner, name);
  } else {
    // As irace: the launcher must be executable; the runner is only its argument.
    options_.launcher = program(options_.launcher, "targetRunnerLauncher");
    options_.target_runner = fs::absolute(options_.target_runner, ec).lexically_normal().string();
    for (const char* placeholder : {"{targetRunner}", "{targetRunnerArgs}"})
      if (options_.launcher_args.find(placeholder) == std::string::npos)
        throw RaceError(fmt::format("targetRunnerLauncherArgs '{}' must contain '{}'",
                                    escape_control_characters(options_.launcher_args),
                                    placeholder));
  }
  const fs::path dir = fs::absolute(options_.exec_dir.empty() ? "." : options_.exec_dir, ec);
  if (ec || !fs::is_directory(dir, ec)) {
    throw RaceError(fmt::format("execDir '{}' is not a directory", options_.exec_dir));
  }
  options_.exec_dir = dir.lexically_normal().string();
  if (options_.retries < 0) throw RaceError("targetRunnerRetries must be >= 0");
  if (options_.timeout_seconds < 0) throw RaceError("the target runner timeout must be >= 0");
  options_.parallel = std::max(1, options_.parallel);
}

double ProcessEvaluator::long_call_seconds() {
  if (!median_ && !durations_.empty()) {
    std::vector<double> d = durations_;
    const std::size_t m = d.size() / 2;
    std::nth_element(d.begin(), d.begin() + static_cast<std::ptrdiff_t>(m), d.end());
    double median = d[m];
    if (d.size() % 2 == 0)
      median =
          0.5 * (median + *std::max_element(d.begin(), d.begin() + static_cast<std::ptrdiff_t>(m)));
    median_ = median;
  }
  return std::max(options_.heartbeat_seconds, median_ ? kLongCallFactor * *median_ : 0.0);
}

std::string ProcessEvaluator::bound_text(const Experiment& e) const {
  // irace pastes a bound capping computed as R prints a double; boundMax as an integer.
  return e.bound ? r_as_character(*e.bound) : std::to_string(options_.bound_max);
}

std::vector<std::string> ProcessEvaluator::arguments(const Experiment& e) const {
  std::vector<std::string> args;  // the runner's, after its name
  const auto add_words = [&](std::string_view text) {
    for (auto& word : split_words(text)) args.push_back(std::move(word));
  };
  if (options_.aclib) {
    if (e.configuration == nullptr)
      throw RaceError(fmt::format("aclib = 1: configuration {} has no values to pass", id_of(e)));
    // irace's AClib call: [--cutoff BOUND] --instance I --seed S --config -SWITCH VALUE ...
    if (options_.bound_max > 0) args.insert(args.end(), {"--cutoff", bound_text(e)});
    args.push_back("--instance");
    add_words(e.instance);
    args.insert(args.end(), {"--seed", std::to_string(e.seed), "--config"});
    const ParameterSpace& space = *options_.aclib_space;
    for (std::size_t p = 0; p < space.size(); ++p) {
      if ((*e.configuration)[p].na) continue;
      add_words(fmt::format("-{} {}", space[p].label, space.format_value(*e.configuration, p)));
    }
  } else {
    args = {id_of(e), iid_of(e), std::to_string(e.seed)};
    add_words(e.instance);
    if (options_.bound_max > 0) args.push_back(bound_text(e));
    add_words(e.command_line);
  }
  if (options_.launcher.empty()) {
    args.insert(args.begin(), options_.target_runner);
    return args;
  }
  // irace replaces {targetRunner}, then {targetRunnerArgs} (the arguments joined by spaces),
  // and the shell splits the result.
  std::string joined;
  for (const std::string& a : args) joined += joined.empty() ? a : " " + a;
  const auto replace_all = [](std::string text, std::string_view from, const std::string& to) {
    for (std::size_t at = text.find(from); at != std::string::npos;
         at = text.find(from, at + to.size()))
      text.replace(at, from.size(), to);
    return text;
  };
  const std::string line =
      replace_all(replace_all(options_.launcher_args, "{targetRunner}", options_.target_runner),
                  "{targetRunnerArgs}", joined);
  std::vector<std::string> argv{options_.launcher};
  for (auto& word : split_words(line)) argv.push_back(std::move(word));
  return argv;
}

ReevaluatingEvaluator::ReevaluatingEvaluator(std::unique_ptr<ProcessEvaluator> runner,
                                             std::unique_ptr<ProcessEvaluator> target_evaluator)
    : runner_(std::move(runner)), evaluator_(std::move(target_evaluator)) {
  if (!runner_->options().time_only)
    throw RaceError("the runner of a targetEvaluator scenario must print nothing or its time");
  if (!evaluator_->options().is_target_evaluator)
    throw RaceError("ReevaluatingEvaluator needs a target evaluator");
}

std::vector<Result> ReevaluatingEvaluator::evaluate(const std::vector<Experiment>& batch,
                                                    const Listener& on_result) {
  // The target-runner for the experiments the race has no result for.
  std::vector<Experiment> to_run;
  std::vector<std::size_t> run_index;
  for (std::size_t k = 0; k < batch.size(); ++k)
    if (!batch[k].known) {
      to_run.push_back(batch[k]);
      run_index.push_back(k);
    }
  std::vector<std::optional<double>> runner_time(batch.size());
  if (!to_run.empty()) {
    const std::vector<Result> ran = runner_->evaluate(to_run);
    for (std::size_t k = 0; k < ran.size(); ++k) runner_time[run_index[k]] = ran[k].time;
  }
  // Then the evaluator, per instance and seed, in batch order.
  std::vector<Result> results(batch.size());
  std::vector<bool> done(batch.size(), false);
  for (std::size_t first = 0; first < batch.size(); ++first) {
    if (done[first]) continue;
    std::vector<Experiment> group;
    std::vector<std::size_t> index;
    for (std::size_t k = first; k < batch.size(); ++k)
      if (!done[k] && batch[k].instance_index == batch[first].instance_index &&
          batch[k].instance_label == batch[first].instance_label &&
          batch[k].seed == batch[first].seed) {
        group.push_back(batch[k]);
        index.push_back(k);
        done[k] = true;
      }
    const Listener report = [&](std::size_t g, const Result& r) {
      Result result = r;
      if (!result.time) result.time = runner_time[index[g]];
      results[index[g]] = result;
      if (on_result) on_result(index[g], result);
    };
    const std::vector<Result> scored = evaluator_->evaluate(group, report);
    for (std::size_t g = 0; g < scored.size(); ++g) {
      results[index[g]] = scored[g];
      if (!scored[g].time) results[index[g]].time = runner_time[index[g]];
    }
  }
  return results;
}

std::vector<std::string> ProcessEvaluator::evaluator_arguments(
    const Experiment& e, const std::vector<Experiment>& batch) const {
  // irace: targetEvaluator ID IID SEED INSTANCE N ID1 ... IDN, split by the shell.
  std::vector<std::string> argv{options_.target_runner, id_of(e), iid_of(e),
                                std::to_string(e.seed)};
  for (auto& word : split_words(e.instance)) argv.push_back(std::move(word));
  argv.push_back(std::to_string(batch.size()));
  for (const Experiment& other : batch) argv.push_back(id_of(other));
  return argv;
}

std::vector<Result> ProcessEvaluator::evaluate(const std::vector<Experiment>& batch,
                                               const Listener& on_result) {
  std::vector<Result> results(batch.size());
  std::vector<std::vector<std::string>> argvs;
  argvs.reserve(batch.size());
  for (const auto& e : batch)
    argvs.push_back(options_.is_target_evaluator ? evaluator_arguments(e, batch) : arguments(e));
  const std::string program = options_.is_target_evaluator ? "target evaluator" : "target runner";
  // What went wrong in each earlier attempt of an experiment, for the final message.
  std::vector<std::vector<std::string>> failures(batch.size());

  // (index, attempt) still to start; retries go to the front so they finish early.
  std::deque<std::pair<std::size_t, int>> pending;
  for (std::size_t i = 0; i < batch.size(); ++i) pending.emplace_back(i, 0);
  Pool pool(options_);
  const auto timeout = std::chrono::duration_cast<Clock::duration>(
      std::chrono::duration<double>(options_.timeout_seconds));
  const auto seconds = [](Clock::duration d) { return std::chrono::duration<double>(d).count(); };

  // Calls at once: --parallel, unless the open-file limit cannot hold that many pipes.
  const std::uint64_t limit = open_file_limit();
  const std::uint64_t open = open_descriptors();
  const int parallel = calls_within_open_file_limit(options_.parallel, limit, open);
  if (parallel < options_.parallel && batch.size() > static_cast<std::size_t>(parallel) &&
      !cap_reported_) {
    cap_reported_ = true;
    log(fmt::format(
        "at most {} target-runner calls at once instead of {} (parallel): the "
        "open-file limit is {} (ulimit -n) and each call holds {} descriptors; "
        "raise it to {} (ulimit -n {}) to run {} at once",
        parallel, options_.parallel, limit, kFdsPerCall, open_files_needed(options_.parallel, open),
        open_files_needed(options_.parallel, open), options_.parallel));
  }

  const auto start = [&](std::size_t index, int attempt) {
    auto child = std::make_unique<Child>();
    child->index = index;
    child->attempt = attempt;
    int out_pipe[2], err_pipe[2];
    const auto pipe_error = [&](int error) {
      std::string advice;
      if (error == EMFILE || error == ENFILE)
        advice = fmt::format(
            " ({} calls running, open-file limit {}: raise it with ulimit -n, "
            "or lower parallel)",
            pool.children.size(), limit);
      return RaceError(fmt::format("cannot create a pipe: {}{}", std::strerror(error), advice));
    };
    if (::pipe2(out_pipe, O_CLOEXEC) != 0) throw pipe_error(errno);
    if (::pipe2(err_pipe, O_CLOEXEC) != 0) {
      const int error = errno;
      ::close(out_pipe[0]);
      ::close(out_pipe[1]);
      throw pipe_error(error);
    }
    child->out = out_pipe[0];
    child->err = err_pipe[0];

    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_addopen(&actions, 0, "/dev/null", O_RDONLY, 0);
    posix_spawn_file_actions_adddup2(&actions, out_pipe[1], 1);
    posix_spawn_file_actions_adddup2(&actions, err_pipe[1], 2);
    posix_spawn_file_actions_addchdir_np(&actions, options_.exec_dir.c_str());
    posix_spawnattr_t attr;
    posix_spawnattr_init(&attr);
    // Own process group (so a timeout kills the runner's children too), default signals.
    posix_spawnattr_setflags(
        &attr, POSIX_SPAWN_SETPGROUP | POSIX_SPAWN_SETSIGMASK | POSIX_SPAWN_SETSIGDEF);
    posix_spawnattr_setpgroup(&attr, 0);
    sigset_t mask;
    sigemptyset(&mask);
    posix_spawnattr_setsigmask(&attr, &mask);
    sigset_t defaults;
    sigemptyset(&defaults);
    for (int sig : {SIGINT, SIGTERM, SIGQUIT, SIGHUP, SIGPIPE}) sigaddset(&defaults, sig);
    posix_spawnattr_setsigdefault(&attr, &defaults);

    if (options_.trace) options_.trace(shell_quote(argvs[index]));
    std::vector<char*> argv;
    for (auto& word : argvs[index]) argv.push_back(const_cast<char*>(word.c_str()));
    argv.push_back(nullptr);
    pid_t pid = -1;
    const int rc =
        ::posix_spawn(&pid, argvs[index][0].c_str(), &actions, &attr, argv.data(), environ);
    posix_spawn_file_actions_destroy(&actions);
    posix_spawnattr_destroy(&attr);
    ::close(out_pipe[1]);
    ::close(err_pipe[1]);
    if (rc != 0) {
      close_fd(child->out);
      close_fd(child->err);
      return std::optional<std::string>(fmt::format("cannot start: {}", std::strerror(rc)));
    }
    child->pid = pid;
    child->started = Clock::now();
    ::fcntl(child->out, F_SETFL, ::fcntl(child->out, F_GETFL) | O_NONBLOCK);
    ::fcntl(child->err, F_SETFL, ::fcntl(child->err, F_GETFL) | O_NONBLOCK);
    // A pidfd makes poll() wake up when the child exits even if a grandchild keeps the
    // pipes open; without one (old kernels) poll() falls back to a short period.
    child->pidfd = static_cast<int>(::syscall(SYS_pidfd_open, pid, 0));
    if (child->pidfd < 0) child->pidfd = -1;
    if (options_.timeout_seconds > 0) {
      child->has_deadline = true;
      child->deadline = Clock::now() + timeout;
    }
    pool.children.push_back(std::move(child));
    return std::optional<std::string>();
  };

  // A failed attempt: retry, or throw the full story of the call.
  const auto fail = [&](std::size_t index, int attempt, const std::string& what,
                        const std::string& out, bool out_cut, const std::string& err,
                        bool err_cut) {
    failures[index].push_back(what);
    const Experiment& e = batch[index];
    if (attempt < options_.retries) {
      const int left = options_.retries - attempt - 1;
      log(fmt::format(
          "{} call failed for configuration {} on instance {} (seed {}): "
          "{}; retrying (retry {} of {}, {} left after it)",
          program, id_of(e), iid_of(e), e.seed, what, attempt + 1, options_.retries, left));
      pending.emplace_front(index, attempt + 1);
      return;
    }
    std::string message = fmt::format(
        "{} failed for configuration {} on instance {} (seed {}){}: {}\n"
        "  call: {}\n  cwd: {}\n",
        program, id_of(e), iid_of(e), e.seed,
        attempt > 0 ? fmt::format(" after {} attempts", attempt + 1) : "", what,
        shell_quote(argvs[index]), options_.exec_dir);
    const auto& tried = failures[index];
    if (std::adjacent_find(tried.begin(), tried.end(), std::not_equal_to<>()) != tried.end()) {
      message += "  attempts:";
      for (std::size_t k = 0; k < failures[index].size(); ++k) {
        message += fmt::format(" {}) {};", k + 1, failures[index][k]);
      }
      message.back() = '\n';
    }
    message += fmt::format("  stderr (last {} lines):\n", options_.tail_lines);
    message += tail_lines(err, options_.tail_lines, err_cut);
    message += fmt::format("  stdout (last {} lines):\n", options_.tail_lines);
    message += tail_lines(out, options_.tail_lines, out_cut);
    message.pop_back();
    throw RaceError(message);
  };

  const auto finish = [&](Child& c, int status) {
    std::string what;
    Result result;
    if (c.timed_out) {
      what = fmt::format("timed out after {} s (process group killed)", options_.timeout_seconds);
    } else if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
      what = describe_status(status);
    } else if (c.out_overflow) {
      what = fmt::format("more than {} bytes on stdout", options_.stdout_limit);
    } else {
      try {
        if (options_.aclib)
          result = parse_aclib_output(c.out_text, options_.min_measurable_time);
        else if (options_.time_only)
          result = parse_time_only_output(c.out_text, options_.min_measurable_time);
        else
          result =
              parse_runner_output(c.out_text, options_.require_time, options_.min_measurable_time);
      } catch (const RaceError& error) {
        what = error.what();
      }
    }
    if (what.empty()) {
      durations_.push_back(seconds(Clock::now() - c.started));
      median_.reset();
      results[c.index] = result;
      if (on_result) on_result(c.index, result);
      return;
    }
    fail(c.index, c.attempt, what, c.out_text, c.out_overflow, c.err_text, c.err_cut);
  };

  std::vector<pollfd> fds;
  while (!pending.empty() || !pool.children.empty()) {
    if (stop_ && stop_->load()) {
      throw RaceError(
          fmt::format("interrupted: {} {} call(s) killed", pool.children.size(), program));
    }
    while (!pending.empty() && pool.children.size() < static_cast<std::size_t>(parallel)) {
      const auto [index, attempt] = pending.front();
      pending.pop_front();
      if (auto error = start(index, attempt)) fail(index, attempt, *error, "", false, "", false);
    }
    if (pool.children.empty()) continue;

    // The heartbeat: the calls running long, at most once a period.
    const auto now = Clock::now();
    std::optional<Clock::time_point> next_heartbeat;
    if (options_.heartbeat_seconds > 0 && options_.log) {
      const auto period = std::chrono::duration_cast<Clock::duration>(
          std::chrono::duration<double>(options_.heartbeat_seconds));
      const auto long_after = std::chrono::duration_cast<Clock::duration>(
          std::chrono::duration<double>(long_call_seconds()));
      const bool due = !last_heartbeat_ || now - *last_heartbeat_ >= period;
      std::vector<const Child*> long_calls;
      std::optional<Clock::time_point> first_long;  // when the next call becomes long
      for (const auto& c : pool.children) {
        if (now - c->started >= long_after) {
          long_calls.push_back(c.get());
        } else if (!first_long || c->started + long_after < *first_long) {
          first_long = c->started + long_after;
        }
      }
      if (due && !long_calls.empty()) {
        std::sort(long_calls.begin(), long_calls.end(),
                  [](const Child* a, const Child* b) { return a->started < b->started; });
        std::string line =
            fmt::format("heartbeat: {} target-runner call{} running long ({}):", long_calls.size(),
                        long_calls.size() == 1 ? "" : "s",
                        median_ ? fmt::format("the median call took {}", duration_text(*median_))
                                : std::string("no call has finished yet"));
        constexpr std::size_t kShown = 5;
        for (std::size_t k = 0; k < long_calls.size() && k < kShown; ++k) {
          const Child& c = *long_calls[k];
          const Experiment& e = batch[c.index];
          line += fmt::format("{} configuration {} on instance {} ({}, seed {}) for {}{}",
                              k == 0 ? "" : ";", id_of(e), iid_of(e),
                              escape_control_characters(e.instance), e.seed,
                              duration_text(seconds(now - c.started)),
                              c.attempt > 0 ? fmt::format(" (retry {})", c.attempt) : "");
        }
        if (long_calls.size() > kShown)
          line += fmt::format("; and {} more", long_calls.size() - kShown);
        log(line);
        last_heartbeat_ = now;
      }
      // Wake up when the next line may be due: a period after the last one, and not before
      // some call is long.
      if (last_heartbeat_) {
        const auto allowed = *last_heartbeat_ + period;
        if (!long_calls.empty()) next_heartbeat = allowed;
        if (first_long)
          next_heartbeat = std::min(next_heartbeat.value_or(Clock::time_point::max()),
                                    std::max(allowed, *first_long));
      } else if (first_long) {
        next_heartbeat = first_long;
      }
    }

    // Sleep until output, an exit, the nearest deadline, the next heartbeat or (stop flag) a
    // periodic check.
    fds.clear();
    int wait_ms = -1;
    if (next_heartbeat) {
      const auto left = std::chrono::ceil<std::chrono::milliseconds>(*next_heartbeat - now);
      wait_ms = static_cast<int>(std::clamp<std::int64_t>(left.count(), 0, 1 << 30));
    }
    for (const auto& c : pool.children) {
      if (c->out >= 0) fds.push_back({c->out, POLLIN, 0});
      if (c->err >= 0) fds.push_back({c->err, POLLIN, 0});
      if (c->pidfd >= 0) {
        fds.push_back({c->pidfd, POLLIN, 0});
      } else {
        wait_ms = wait_ms < 0 ? 10 : std::min(wait_ms, 10);
      }
      if (c->has_deadline && !c->timed_out) {
        const auto left = std::chrono::ceil<std::chrono::milliseconds>(c->deadline - now);
        const int ms = static_cast<int>(std::max<std::int64_t>(0, left.count()));
        wait_ms = wait_ms < 0 ? ms : std::min(wait_ms, ms);
      }
    }
    if (stop_) wait_ms = wait_ms < 0 ? 100 : std::min(wait_ms, 100);
    if (::poll(fds.data(), fds.size(), wait_ms) < 0 && errno != EINTR) {
      throw RaceError(fmt::format("poll failed: {}", std::strerror(errno)));
    }

    for (std::size_t k = 0; k < pool.children.size();) {
      Child& c = *pool.children[k];
      pool.drain(c, c.out, true);
      pool.drain(c, c.err, false);
      if (c.has_deadline && !c.timed_out && Clock::now() >= c.deadline) {
        ::kill(-c.pid, SIGKILL);
        c.timed_out = true;
      }
      int status = 0;
      pid_t done = ::waitpid(c.pid, &status, WNOHANG);
      if (done == 0 || (done < 0 && errno == EINTR)) {
        ++k;
        continue;
      }
      // Exited: whatever it wrote is in the pipes now; grandchildren may keep them open,
      // so read what is there and stop listening.
      pool.drain(c, c.out, true);
      pool.drain(c, c.err, false);
      close_fd(c.out);
      close_fd(c.err);
      close_fd(c.pidfd);
      c.pid = -1;
      std::unique_ptr<Child> owned = std::move(pool.children[k]);
      pool.children.erase(pool.children.begin() + static_cast<std::ptrdiff_t>(k));
      if (done < 0) {
        fail(owned->index, owned->attempt,
             fmt::format("cannot wait for the process: {}", std::strerror(errno)), owned->out_text,
             owned->out_overflow, owned->err_text, owned->err_cut);
      } else {
        finish(*owned, status);
      }
    }
  }
  return results;
}

}  // namespace automode::race
