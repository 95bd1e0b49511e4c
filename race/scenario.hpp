#pragma once
// irace 3.5 scenario files (docs/race.md, "Scenario files") and command-line overrides.
//
// A scenario file is R code that irace source()s; we accept the subset used in practice:
// one assignment per line (`name = value` or `name <- value`, also several separated by ';'),
// '#' comments, values that are R expressions of literals and of variables assigned earlier
// in the file (strings, numbers, TRUE/FALSE, NA, arithmetic, c(...) is not an option value).
// Unknown names are errors; names starting with '.' are ignored by irace and kept here in
// `extras` (e.g. `.automode_mode = "frace"`, `.automode_evaluator = "builtin"`,
// `.automode_timeout = 60`: irace 3.5 rejects unknown names, so ours keep the dot).
// R objects irace accepts only from R (targetRunnerData, instances, forbiddenExps, ...) are
// errors: they cannot be set from a file that R irace also reads as plain values.
//
// Relative paths set in the file are made absolute against the file's directory, except
// logFile, which is relative to execDir (resolved by validate()). Paths given as command-line
// overrides, and default paths still relative at validate(), are relative to the current
// directory (irace's checkScenario does the same). Every error is a RaceError naming the file
// and line (or the command-line flag) and the problem.
#include <cstdint>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

namespace automode::race {

// Every irace 3.5 option that a scenario file can set, with the 3.5 default.
struct Scenario {
  std::string scenario_file;  // the file read ("" if none)

  std::string exec_dir = "./";
  std::string parameter_file = "./parameters.txt";
  std::string forbidden_file;
  std::string configurations_file;
  std::string log_file = "./irace.Rdata";  // "" disables the log
  std::string recovery_file;

  std::string train_instances_dir = "./Instances";
  std::string train_instances_file;
  bool sample_instances = true;
  std::string test_instances_dir;
  std::string test_instances_file;
  int test_nb_elites = 1;
  bool test_iteration_elites = false;

  std::string test_type;  // "" = F-test (t-test when capping); see validate()
  int first_test = 5;
  int each_test = 1;

  std::string target_runner = "./target-runner";
  std::string target_runner_launcher;
  std::string target_runner_args = "{targetRunner} {targetRunnerArgs}";
  int target_runner_retries = 0;
  std::string target_evaluator;
  bool deterministic = false;

  std::int64_t max_experiments = 0;
  std::int64_t max_time = 0;  // seconds
  double budget_estimation = 0.02;
  double min_measurable_time = 0.01;

  int parallel = 0;  // 0 or 1 = sequential
  bool load_balancing = true;
  bool mpi = false;
  std::string batchmode = "0";
  int digits = 4;
  bool quiet = false;
  int debug_level = 0;
  std::optional<std::int64_t> seed;  // NA = drawn at random

  bool soft_restart = true;
  std::optional<double> soft_restart_threshold;  // unset = 10^-digits
  bool elitist = true;
  int elitist_new_instances = 1;
  int elitist_limit = 2;  // 0 = no limit

  bool capping = false;
  std::string capping_type = "median";
  std::string bound_type = "candidate";
  std::int64_t bound_max = 0;
  int bound_digits = 0;
  int bound_par = 1;
  bool bound_as_timeout = true;
  double postselection = 0.0;
  bool aclib = false;

  int nb_iterations = 0;                 // 0 = computed
  int nb_experiments_per_iteration = 0;  // 0 = computed
  int min_nb_survival = 0;               // 0 = computed
  int nb_configurations = 0;             // 0 = computed
  int mu = 5;
  double confidence = 0.95;

  // Dot-prefixed variables of the scenario file, value as R prints it ("frace", "1").
  std::map<std::string, std::string> extras;
  // irace names of the options set by the file or by an override.
  std::set<std::string> set_options;
  // The overrides applied, as typed ("--max-experiments -1"), the last one of a flag only:
  // validate() names them with the file, since a value it refuses may come from either.
  std::map<std::string, std::string> overrides;

  // soft_restart_threshold or its default 10^-digits.
  double effective_soft_restart_threshold() const;
  // Checks the values together (call after all overrides): exactly one of maxExperiments /
  // maxTime > 0, firstTest > 1 and a multiple of eachTest, ranges of every option, execDir
  // exists; makes the remaining relative paths absolute (against the current directory,
  // logFile against execDir). Throws RaceError.
  void validate();
};

// The irace 3.5 options automode race reads but does not run yet (docs/race.md, "irace
// options"): RaceError "race: irace option NAME (FLAG) ...: what to do instead" for the first one
// set to a value that asks for what automode does not do (logFile given and not "",
// recoveryFile, mpi, batchmode). Options that only matter together with
// one of these (testNbElites, boundType, ...) are accepted, as irace ignores them too.
void check_race_support(const Scenario& scenario);

// A dot-prefixed variable of the file that holds seconds (`.automode_timeout = 30`): nullopt
// when the file does not set it, else its value, a finite number >= 0 (or a string holding
// one); RaceError "FILE: NAME must be a number of seconds >= 0, not VALUE" otherwise.
std::optional<double> extra_seconds(const Scenario& scenario, const std::string& name);

// Reads a scenario file (RaceError "PATH:LINE: problem").
Scenario read_scenario(const std::string& path);
// Same from text; `path` names it and gives the directory for relative paths.
Scenario parse_scenario(const std::string& text, const std::string& path);

// Applies one override by irace's command-line flag (`--max-experiments`, `-p`, ...), value
// as text. Unknown flags are errors. Paths are relative to the current directory.
void apply_override(Scenario& scenario, const std::string& flag, const std::string& value);
// Applies a list of `--flag value` and `--flag=value` arguments.
void apply_overrides(Scenario& scenario, const std::vector<std::string>& args);
// The irace command-line flags we accept (long forms), for help texts.
std::vector<std::string> scenario_flags();
// One irace scenario option as the command line names it: its scenario name (`maxExperiments`),
// long flag (`--max-experiments`) and short flag (`-p`, or "" when it has none).
struct ScenarioFlag {
  std::string name, flag, short_flag;
};
// Every scenario option that has a command-line flag, in irace's order.
std::vector<ScenarioFlag> scenario_flag_table();

// One scenario option's value as R holds it in irace's scenario list (for the irace log): a
// character string, a number or a logical; `na` for NA (a drawn seed, an unset threshold).
struct ScenarioValue {
  enum class Kind { kString, kNumber, kLogical };
  std::string name;
  Kind kind = Kind::kString;
  std::string text;
  double number = 0.0;
  bool logical = false;
  bool na = false;
};
// Every option of the table, in its order.
std::vector<ScenarioValue> scenario_values(const Scenario& scenario);

// Instances as irace 3.5 builds them (docs/race.md, "Scenario files"): with `file`, one instance
// per line ('#' comments and leading whitespace removed, empty lines dropped), each prefixed by
// `dir` + "/" when `dir` is not empty; without a file, every regular file under `dir`, recursively,
// sorted by full path (byte order). RaceError when the file or directory is missing or gives
// nothing.
std::vector<std::string> load_instances(const std::string& dir, const std::string& file);
std::vector<std::string> train_instances(const Scenario& scenario);
// Empty when neither testInstancesDir nor testInstancesFile is set.
std::vector<std::string> test_instances(const Scenario& scenario);

}  // namespace automode::race
