#include "race/budget.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <stdexcept>

#include "race/r_print.hpp"

namespace automode::race {

namespace {

void require(bool condition, const char* message) {
  if (!condition) throw std::invalid_argument(message);
}

}  // namespace

int iteration_count(int parameters) {
  require(parameters >= 1, "iteration_count: needs at least one parameter");
  // floor(2 + log2 d) = 2 + floor(log2 d) for integer d; bit_width avoids rounding in log2.
  return 2 + static_cast<int>(std::bit_width(static_cast<unsigned>(parameters))) - 1;
}

int min_survivors(int parameters) { return iteration_count(parameters); }

int effective_mu(const BudgetSettings& settings) {
  return std::max(settings.mu, settings.first_test);
}

std::int64_t minimum_budget_factor(const BudgetSettings& settings, int n_iterations) {
  require(n_iterations >= 1, "minimum_budget_factor: needs at least one iteration");
  const std::int64_t mu = effective_mu(settings);
  const std::int64_t te = settings.each_test;
  const std::int64_t tn = settings.elitist_new_instances;
  if (!settings.elitist) return mu + 5 * te;
  if (n_iterations > 5) return mu + te + (n_iterations - 5) * tn + 5 * std::max(te, tn);
  return mu + te + (n_iterations - 1) * std::max(te, tn);
}

std::int64_t minimum_budget(const BudgetSettings& settings, int min_survivors, int n_iterations) {
  return (static_cast<std::int64_t>(min_survivors) + 1) * n_iterations *
         minimum_budget_factor(settings, n_iterations);
}

std::optional<std::string> check_minimum_budget(std::int64_t budget, const BudgetSettings& settings,
                                                int min_survivors, int n_iterations) {
  const std::int64_t needed = minimum_budget(settings, min_survivors, n_iterations);
  if (budget >= needed) return std::nullopt;
  return fmt::format(
      "Insufficient budget: with the current settings the race requires maxExperiments of at "
      "least {} = (minimum survivors {} + 1) x {} iterations x {}, but it is {}",
      needed, min_survivors, n_iterations, minimum_budget_factor(settings, n_iterations), budget);
}

std::int64_t iteration_budget(std::int64_t remaining, int iteration, int n_iterations) {
  require(iteration >= 1 && iteration <= n_iterations, "iteration_budget: iteration out of range");
  const std::int64_t left = n_iterations - iteration + 1;
  // floor() also for a negative remainder, as R's.
  std::int64_t q = remaining / left;
  if (remaining % left != 0 && remaining < 0) --q;
  return q;
}

std::int64_t ceil_to_multiple(std::int64_t value, std::int64_t multiple) {
  require(value >= 0 && multiple >= 1, "ceil_to_multiple: bad arguments");
  return (value + multiple - 1) / multiple * multiple;
}

std::int64_t configurations_for_iteration(std::int64_t iteration_budget, int iteration,
                                          std::int64_t elites, std::int64_t old_instances,
                                          const BudgetSettings& settings,
                                          std::optional<std::int64_t> cap) {
  return configurations_for_race(iteration_budget, iteration, iteration == 1, elites,
                                 old_instances, settings, cap);
}

std::int64_t configurations_for_race(std::int64_t iteration_budget, int iteration,
                                     bool first_race, std::int64_t elites,
                                     std::int64_t old_instances, const BudgetSettings& settings,
                                     std::optional<std::int64_t> cap) {
  require(iteration >= 1, "configurations_for_iteration: iteration must be >= 1");
  const std::int64_t te = settings.each_test;
  // irace passes no elite data to the first race and to non-elitist races.
  const bool with_elites = settings.elitist && !first_race;
  if (!with_elites) elites = old_instances = 0;
  const std::int64_t new_instances = with_elites ? settings.elitist_new_instances : 0;
  const std::int64_t saved = elites * old_instances;
  const std::int64_t per_configuration =
      std::max<std::int64_t>(effective_mu(settings) + te * std::min(5, iteration),
                             ceil_to_multiple(old_instances + new_instances, te));
  const std::int64_t total = iteration_budget + saved;
  std::int64_t n = total / per_configuration;
  if (total % per_configuration != 0 && total < 0) --n;
  return cap ? std::min(n, *cap) : n;
}

std::optional<std::string> stop_reason(std::int64_t n_configurations, int iteration,
                                       std::int64_t elites, std::int64_t iteration_budget,
                                       int min_survivors, const BudgetSettings& settings) {
  const std::int64_t mu = effective_mu(settings);
  if (n_configurations <= min_survivors) {
    return "Not enough budget to race more than the minimum configurations";
  }
  if (iteration >= 2 && n_configurations <= elites) {
    return "Not enough budget left to race newly sampled configurations";
  }
  const std::int64_t first_runs =
      settings.elitist ? (n_configurations - elites) * mu +
                             elites * std::min<std::int64_t>(settings.elitist_new_instances, mu)
                       : n_configurations * mu;
  if (first_runs > iteration_budget) {
    return "Not enough budget to race all configurations up to the first test (or mu)";
  }
  return std::nullopt;
}

std::int64_t estimation_time(std::int64_t max_time, double budget_estimation) {
  require(max_time > 0 && budget_estimation >= 0, "estimation_time: bad arguments");
  return static_cast<std::int64_t>(std::ceil(static_cast<double>(max_time) * budget_estimation));
}

std::int64_t estimation_first_configurations(int parallel, int first_test) {
  require(first_test >= 1, "estimation_first_configurations: firstTest < 1");
  return std::max<std::int64_t>(2, std::max(parallel, 1) / first_test);
}

std::int64_t estimation_more_configurations(double estimation_time, double time_used,
                                            double bound_estimate, int first_test, int parallel) {
  require(first_test >= 1 && bound_estimate > 0, "estimation_more_configurations: bad arguments");
  const double fit = std::floor(((estimation_time - time_used) / bound_estimate) / first_test);
  const std::int64_t at_once = std::max<std::int64_t>(1, std::max(parallel, 1) / first_test);
  // fit may be huge or negative; compare as doubles before converting.
  return fit >= static_cast<double>(at_once) ? at_once : static_cast<std::int64_t>(fit);
}

std::int64_t time_remaining_budget(std::int64_t max_time, double time_used, double bound_estimate) {
  require(bound_estimate > 0, "time_remaining_budget: bound estimate <= 0");
  // R's round(): to the nearest, halves to even (the default rounding mode of nearbyint).
  return static_cast<std::int64_t>(
      std::nearbyint((static_cast<double>(max_time) - time_used) / bound_estimate));
}

int iterations_within_time_budget(std::int64_t remaining, const BudgetSettings& settings,
                                  int min_survivors, int n_iterations, double bound_estimate,
                                  double time_used) {
  while (remaining < minimum_budget(settings, min_survivors, n_iterations)) {
    if (n_iterations == 1) {
      const double needed =
          static_cast<double>(minimum_budget(settings, min_survivors, 1)) * bound_estimate +
          time_used;
      throw std::invalid_argument(fmt::format(
          "Insufficient budget: with the current settings and estimated time per run ({}) the "
          "race requires maxTime of at least {} (an experiment budget of {}), but {} "
          "experiments are left",
          format_r_numbers({bound_estimate}).front(), format_r_numbers({needed}).front(),
          minimum_budget(settings, min_survivors, 1), remaining));
    }
    --n_iterations;
  }
  return n_iterations;
}

std::int64_t frace_candidates(std::int64_t budget, const BudgetSettings& settings) {
  return configurations_for_iteration(budget, 1, 0, 0, settings, std::nullopt);
}

}  // namespace automode::race
