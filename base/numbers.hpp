#pragma once
// The two number grammars of automode (docs/numbers.md), and one place for the messages about
// numbers. Nothing here throws: each library turns a problem into its own one-line error
// (automode::Error, race::RaceError).
//
// R's grammar: what irace reads (scenario values, irace's command-line overrides, parameter
// and configurations files, target-runner output), as R's parser reads a numeric literal.
// A decimal with an optional fraction and exponent ("0.5", ".5", "1.", "01", "1e3", "1e-04"),
// a hexadecimal ("0x10", "0X1a", "0x1p3"), Inf or NaN, with one optional sign in front (R's
// unary minus or plus). Too large a number is Inf ("1e309"), too small one is 0. Not numbers
// here: "", NA, TRUE, FALSE, "1L", "inf", "1e".
//
// Ours: the PFSM string and automode's own flags (--seed, --runs, --parallel, budgets,
// --timeout), genome files. Strict decimal, what irace 3.5 prints on a target-runner's command
// line (format(value, digits = 15, scientific = FALSE)) and what R prints ("1e-04"):
//   integer  0 | [1-9][0-9]*, with '-' in front only where negative values are allowed
//            (never "-0", "+1" or "01")
//   real     -?(0|[1-9][0-9]*)(\.[0-9]+)?([eE][+-]?[0-9]+)?, finite
// so ".5", "1.", "01", "0x10", "Inf" and "NaN" are refused.
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace automode::base {

enum class Grammar { kR, kOurs };

// R's grammar: the value of `text` (no blanks around it), or nullopt when it is not a number.
std::optional<double> parse_r_number(std::string_view text);
// R's as.numeric() of a string, as irace reads a target-runner's output: R's grammar, and also
// "inf", "infinity" and "nan" in any case (R's strtod takes them). Blanks are not trimmed.
std::optional<double> parse_r_as_numeric(std::string_view text);

// Our grammar, syntax only: whether `text` is an integer (a real) as above.
bool is_our_integer(std::string_view text, bool negative_allowed);
bool is_our_real(std::string_view text);

// A number read for `source` (what the message names first: "--seed", "scenario.txt: seed",
// "--att0"). `error` is empty on success, else the whole one-line message:
//   SOURCE: "TEXT" is not an integer
//   SOURCE: "TEXT" is not a number
//   SOURCE: "TEXT" is not a finite number      (R's Inf and NaN where finite values are read)
//   SOURCE: TEXT out of range [LO, HI]        (TEXT as written: "1e18", never "1e+18")
// TEXT is quoted as quoted() does ("" for an empty token, \n and \x01 escaped).
template <typename T>
struct Parsed {
  T value{};
  std::string error;
  explicit operator bool() const { return error.empty(); }
};

// An integer in [lo, hi] (inclusive). Under R's grammar any number of whole value is one
// ("0x10" is 16, "1e3" is 1000; "1.5" is not an integer). `negative_allowed` (ours only) says
// whether a '-' may be written at all: with false, "-1" is not an integer.
Parsed<std::int64_t> parse_integer(std::string_view text, Grammar grammar, std::int64_t lo,
                                   std::int64_t hi, std::string_view source,
                                   bool negative_allowed = true);
// A finite real in [lo, hi]. Under R's grammar Inf and NaN are "not a finite number"; under
// ours they are not numbers; a value beyond the doubles ("1e309") is out of range.
Parsed<double> parse_real(std::string_view text, Grammar grammar, double lo, double hi,
                          std::string_view source);

// `text` in double quotes with its control characters escaped (\n, \r, \t, else \xNN), and
// '"' and '\' escaped: a value shown in a one-line message.
std::string quoted(std::string_view text);
// The shortest decimal that reads back to `v` ("0.05", "1e+300", "-1e-09", "inf"; 0 is "0",
// never "-0"): what programs read (runner::format_number), and a value in a message, never
// std::to_string's "%f" ("0.000000", or 300 digits).
std::string shortest(double v);
// `text` with its control characters escaped as quoted() does, nothing else changed: an error
// message that holds a path or argument with a newline stays one line.
std::string one_line(std::string_view text);

}  // namespace automode::base
