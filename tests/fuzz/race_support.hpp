#pragma once
// Shared by the race/ targets (docs/fuzzing.md): a configurations file written from
// configurations of a space, so a target can check that what the race samples reads back.
#include <optional>
#include <string>
#include <vector>

#include "race/parameters.hpp"

namespace automode::fuzz {

// A configurations file (header of every parameter name, one row per configuration, NA for
// inactive parameters, categorical values in double quotes); nullopt when a value cannot be
// written in one (a quote, a '#' or a line break inside a string value).
inline std::optional<std::string> configurations_text(const race::ParameterSpace& space,
                                                      const std::vector<race::Configuration>& rows) {
  std::string text;
  for (std::size_t p = 0; p < space.size(); ++p) text += (p ? " " : "") + space[p].name;
  text += '\n';
  for (const race::Configuration& row : rows) {
    for (std::size_t p = 0; p < space.size(); ++p) {
      if (p) text += ' ';
      if (row[p].na) {
        text += "NA";
      } else if (space[p].is_numeric()) {
        text += space.format_value(row, p);
      } else {
        const std::string& s = row[p].string;
        if (s.find_first_of("\"#\n\r\\") != std::string::npos) return std::nullopt;
        text += '"' + s + '"';
      }
    }
    text += '\n';
  }
  return text;
}

// True when a and b print the same on a command line: what the target-runner sees. Values
// with more than 15 significant digits (reals with large bounds, integers beyond 10^15) are
// printed rounded, as irace prints them, so comparing the doubles would flag irace's rule.
inline bool same_command_values(const race::ParameterSpace& space, const race::Configuration& a,
                                const race::Configuration& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t p = 0; p < a.size(); ++p) {
    if (space.format_value(a, p) != space.format_value(b, p)) return false;
  }
  return true;
}

}  // namespace automode::fuzz
