#pragma once
// Splitting test output and files: lines, and the comma-separated fields of a CSV line.
#include <cstddef>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

namespace automode::testing {

// The lines of `text`, without their '\n' (a last line without one counts too).
inline std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

// The first `n` comma-separated fields of a CSV `line` (all of them by default). Quoted
// fields may hold commas; the quotes are dropped (R's write.csv quotes strings).
inline std::vector<std::string> csv_fields(const std::string& line,
                                           std::size_t n = std::numeric_limits<std::size_t>::max()) {
  std::vector<std::string> f;
  std::string cur;
  bool quoted = false;
  for (char c : line) {
    if (c == '"') {
      quoted = !quoted;
    } else if (c == ',' && !quoted) {
      f.push_back(cur);
      cur.clear();
      if (f.size() == n) return f;
    } else {
      cur += c;
    }
  }
  f.push_back(cur);
  return f;
}

}  // namespace automode::testing
