#pragma once
// `automode evostick`: EvoStick, the neuro-evolution baseline (docs/evostick.md): `design`
// evolves a perceptron genome for a mission, `run` simulates one, `target-runner` is irace's
// protocol for a genome given as --w0 ... --w49, `grammar` prints their irace parameter file and
// `random-genome` draws a genome uniformly.
#include <string>
#include <vector>

namespace automode::runner {

// Runs the subcommand with the arguments after "evostick"; returns the exit status (128 + the
// signal when a design is stopped by SIGINT, SIGTERM or SIGHUP: 130, 143, 129). Throws
// automode::Error with a one-line message on bad input.
int cmd_evostick(const std::vector<std::string>& args);

}  // namespace automode::runner
