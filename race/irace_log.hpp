#pragma once
// irace's log file (docs/race.md, "The irace log"): the `iraceResults` list R irace saves in
// logFile (irace.Rdata), written by our own code in R's serialization format, with the fields
// irace's own functions read: scenario, parameters, allConfigurations, experiments,
// experimentLog, iterationElites, allElites, softRestart and the state's counters, so that
// irace::getFinalElites(), irace::getConfigurationById() and irace::ablation() work on it.
#include <cstdint>
#include <string>
#include <vector>

#include "race/iterated_race.hpp"
#include "race/parameters.hpp"
#include "race/r_data.hpp"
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

// The whole `iraceResults` list.
rdata::Value irace_results(const IraceLogInput& input);

// The .Rdata file holding it, as irace's save(iraceResults, file = logFile, version = 2).
std::string irace_log_file(const IraceLogInput& input);

}  // namespace automode::race
