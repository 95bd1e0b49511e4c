#include "runner/numbers.hpp"

#include <charconv>

#include <fmt/format.h>

#include "sim/error.hpp"

namespace automode::runner {

std::uint32_t parse_seed(std::string_view text, std::string_view what) {
  std::uint64_t v = 0;
  const bool digits = !text.empty() && text.find_first_not_of("0123456789") == std::string_view::npos;
  auto [ptr, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
  if (!digits || ec != std::errc() || ptr != text.data() + text.size() || v > 4294967295ULL) {
    throw Error(fmt::format("{}: \"{}\" is not a seed (an integer in [0, 4294967295])", what, text));
  }
  return static_cast<std::uint32_t>(v);
}

int parse_count(std::string_view text, std::string_view what, int limit) {
  int v = 0;
  auto [ptr, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
  if (text.empty() || ec != std::errc() || ptr != text.data() + text.size() || v < 1 || v > limit) {
    throw Error(fmt::format("{}: \"{}\" is not an integer in [1, {}]", what, text, limit));
  }
  return v;
}

std::string format_number(double v) {
  if (v == 0.0) return "0";
  return fmt::format("{}", v);
}

}  // namespace automode::runner
