#pragma once
// Strict reading of TOML tables into structs: every key must be known and of the right
// type, every number in range; errors name the file, the key and the problem. A value read
// through an `inherit` chain (parse_toml_file_inheriting) is reported in the file that
// wrote it.
#include <array>
#include <set>
#include <string>
#include <string_view>
#include <vector>

#include <toml++/toml.h>

#include "sim/error.hpp"

namespace automode::sim {

class TomlReader {
 public:
  // `path` is the dotted path of `table` inside the file ("" for the root).
  TomlReader(const std::string& file, const toml::table& table, std::string path = "");

  bool has(std::string_view key) const;
  double number(std::string_view key);                     // required int or float
  double number(std::string_view key, double fallback);    // optional
  double positive(std::string_view key);                   // > 0
  double non_negative(std::string_view key);               // >= 0
  double non_negative(std::string_view key, double fallback);
  double probability(std::string_view key);                // in [0, 1]
  long long integer(std::string_view key);
  long long integer(std::string_view key, long long fallback);
  bool boolean(std::string_view key);
  bool boolean(std::string_view key, bool fallback);
  std::string string(std::string_view key);
  std::string string(std::string_view key, const std::string& fallback);
  std::vector<double> numbers(std::string_view key);       // array of numbers
  // Array of arrays of `width` numbers each ([[a, b], [c, d]] for width 2).
  std::vector<std::vector<double>> rows(std::string_view key, std::size_t width);
  template <std::size_t N>
  std::array<double, N> fixed(std::string_view key) {
    const auto v = numbers(key);
    if (v.size() != N) fail(key, "must be an array of " + std::to_string(N) + " numbers");
    std::array<double, N> out{};
    for (std::size_t i = 0; i < N; ++i) out[i] = v[i];
    return out;
  }
  TomlReader table(std::string_view key);                  // required sub-table
  std::vector<TomlReader> tables(std::string_view key);    // array of tables (may be absent)
  const toml::node* node(std::string_view key);            // marks key as used

  // Throws on any key of the table that was never asked for.
  void finish() const;
  // Throws Error "<file>: <key path>: <problem>", <file> being the file that wrote the key
  // (the reader's own file when the key is absent).
  [[noreturn]] void fail(std::string_view key, const std::string& problem) const;
  std::string key_path(std::string_view key) const;
  const std::string& file() const { return file_; }

 private:
  const toml::node& require(std::string_view key);

  std::string file_;
  const toml::table* table_;
  std::string path_;
  std::set<std::string, std::less<>> used_;
};

// The largest mission or model file read (bytes).
inline constexpr std::size_t kMaxTomlBytes = std::size_t{4} << 20;

// Parses a TOML file; a missing file, a directory, anything but a regular file (devices,
// pipes), a file beyond kMaxTomlBytes or a syntax error throws Error naming the file.
toml::table parse_toml_file(const std::string& path);

// Parses a TOML file that may start from another one: a top-level string key
// `inherit = "PATH"` (PATH relative to the file's folder) loads that file first (itself
// possibly inheriting), then lays this file's keys over it: a table merges key by key,
// recursively; any other value (number, string, array) replaces the inherited one whole.
// The `inherit` key itself is removed from the result. Every value keeps the file it came
// from, so TomlReader's errors name the right file. A cycle, a missing base or a non-string
// `inherit` throws Error naming the file and the key `inherit`.
toml::table parse_toml_file_inheriting(const std::string& path);

}  // namespace automode::sim
