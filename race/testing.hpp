#pragma once
// irace's testing of the final (and iteration) elites on test instances, after the race
// (docs/race.md, "Testing"): which configurations, the experiments, and the report irace
// prints ("# Testing of elite configurations" ... "# Finished testing").
#include <cstdint>
#include <string>
#include <vector>

#include "race/capping.hpp"
#include "race/evaluator.hpp"
#include "race/iterated_race.hpp"
#include "race/parameters.hpp"

namespace automode::race {

// The configurations irace 3.5 tests (its testing_fromlog): with `iteration_elites`, the first
// min(n, test_nb_elites) elites of every iteration, else those of the last iteration; duplicates
// dropped, first occurrence kept. Empty when test_nb_elites <= 0.
std::vector<int> configurations_to_test(const IteratedRaceResult& result, int test_nb_elites,
                                        bool iteration_elites);

struct TestingResult {
  std::vector<int> ids;                    // the configurations tested, in that order
  std::vector<std::string> instances;      // the test instances, IDs "1t", "2t", ...
  std::vector<std::uint32_t> seeds;        // one per test instance, the same for every ID
  std::vector<std::vector<double>> costs;  // costs[instance][configuration]
};

// Runs every configuration of `ids` once on every test instance (seed per instance drawn with
// Random(seed) as irace draws instance seeds, IID "kt" for the k-th instance), in one batch.
// Under capping (capping.on) the runs get boundMax and their costs boundPar's penalty.
TestingResult test_configurations(const IteratedRaceResult& result, const ParameterSpace& space,
                                  const std::vector<std::string>& instances,
                                  const std::vector<int>& ids, Evaluator& evaluator,
                                  std::uint64_t seed, const CappingSettings& capping = {});

// What irace prints on stdout for the testing, without its time stamps: the two settings
// lines, the tested IDs, their table and the matrix of costs (rows "1t", "2t", ...; columns the
// IDs, each formatted as R prints a numeric matrix column with 7 digits), unless `quiet`.
std::string testing_report(const TestingResult& testing, const ParameterSpace& space,
                           const IteratedRaceResult& result, int test_nb_elites,
                           bool iteration_elites, bool quiet);

// What irace's --only-test prints (its testing_fromfile), without time stamps: "# Testing
// configurations (in the order given as input): ", the table of the configurations, then the
// matrix of costs as testing_report prints it; `result.configurations` holds the file's rows.
std::string only_test_report(const TestingResult& testing, const ParameterSpace& space,
                             const IteratedRaceResult& result, bool quiet);

}  // namespace automode::race
