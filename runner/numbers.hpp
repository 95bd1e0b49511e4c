#pragma once
// Strict reading and printing of the numbers of the command line.
#include <cstdint>
#include <string>
#include <string_view>

namespace automode::runner {

// An unsigned 32-bit seed written in decimal digits only; throws Error naming `what`.
std::uint32_t parse_seed(std::string_view text, std::string_view what);
// A positive count (1..limit); throws Error naming `what`.
int parse_count(std::string_view text, std::string_view what, int limit);
// Shortest form that reads back to the same double; 0 prints as "0", never "-0".
std::string format_number(double v);

}  // namespace automode::runner
