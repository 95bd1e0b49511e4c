#include "race/capping.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numeric>

#include "race/error.hpp"
#include "race/statistics.hpp"

namespace automode::race {

CappingType parse_capping_type(const std::string& name) {
  if (name == "median") return CappingType::kMedian;
  if (name == "mean") return CappingType::kMean;
  if (name == "worst") return CappingType::kWorst;
  if (name == "best") return CappingType::kBest;
  throw RaceError(fmt::format("cappingType '{}' is not one of median, mean, worst, best", name));
}

CappingSettings capping_settings(const Scenario& scenario) {
  CappingSettings s;
  s.on = scenario.capping;
  s.bound_max = scenario.bound_max;
  s.bound_par = scenario.bound_par;
  s.bound_digits = scenario.bound_digits;
  s.bound_as_timeout = scenario.bound_as_timeout;
  s.per_instance = scenario.bound_type == "instance";
  s.type = parse_capping_type(scenario.capping_type);
  s.min_measurable_time = scenario.min_measurable_time;
  return s;
}

namespace {

// R's median().
double r_median(std::vector<double> x) {
  std::sort(x.begin(), x.end());
  const std::size_t n = x.size();
  if (n % 2 == 1) return x[n / 2];
  const double middle[2] = {x[n / 2 - 1], x[n / 2]};
  return r_mean(middle);
}

std::vector<double> without_nan(const std::vector<double>& x) {
  std::vector<double> out;
  for (double v : x)
    if (!std::isnan(v)) out.push_back(v);
  return out;
}

// R's colMeans(): a long double sum divided by n (NaN when a value is).
double column_mean(const std::vector<double>& x) {
  long double s = 0.0L;
  for (double v : x) s += v;
  return static_cast<double>(s / static_cast<long double>(x.size()));
}

double summary(const std::vector<double>& x, CappingType type) {
  switch (type) {
    case CappingType::kMedian:
      return r_median(x);
    case CappingType::kMean:
      return r_mean(x);
    case CappingType::kWorst:
      return *std::max_element(x.begin(), x.end());
    case CappingType::kBest:
      break;
  }
  return *std::min_element(x.begin(), x.end());
}

}  // namespace

double ceiling_digits(double x, int digits) {
  const double multiple = std::pow(10.0, -digits);
  const double div = x / multiple;
  const double int_div = std::trunc(div);
  return int_div * multiple + std::ceil(div - int_div) * multiple;
}

double execution_bound(const Columns& columns, CappingType type) {
  if (columns.empty()) throw RaceError("capping: no elite to compute the bound from");
  if (columns.size() == 1) return r_mean(without_nan(columns.front()));
  std::vector<double> means;
  for (const std::vector<double>& c : columns) {
    const double m = column_mean(c);
    if (std::isnan(m))
      throw RaceError("capping: an elite lacks a result on an instance of the race");
    means.push_back(m);
  }
  return summary(means, type);
}

double instance_bound(const std::vector<double>& times, CappingType type) {
  const std::vector<double> x = without_nan(times);
  if (x.empty()) throw RaceError("capping: no elite time on the instance");
  return summary(x, type);
}

double apply_par(double cost, const CappingSettings& s) {
  const double max = static_cast<double>(s.bound_max);
  if (s.bound_par != 1 && std::isfinite(cost) && cost >= max) return max * s.bound_par;
  return cost;
}

StepBounds step_bounds(const Columns& elite_times, const Columns& run_times,
                       const CappingSettings& s) {
  const double max = static_cast<double>(s.bound_max);
  StepBounds out;
  out.bounds.assign(run_times.size(), max);
  out.elite_bound = max;
  Columns elites;
  for (const std::vector<double>& c : elite_times)
    if (!c.empty() && !std::isnan(c.back())) elites.push_back(c);
  if (elites.empty() || run_times.empty()) return out;
  out.computed = true;
  if (s.per_instance) {
    std::vector<double> current;
    for (const std::vector<double>& c : elites) current.push_back(c.back());
    out.elite_bound = instance_bound(current, s.type);
    const double bound =
        ceiling_digits(std::min(out.elite_bound + s.min_measurable_time, max), s.bound_digits);
    std::fill(out.bounds.begin(), out.bounds.end(), bound);
    return out;
  }
  out.elite_bound = std::min(execution_bound(elites, s.type), max);
  const double rows = static_cast<double>(elites.front().size());
  const double total = rows * out.elite_bound + s.min_measurable_time;
  for (std::size_t k = 0; k < run_times.size(); ++k) {
    long double used = 0.0L;  // colSums(na.rm = TRUE)
    for (double v : run_times[k])
      if (!std::isnan(v)) used += v;
    const double left = total - static_cast<double>(used);
    double bound = ceiling_digits(std::min(left, max), s.bound_digits);
    // irace: a bound <= 0 (little budget left) becomes the elites' bound.
    if (bound <= 0) bound = out.elite_bound;
    out.bounds[k] = bound;
  }
  return out;
}

std::vector<bool> dominance_survivors(const Columns& costs,
                                      const std::vector<bool>& protected_elite, int min_survivors,
                                      CappingType type) {
  std::vector<double> means;
  for (const std::vector<double>& c : costs) means.push_back(column_mean(c));
  std::vector<std::size_t> bounding;
  for (std::size_t k = 0; k < costs.size(); ++k)
    if (protected_elite[k]) bounding.push_back(k);
  if (bounding.empty()) {
    std::vector<std::size_t> order(costs.size());
    std::iota(order.begin(), order.end(), std::size_t{0});
    std::stable_sort(order.begin(), order.end(),
                     [&](std::size_t a, std::size_t b) { return means[a] < means[b]; });
    const std::size_t n = costs.size() <= 2 ? 1 : static_cast<std::size_t>(min_survivors);
    bounding.assign(order.begin(), order.begin() + static_cast<std::ptrdiff_t>(n));
  }
  Columns chosen;
  for (std::size_t k : bounding) chosen.push_back(costs[k]);
  const double bound = execution_bound(chosen, type);
  std::vector<bool> alive(costs.size());
  for (std::size_t k = 0; k < costs.size(); ++k) alive[k] = bound + 1e-5 >= means[k];
  return alive;
}

}  // namespace automode::race
