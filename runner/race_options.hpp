#pragma once
// `automode race`'s command line, parsed with CLI11: automode's own flags, irace 3.5's
// scenario flags (they override the scenario file, with irace's names) and irace's
// command-only flags (--check, --init, --only-test, --version; docs/race.md, "The command
// line").
#include <spdlog/common.h>

#include <optional>
#include <string>
#include <vector>

namespace automode::runner {

struct RaceCommandOptions {
  std::string scenario, mode, evaluator, summary, journal, resume;
  // Whether the flag was given (an empty path is an error, not "no file").
  bool summary_given = false, journal_given = false, resume_given = false;
  std::optional<double> timeout, heartbeat;  // seconds, automode's grammar
  bool verbose = false, no_cap = false;
  bool mpi_target_runner = false;  // --evaluator mpi: the workers run the process evaluator
  bool irace_output = false;  // stdout laid out as R irace's (runner/irace_output.hpp)
  // --log-level (runner/log.hpp), when given.
  std::optional<spdlog::level::level_enum> log_level;
  bool check = false;  // irace's --check: run the target-runner on sample configurations, no race
  bool init = false;   // irace's --init: write a scenario into the current folder, no race
  // irace's --only-test FILE: test the configurations of FILE on the test instances, no race.
  std::string only_test;
  bool only_test_given = false;
  // irace scenario overrides as race::apply_overrides takes them: "--flag", "value", ...
  std::vector<std::string> overrides;
  // The arguments as given, for the "resume with" line.
  std::vector<std::string> args;
};

// Parses the arguments after "race". Returns nullopt when it printed the help or the version
// (exit status 0). Throws race::RaceError "race: ..." (one line) on a bad command line: an
// unknown flag, a flag without its value, an irace flag automode does not offer.
std::optional<RaceCommandOptions> parse_race_options(const std::vector<std::string>& args);

}  // namespace automode::runner
