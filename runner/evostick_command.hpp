#pragma once
// `automode evostick`: EvoStick, the neuro-evolution baseline (SPEC §7): `design` evolves a
// perceptron genome for a mission, `run` simulates one, `target-runner` is irace's protocol
// for a genome given as --w0 ... --w49, `grammar` prints their irace parameter file and
// `random-genome` draws a genome uniformly.
#include <string>
#include <vector>

namespace automode::runner {

// Runs the subcommand with the arguments after "evostick"; returns the exit status (130 when
// a design is interrupted by Ctrl-C). Throws automode::Error with a one-line message on bad
// input.
int cmd_evostick(const std::vector<std::string>& args);

}  // namespace automode::runner
