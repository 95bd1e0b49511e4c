#pragma once
// `automode race`: irace's iterated race (or Vanilla's F-Race) over an irace scenario.
#include <string>
#include <vector>

namespace automode::runner {

// Runs the subcommand with the arguments after "race"; returns the exit status. Throws
// automode::Error or race::RaceError with a one-line message on bad input.
int cmd_race(const std::vector<std::string>& args);

}  // namespace automode::runner
