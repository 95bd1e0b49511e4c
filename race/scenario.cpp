#include "race/scenario.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <string_view>
#include <type_traits>
#include <variant>

#include "base/numbers.hpp"
#include "race/error.hpp"
#include "race/expression.hpp"
#include "race/parameters.hpp"

namespace automode::race {

namespace fs = std::filesystem;

namespace {

// How an option's value is read: a path (made absolute), a string, an integer, a real, a 0/1
// boolean; seed (integer or NA) and softRestartThreshold (real or "" / NA) are special.
enum class Kind { kPath, kString, kInt, kInt64, kReal, kBool, kSeed, kThreshold };

using Member =
    std::variant<std::string Scenario::*, int Scenario::*, std::int64_t Scenario::*,
                 double Scenario::*, bool Scenario::*, std::optional<std::int64_t> Scenario::*,
                 std::optional<double> Scenario::*>;

struct Option {
  const char* name;        // irace's scenario name
  const char* flag;        // long command-line flag
  const char* short_flag;  // "" if none
  Kind kind;
  Member member;
};

const Option kOptions[] = {
    {"execDir", "--exec-dir", "", Kind::kPath, &Scenario::exec_dir},
    {"parameterFile", "--parameter-file", "-p", Kind::kPath, &Scenario::parameter_file},
    {"forbiddenFile", "--forbidden-file", "", Kind::kPath, &Scenario::forbidden_file},
    {"configurationsFile", "--configurations-file", "", Kind::kPath,
     &Scenario::configurations_file},
    {"logFile", "--log-file", "-l", Kind::kString, &Scenario::log_file},
    {"recoveryFile", "--recovery-file", "", Kind::kPath, &Scenario::recovery_file},
    {"trainInstancesDir", "--train-instances-dir", "", Kind::kPath, &Scenario::train_instances_dir},
    {"trainInstancesFile", "--train-instances-file", "", Kind::kPath,
     &Scenario::train_instances_file},
    {"sampleInstances", "--sample-instances", "", Kind::kBool, &Scenario::sample_instances},
    {"testInstancesDir", "--test-instances-dir", "", Kind::kPath, &Scenario::test_instances_dir},
    {"testInstancesFile", "--test-instances-file", "", Kind::kPath, &Scenario::test_instances_file},
    {"testNbElites", "--test-num-elites", "", Kind::kInt, &Scenario::test_nb_elites},
    {"testIterationElites", "--test-iteration-elites", "", Kind::kBool,
     &Scenario::test_iteration_elites},
    {"testType", "--test-type", "", Kind::kString, &Scenario::test_type},
    {"firstTest", "--first-test", "", Kind::kInt, &Scenario::first_test},
    {"eachTest", "--each-test", "", Kind::kInt, &Scenario::each_test},
    {"targetRunner", "--target-runner", "", Kind::kPath, &Scenario::target_runner},
    {"targetRunnerLauncher", "--target-runner-launcher", "", Kind::kPath,
     &Scenario::target_runner_launcher},
    {"targetRunnerLauncherArgs", "--target-runner-args", "", Kind::kString,
     &Scenario::target_runner_args},
    {"targetRunnerRetries", "--target-runner-retries", "", Kind::kInt,
     &Scenario::target_runner_retries},
    {"targetEvaluator", "--target-evaluator", "", Kind::kPath, &Scenario::target_evaluator},
    {"deterministic", "--deterministic", "", Kind::kBool, &Scenario::deterministic},
    {"maxExperiments", "--max-experiments", "", Kind::kInt64, &Scenario::max_experiments},
    {"maxTime", "--max-time", "", Kind::kInt64, &Scenario::max_time},
    {"budgetEstimation", "--budget-estimation", "", Kind::kReal, &Scenario::budget_estimation},
    {"minMeasurableTime", "--min-measurable-time", "", Kind::kReal, &Scenario::min_measurable_time},
    {"parallel", "--parallel", "", Kind::kInt, &Scenario::parallel},
    {"loadBalancing", "--load-balancing", "", Kind::kBool, &Scenario::load_balancing},
    {"mpi", "--mpi", "", Kind::kBool, &Scenario::mpi},
    {"batchmode", "--batchmode", "", Kind::kString, &Scenario::batchmode},
    {"digits", "--digits", "", Kind::kInt, &Scenario::digits},
    {"quiet", "--quiet", "-q", Kind::kBool, &Scenario::quiet},
    {"debugLevel", "--debug-level", "", Kind::kInt, &Scenario::debug_level},
    {"seed", "--seed", "", Kind::kSeed, &Scenario::seed},
    {"softRestart", "--soft-restart", "", Kind::kBool, &Scenario::soft_restart},
    {"softRestartThreshold", "--soft-restart-threshold", "", Kind::kThreshold,
     &Scenario::soft_restart_threshold},
    {"elitist", "--elitist", "-e", Kind::kBool, &Scenario::elitist},
    {"elitistNewInstances", "--elitist-new-instances", "", Kind::kInt,
     &Scenario::elitist_new_instances},
    {"elitistLimit", "--elitist-limit", "", Kind::kInt, &Scenario::elitist_limit},
    {"capping", "--capping", "", Kind::kBool, &Scenario::capping},
    {"cappingType", "--capping-type", "", Kind::kString, &Scenario::capping_type},
    {"boundType", "--bound-type", "", Kind::kString, &Scenario::bound_type},
    {"boundMax", "--bound-max", "", Kind::kInt64, &Scenario::bound_max},
    {"boundDigits", "--bound-digits", "", Kind::kInt, &Scenario::bound_digits},
    {"boundPar", "--bound-par", "", Kind::kInt, &Scenario::bound_par},
    {"boundAsTimeout", "--bound-as-timeout", "", Kind::kBool, &Scenario::bound_as_timeout},
    {"postselection", "--postselection", "", Kind::kReal, &Scenario::postselection},
    {"aclib", "--aclib", "", Kind::kBool, &Scenario::aclib},
    {"nbIterations", "--iterations", "", Kind::kInt, &Scenario::nb_iterations},
    {"nbExperimentsPerIteration", "--experiments-per-iteration", "", Kind::kInt,
     &Scenario::nb_experiments_per_iteration},
    {"minNbSurvival", "--min-survival", "", Kind::kInt, &Scenario::min_nb_survival},
    {"nbConfigurations", "--num-configurations", "", Kind::kInt, &Scenario::nb_configurations},
    {"mu", "--mu", "", Kind::kInt, &Scenario::mu},
    {"confidence", "--confidence", "", Kind::kReal, &Scenario::confidence},
};

// irace options that only R code can give (R objects): refused with a clear message.
const char* const kROnly[] = {"forbiddenExps",       "initConfigurations", "instances",
                              "testInstances",       "targetRunnerData",   "targetRunnerParallel",
                              "repairConfiguration", "scenarioFile"};

// automode's own scenario variables (docs/race.md, "Scenario files"); R irace ignores them, as
// every name that starts with '.'.
const std::string_view kAutomodeVariables[] = {".automode_mode", ".automode_evaluator",
                                               ".automode_timeout", ".automode_heartbeat"};

const Option* find_by_name(const std::string& name) {
  for (const Option& o : kOptions) {
    if (name == o.name) return &o;
  }
  return nullptr;
}

const Option* find_by_flag(const std::string& flag) {
  for (const Option& o : kOptions) {
    if (flag == o.flag || (o.short_flag[0] != '\0' && flag == o.short_flag)) return &o;
  }
  return nullptr;
}

std::string resolve_path(const std::string& path, const fs::path& base) {
  if (path.empty()) return path;
  fs::path p(path);
  if (path == "~" || path.starts_with("~/")) {
    if (const char* home = std::getenv("HOME"))
      p = fs::path(home) / path.substr(std::min<std::size_t>(2, path.size()));
  }
  if (p.is_relative()) p = base / p;
  std::string s = p.lexically_normal().string();
  if (s.size() > 1 && s.back() == '/') s.pop_back();
  return s;
}

// How a message shows a value: a number literal as the user wrote it (`written`: "1e18", not
// R's "1e+18"), another whole number as an integer, a string in quotes (docs/numbers.md).
std::string shown_value(const Value& v, std::string_view written) {
  if (v.size() == 1 && !v[0].na && v.type() == ValueType::kString) {
    return base::quoted(v[0].string);
  }
  if (v.size() == 1 && !v[0].na && v.type() == ValueType::kNumber) {
    std::string_view w = written;
    while (!w.empty() && std::isspace(static_cast<unsigned char>(w.front()))) w.remove_prefix(1);
    while (!w.empty() && std::isspace(static_cast<unsigned char>(w.back()))) w.remove_suffix(1);
    if (!w.empty() && base::parse_r_number(w)) return std::string(w);
    const double d = v[0].number;
    if (d == std::floor(d) && std::fabs(d) < 9.2e18) {
      return fmt::format("{}", static_cast<std::int64_t>(d));
    }
  }
  return v.to_string();
}

// Stores an R value into the option; `fail` throws with the place; `written` is the value's
// text as the user wrote it (for messages).
void store(Scenario& s, const Option& o, const Value& v, const fs::path& base,
           const std::function<void(const std::string&)>& fail, std::string_view written) {
  const std::string shown = shown_value(v, written);
  if (v.size() == 0) {
    // NULL (or another empty vector): irace drops the option, so its default applies.
    static const Scenario defaults;
    std::visit([&](auto member) { s.*member = defaults.*member; }, o.member);
    s.set_options.erase(o.name);
    return;
  }
  if (v.size() != 1) fail(fmt::format("{} needs a single value, not {}", o.name, shown));
  const Scalar& x = v[0];
  auto number = [&]() -> double {
    if (x.na || v.type() == ValueType::kString || std::isnan(x.number)) {
      fail(fmt::format("{} must be a number, not {}", o.name, shown));
    }
    return x.number;
  };
  // A whole number in [lo, hi]; one message for the range, as base/numbers.hpp words it.
  auto whole_in = [&](double lo, double hi) -> std::int64_t {
    const double d = number();
    if (std::isfinite(d) && d != std::floor(d)) {
      fail(fmt::format("{} must be an integer, not {}", o.name, shown));
    }
    if (!(d >= lo && d <= hi)) {
      fail(fmt::format("{} {} out of range [{}, {}]", o.name, shown, static_cast<std::int64_t>(lo),
                       static_cast<std::int64_t>(hi)));
    }
    return static_cast<std::int64_t>(d);
  };
  // Doubles hold every integer up to 2^53 exactly: counts beyond are refused.
  auto whole = [&]() { return whole_in(-9.0e15, 9.0e15); };
  auto text = [&]() -> std::string {
    if (v.type() != ValueType::kString || x.na) {
      fail(fmt::format("{} must be a string in quotes, not {}", o.name, shown));
    }
    return x.string;
  };
  switch (o.kind) {
    case Kind::kPath:
      s.*std::get<std::string Scenario::*>(o.member) = resolve_path(text(), base);
      break;
    case Kind::kString:
      s.*std::get<std::string Scenario::*>(o.member) = text();
      break;
    case Kind::kInt:
      s.*std::get<int Scenario::*>(o.member) =
          static_cast<int>(whole_in(-2147483647.0, 2147483647.0));
      break;
    case Kind::kInt64:
      s.*std::get<std::int64_t Scenario::*>(o.member) = whole();
      break;
    case Kind::kReal:
      s.*std::get<double Scenario::*>(o.member) = number();
      break;
    case Kind::kBool: {
      const std::int64_t b =
          v.type() == ValueType::kLogical && !x.na ? static_cast<std::int64_t>(x.number) : whole();
      if (b != 0 && b != 1) fail(fmt::format("{} must be 0 or 1, not {}", o.name, shown));
      s.*std::get<bool Scenario::*>(o.member) = b == 1;
      break;
    }
    case Kind::kSeed:
      if (x.na) {
        s.seed.reset();
      } else {
        s.seed = whole_in(0.0, 2147483647.0);  // irace's seeds: named here, with the source
      }
      break;
    case Kind::kThreshold:
      if (x.na || (v.type() == ValueType::kString && x.string.empty())) {
        s.soft_restart_threshold.reset();
      } else {
        s.soft_restart_threshold = number();
      }
      break;
  }
  s.set_options.insert(o.name);
}

bool is_space(char c) { return std::isspace(static_cast<unsigned char>(c)) != 0; }

std::string trim(const std::string& s) {
  std::size_t b = 0, e = s.size();
  while (b < e && is_space(s[b])) ++b;
  while (e > b && is_space(s[e - 1])) --e;
  return s.substr(b, e - b);
}

// Splits one line of R code into statements at ';' outside strings, dropping the comment.
std::vector<std::string> statements(const std::string& line) {
  std::vector<std::string> out;
  std::string current;
  char quote = 0;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quote) {
      current += c;
      if (c == '\\' && i + 1 < line.size()) {
        current += line[++i];
      } else if (c == quote) {
        quote = 0;
      }
      continue;
    }
    if (c == '#') break;
    if (c == '"' || c == '\'') quote = c;
    if (c == ';') {
      out.push_back(current);
      current.clear();
      continue;
    }
    current += c;
  }
  out.push_back(current);
  return out;
}

}  // namespace

double Scenario::effective_soft_restart_threshold() const {
  return soft_restart_threshold ? *soft_restart_threshold : std::pow(10.0, -digits);
}

namespace {

// R's `if` in a scenario file: the branch an `if (COND) {` ... `} else if (COND) {` ...
// `} else {` ... `}` chain is in, and whether an earlier branch of the chain ran.
struct Branch {
  bool outer_active;  // the chain's enclosing code runs
  bool taken;         // a branch of this chain was (or is) the one that runs
  bool active;        // this branch runs
};

// Walks `s` from `from`, skipping quoted strings, and returns the first position i where
// `stop(i, depth)` holds, depth counting the parentheses open at i (s[i] included), or npos.
template <class Stop>
std::size_t scan_unquoted(const std::string& s, std::size_t from, Stop stop) {
  int depth = 0;
  char quote = 0;
  for (std::size_t i = from; i < s.size(); ++i) {
    const char c = s[i];
    if (quote) {
      if (c == '\\')
        ++i;
      else if (c == quote)
        quote = 0;
      continue;
    }
    if (c == '"' || c == '\'') {
      quote = c;
      continue;
    }
    if (c == '(') ++depth;
    if (c == ')') --depth;
    if (stop(i, depth)) return i;
  }
  return std::string::npos;
}

// The position just past the parenthesis that closes the one at `open`, or npos.
std::size_t matching_paren(const std::string& s, std::size_t open) {
  const std::size_t close =
      scan_unquoted(s, open, [&](std::size_t i, int depth) { return s[i] == ')' && depth == 0; });
  return close == std::string::npos ? close : close + 1;
}

// The position of a top-level " else " in `s` (outside quotes and parentheses), or npos.
std::size_t top_level_else(const std::string& s) {
  return scan_unquoted(
      s, 0, [&](std::size_t i, int depth) { return depth == 0 && s.compare(i, 6, " else ") == 0; });
}

}  // namespace

Scenario parse_scenario(const std::string& text, const std::string& path) {
  Scenario s;
  s.scenario_file = path;
  const fs::path base = fs::absolute(fs::path(path)).parent_path();
  std::map<std::string, Value> variables;
  std::vector<Branch> branches;
  std::size_t line_no = 0;
  auto fail = [&](const std::string& what) {
    throw RaceError(fmt::format("{}:{}: {}", path, line_no, what));
  };
  auto evaluate = [&](const std::string& expression) {
    Value value;
    try {
      value = Expression::parse(expression).evaluate([&](const std::string& var) -> Value {
        const auto it = variables.find(var);
        if (it == variables.end()) throw RaceError("object '" + var + "' not found");
        return it->second;
      });
    } catch (const RaceError& e) {
      fail(e.what());
    }
    return value;
  };
  auto active = [&] { return branches.empty() || branches.back().active; };
  // `(COND)` at the start of `rest`: its value as R's `if` takes it; `rest` keeps what follows.
  auto condition = [&](std::string& rest, bool live) {
    if (!rest.starts_with("(")) fail("expected '(' after 'if', not: " + rest);
    const std::size_t close = matching_paren(rest, 0);
    if (close == std::string::npos) fail("unbalanced parentheses in: if " + rest);
    const std::string cond = rest.substr(1, close - 2);
    rest = trim(rest.substr(close));
    if (!live) return false;  // a branch that does not run: its syntax only
    const Value v = evaluate(cond);
    if (v.size() != 1 || v[0].na)
      fail(fmt::format("the condition of 'if ({})' must be one TRUE or FALSE, not {}", cond,
                       v.to_string()));
    return v.is_true();
  };
  // name = value or name <- value; the name is the leading R identifier.
  auto assign = [&](const std::string& stmt) {
    std::size_t n = 0;
    while (n < stmt.size() && (std::isalnum(static_cast<unsigned char>(stmt[n])) ||
                               stmt[n] == '.' || stmt[n] == '_')) {
      ++n;
    }
    const std::string name = stmt.substr(0, n);
    std::string rest = trim(stmt.substr(n));
    if (name.empty() || std::isdigit(static_cast<unsigned char>(name[0]))) {
      fail("expected an assignment 'name = value', not: " + stmt);
    }
    if (rest.starts_with("<-")) {
      rest = trim(rest.substr(2));
    } else if (rest.starts_with("=") && !rest.starts_with("==")) {
      rest = trim(rest.substr(1));
    } else {
      fail("expected an assignment 'name = value', not: " + stmt);
    }
    if (rest.empty()) fail("missing value after '" + name + " ='");
    if (!active()) return;
    const Value value = evaluate(rest);
    variables[name] = value;
    if (name[0] == '.') {
      // Ours start with ".automode_": a misspelt one would be ignored, so it is refused.
      if (name.starts_with(".automode_") &&
          std::find(std::begin(kAutomodeVariables), std::end(kAutomodeVariables), name) ==
              std::end(kAutomodeVariables))
        fail(fmt::format("unknown automode variable '{}' (known: {})", name,
                         fmt::join(kAutomodeVariables, ", ")));
      s.extras[name] = value.to_string();
      return;
    }
    if (std::find_if(std::begin(kROnly), std::end(kROnly),
                     [&](const char* r) { return name == r; }) != std::end(kROnly)) {
      fail(
          fmt::format("'{}' is an R object that only R irace can use; automode cannot read "
                      "it from a scenario file",
                      name));
    }
    const Option* o = find_by_name(name);
    if (!o) fail(fmt::format("unknown scenario option '{}'", name));
    store(s, *o, value, base, fail, rest);
  };
  auto is_if = [](const std::string& stmt) {
    return stmt.starts_with("if") && stmt.size() > 2 && (stmt[2] == '(' || is_space(stmt[2]));
  };
  // `if (COND) {` opens a chain; `if (COND) STATEMENT [else STATEMENT]` is one line.
  auto open_if = [&](std::string rest, bool outer_active) {
    const bool cond = condition(rest, outer_active);
    if (rest == "{") {
      branches.push_back({outer_active, cond, outer_active && cond});
      return;
    }
    if (rest.empty() || rest.find('{') != std::string::npos)
      fail(
          "write 'if (COND) name = value [else name = value]' on one line, or end the line "
          "with '{' and close the block with '}' on a line of its own");
    std::string then = rest, otherwise;
    if (const std::size_t e = top_level_else(rest); e != std::string::npos) {
      then = trim(rest.substr(0, e));
      otherwise = trim(rest.substr(e + 6));
    }
    branches.push_back({outer_active, cond, outer_active && cond});
    assign(then);
    branches.back().active = outer_active && !cond;
    if (!otherwise.empty()) assign(otherwise);
    branches.pop_back();
  };

  std::size_t start = 0;
  while (start <= text.size()) {
    std::size_t end = text.find('\n', start);
    if (end == std::string::npos) end = text.size();
    const std::string line = text.substr(start, end - start);
    ++line_no;
    for (const std::string& raw : statements(line)) {
      std::string stmt = trim(raw);
      if (stmt.empty()) continue;
      if (stmt.starts_with("}")) {
        if (branches.empty()) fail("'}' without an open 'if (...) {'");
        std::string rest = trim(stmt.substr(1));
        if (rest.empty()) {
          branches.pop_back();
          continue;
        }
        if (!rest.starts_with("else")) fail("expected 'else' or nothing after '}', not: " + rest);
        rest = trim(rest.substr(4));
        Branch& b = branches.back();
        if (rest == "{") {
          b.active = b.outer_active && !b.taken;
          b.taken = true;
          continue;
        }
        if (!is_if(rest) || rest.back() != '{')
          fail("expected '} else {' or '} else if (COND) {', not: " + stmt);
        std::string cond_rest = trim(rest.substr(2));
        // The condition is evaluated only when no earlier branch of the chain ran.
        const bool live = !b.taken && b.outer_active;
        const bool cond = condition(cond_rest, live);
        b.active = live && cond;
        b.taken = b.taken || cond;
        continue;
      }
      if (is_if(stmt)) {
        open_if(trim(stmt.substr(2)), active());
        continue;
      }
      assign(stmt);
    }
    if (end == text.size()) break;
    start = end + 1;
  }
  if (!branches.empty()) fail("missing '}' at the end of the file");
  return s;
}

std::optional<double> extra_seconds(const Scenario& scenario, const std::string& name) {
  const auto it = scenario.extras.find(name);
  if (it == scenario.extras.end()) return std::nullopt;
  double seconds = 0.0;
  if (!r_parse_number(it->second, seconds) || !std::isfinite(seconds) || seconds < 0) {
    throw RaceError(fmt::format("{}{}{} must be a number of seconds >= 0, not \"{}\"",
                                scenario.scenario_file, scenario.scenario_file.empty() ? "" : ": ",
                                name, it->second));
  }
  return seconds;
}

Scenario read_scenario(const std::string& path) {
  return parse_scenario(read_text_file(path, "scenario file"), path);
}

void apply_override(Scenario& scenario, const std::string& flag, const std::string& value) {
  const Option* o = find_by_flag(flag);
  // The value as typed, quoted and escaped when it is empty or holds blanks or control
  // characters, so the message stays one line.
  const bool plain = !value.empty() && std::none_of(value.begin(), value.end(), [](char c) {
    return static_cast<unsigned char>(c) <= ' ' || c == 0x7f || c == '"';
  });
  auto fail = [&](const std::string& what) {
    throw RaceError(
        fmt::format("command line {} {}: {}", flag, plain ? value : base::quoted(value), what));
  };
  if (!o) {
    throw RaceError(fmt::format("unknown option {} (irace scenario options: {})", flag,
                                fmt::join(scenario_flags(), " ")));
  }
  Value v;
  switch (o->kind) {
    case Kind::kPath:
    case Kind::kString:
      v = Value::string(value);
      break;
    default: {
      double d = 0.0;
      if (value == "NA") {
        v = Value::na();
      } else if (value == "TRUE" || value == "FALSE") {
        v = Value::logical(value == "TRUE");
      } else if (value.empty() && o->kind == Kind::kThreshold) {
        v = Value::string("");
      } else if (r_parse_number(value, d)) {
        v = Value::number(d);
      } else {
        v = Value::string(value);
      }
    }
  }
  store(scenario, *o, v, fs::current_path(), fail, value);
  scenario.overrides[o->flag] = plain ? value : base::quoted(value);
}

void apply_overrides(Scenario& scenario, const std::vector<std::string>& args) {
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    const std::size_t eq = a.find('=');
    if (a.starts_with("--") && eq != std::string::npos) {
      apply_override(scenario, a.substr(0, eq), a.substr(eq + 1));
      continue;
    }
    if (!find_by_flag(a)) apply_override(scenario, a, "");  // reports the unknown flag
    if (i + 1 >= args.size()) throw RaceError("command line " + a + ": missing value");
    apply_override(scenario, a, args[i + 1]);
    ++i;
  }
}

std::vector<std::string> scenario_flags() {
  std::vector<std::string> flags;
  for (const Option& o : kOptions) flags.emplace_back(o.flag);
  return flags;
}

void check_race_support(const Scenario& s) {
  auto refuse = [](const char* name, const std::string& what) {
    const Option* o = find_by_name(name);
    throw RaceError(fmt::format("race: irace option {} ({}) {}", name, o ? o->flag : "?", what));
  };
  if (!s.recovery_file.empty())
    refuse("recoveryFile",
           "is set: automode resumes from its journal instead (start the run "
           "with --journal FILE.jsonl, continue it with --resume FILE.jsonl)");
  if (s.batchmode != "0")
    refuse("batchmode", fmt::format("is \"{}\", but automode race submits no cluster jobs: "
                                    "use --parallel N on one machine",
                                    s.batchmode));
}

std::vector<ScenarioFlag> scenario_flag_table() {
  std::vector<ScenarioFlag> table;
  for (const Option& o : kOptions) table.push_back({o.name, o.flag, o.short_flag});
  return table;
}

std::vector<ScenarioValue> scenario_values(const Scenario& scenario) {
  std::vector<ScenarioValue> values;
  for (const Option& o : kOptions) {
    ScenarioValue v;
    v.name = o.name;
    std::visit(
        [&](auto member) {
          const auto& x = scenario.*member;
          using T = std::decay_t<decltype(x)>;
          if constexpr (std::is_same_v<T, std::string>) {
            v.kind = ScenarioValue::Kind::kString;
            v.text = x;
          } else if constexpr (std::is_same_v<T, bool>) {
            v.kind = ScenarioValue::Kind::kLogical;
            v.logical = x;
          } else if constexpr (std::is_same_v<T, std::optional<std::int64_t>> ||
                               std::is_same_v<T, std::optional<double>>) {
            v.kind = ScenarioValue::Kind::kNumber;
            v.na = !x.has_value();
            if (x) v.number = static_cast<double>(*x);
          } else {
            v.kind = ScenarioValue::Kind::kNumber;
            v.number = static_cast<double>(x);
          }
        },
        o.member);
    values.push_back(std::move(v));
  }
  return values;
}

void Scenario::validate() {
  // "./scenario.txt: ...", or "./scenario.txt with the command line's --max-experiments -1:
  // ..." when the command line changed it.
  std::string source = scenario_file;
  if (!overrides.empty()) {
    std::string given;
    for (const auto& [flag, value] : overrides)
      given += (given.empty() ? "" : " ") + flag + " " + value;
    source += (source.empty() ? "" : " with ") + std::string("the command line's ") + given;
  }
  auto fail = [&](const std::string& what) {
    throw RaceError(source.empty() ? what : source + ": " + what);
  };
  if ((max_experiments > 0) == (max_time > 0)) {
    fail(fmt::format("exactly one of maxExperiments ({}) and maxTime ({}) must be > 0",
                     max_experiments, max_time));
  }
  if (max_experiments < 0 || max_time < 0) fail("maxExperiments and maxTime must be >= 0");
  if (each_test < 1) fail(fmt::format("eachTest must be >= 1, not {}", each_test));
  if (first_test <= 1) fail(fmt::format("firstTest must be > 1, not {}", first_test));
  if (first_test % each_test != 0) {
    fail(fmt::format("firstTest ({}) must be a multiple of eachTest ({})", first_test, each_test));
  }
  if (aclib) digits = 15;  // as irace, before its check: AClib benchmarks use 15 digits
  if (digits < 1 || digits > 15) fail(fmt::format("digits must be in 1..15, not {}", digits));
  if (!(confidence > 0.0 && confidence < 1.0)) {
    fail(fmt::format("confidence must be in (0, 1), not {}", r_as_character(confidence)));
  }
  auto at_least = [&](const char* name, std::int64_t v, std::int64_t lo) {
    if (v < lo) fail(fmt::format("{} must be >= {}, not {}", name, lo, v));
  };
  at_least("parallel", parallel, 0);
  at_least("mu", mu, 1);
  at_least("targetRunnerRetries", target_runner_retries, 0);
  at_least("elitistLimit", elitist_limit, 0);
  at_least("elitistNewInstances", elitist_new_instances, 0);
  at_least("nbIterations", nb_iterations, 0);
  at_least("nbExperimentsPerIteration", nb_experiments_per_iteration, 0);
  at_least("minNbSurvival", min_nb_survival, 0);
  at_least("nbConfigurations", nb_configurations, 0);
  at_least("testNbElites", test_nb_elites, 0);
  at_least("boundMax", bound_max, 0);
  at_least("boundPar", bound_par, 1);
  // Capping rounds bounds up to boundDigits decimals: beyond 15 a double has none left.
  if (bound_digits < 0 || bound_digits > 15)
    fail(fmt::format("boundDigits ({}) must be between 0 and 15", bound_digits));
  at_least("debugLevel", debug_level, 0);
  if (seed && (*seed < 0 || *seed > 2147483647)) {
    fail(fmt::format("seed must be in 0..2147483647, not {}", *seed));
  }
  if (soft_restart_threshold && !(*soft_restart_threshold >= 0.0)) {
    fail("softRestartThreshold must be >= 0");
  }
  if (!(postselection >= 0.0)) fail("postselection must be >= 0");
  if (!(budget_estimation > 0.0 && budget_estimation < 1.0)) {
    fail("budgetEstimation must be in (0, 1)");
  }
  static const char* const kTests[] = {
      "",       "F-test",       "friedman", "t-test", "t-test-bonferroni", "t-test-holm",
      "t.none", "t.bonferroni", "t.holm"};
  if (std::none_of(std::begin(kTests), std::end(kTests),
                   [&](const char* t) { return test_type == t; })) {
    fail(
        fmt::format("testType '{}' is not one of F-test, t-test, t-test-bonferroni, "
                    "t-test-holm",
                    test_type));
  }
  if (capping_type != "median" && capping_type != "mean" && capping_type != "worst" &&
      capping_type != "best") {
    fail(fmt::format("cappingType '{}' is not one of median, mean, worst, best", capping_type));
  }
  if (bound_type != "candidate" && bound_type != "instance") {
    fail(fmt::format("boundType '{}' is not one of candidate, instance", bound_type));
  }
  if (capping && (!elitist || bound_max <= 0)) {
    fail("capping needs elitist = 1 and boundMax > 0");
  }
  // irace: under capping the default test is the t-test.
  if (capping && test_type.empty()) test_type = "t-test";
  if (batchmode != "0" && target_evaluator.empty()) {
    fail("batchmode needs a targetEvaluator");
  }
  // Paths still relative (defaults) are relative to the current directory, as in irace.
  const fs::path cwd = fs::current_path();
  for (const Option& o : kOptions) {
    if (o.kind == Kind::kPath) {
      std::string& p = this->*std::get<std::string Scenario::*>(o.member);
      p = resolve_path(p, cwd);
    }
  }
  std::error_code ec;
  if (!fs::is_directory(exec_dir, ec)) {
    fail(fmt::format("execDir '{}' is not an existing directory", exec_dir));
  }
  if (!log_file.empty()) log_file = resolve_path(log_file, fs::path(exec_dir));
}

std::vector<std::string> load_instances(const std::string& dir, const std::string& file) {
  std::vector<std::string> out;
  if (!file.empty()) {
    const std::string text = read_text_file(file, "list of instances", kMaxInstancesFileBytes);
    std::size_t start = 0;
    while (start <= text.size()) {
      std::size_t end = text.find('\n', start);
      if (end == std::string::npos) end = text.size();
      std::string line = text.substr(start, end - start);
      if (!line.empty() && line.back() == '\r') line.pop_back();
      line = line.substr(0, line.find('#'));
      std::size_t b = 0;
      while (b < line.size() && is_space(line[b])) ++b;
      line = line.substr(b);  // irace keeps trailing whitespace
      if (!line.empty()) out.push_back(dir.empty() ? line : dir + "/" + line);
      if (end == text.size()) break;
      start = end + 1;
    }
    if (out.empty()) throw RaceError(file + ": no instances in the instances file");
    return out;
  }
  if (dir.empty()) throw RaceError("no instances: set trainInstancesDir or trainInstancesFile");
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) {
    throw RaceError(fmt::format("instances directory '{}' does not exist", dir));
  }
  for (const auto& entry : fs::recursive_directory_iterator(dir)) {
    if (entry.is_regular_file()) out.push_back(entry.path().string());
  }
  std::sort(out.begin(), out.end());
  if (out.empty()) throw RaceError(fmt::format("instances directory '{}' has no files", dir));
  return out;
}

std::vector<std::string> train_instances(const Scenario& scenario) {
  return load_instances(scenario.train_instances_dir, scenario.train_instances_file);
}

std::vector<std::string> test_instances(const Scenario& scenario) {
  if (scenario.test_instances_dir.empty() && scenario.test_instances_file.empty()) return {};
  return load_instances(scenario.test_instances_dir, scenario.test_instances_file);
}

}  // namespace automode::race
