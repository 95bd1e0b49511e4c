#pragma once
// `automode ablation`: irace's ablation between two configurations of an irace log
// (docs/ablation.md), with the options of irace's `ablation` command.
#include <string>
#include <vector>

namespace automode::runner {

// Runs the subcommand with the arguments after "ablation"; returns the exit status. Throws
// automode::Error or race::RaceError with a one-line message on bad input.
int cmd_ablation(const std::vector<std::string>& args);

}  // namespace automode::runner
