// race/iterated_race: the whole tuning on a noisy synthetic target (docs/race.md), F-Race
// (docs/race.md, "F-Race"), the budget, determinism across thread counts, and the minimum-budget
// check on vanilla.txt.
#include "race/iterated_race.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>

#include "race/budget.hpp"
#include "race/error.hpp"
#include "race/process_evaluator.hpp"

namespace automode::race {
namespace {

// 1 + quadratic in x and y + a categorical penalty; algo "c" adds a term in a conditional
// log-real z whose optimum is z = 0.1. Optimum cost 1 at x = 1, y = -2, algo c, z = 0.1.
const char* kSpace =
    "x    \"--x \"    r (-5, 5)\n"
    "y    \"--y \"    r (-5, 5)\n"
    "algo \"--algo \" c (a, b, c)\n"
    "z    \"--z \"    r,log (0.001, 10) | algo == \"c\"\n";

double true_cost(const Configuration& c) {
  const double x = c[0].number, y = c[1].number;
  double cost = 1.0 + 0.2 * ((x - 1) * (x - 1) + (y + 2) * (y + 2));
  if (c[2].string == "a") cost += 0.3;
  if (c[2].string == "b") cost += 0.6;
  if (c[2].string == "c") cost += 0.2 * std::pow(std::log(c[3].number / 0.1), 2);
  return cost;
}

// Multiplicative noise, from the pair's seed and the configuration only (thread-independent).
double noise_cost(const Experiment& e) {
  Random r(e.seed * 1000003ULL + static_cast<std::uint64_t>(e.configuration_id));
  return true_cost(*e.configuration) * (1.0 + 0.1 * r.normal());
}
Result noisy_cost(const Experiment& e) { return Result{noise_cost(e), {}}; }

Scenario synthetic_scenario(std::int64_t budget) {
  Scenario s;
  s.max_experiments = budget;
  s.train_instances_dir = "";
  return s;
}

std::vector<std::string> instance_names(int n) {
  std::vector<std::string> out;
  for (int i = 1; i <= n; ++i) out.push_back("inst" + std::to_string(i));
  return out;
}

TEST(IteratedRace, ReachesTheOptimumOnMostSeeds) {
  const ParameterSpace space = parse_parameters(kSpace, "synthetic.txt", 4);
  const auto instances = instance_names(20);
  int good = 0;
  std::string costs;
  for (std::uint64_t seed = 1; seed <= 10; ++seed) {
    CallbackEvaluator eval(noisy_cost, 2);
    IteratedRaceOptions options;
    options.seed = seed;
    const IteratedRaceResult r = iterated_race(synthetic_scenario(3000), space, {}, {}, instances,
                                               eval, options);
    ASSERT_FALSE(r.elites.empty());
    EXPECT_LE(r.experiments, 3000);
    const double c = true_cost(r.elites.front());
    costs += " " + std::to_string(c);
    if (c <= 1.05) ++good;
  }
  EXPECT_GE(good, 8) << "true costs of the best:" << costs;
}

TEST(IteratedRace, PlanMatchesTheArithmetic) {
  const ParameterSpace space = parse_parameters(kSpace, "synthetic.txt", 4);
  const RacePlan plan = plan_race(synthetic_scenario(300), space, 5, {});
  EXPECT_EQ(plan.n_iterations, 4);
  EXPECT_EQ(plan.min_survivors, 4);
  EXPECT_EQ(plan.iteration_budgets.front(), 75);
  EXPECT_EQ(plan.first_configurations, 12);
}

TEST(IteratedRace, NeverExceedsTheBudget) {
  const ParameterSpace space = parse_parameters(kSpace, "synthetic.txt", 4);
  for (std::int64_t budget : {180, 257, 600, 1111}) {
    for (bool elitist : {true, false}) {
      std::atomic<std::int64_t> calls{0};
      CallbackEvaluator eval([&](const Experiment& e) {
        ++calls;
        return noisy_cost(e);
      });
      Scenario s = synthetic_scenario(budget);
      s.elitist = elitist;
      IteratedRaceOptions options;
      options.seed = static_cast<std::uint64_t>(budget);
      if (!elitist && budget < 360) continue;  // below the non-elitist minimum budget
      const IteratedRaceResult r =
          iterated_race(s, space, {}, {}, instance_names(7), eval, options);
      EXPECT_LE(r.experiments, budget);
      EXPECT_EQ(r.experiments, calls.load());
      EXPECT_FALSE(r.stop_reason.empty());
    }
  }
}

TEST(IteratedRace, SameSeedSameElitesWithOneAndTwoThreads) {
  const ParameterSpace space = parse_parameters(kSpace, "synthetic.txt", 4);
  IteratedRaceOptions options;
  options.seed = 99;
  CallbackEvaluator one(noisy_cost, 1), two(noisy_cost, 2);
  const auto a = iterated_race(synthetic_scenario(1000), space, {}, {}, instance_names(9), one,
                               options);
  const auto b = iterated_race(synthetic_scenario(1000), space, {}, {}, instance_names(9), two,
                               options);
  EXPECT_EQ(a.elite_ids, b.elite_ids);
  ASSERT_EQ(a.elites.size(), b.elites.size());
  for (std::size_t k = 0; k < a.elites.size(); ++k)
    EXPECT_EQ(space.command_line(a.elites[k]), space.command_line(b.elites[k]));
  EXPECT_EQ(a.elite_means, b.elite_means);
  EXPECT_EQ(a.experiments, b.experiments);
}

// irace's trivial example (examples/target-runner-python/trivial: 2 instances, budget 500)
// with nbConfigurations = 30. Iteration 1 can race only 27, so irace 3.5 skips it ("Not enough
// budget for this iteration, skipping to the next one"); iteration 2 is then still the first
// race: 30 uniformly sampled configurations and no elites. It segfaulted here: the model
// sampled around the elites of a race that never ran. R irace with --seed 1 races iterations
// 2 and 3 and stops with the same reason after 296 experiments (ours 297: other random draws).
TEST(IteratedRace, IterationSkippedForNbConfigurationsLeavesTheFirstRaceToTheNext) {
  const ParameterSpace space = parse_parameters(
      "param1 \"--param1 \" r (1,100)   | ptype == \"a\"\n"
      "param2 \"--param2 \" i (200,300) | ptype == \"b\"\n"
      "ptype  \"--ptype \" c (\"a\",\"b\")\n",
      "trivial.txt", 4);
  Scenario scenario = synthetic_scenario(500);
  scenario.nb_configurations = 30;
  IteratedRaceOptions options;
  options.seed = 1;
  CallbackEvaluator eval(
      [](const Experiment& e) {
        const Configuration& c = *e.configuration;
        return Result{c[2].string == "a" ? c[0].number / 10.0 : c[1].number / 100.0, {}};
      },
      1);
  const auto r = iterated_race(scenario, space, {}, {}, instance_names(2), eval, options);
  ASSERT_EQ(r.iterations.size(), 2u);
  EXPECT_EQ(r.iterations[0].iteration, 2);
  EXPECT_EQ(r.iterations[0].configurations, 30);
  EXPECT_EQ(r.iterations[1].iteration, 3);
  EXPECT_EQ(r.iterations[1].configurations, 30);
  EXPECT_EQ(r.stop_reason, "Not enough budget to enforce the value of nbConfigurations");
  // The first race's 30 are all new (ids 1..30); the second adds 30 minus its elites.
  for (int id : r.iterations[0].elites) EXPECT_LE(id, 30);
  EXPECT_EQ(static_cast<int>(r.configurations.size()),
            60 - static_cast<int>(r.iterations[0].elites.size()));
  EXPECT_FALSE(r.elite_ids.empty());
  EXPECT_LE(r.experiments, 500);
}

TEST(IteratedRace, ReportsEachIterationWhenItEnds) {
  const ParameterSpace space = parse_parameters(kSpace, "synthetic.txt", 4);
  IteratedRaceOptions options;
  options.seed = 7;
  CallbackEvaluator eval(noisy_cost, 1);
  std::vector<IterationRecord> reported;
  int steps_at_last_report = 0, steps = 0;
  std::vector<int> steps_before;  // race steps seen before each report
  const auto r = iterated_race(
      synthetic_scenario(1000), space, {}, {}, instance_names(9), eval, options,
      [&](const RaceProgress& p) {
        ++steps;
        // Once iteration j's record is out, no step of iteration j follows.
        if (!reported.empty()) {
          EXPECT_GT(p.iteration, reported.back().iteration);
        }
      },
      [&](const IterationRecord& record) {
        reported.push_back(record);
        steps_before.push_back(steps - steps_at_last_report);
        steps_at_last_report = steps;
      });
  ASSERT_GE(r.iterations.size(), 3u);
  ASSERT_EQ(reported.size(), r.iterations.size());
  std::int64_t used = 0;
  for (std::size_t k = 0; k < reported.size(); ++k) {
    const IterationRecord& a = reported[k];
    const IterationRecord& b = r.iterations[k];
    EXPECT_EQ(a.iteration, static_cast<int>(k) + 1);
    EXPECT_GT(steps_before[k], 0);  // reported at the end of its race, not all at the end
    EXPECT_EQ(a.elites, b.elites);
    EXPECT_EQ(a.elite_means, b.elite_means);
    used += a.experiments;
    EXPECT_EQ(a.experiments_used, used);
    ASSERT_EQ(a.elite_means.size(), a.elites.size());
    for (double m : a.elite_means) EXPECT_TRUE(std::isfinite(m));
  }
  EXPECT_EQ(used, r.experiments);
  // The last record is the final result.
  EXPECT_EQ(reported.back().elites, r.elite_ids);
  EXPECT_EQ(reported.back().elite_means, r.elite_means);
}

TEST(IteratedRace, ConfigurationsFileComesFirst) {
  const ParameterSpace space = parse_parameters(kSpace, "synthetic.txt", 4);
  Configuration best = space.empty_configuration();
  best[0] = Scalar{false, 1.0, ""};
  best[1] = Scalar{false, -2.0, ""};
  best[2] = Scalar{false, 0, "c"};
  best[3] = Scalar{false, 0.1, ""};
  CallbackEvaluator eval(noisy_cost, 1);
  IteratedRaceOptions options;
  options.seed = 4;
  const auto r = iterated_race(synthetic_scenario(600), space, {}, {best}, instance_names(5),
                               eval, options);
  ASSERT_FALSE(r.configurations.empty());
  EXPECT_EQ(space.command_line(r.configurations.front().configuration),
            "--x 1 --y -2 --algo c --z 0.1");
}

// ---------------------------------------------------------------------------------------------
// Infinite costs (docs/target-runners.md, irace 3.5's immediate rejection): the configuration
// leaves the race at once, is recorded as rejected and is never sampled again; if every
// configuration is rejected, the tuning stops without elites. NaN is an error, as in irace ("not
// numeric").

// Two categorical parameters, 12 configurations in all, so that a rejected one would come
// back unless it is forbidden. "a" and "1" are the best values: without the rejection, (a, 1)
// would win, and the models of the elites keep sampling both values.
const char* kSmallSpace =
    "algo  \"--algo \"  c (a, b, c, d)\n"
    "level \"--level \" c (1, 2, 3)\n";

struct InfiniteCase {
  const char* name;
  std::string output;      // what the target-runner prints for the (a, 1) configuration
  bool every_one = false;  // every configuration prints it
  double expected = 0.0;   // the cost it stands for (+-Inf) when it rejects
  std::string error;       // a part of the expected error when it does not parse
};

TEST(IteratedRace, InfiniteCostRejectsAndForbidsTable) {
  const double inf = std::numeric_limits<double>::infinity();
  const std::vector<InfiniteCase> cases = {
      {"inf", "Inf\n", false, inf, ""},
      {"minus_inf", "-Inf\n", false, -inf, ""},
      {"beyond_double", "1e309\n", false, inf, ""},
      {"minus_beyond_double", "-1e309", false, -inf, ""},
      {"inf_with_windows_line_ending", "Inf\r\n", false, inf, ""},
      {"infinity_lowercase", "infinity", false, inf, ""},
      {"nan", "NaN\n", false, 0.0, "'NaN' is not a number"},
      {"every_configuration_inf", "Inf\n", true, inf, ""},
  };
  const ParameterSpace space = parse_parameters(kSmallSpace, "small.txt", 4);
  Configuration rejected_one = space.empty_configuration();
  rejected_one[0] = Scalar{false, 0, "a"};
  rejected_one[1] = Scalar{false, 0, "1"};
  for (const InfiniteCase& c : cases) {
    SCOPED_TRACE(c.name);
    const auto is_rejected_one = [&](const Configuration& config) {
      return same_configuration(config, rejected_one);
    };
    std::atomic<int> max_id{0};
    CallbackEvaluator eval(
        [&](const Experiment& e) {
          max_id = std::max(max_id.load(), e.configuration_id);
          if (c.every_one || is_rejected_one(*e.configuration))
            return parse_runner_output(c.output);
          const double rank = static_cast<double>((*e.configuration)[0].string[0] - 'a') +
                              std::stod((*e.configuration)[1].string);
          Random noise(e.seed * 1000003ULL + static_cast<std::uint64_t>(e.configuration_id));
          return Result{rank * (1.0 + 0.05 * noise.normal()), {}};
        },
        1);
    Scenario scenario = synthetic_scenario(1000);
    IteratedRaceOptions options;
    options.seed = 3;
    std::vector<Rejection> reported;
    std::vector<int> newest_at_rejection;  // the largest ID that existed at each rejection
    const auto run = [&] {
      return iterated_race(scenario, space, {}, {rejected_one}, instance_names(6), eval, options,
                           [&](const RaceProgress& p) {
                             for (const Rejection& r : p.step.rejected) {
                               reported.push_back(r);
                               newest_at_rejection.push_back(max_id.load());
                             }
                           });
    };
    if (!c.error.empty()) {
      try {
        run();
        ADD_FAILURE() << "no error";
      } catch (const RaceError& e) {
        EXPECT_NE(std::string(e.what()).find(c.error), std::string::npos) << e.what();
      }
      continue;
    }
    const IteratedRaceResult r = run();
    // Rejected at once (the configurations file's row is raced first: ID 1), reported with
    // its instance and the sign of its cost.
    ASSERT_FALSE(r.rejected.empty());
    EXPECT_EQ(r.rejected.front(), 1);
    ASSERT_EQ(reported.size(), r.rejected.size());
    for (std::size_t k = 0; k < reported.size(); ++k) {
      EXPECT_EQ(reported[k].configuration_id, r.rejected[k]);
      EXPECT_EQ(reported[k].cost, c.expected);
      EXPECT_GE(reported[k].instance_index, 1);
      EXPECT_EQ(reported[k].instance, "inst" + std::to_string(reported[k].instance_index));
    }
    if (c.every_one) {
      EXPECT_TRUE(r.elite_ids.empty());
      EXPECT_EQ(r.stop_reason, "All configurations were rejected");
      EXPECT_EQ(r.rejected.size(), r.configurations.size());
      continue;
    }
    // Never an elite, never sampled again after its rejection.
    for (const Configuration& e : r.elites) EXPECT_FALSE(is_rejected_one(e));
    for (double m : r.elite_means) EXPECT_TRUE(std::isfinite(m));
    for (const Candidate& k : r.configurations) {
      if (k.id > newest_at_rejection.front()) {
        EXPECT_FALSE(is_rejected_one(k.configuration)) << "configuration " << k.id;
      }
    }
    EXPECT_GE(r.iterations.size(), 3u);
  }
}

TEST(Forbidden, RejectedConfigurationIsForbiddenOnItsActiveValues) {
  const ParameterSpace space = parse_parameters(kSpace, "synthetic.txt", 4);
  Configuration c = space.empty_configuration();
  c[0] = Scalar{false, 1.5, ""};
  c[1] = Scalar{false, -2, ""};
  c[2] = Scalar{false, 0, "a"};  // z inactive (NA)
  Forbidden forbidden;
  EXPECT_TRUE(forbidden.empty());
  forbidden.add_configuration(c);
  EXPECT_FALSE(forbidden.empty());
  EXPECT_TRUE(forbidden.is_forbidden(space, c));
  Configuration other = c;
  other[0].number = 1.5001;
  EXPECT_FALSE(forbidden.is_forbidden(space, other));
  other = c;
  other[2].string = "b";
  EXPECT_FALSE(forbidden.is_forbidden(space, other));
}

TEST(FRace, UsesTheBudgetWhileSeveralCandidatesLive) {
  const ParameterSpace space = parse_parameters(kSpace, "synthetic.txt", 4);
  for (std::int64_t budget : {600, 1200, 3000}) {
    for (bool flat : {true, false}) {
      // flat: every configuration has the same expected cost, so few are discarded.
      CallbackEvaluator eval([&](const Experiment& e) {
        Random r(e.seed * 1000003ULL + static_cast<std::uint64_t>(e.configuration_id));
        return Result{flat ? r.normal() : noise_cost(e), {}};
      });
      Scenario s = synthetic_scenario(budget);
      s.nb_iterations = 1;
      s.min_nb_survival = 1;
      s.elitist = false;
      IteratedRaceOptions options;
      options.mode = Mode::kFRace;
      options.seed = 7;
      const auto r = iterated_race(s, space, {}, {}, instance_names(10), eval, options);
      EXPECT_EQ(r.plan.first_configurations, budget / 6);
      EXPECT_EQ(r.iterations.size(), 1u);
      EXPECT_EQ(r.iterations.front().configurations, budget / 6);
      EXPECT_LE(r.experiments, budget);
      if (r.stop_reason != "F-Race ended with a single survivor") {
        EXPECT_GE(r.experiments, 0.95 * static_cast<double>(budget))
            << budget << " " << r.stop_reason;
      }
      EXPECT_EQ(r.elite_ids.size(), 1u);
    }
  }
}

TEST(FRace, NoCapAbove6144) {
  const ParameterSpace space = parse_parameters(kSpace, "synthetic.txt", 4);
  IteratedRaceOptions options;
  options.mode = Mode::kFRace;
  Scenario s = synthetic_scenario(10000);
  EXPECT_EQ(plan_race(s, space, 1, options).first_configurations, 1666);
  options.mode = Mode::kIrace;
  s.nb_iterations = 1;
  s.min_nb_survival = 1;
  s.elitist = false;
  EXPECT_EQ(plan_race(s, space, 1, options).first_configurations, 1024);
  options.lift_cap = true;
  EXPECT_EQ(plan_race(s, space, 1, options).first_configurations, 1666);
}

TEST(IteratedRace, MinimumBudgetOnVanilla) {
  const ParameterSpace space =
      read_parameters(std::string(AUTOMODE_SOURCE_DIR) + "/grammar/vanilla.txt", 2);
  CallbackEvaluator eval([](const Experiment&) { return Result{0.0, {}}; });
  const auto expected = check_minimum_budget(1349, BudgetSettings{}, 9, 9);
  ASSERT_TRUE(expected.has_value());
  try {
    iterated_race(synthetic_scenario(1349), space, {}, {}, instance_names(1), eval, {});
    FAIL() << "no error below 1350";
  } catch (const RaceError& e) {
    EXPECT_EQ(std::string(e.what()), *expected);
    EXPECT_NE(std::string(e.what()).find("1350"), std::string::npos);
  }
  EXPECT_NO_THROW(plan_race(synthetic_scenario(1350), space, 1, {}));
}

}  // namespace
}  // namespace automode::race
