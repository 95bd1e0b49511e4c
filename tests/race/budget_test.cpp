// The budget arithmetic of irace 3.5 (docs/race.md, "Budget"), fed the numbers measured on the real
// irace: the 4-parameter demo with B = 300, F-Race with B = 10000, the 133-parameter Vanilla
// space.
#include "race/budget.hpp"

#include <gtest/gtest.h>

namespace automode::race {
namespace {

TEST(IterationCount, FloorOfTwoPlusLog2) {
  EXPECT_EQ(iteration_count(1), 2);
  EXPECT_EQ(iteration_count(2), 3);
  EXPECT_EQ(iteration_count(3), 3);
  EXPECT_EQ(iteration_count(4), 4);
  EXPECT_EQ(iteration_count(7), 4);
  EXPECT_EQ(iteration_count(8), 5);
  EXPECT_EQ(iteration_count(133), 9);
  EXPECT_EQ(min_survivors(4), 4);
  EXPECT_EQ(min_survivors(133), 9);
  EXPECT_THROW(iteration_count(0), std::invalid_argument);
}

TEST(EffectiveMu, IsTheLargerOfMuAndFirstTest) {
  EXPECT_EQ(effective_mu(BudgetSettings{}), 5);
  BudgetSettings s;
  s.first_test = 10;
  EXPECT_EQ(effective_mu(s), 10);
  s.mu = 12;
  EXPECT_EQ(effective_mu(s), 12);
}

TEST(MinimumBudget, DemoNeeds180) {
  BudgetSettings s;  // irace defaults: elitist
  EXPECT_EQ(minimum_budget_factor(s, 4), 9);
  EXPECT_EQ(minimum_budget(s, min_survivors(4), iteration_count(4)), 180);
  EXPECT_FALSE(check_minimum_budget(300, s, 4, 4));
  EXPECT_FALSE(check_minimum_budget(180, s, 4, 4));
  EXPECT_TRUE(check_minimum_budget(179, s, 4, 4));
}

TEST(MinimumBudget, VanillaSpaceNeeds1350) {
  BudgetSettings s;
  int n_iter = iteration_count(133);
  int n_min = min_survivors(133);
  EXPECT_EQ(minimum_budget_factor(s, n_iter), 15);  // 5 + 1 + (9 - 5) * 1 + 5 * 1
  EXPECT_EQ(minimum_budget(s, n_min, n_iter), 1350);
  EXPECT_FALSE(check_minimum_budget(1350, s, n_min, n_iter));
  std::optional<std::string> message = check_minimum_budget(1349, s, n_min, n_iter);
  ASSERT_TRUE(message);
  EXPECT_NE(message->find("Insufficient budget"), std::string::npos) << *message;
  EXPECT_NE(message->find("at least 1350"), std::string::npos) << *message;
  EXPECT_EQ(message->find('\n'), std::string::npos) << *message;
}

TEST(MinimumBudget, FactorFormulas) {
  BudgetSettings s;
  s.each_test = 2;
  s.elitist_new_instances = 3;
  // Elitist, N_iter <= 5: mu' + Te + (N_iter - 1) max(Te, Tn).
  EXPECT_EQ(minimum_budget_factor(s, 5), 5 + 2 + 4 * 3);
  // Elitist, N_iter > 5: mu' + Te + (N_iter - 5) Tn + 5 max(Te, Tn).
  EXPECT_EQ(minimum_budget_factor(s, 7), 5 + 2 + 2 * 3 + 5 * 3);
  // Non-elitist: mu' + 5 Te.
  s.elitist = false;
  EXPECT_EQ(minimum_budget_factor(s, 7), 5 + 5 * 2);
  EXPECT_EQ(minimum_budget(s, 1, 1), 2 * 1 * 15);
}

TEST(IterationBudget, DividesTheRemainderOverTheIterationsLeft) {
  EXPECT_EQ(iteration_budget(300, 1, 4), 75);
  EXPECT_EQ(iteration_budget(240, 2, 4), 80);
  EXPECT_EQ(iteration_budget(185, 3, 4), 92);
  EXPECT_EQ(iteration_budget(128, 4, 4), 128);
  EXPECT_EQ(iteration_budget(10000, 1, 1), 10000);
}

TEST(ConfigurationsForIteration, Demo) {
  BudgetSettings s;
  EXPECT_EQ(configurations_for_iteration(75, 1, 0, 0, s), 12);
  EXPECT_EQ(configurations_for_iteration(80, 2, 1, 5, s), 12);   // floor(85 / 7)
  EXPECT_EQ(configurations_for_iteration(92, 3, 1, 5, s), 12);   // floor(97 / 8)
  EXPECT_EQ(configurations_for_iteration(128, 4, 2, 7, s), 15);  // floor(142 / 9)
}

TEST(ConfigurationsForIteration, OldInstancesCanSetTheDivisor) {
  BudgetSettings s;
  s.each_test = 2;
  // max(5 + 2 * 2, ceil2(12 + 1) = 14) = 14: floor((200 + 3 * 12) / 14) = 16.
  EXPECT_EQ(configurations_for_iteration(200, 2, 3, 12, s), 16);
  // Non-elitist races get no elite data: floor(200 / (5 + 2 * 2)) = 22.
  s.elitist = false;
  EXPECT_EQ(configurations_for_iteration(200, 2, 3, 12, s), 22);
  EXPECT_EQ(ceil_to_multiple(13, 2), 14);
  EXPECT_EQ(ceil_to_multiple(14, 2), 14);
  EXPECT_EQ(ceil_to_multiple(0, 3), 0);
}

TEST(ConfigurationsForIteration, FRaceCapIsOptional) {
  BudgetSettings s;
  s.elitist = false;
  int n_iter = 1;  // nbIterations 1
  std::int64_t b1 = iteration_budget(10000, 1, n_iter);
  EXPECT_EQ(configurations_for_iteration(b1, 1, 0, 0, s), 1024);
  EXPECT_EQ(configurations_for_iteration(b1, 1, 0, 0, s, std::nullopt), 1666);
  EXPECT_EQ(frace_candidates(10000, s), 1666);
  EXPECT_EQ(frace_candidates(3000, s), 500);
  EXPECT_EQ(frace_candidates(50000, s), 8333);
  EXPECT_EQ(configurations_for_iteration(3000, 1, 0, 0, s), 500);
}

TEST(StopReason, DemoIterationsGoOn) {
  BudgetSettings s;
  EXPECT_FALSE(stop_reason(12, 1, 0, 75, 4, s));
  EXPECT_FALSE(stop_reason(12, 2, 1, 80, 4, s));
  EXPECT_FALSE(stop_reason(12, 3, 1, 92, 4, s));
  EXPECT_FALSE(stop_reason(15, 4, 2, 128, 4, s));
}

TEST(StopReason, EachCondition) {
  BudgetSettings s;
  EXPECT_EQ(stop_reason(4, 3, 1, 1000, 4, s),
            "Not enough budget to race more than the minimum configurations");
  // N_j <= E only counts from the second iteration.
  EXPECT_EQ(stop_reason(6, 2, 6, 1000, 4, s),
            "Not enough budget left to race newly sampled configurations");
  EXPECT_FALSE(stop_reason(6, 1, 6, 1000, 4, s));
  // Elitist: (N - E) mu' + E min(Tn, mu') = 8 * 5 + 2 * 1 = 42.
  EXPECT_FALSE(stop_reason(10, 2, 2, 42, 4, s));
  EXPECT_EQ(stop_reason(10, 2, 2, 41, 4, s),
            "Not enough budget to race all configurations up to the first test (or mu)");
  // Non-elitist: N mu' = 50.
  s.elitist = false;
  EXPECT_FALSE(stop_reason(10, 2, 2, 50, 4, s));
  EXPECT_EQ(stop_reason(10, 2, 2, 49, 4, s),
            "Not enough budget to race all configurations up to the first test (or mu)");
}

// irace's time estimation arithmetic (docs/race.md, "Time budgets").
TEST(TimeBudget, EstimationArithmeticTable) {
  EXPECT_EQ(estimation_time(1000, 0.02), 20);
  EXPECT_EQ(estimation_time(10, 0.02), 1);  // ceil(0.2)
  EXPECT_EQ(estimation_time(300, 0.1), 30);
  EXPECT_EQ(estimation_time(1000, 0.015), 15);
  const struct {
    int parallel, first_test;
    std::int64_t first;
  } firsts[] = {{0, 5, 2}, {1, 5, 2}, {10, 5, 2}, {15, 5, 3}, {30, 5, 6}, {30, 4, 7}};
  for (const auto& c : firsts)
    EXPECT_EQ(estimation_first_configurations(c.parallel, c.first_test), c.first)
        << c.parallel << " " << c.first_test;
  const struct {
    double estimation, used, bound;
    int first_test, parallel;
    std::int64_t more;
  } mores[] = {
      {20, 10, 1, 5, 1, 1},   // fits 2, one at a time
      {20, 10, 1, 5, 10, 2},  // fits 2, two at a time
      {20, 18, 1, 5, 10, 0},  // fits none: stop
      {20, 25, 1, 5, 1, -1},  // past the estimation time
      {7, 2, 0.5, 2, 9, 4},   // fits 5, four at a time
      {1e9, 0, 1e-3, 5, 1, 1},
  };
  for (const auto& c : mores)
    EXPECT_EQ(
        estimation_more_configurations(c.estimation, c.used, c.bound, c.first_test, c.parallel),
        c.more)
        << c.estimation << " " << c.used;
  // R's round(): halves to even.
  const struct {
    std::int64_t max_time;
    double used, bound;
    std::int64_t remaining;
  } remainings[] = {{1000, 20, 1, 980},    {10, 0, 4, 2},      {14, 0, 4, 4},        {18, 0, 4, 4},
                    {10, 0.95, 0.01, 905}, {100, 110, 1, -10}, {2000, 100, 2.5, 760}};
  for (const auto& c : remainings)
    EXPECT_EQ(time_remaining_budget(c.max_time, c.used, c.bound), c.remaining)
        << c.max_time << " " << c.used << " " << c.bound;
}

TEST(TimeBudget, FewerIterationsOrTheMaxTimeNeeded) {
  BudgetSettings s;  // elitist, mu 5, firstTest 5, eachTest 1, Tn 1
  // N_min 3: B_min(3) = 4 * 3 * 8 = 96, B_min(2) = 4 * 2 * 7 = 56, B_min(1) = 4 * 6 = 24.
  EXPECT_EQ(iterations_within_time_budget(980, s, 3, 3, 1.0, 20), 3);
  EXPECT_EQ(iterations_within_time_budget(96, s, 3, 3, 1.0, 20), 3);
  EXPECT_EQ(iterations_within_time_budget(90, s, 3, 3, 1.0, 10), 2);
  EXPECT_EQ(iterations_within_time_budget(30, s, 3, 3, 1.0, 10), 1);
  try {
    iterations_within_time_budget(20, s, 3, 3, 1.0, 10);
    ADD_FAILURE() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()),
              "Insufficient budget: with the current settings and estimated time per run (1) "
              "the race requires maxTime of at least 34 (an experiment budget of 24), but 20 "
              "experiments are left");
  }
}

}  // namespace
}  // namespace automode::race
