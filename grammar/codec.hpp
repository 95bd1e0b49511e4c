#pragma once
// The AutoMoDe PFSM string (the paper's Eq. 4, ARGoS3-AutoMoDe's --fsm-config format) to
// fsm::Spec and back, with strict validation (docs/grammar.md).
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "fsm/spec.hpp"

namespace automode::grammar {

// Parses whitespace-separated tokens (an optional leading "--fsm-config" is skipped).
// Throws automode::Error with a one-line message naming the offending token on any
// violation of docs/grammar.md, "Validation". Targets in the result are absolute state indices.
// Numbers follow our grammar (docs/numbers.md). Integer values (--nstates, --sI, --nI,
// --nIxJ, --cIxJ, and parameters the registry types as integers: tau, xi) must be plain
// decimal integers as irace prints them ("7"; "7.0", "7.5", "1e1", "+7", "07" and "-0" are
// rejected). Real values are decimals with an optional exponent ("0.5", "5e-1", "1e-04";
// ".5", "1.", "0x10", "+1", "inf" and "nan" are rejected).
fsm::Spec parse(std::span<const std::string> tokens);
fsm::Spec parse(std::string_view text);

// The canonical string: --nstates N, then per state --sI B [param] [--nI K and per
// transition --nIxJ T --cIxJ C [params]]; numbers in the shortest form that reads back
// to the same double. parse(format(s)) == s for every valid spec. Throws automode::Error
// if a module id is not in the registry or its parameter count differs from the registry's.
std::string format(const fsm::Spec& spec);

// Splits on whitespace.
std::vector<std::string> split(std::string_view text);

}  // namespace automode::grammar
