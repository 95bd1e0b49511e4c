#pragma once
// The budget arithmetic of irace 3.5 (docs/race.md, "Budget"), as pure functions: number of
// iterations, minimum survivors, the minimum-budget check, the budget and the number of
// configurations of each iteration, the stop conditions before a race, and F-Race's B/6.
// Budgets and counts are numbers of experiments (one configuration run on one
// (instance, seed) pair). Functions throw std::invalid_argument on inputs outside their
// domain (non-positive counts); check_minimum_budget reports a user error as a message.
#include <cstdint>
#include <optional>
#include <string>

namespace automode::race {

// The scenario options the arithmetic depends on, with irace's defaults.
struct BudgetSettings {
  int mu = 5;                     // mu
  int first_test = 5;             // firstTest
  int each_test = 1;              // eachTest (Te)
  int elitist_new_instances = 1;  // elitistNewInstances (Tn)
  bool elitist = true;            // elitist
};

// irace's hard-coded cap on the number of configurations of one iteration.
inline constexpr std::int64_t kMaxConfigurationsPerIteration = 1024;

// N_iter(d) = floor(2 + log2 d) for d >= 1 non-fixed parameters (d = 4 gives 4, 133 gives 9).
int iteration_count(int parameters);

// N_min(d): the same formula (irace's computeTerminationOfRace).
int min_survivors(int parameters);

// mu' = max(mu, firstTest).
int effective_mu(const BudgetSettings& settings);

// T of the minimum-budget check for n_iterations iterations: non-elitist mu' + 5 Te;
// elitist mu' + Te + (N_iter - 1) max(Te, Tn) if N_iter <= 5, else
// mu' + Te + (N_iter - 5) Tn + 5 max(Te, Tn).
std::int64_t minimum_budget_factor(const BudgetSettings& settings, int n_iterations);

// B_min = (N_min + 1) * N_iter * T (demo: 5 * 4 * 9 = 180; Vanilla's 133 parameters with
// the defaults: 10 * 9 * 15 = 1350).
std::int64_t minimum_budget(const BudgetSettings& settings, int min_survivors, int n_iterations);

// The check irace makes once at start: the one-line message ("Insufficient budget: ...
// at least B_min ...") if budget < B_min, else nothing.
std::optional<std::string> check_minimum_budget(std::int64_t budget, const BudgetSettings& settings,
                                                int min_survivors, int n_iterations);

// B_j = floor(B_rem / (N_iter - j + 1)) for iteration j (from 1, j <= N_iter).
std::int64_t iteration_budget(std::int64_t remaining, int iteration, int n_iterations);

// Smallest multiple of `multiple` that is >= value (value >= 0, multiple >= 1).
std::int64_t ceil_to_multiple(std::int64_t value, std::int64_t multiple);

// N_j = min(cap, floor((B_j + E T_old) / max(mu' + Te min(5, j), ceilTe(T_old + Tn)))).
// E (elites), T_old (rows of the experiments matrix so far) and Tn only count in an
// elitist race with j >= 2; otherwise they are ignored (taken as 0), as in irace.
// cap = std::nullopt lifts irace's 1024 (F-Race mode).
std::int64_t configurations_for_iteration(
    std::int64_t iteration_budget, int iteration, std::int64_t elites, std::int64_t old_instances,
    const BudgetSettings& settings,
    std::optional<std::int64_t> cap = kMaxConfigurationsPerIteration);
// The same with irace's firstRace given: true until a race has run, so an iteration that
// nbConfigurations made irace skip leaves the next one a first race (no elites, uniform
// sampling) although j >= 2. configurations_for_iteration takes first_race = (j == 1).
std::int64_t configurations_for_race(std::int64_t iteration_budget, int iteration,
                                     bool first_race, std::int64_t elites,
                                     std::int64_t old_instances, const BudgetSettings& settings,
                                     std::optional<std::int64_t> cap);

// The stop conditions checked before the race of iteration j, in irace's order; returns
// irace's reason string or nothing:
//   N_j <= N_min: "Not enough budget to race more than the minimum configurations";
//   j >= 2 and N_j <= E: "Not enough budget left to race newly sampled configurations";
//   elitist and (N_j - E) mu' + E min(Tn, mu') > B_j, or non-elitist and N_j mu' > B_j:
//   "Not enough budget to race all configurations up to the first test (or mu)".
std::optional<std::string> stop_reason(std::int64_t n_configurations, int iteration,
                                       std::int64_t elites, std::int64_t iteration_budget,
                                       int min_survivors, const BudgetSettings& settings);

// irace's time budgets (maxTime > 0; docs/race.md, "Time budgets"). Before the first iteration,
// configurations run on the first firstTest instances until the time they report reaches
// ceil(maxTime * budgetEstimation) (estimation_time); the first round has
// max(2, floor(parallel / firstTest)) configurations (estimation_first_configurations); each
// round adds min(floor(((estimation time - used) / bound) / firstTest),
// max(1, floor(parallel / firstTest))) (estimation_more_configurations, <= 0: stop), up to
// kMaxConfigurationsPerIteration in all. bound is the mean reported time of every experiment
// so far; the budget left in experiments is R's round((maxTime - used) / bound), halves to even
// (time_remaining_budget).
std::int64_t estimation_time(std::int64_t max_time, double budget_estimation);
std::int64_t estimation_first_configurations(int parallel, int first_test);
std::int64_t estimation_more_configurations(double estimation_time, double time_used,
                                            double bound_estimate, int first_test, int parallel);
std::int64_t time_remaining_budget(std::int64_t max_time, double time_used, double bound_estimate);

// With a time budget, irace checks the minimum budget after the estimation and lowers
// N_iter until (remaining budget) >= B_min; at N_iter = 1 the budget is a user error: the
// message ("Insufficient budget: ... maxTime of at least X", X = B_min * bound + used).
// Returns the number of iterations kept, or throws std::invalid_argument with that message.
int iterations_within_time_budget(std::int64_t remaining, const BudgetSettings& settings,
                                  int min_survivors, int n_iterations, double bound_estimate,
                                  double time_used);

// F-Race's number of candidates: floor(B / (mu' + Te)) without cap (B / 6 for firstTest 5,
// eachTest 1, mu 5), i.e. configurations_for_iteration for its single iteration, uncapped.
std::int64_t frace_candidates(std::int64_t budget, const BudgetSettings& settings);

}  // namespace automode::race
