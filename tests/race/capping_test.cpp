// irace's capping arithmetic (docs/race.md, "Capping"), on values small enough to check by hand;
// RaceCli.CappingAsIrace checks whole races against R irace.
#include "race/capping.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "race/error.hpp"

namespace automode::race {
namespace {

constexpr double kNA = std::numeric_limits<double>::quiet_NaN();

CappingSettings settings(int digits = 0, bool per_instance = false) {
  CappingSettings s;
  s.on = true;
  s.bound_max = 15;
  s.bound_digits = digits;
  s.per_instance = per_instance;
  return s;
}

TEST(Capping, CeilingDigitsRoundsUpAsIrace) {
  EXPECT_DOUBLE_EQ(ceiling_digits(1.81, 0), 2.0);
  EXPECT_DOUBLE_EQ(ceiling_digits(2.0, 0), 2.0);
  EXPECT_DOUBLE_EQ(ceiling_digits(12.341, 2), 12.35);
  EXPECT_DOUBLE_EQ(ceiling_digits(2.61, 1), 2.7);
  // 0.1 + 0.2 is a little above 0.3: irace's arithmetic rounds it up to 0.4.
  EXPECT_DOUBLE_EQ(ceiling_digits(0.1 + 0.2, 1), 0.4);
  EXPECT_DOUBLE_EQ(ceiling_digits(-0.99, 0), 0.0);
}

TEST(Capping, ExecutionAndInstanceBounds) {
  // One elite: the mean of its times, NA skipped.
  EXPECT_DOUBLE_EQ(execution_bound({{1.0, kNA, 2.0}}, CappingType::kMedian), 1.5);
  // Several: the cappingType of their means (2, 3, 7; an even count takes the middle pair's mean).
  const Columns three = {{1.0, 3.0}, {2.0, 4.0}, {6.0, 8.0}};
  EXPECT_DOUBLE_EQ(execution_bound(three, CappingType::kMedian), 3.0);
  EXPECT_DOUBLE_EQ(execution_bound(three, CappingType::kMean), 4.0);
  EXPECT_DOUBLE_EQ(execution_bound(three, CappingType::kWorst), 7.0);
  EXPECT_DOUBLE_EQ(execution_bound(three, CappingType::kBest), 2.0);
  EXPECT_DOUBLE_EQ(execution_bound({{1.0}, {2.0}}, CappingType::kMedian), 1.5);
  EXPECT_THROW(execution_bound({{1.0, kNA}, {2.0, 3.0}}, CappingType::kMedian), RaceError);
  EXPECT_DOUBLE_EQ(instance_bound({1.8, kNA, 2.1}, CappingType::kMedian), 1.95);
  EXPECT_DOUBLE_EQ(instance_bound({1.8, 2.1, 0.5}, CappingType::kBest), 0.5);
  EXPECT_DOUBLE_EQ(instance_bound({1.8, 2.1, 0.5}, CappingType::kWorst), 2.1);
}

TEST(Capping, ParPenalisesOnlyFiniteCostsAtBoundMax) {
  CappingSettings s = settings();
  EXPECT_EQ(apply_par(15.0, s), 15.0);  // boundPar 1: unchanged
  s.bound_par = 3;
  EXPECT_EQ(apply_par(15.0, s), 45.0);
  EXPECT_EQ(apply_par(16.0, s), 45.0);
  EXPECT_EQ(apply_par(14.9, s), 14.9);
  EXPECT_EQ(apply_par(std::numeric_limits<double>::infinity(), s),
            std::numeric_limits<double>::infinity());
}

TEST(Capping, StepBoundsByCandidateAndByInstance) {
  // Two rows: the elite took 1.8 and 1.8, so E = 1.8 and a configuration may use
  // 2 * 1.8 + 0.01 = 3.61 over both; one that used 1.0 gets 2.61, rounded up.
  const Columns elite = {{1.8, 1.8}};
  const Columns run = {{1.0, kNA}, {kNA, kNA}};
  StepBounds b = step_bounds(elite, run, settings());
  EXPECT_TRUE(b.computed);
  EXPECT_DOUBLE_EQ(b.elite_bound, 1.8);
  EXPECT_DOUBLE_EQ(b.bounds[0], 3.0);
  EXPECT_DOUBLE_EQ(b.bounds[1], 4.0);
  b = step_bounds(elite, run, settings(1));
  EXPECT_DOUBLE_EQ(b.bounds[0], 2.7);
  EXPECT_DOUBLE_EQ(b.bounds[1], 3.7);
  // boundMax caps every bound.
  b = step_bounds({{14.0, 14.0}}, {{kNA, kNA}}, settings());
  EXPECT_DOUBLE_EQ(b.bounds[0], 15.0);
  // A configuration past its share gets E itself.
  b = step_bounds({{1.0, 1.0}}, {{3.0, kNA}}, settings());
  EXPECT_DOUBLE_EQ(b.bounds[0], 1.0);
  // By instance: the median of the elites' times here (1.8, 2.1) + 0.01, rounded up.
  b = step_bounds({{5.0, 1.8}, {5.0, 2.1}}, run, settings(0, true));
  EXPECT_DOUBLE_EQ(b.elite_bound, 1.95);
  EXPECT_DOUBLE_EQ(b.bounds[0], 2.0);
  EXPECT_DOUBLE_EQ(b.bounds[1], 2.0);
  // Elites without a time on this row do not count; without any, boundMax for all.
  b = step_bounds({{1.0, kNA}}, run, settings());
  EXPECT_FALSE(b.computed);
  EXPECT_DOUBLE_EQ(b.elite_bound, 15.0);
  EXPECT_DOUBLE_EQ(b.bounds[0], 15.0);
}

TEST(Capping, DominanceEliminationAgainstTheElitesOrTheBest) {
  // A protected elite with mean cost 1 bounds the others: 1.5 goes, 1 stays.
  const Columns costs = {{1.0, 1.0}, {1.0, 2.0}, {0.5, 1.5}};
  std::vector<bool> alive =
      dominance_survivors(costs, {true, false, false}, 2, CappingType::kMedian);
  EXPECT_EQ(alive, (std::vector<bool>{true, false, true}));
  // Without one, the best N_min = 2 by mean (1 and 1) make the bound; three means 1, 2, 3 give
  // the bound 1.5, which the second of them also exceeds.
  alive =
      dominance_survivors({{1.0}, {2.0}, {3.0}}, {false, false, false}, 2, CappingType::kMedian);
  EXPECT_EQ(alive, (std::vector<bool>{true, false, false}));
  // Two alive: the best alone makes the bound.
  alive = dominance_survivors({{2.0}, {1.0}}, {false, false}, 2, CappingType::kWorst);
  EXPECT_EQ(alive, (std::vector<bool>{false, true}));
  // Within 1e-5 of the bound survives.
  alive = dominance_survivors({{1.0}, {1.000005}}, {true, false}, 1, CappingType::kMedian);
  EXPECT_EQ(alive, (std::vector<bool>{true, true}));
}

TEST(Capping, TypesByName) {
  EXPECT_EQ(parse_capping_type("worst"), CappingType::kWorst);
  EXPECT_THROW(parse_capping_type("max"), RaceError);
}

}  // namespace
}  // namespace automode::race
