#pragma once
// `automode race`'s command line, parsed with CLI11: automode's own flags, irace 3.5's
// scenario flags (they override the scenario file, with irace's names), and irace's
// command-only flags that automode does not offer, refused by name (docs/race.md, "The
// command line").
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
  bool check = false;  // irace's --check: run the target-runner on sample configurations, no race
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
