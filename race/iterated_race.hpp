#pragma once
// irace's iterated race (docs/race.md, "Budget" and "Instances and seeds") and Vanilla's F-Race
// (docs/race.md, "F-Race") over a parameter space, a list of instances and an Evaluator. The
// arithmetic follows race/budget.hpp; the randomness (instance order, seeds, sampling) comes from
// one Random seeded by `seed`, and never from the evaluator's threads, so a seed gives the same
// race with any parallelism.
//
// Choices where irace's documentation is silent (docs/race.md, "Where we differ from irace"): a
// non-elitist iteration races its elites again from scratch (N_new = N_j - E); an i,log model maps
// ln(mean) without the +0.5 shift of linear integers; soft restart compares differences relative to
// the domain's width (positions within the domain for dependent parameters), on the values
// themselves, not their logarithms; F-Race forces one non-elitist iteration with N_min = 1 and no
// cap, whatever the scenario says; a race never starts a step that would exceed its budget, even
// before the first test.
#include <chrono>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "race/race.hpp"
#include "race/scenario.hpp"

namespace automode::race {

enum class Mode { kIrace, kFRace };

struct IteratedRaceOptions {
  Mode mode = Mode::kIrace;
  // Lift irace's cap of 1024 configurations per iteration (always lifted in F-Race).
  bool lift_cap = false;
  std::uint64_t seed = 0;
};

// The plan printed up front: what the arithmetic predicts if every race uses its budget.
struct RacePlan {
  Mode mode = Mode::kIrace;
  std::int64_t budget = 0;    // experiments (maxExperiments); 0 with a time budget
  std::int64_t max_time = 0;  // seconds (maxTime): the budget in experiments comes later
  int dimension = 0;         // d
  int n_iterations = 0;      // N_iter (a minimum when nbIterations = 0)
  int min_survivors = 0;     // N_min
  std::vector<std::int64_t> iteration_budgets;  // B_j estimates, j = 1..N_iter
  std::int64_t first_configurations = 0;        // N_1
  std::size_t instances = 0;
};

// Progress after each race step.
struct RaceProgress {
  int iteration = 0;
  RaceStep step;
  std::int64_t used = 0;     // experiments of the whole run so far
  std::int64_t budget = 0;   // used + the budget left (with maxTime: as last estimated)
  double elapsed = 0.0;      // seconds since the start
};

struct IterationRecord {
  int iteration = 0;
  std::int64_t budget = 0;            // B_j
  std::int64_t configurations = 0;    // N_j
  std::int64_t experiments = 0;       // used by its race
  std::int64_t experiments_used = 0;  // used by the whole run at the end of this iteration
  bool soft_restart = false;
  // With maxTime: the time used so far, the mean time per experiment and the experiments
  // left after this iteration (irace's timeUsed, boundEstimate, remainingBudget).
  double time_used = 0.0;
  double bound_estimate = 0.0;
  std::int64_t remaining = 0;
  std::vector<int> elites;          // IDs after the race, best first
  std::vector<double> elite_means;  // each elite's mean cost over all its experiments so far
  double race_best_mean = kNaN;     // the best's mean over its race's rows (RaceOutcome)
};

// irace's state where its loop prints it (docs/race.md, "irace's standard output"): when an
// iteration's race starts, when an iteration is skipped (nbConfigurations too large for its
// budget) and when the tuning stops. The names are irace's variables.
struct LoopState {
  enum class Event { kStart, kSkip, kStop };
  Event event = Event::kStart;
  int iteration = 0;                  // indexIteration
  int n_iterations = 0;               // nbIterations
  std::int64_t experiments_used = 0;  // experimentsUsedSoFar
  double time_used = 0.0;             // timeUsed (maxTime only)
  double bound_estimate = 0.0;        // boundEstimate (maxTime only)
  std::int64_t remaining = 0;         // remainingBudget
  std::int64_t current_budget = 0;    // currentBudget (the last computed)
  std::int64_t elites = 0;            // nrow(eliteConfigurations)
  std::int64_t configurations = 0;    // nbConfigurations (the last computed)
  // kStart under capping: the elites run first on the race's first `preliminary_rows` rows.
  std::int64_t preliminary_elites = 0;
  int preliminary_rows = 0;
  std::string stop_reason;  // kStop: IteratedRaceResult::stop_reason
};

// irace's time estimation (maxTime > 0), before the first iteration: configurations run on the
// first firstTest pairs until their reported time reaches the estimation time.
struct TimeEstimation {
  std::int64_t estimation_time = 0;  // ceil(maxTime * budgetEstimation), seconds
  std::int64_t configurations = 0;   // run (IDs 1..configurations)
  std::int64_t instances = 0;        // firstTest
  std::int64_t experiments = 0;
  double time_used = 0.0;       // as irace counts it on (0 again when not elitist)
  double measured_time = 0.0;   // the time the estimation's runs reported
  double bound_estimate = 0.0;  // mean time per experiment
  std::int64_t remaining = 0;   // round((maxTime - time_used) / bound_estimate)
  int n_iterations = 0;         // N_iter after the minimum-budget check
  std::vector<int> rejected;    // IDs rejected for an infinite cost
};

struct IteratedRaceResult {
  RacePlan plan;
  std::optional<TimeEstimation> estimation;   // with maxTime only
  std::vector<int> elite_ids;                 // best first
  std::vector<Configuration> elites;
  std::vector<double> elite_means;            // mean cost over every experiment of each elite
  std::vector<int> elite_experiments;         // number of experiments of each elite
  std::string stop_reason;
  std::int64_t experiments = 0;               // used
  std::vector<Candidate> configurations;      // every configuration raced, by ID - 1
  std::vector<IterationRecord> iterations;
  // IDs rejected for an infinite cost, in order. As in irace 3.5, such a configuration leaves
  // the race at once and is forbidden from then on (never sampled again); when every
  // configuration of a race is rejected the tuning stops with no elites.
  std::vector<int> rejected;
  // irace's experimentLog (every experiment run, in order; the time estimation's as iteration
  // 0) and experiments matrix: costs[pair][configuration ID - 1], NaN where not run.
  std::vector<LoggedExperiment> experiment_log;
  std::vector<std::vector<double>> costs;
};

// The plan without running anything (also checks the minimum budget: RaceError).
RacePlan plan_race(const Scenario& scenario, const ParameterSpace& space,
                   std::size_t n_instances, const IteratedRaceOptions& options);

// Runs the whole tuning. `initial` are the configurations file's rows (raced first);
// `on_step` (optional) is called after every race step, `on_iteration` (optional) when an
// iteration ends, with its record (the one also returned in `iterations`), `on_result`
// (optional) then with the result so far (that iteration's elites, no stop reason); an
// exception they throw ends the tuning. `on_loop` (optional) is called where irace's loop
// prints its state (LoopState). Throws RaceError (budget too small, sampling, evaluator
// failures).
IteratedRaceResult iterated_race(
    const Scenario& scenario, const ParameterSpace& space, const Forbidden& forbidden,
    const std::vector<Configuration>& initial, const std::vector<std::string>& instances,
    Evaluator& evaluator, const IteratedRaceOptions& options,
    const std::function<void(const RaceProgress&)>& on_step = {},
    const std::function<void(const IterationRecord&)>& on_iteration = {},
    const std::function<void(const TimeEstimation&)>& on_estimation = {},
    const std::function<void(const IteratedRaceResult&)>& on_result = {},
    const std::function<void(const LoopState&)>& on_loop = {});

}  // namespace automode::race
