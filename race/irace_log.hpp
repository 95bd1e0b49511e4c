#pragma once
// irace's log file (docs/race.md, "The irace log"): the `iraceResults` list R irace saves in
// logFile (irace.Rdata), written by our own code in R's serialization format, with the fields
// irace's own functions read: scenario, parameters, allConfigurations, experiments,
// experimentLog, iterationElites, allElites, softRestart and the state's counters, so that
// irace::getFinalElites(), irace::getConfigurationById() and irace::ablation() work on it.
// Read back (read_irace_log) from ours or R irace's, for automode ablation.
#include <cstdint>
#include <string>
#include <vector>

#include "race/iterated_race.hpp"
#include "race/parameters.hpp"
#include "race/r_data.hpp"
#include "race/sampler.hpp"
#include "race/scenario.hpp"

namespace automode::race {

struct IraceLogInput {
  const Scenario* scenario = nullptr;
  const ParameterSpace* space = nullptr;
  const std::vector<std::string>* instances = nullptr;  // the training instances
  std::uint64_t seed = 0;                               // the seed the run used
  const IteratedRaceResult* result = nullptr;
  double elapsed = 0.0;  // wall-clock seconds
};

// irace's `parameters` list (readParameters): names, types, switches, domain, conditions,
// isFixed, transform, isDependent, depends, hierarchy, nbParameters, nbFixed, nbVariable.
rdata::Value irace_parameters(const ParameterSpace& space);

// irace's `scenario` list as checkScenario leaves it (seed the run's, instances the training
// instances).
rdata::Value irace_scenario(const Scenario& scenario, const std::vector<std::string>& instances,
                            std::uint64_t seed);

// irace's allConfigurations data frame: .ID., one column per parameter, .PARENT.
rdata::Value irace_configurations(const ParameterSpace& space, const std::vector<Candidate>& all);

// The whole `iraceResults` list.
rdata::Value irace_results(const IraceLogInput& input);

// The .Rdata file holding it, as irace's save(iraceResults, file = logFile, version = 2).
std::string irace_log_file(const IraceLogInput& input);

// What automode ablation takes from an irace log, ours or R irace's.
struct IraceLog {
  Scenario scenario;  // every option the log's scenario holds; logFile ""; not validated
  std::vector<std::string> instances;     // scenario$instances
  ParameterSpace space;                   // from the log's parameters
  std::vector<Candidate> configurations;  // allConfigurations, by row
  std::vector<int> iteration_elites;      // iterationElites
};

// Reads the iraceResults of the .Rdata file at `path` (RaceError "PATH: problem"): the
// scenario's options applied as command-line overrides would be (testType named as in
// scenario files), the parameter space rebuilt as a parameter file from the parameters list
// (its conditions and dependent bounds deparsed), the configurations with their values.
IraceLog read_irace_log(const std::string& path);

}  // namespace automode::race
