#pragma once
// Graphviz DOT of a PFSM in the style of the paper's Fig. 6: states labelled with their
// behaviour and parameters, edges with their condition and parameters, the initial state
// double-circled.
#include <string>

#include "fsm/spec.hpp"

namespace automode::fsm {

std::string to_dot(const Spec& spec);

}  // namespace automode::fsm
