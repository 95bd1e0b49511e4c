#include "evostick/genome.hpp"

#include <fmt/format.h>

#include <charconv>
#include <cmath>
#include <fstream>
#include <sstream>
#include <system_error>

#include "base/files.hpp"
#include "sim/error.hpp"

namespace automode::evostick {

std::string format_weight(double w) {
  if (w == 0.0) return "0";
  char buffer[64];
  const auto [end, ec] = std::to_chars(buffer, buffer + sizeof buffer, w);
  return std::string(buffer, ec == std::errc() ? end : buffer);
}

std::string format_genome(const Genome& genome) {
  std::string line;
  for (std::size_t k = 0; k < genome.size(); ++k) {
    if (k > 0) line += ' ';
    line += format_weight(genome[k]);
  }
  line += '\n';
  return line;
}

namespace {

// Decimal or exponent form with an optional sign, nothing else around it; finite.
bool read_number(std::string_view text, double& value) {
  if (!text.empty() && text.front() == '+') {
    text.remove_prefix(1);
    if (!text.empty() && text.front() == '-') return false;
  }
  if (text.empty()) return false;
  const auto [ptr, ec] =
      std::from_chars(text.data(), text.data() + text.size(), value, std::chars_format::general);
  return ec == std::errc() && ptr == text.data() + text.size() && std::isfinite(value);
}

}  // namespace

double parse_weight(std::string_view text, std::string_view what) {
  double v = 0.0;
  if (!read_number(text, v)) throw Error(fmt::format("{}: \"{}\" is not a number", what, text));
  if (!(v >= -kWeightBound && v <= kWeightBound))
    throw Error(fmt::format("{}: {} is outside [-5, 5]", what, text));
  return v;
}

Genome parse_genome(std::string_view text, std::string_view source) {
  Genome genome{};
  std::size_t count = 0;
  std::size_t pos = 0;
  const auto space = [](char c) {
    return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\v' || c == '\f';
  };
  while (pos < text.size()) {
    while (pos < text.size() && space(text[pos])) ++pos;
    if (pos == text.size()) break;
    std::size_t end = pos;
    while (end < text.size() && !space(text[end])) ++end;
    const std::string_view token = text.substr(pos, end - pos);
    if (count < kWeights) {
      genome[count] = parse_weight(token, fmt::format("{}: weight {}", source, count));
    }
    ++count;
    pos = end;
  }
  if (count != kWeights)
    throw Error(fmt::format("{}: expected {} weights (one line of numbers), found {}", source,
                            kWeights, count));
  return genome;
}

Genome read_genome(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(fmt::format("{}: cannot read genome file", path));
  std::stringstream text;
  text << in.rdbuf();
  if (in.bad()) throw Error(fmt::format("{}: cannot read genome file", path));
  return parse_genome(text.str(), path);
}

void write_genome(const std::string& path, const Genome& genome) {
  const std::string problem = base::write_file_atomically(path, format_genome(genome));
  if (!problem.empty()) throw Error(fmt::format("{}: genome file: {}", path, problem));
}

Genome random_genome(sim::Rng& rng) {
  Genome genome{};
  for (double& w : genome) w = rng.uniform(-kWeightBound, kWeightBound);
  return genome;
}

}  // namespace automode::evostick
