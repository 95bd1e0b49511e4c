#pragma once
// irace's adaptive capping (docs/race.md, "Capping"): in an elitist race the elites run first on
// each instance with boundMax; every other configuration then gets a time bound computed from
// the elites' times, its costs are penalised past the bound (boundPar, boundAsTimeout), and
// after each step the configurations whose mean cost exceeds the elites' bound are dropped
// (dominance elimination), before and besides the statistical test.
#include <cstdint>
#include <string>
#include <vector>

#include "race/scenario.hpp"

namespace automode::race {

// cappingType: which of the elites' mean times (or costs) makes the bound.
enum class CappingType { kMedian, kMean, kWorst, kBest };

// "median", "mean", "worst", "best"; RaceError otherwise.
CappingType parse_capping_type(const std::string& name);

struct CappingSettings {
  bool on = false;
  std::int64_t bound_max = 0;
  int bound_par = 1;             // costs >= boundMax become boundMax * boundPar
  int bound_digits = 0;          // bounds rounded up to this many decimals
  bool bound_as_timeout = true;  // a cost at or past its bound (below boundMax) is boundMax
  bool per_instance = false;     // boundType instance (else candidate)
  CappingType type = CappingType::kMedian;
  double min_measurable_time = 0.01;
};

// The scenario's capping options (`on` = capping).
CappingSettings capping_settings(const Scenario& scenario);

// A configuration's values on the rows of the race so far (NaN = not run), one per column.
using Columns = std::vector<std::vector<double>>;

// irace's ceiling.digits(x, digits): x rounded up to `digits` decimals, computed as irace does
// (so 0.1 + 0.2 rounds as R would round it).
double ceiling_digits(double x, int digits);

// irace's executionBound: the mean of a single column (NaN skipped), else the median, mean,
// largest or smallest of the column means (the columns must be complete).
double execution_bound(const Columns& columns, CappingType type);

// irace's instanceBound: the median, mean, largest or smallest of the elites' times on one
// instance (NaN skipped).
double instance_bound(const std::vector<double>& times, CappingType type);

// irace's applyPAR: a finite cost >= boundMax becomes boundMax * boundPar.
double apply_par(double cost, const CappingSettings& s);

// irace's final.execution.bound for one step. `elite_times`: the times of the elites still
// protected (columns over the race's rows up to and including the current one, the last row);
// those without a time on the current row are left out. `run_times`: the same for the
// configurations about to run (the current row NaN). Without an elite, or nothing to run,
// every bound is boundMax and `computed` is false (irace keeps its integer boundMax then).
struct StepBounds {
  std::vector<double> bounds;  // one per run_times column
  double elite_bound = 0.0;    // what the race table prints in its Bound column
  bool computed = false;
};
StepBounds step_bounds(const Columns& elite_times, const Columns& run_times,
                       const CappingSettings& s);

// irace's dom.elim: which of the alive configurations (`costs`, complete columns over the rows
// so far) survive dominance elimination. `protected_elite[k]` marks the elites still protected;
// without any, the best min_survivors by mean cost (the best one when two or fewer are alive)
// make the bound. A configuration survives when bound + 1e-5 >= its mean cost.
std::vector<bool> dominance_survivors(const Columns& costs,
                                      const std::vector<bool>& protected_elite, int min_survivors,
                                      CappingType type);

}  // namespace automode::race
