#pragma once
// The messages of the MPI evaluator (race/mpi_evaluator.hpp): a batch of experiments and its
// results as bytes. Both ends are the same automode binary on machines of one architecture
// (an MPI job), so numbers travel as their bytes: a cost of Inf or NaN and every bit of a
// double arrive as they left. Kept apart from MPI so it is tested in every build.
#include <cstdint>
#include <string>
#include <vector>

#include "race/evaluator.hpp"

namespace automode::race {

// An experiment as a worker receives it, with the configuration it points to.
struct WireExperiment {
  Experiment experiment;  // experiment.configuration points to `configuration` once placed
  Configuration configuration;
  bool has_configuration = false;
};

// A chunk of a batch: its number (so the answer can be matched) and its experiments.
std::vector<char> encode_experiments(std::uint64_t chunk, const std::vector<Experiment>& batch,
                                     std::size_t first, std::size_t count);
// Throws RaceError("MPI message: ...") on a truncated or malformed message.
std::vector<WireExperiment> decode_experiments(const std::vector<char>& bytes,
                                               std::uint64_t& chunk);

std::vector<char> encode_results(std::uint64_t chunk, const std::vector<Result>& results);
std::vector<Result> decode_results(const std::vector<char>& bytes, std::uint64_t& chunk);

// A failed chunk: its number and the error's text.
std::vector<char> encode_failure(std::uint64_t chunk, const std::string& message);
std::string decode_failure(const std::vector<char>& bytes, std::uint64_t& chunk);

}  // namespace automode::race
