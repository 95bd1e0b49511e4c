#pragma once
// EvoStick's genome: the 50 weights of the perceptron (docs/evostick.md), and its file format: one
// line of 50 numbers, weight w[o·25 + i] for output o (0 left wheel, 1 right wheel) and
// input i (i = 24 is the bias), each in [-5, 5].
#include <array>
#include <cstddef>
#include <string>
#include <string_view>

#include "sim/rng.hpp"

namespace automode::evostick {

inline constexpr std::size_t kInputs = 25;  // 24 inputs and the bias
inline constexpr std::size_t kOutputs = 2;
inline constexpr std::size_t kWeights = kInputs * kOutputs;
inline constexpr double kWeightBound = 5.0;  // every weight is in [-5, 5]

using Genome = std::array<double, kWeights>;

// A weight as it is printed: the shortest form that reads back to the same double, "0" for
// zero (never "-0").
std::string format_weight(double w);
// One line: the 50 weights separated by single spaces, then a newline.
std::string format_genome(const Genome& genome);
// Reads the numbers of a genome file's text (separated by any whitespace). Throws
// automode::Error, prefixed by `source`, when there are not exactly 50, when one is not a
// number, or when one lies outside [-5, 5] (naming its position and text).
Genome parse_genome(std::string_view text, std::string_view source);
// The most a genome file may hold (docs/inputs.md); 50 weights take about a kilobyte.
inline constexpr std::size_t kMaxGenomeBytes = std::size_t{4} << 20;
// Reads a genome file (a regular file of at most kMaxGenomeBytes); throws automode::Error
// naming the file when it cannot be read, is a directory, a device or a fifo, is too large or
// is not a genome (as parse_genome).
Genome read_genome(const std::string& path);
// Writes the genome file as base::write_file_atomically does (a temporary file and a rename, so
// `path` always holds a whole genome or nothing; through symbolic links; straight to a device,
// fifo or /dev/stdout). Throws automode::Error when it cannot be written.
void write_genome(const std::string& path, const Genome& genome);

// 50 weights uniform in [-5, 5), drawn in index order (50 draws of `rng`).
Genome random_genome(sim::Rng& rng);
// Reads one weight value, a real of our grammar (docs/numbers.md); throws automode::Error
// "<what>: ..." for a non-number or a value outside [-5, 5].
double parse_weight(std::string_view text, std::string_view what);

}  // namespace automode::evostick
