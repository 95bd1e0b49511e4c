#pragma once
// The irace parameter file of the Vanilla space (and of smaller variants),
// generated from the module registry: `automode grammar --states N --transitions M`.
#include <string>

namespace automode::grammar {

// The content of the irace 3.5 parameter file for at most `max_states` states and at most
// `max_transitions` outgoing transitions per state. grammar/vanilla.txt is (4, 4).
// Both must be in 1..4, the limits of the PFSM string (docs/grammar.md), else automode::Error.
// Parameter names, switches, types, domains and conditions come from the module registry;
// a count that can only be 1 becomes a fixed categorical (irace 3.5 rejects i (1,1)).
std::string irace_parameters(int max_states, int max_transitions);

}  // namespace automode::grammar
