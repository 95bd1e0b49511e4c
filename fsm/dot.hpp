#pragma once
// Graphviz DOT of a PFSM in the style of the paper's Fig. 6: states labelled with their
// behaviour and parameters, edges with their condition and parameters, the initial state
// double-circled, each state drawn in its behaviour's colour (docs/trace.md, "Colours").
#include <string>

#include "fsm/spec.hpp"

namespace automode::fsm {

std::string to_dot(const Spec& spec);

// The labels the DOT file, the SVG and the viewer share, lines separated by '\n':
// "S0: Attraction\nalpha = 3", "Black floor\nbeta = 1".
std::string state_label(const Spec& spec, int state);
std::string condition_label(const Module& condition);

}  // namespace automode::fsm
