#pragma once
// EvoStick's genome as irace parameters: the parameter file (evostick/evostick.txt, generated
// by `automode evostick grammar`) and the reading of the command line irace builds from it,
// "--w0 X --w1 X ... --w49 X", which `automode evostick target-runner` takes.
#include <string>
#include <vector>

#include "evostick/genome.hpp"

namespace automode::evostick {

// The irace 3.5 parameter file: 50 real parameters w0..w49 in (-5, 5), switch "--wK ".
std::string irace_parameters();

// The weights of `tokens`, pairs "--wK X" (K = 0..49) in any order. Throws automode::Error
// naming the token for an unknown token, a missing value, a weight given twice, a value that
// is not a number or lies outside [-5, 5], and naming the first weight that is missing.
Genome parse_weight_options(const std::vector<std::string>& tokens);

}  // namespace automode::evostick
