#include "evostick/genome.hpp"

#include <fmt/format.h>

#include <charconv>
#include <cmath>
#include <system_error>

#include "base/files.hpp"
#include "base/numbers.hpp"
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

// A real of our grammar (docs/numbers.md) in [-5, 5].
double parse_weight(std::string_view text, std::string_view what) {
  const auto r = base::parse_real(text, base::Grammar::kOurs, -kWeightBound, kWeightBound, what);
  if (!r) throw Error(r.error);
  return r.value;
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
  // Only a regular file of bounded size (docs/inputs.md): /dev/zero would never end.
  base::FileText file = base::read_regular_file(path, kMaxGenomeBytes);
  using Problem = base::FileText::Problem;
  const std::string shown = base::one_line(path);  // one line whatever the path holds
  switch (file.problem) {
    case Problem::kNone:
      return parse_genome(file.text, path);
    case Problem::kMissing:
      throw Error(fmt::format("{}: cannot read genome file (no such file)", shown));
    case Problem::kDirectory:
      throw Error(fmt::format("{}: is a directory, not a genome file", shown));
    case Problem::kNotRegular:
      throw Error(
          fmt::format("{}: not a regular file ({}), not a genome file", shown, file.detail));
    case Problem::kTooLarge:
      throw Error(fmt::format("{}: larger than {} MiB, the most a genome file may be", shown,
                              kMaxGenomeBytes >> 20));
    case Problem::kUnreadable:
      break;
  }
  throw Error(fmt::format("{}: cannot read genome file ({})", shown, file.detail));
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
