#pragma once
// `automode race --init`, irace's --init for automode: writes a ready-to-run scenario into a
// folder (AutoMoDe-Vanilla's F-Race on the default mission), keeping any file already there,
// as irace keeps them when it copies its templates (docs/race.md, "Starting a scenario").
#include <string>

namespace automode::runner {

// Writes scenario.txt, parameters.txt, instances.txt, aggregation.toml and target-runner into
// `folder` (those that exist are kept); says on stderr which were written and which kept.
// Throws Error naming the file that cannot be read or written.
int init_race_folder(const std::string& folder);

}  // namespace automode::runner
