#pragma once
// Reading and printing of automode's own command-line numbers: our grammar of docs/numbers.md
// (strict decimal: no "+1", "01", ".5", "1.", "0x10"), messages from base/numbers.hpp.
#include <cstdint>
#include <string>
#include <string_view>

namespace automode::runner {

// An unsigned 32-bit seed (an integer in [0, 4294967295]); throws Error naming `what`.
std::uint32_t parse_seed(std::string_view text, std::string_view what);
// A positive count (1..limit); throws Error naming `what`.
int parse_count(std::string_view text, std::string_view what, int limit);
// A number of seconds in [0, 1e9] (a real of our grammar); throws Error naming `what`.
double parse_seconds(std::string_view text, std::string_view what);
// Shortest form that reads back to the same double; 0 prints as "0", never "-0". For what
// programs read: stdout of run and target-runner, CSV, JSON, --quiet.
std::string format_number(double v);
// For people (progress lines, summaries on stderr): 4 significant digits ("0.525", "0.2333",
// "-21", "1.5e-05"), whole numbers from 10^4 on ("12346"), "Inf", "-Inf", "NaN".
std::string human_number(double v);

}  // namespace automode::runner
