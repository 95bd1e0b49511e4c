#pragma once
// Shared by the race/ targets (docs/fuzzing.md): a configurations file written from
// configurations of a space, so a target can check that what the race samples reads back.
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

}  // namespace automode::fuzz
