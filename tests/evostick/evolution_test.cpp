#include "evostick/evolution.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <map>
#include <mutex>
#include <numeric>
#include <set>
#include <stdexcept>
#include <vector>

#include "sim/error.hpp"

namespace automode::evostick {
namespace {

// A cheap fitness with a known optimum: the mean weight, 5 when every weight is at +5.
double mean_weight(const Genome& g, std::uint32_t) {
  return std::accumulate(g.begin(), g.end(), 0.0) / static_cast<double>(g.size());
}

// A fitness with a known optimum, 0 at w0 = 2, w1 = -3, w49 = 4.5 (whatever the others).
double sphere(const Genome& g, std::uint32_t) {
  return -((g[0] - 2.0) * (g[0] - 2.0) + (g[1] + 3.0) * (g[1] + 3.0) +
           (g[49] - 4.5) * (g[49] - 4.5));
}

// The mean weight with noise that depends only on the seed (all individuals share a seed's luck).
double noisy_mean_weight(const Genome& g, std::uint32_t seed) {
  sim::Rng rng(seed, 12345);
  return mean_weight(g, seed) + rng.normal(0.0, 0.5) + 0.1 * g[static_cast<std::size_t>(seed % 50)];
}

std::string message_of_split(std::int64_t budget) {
  try {
    split_budget(budget);
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(EvostickBudget, Table2Budgets) {
  const BudgetSplit a = split_budget(10000), b = split_budget(50000), c = split_budget(200000);
  EXPECT_EQ(a.generations, 8);
  EXPECT_EQ(a.post_runs, 20);
  EXPECT_EQ(b.generations, 40);
  EXPECT_EQ(b.post_runs, 100);
  EXPECT_EQ(c.generations, 150);
  EXPECT_EQ(c.post_runs, 500);
  for (const BudgetSplit& s : {a, b, c})
    EXPECT_EQ(s.runs(), s.evolution_runs() + s.post_evaluation_runs());
  EXPECT_EQ(a.runs(), 10000);
  EXPECT_EQ(b.runs(), 50000);
  EXPECT_EQ(c.runs(), 200000);
}

TEST(EvostickBudget, RuleForOtherBudgets) {
  struct Case {
    std::int64_t budget;
    int generations, post;
  };
  for (const Case& c : {Case{1100, 1, 1}, Case{1199, 1, 1}, Case{1200, 1, 2}, Case{2000, 1, 10},
                        Case{2499, 1, 14}, Case{2500, 2, 5}, Case{7000, 5, 20}, Case{12345, 9, 33},
                        Case{199999, 159, 409}, Case{200001, 160, 400}, Case{1000000, 800, 2000}}) {
    const BudgetSplit s = split_budget(c.budget);
    EXPECT_EQ(s.generations, c.generations) << c.budget;
    EXPECT_EQ(s.post_runs, c.post) << c.budget;
  }
  for (std::int64_t b = 1100; b <= 60000; b += 7) {
    if (b == 10000 || b == 50000) continue;
    const BudgetSplit s = split_budget(b);
    EXPECT_EQ(s.generations,
              std::max<std::int64_t>(
                  1, static_cast<std::int64_t>(0.8 * static_cast<double>(b) / 1000.0 + 1e-9)))
        << b;
    EXPECT_EQ(s.post_runs, (b - 1000 * s.generations) / 100) << b;
    EXPECT_GE(s.post_runs, 1) << b;
    EXPECT_LE(s.runs(), b) << b;
    EXPECT_GT(s.runs(), b - 100) << b;
  }
}

TEST(EvostickBudget, TooSmallBudgetIsAnErrorNamingIt) {
  EXPECT_EQ(message_of_split(1099),
            "budget 1099 is too small: EvoStick needs at least 1100 runs (one generation of 100 "
            "x 10 runs and one post-evaluation run each)");
  EXPECT_NE(message_of_split(0).find("budget 0 "), std::string::npos);
  EXPECT_NE(message_of_split(-5).find("budget -5 "), std::string::npos);
  EXPECT_NE(message_of_split(kMaxBudget + 1).find("too large"), std::string::npos);
  EXPECT_THROW(Evolution({1000, 1, 1, nullptr, {}}, mean_weight), Error);
}

TEST(EvostickEvolution, RankingBreaksTiesByIndex) {
  EXPECT_EQ(rank_by_fitness({0.5, 0.9, 0.5, 0.9, 0.1}), (std::vector<int>{1, 3, 0, 2, 4}));
}

TEST(EvostickEvolution, MutationMovesEveryWeightAndClamps) {
  sim::Rng rng(3, 4);
  Genome g{};
  g.fill(4.9);
  Genome m = g;
  mutate(m, rng);
  int clamped = 0;
  for (std::size_t k = 0; k < kWeights; ++k) {
    EXPECT_NE(m[k], g[k]) << k;
    EXPECT_LE(m[k], 5.0);
    EXPECT_GE(m[k], -5.0);
    clamped += m[k] == 5.0;
  }
  EXPECT_GT(clamped, 10);  // about half of N(0,1) draws exceed 0.1
  // The increments are N(0, 1): mean about 0, sd about 1 over many draws.
  double sum = 0.0, ss = 0.0;
  const int n = 20000;
  for (int t = 0; t < n / 50; ++t) {
    Genome z{};
    mutate(z, rng);
    for (double w : z) {
      sum += w;
      ss += w * w;
    }
  }
  EXPECT_NEAR(sum / n, 0.0, 0.05);
  EXPECT_NEAR(std::sqrt(ss / n), 1.0, 0.05);
}

TEST(EvostickEvolution, ElitismAndProgressOnASyntheticFitness) {
  // 25,000 runs: 20 generations and 50 post-evaluation runs.
  EvolutionSettings settings;
  settings.budget = 25000;
  settings.seed = 7;
  settings.threads = 2;
  std::vector<GenerationReport> reports;
  Evolution evolution(settings, sphere);
  ASSERT_EQ(evolution.split().generations, 20);
  const Outcome out = evolution.run([&](const GenerationReport& r) { reports.push_back(r); });
  ASSERT_EQ(reports.size(), 20u);
  ASSERT_EQ(out.best_per_generation.size(), 20u);
  for (std::size_t g = 1; g < reports.size(); ++g) {
    EXPECT_GE(reports[g].best_fitness, reports[g - 1].best_fitness) << g;
    // The 20 elites come first, unchanged, in rank order: the previous top 20 fitnesses.
    std::vector<double> previous = reports[g - 1].fitness;
    std::sort(previous.rbegin(), previous.rend());
    for (int e = 0; e < kElite; ++e)
      EXPECT_EQ(reports[g].fitness[static_cast<std::size_t>(e)],
                previous[static_cast<std::size_t>(e)]);
  }
  // The best of 100 random genomes is about -1 or worse; the optimum is 0.
  EXPECT_LT(reports.front().best_fitness, -0.5);
  EXPECT_GT(reports.back().best_fitness, -0.05);
  EXPECT_LE(reports.back().best_fitness, 0.0);
  EXPECT_NEAR(reports.back().best_genome[0], 2.0, 0.25);
  EXPECT_NEAR(reports.back().best_genome[1], -3.0, 0.25);
  EXPECT_NEAR(reports.back().best_genome[49], 4.5, 0.25);
  EXPECT_DOUBLE_EQ(sphere(reports.back().best_genome, 0), reports.back().best_fitness);
  // Deterministic fitness: the post-evaluation winner is the last generation's best.
  ASSERT_TRUE(out.post_evaluated);
  EXPECT_FALSE(out.interrupted);
  EXPECT_DOUBLE_EQ(out.best_fitness, reports.back().best_fitness);
  EXPECT_EQ(out.winner_generation_fitness, reports.back().best_fitness);
  EXPECT_EQ(out.best, reports.back().best_genome);
  for (double w : out.best) {
    EXPECT_GE(w, -5.0);
    EXPECT_LE(w, 5.0);
  }
}

TEST(EvostickEvolution, BudgetAccountingAndCommonSeeds) {
  for (std::int64_t budget : {std::int64_t{1100}, std::int64_t{7000}, std::int64_t{10000}}) {
    std::mutex mutex;
    std::map<std::uint32_t, int> uses;
    std::int64_t calls = 0;
    EvolutionSettings settings;
    settings.budget = budget;
    settings.seed = 11;
    settings.threads = 3;
    std::vector<std::vector<std::uint32_t>> generation_seeds;
    const Outcome out = Evolution(settings, [&](const Genome& g, std::uint32_t seed) {
                          const std::lock_guard<std::mutex> lock(mutex);
                          ++uses[seed];
                          ++calls;
                          return mean_weight(g, seed);
                        }).run([&](const GenerationReport& r) {
      generation_seeds.push_back(r.seeds);
      EXPECT_EQ(r.runs, 1000 * r.generation);
      EXPECT_EQ(r.budget, split_budget(budget).runs());
    });
    const BudgetSplit s = split_budget(budget);
    EXPECT_EQ(calls, s.runs()) << budget;
    EXPECT_EQ(out.runs, s.runs()) << budget;
    ASSERT_EQ(generation_seeds.size(), static_cast<std::size_t>(s.generations));
    std::set<std::uint32_t> all;
    for (const auto& seeds : generation_seeds) {
      ASSERT_EQ(seeds.size(), 10u);
      EXPECT_EQ(std::set<std::uint32_t>(seeds.begin(), seeds.end()).size(), 10u);
      for (std::uint32_t seed : seeds) {
        EXPECT_LT(seed, 2147483648u);
        all.insert(seed);
      }
    }
    // Every generation seed serves all 100 individuals; every post-evaluation seed too.
    for (const auto& [seed, n] : uses) {
      if (seed < 2147483648u) {
        EXPECT_EQ(n % 100, 0) << seed;
        EXPECT_TRUE(all.count(seed)) << seed;
      } else {
        EXPECT_EQ(n, 100) << seed;
        EXPECT_GE(seed, out.post_first_seed);
        EXPECT_LT(seed - out.post_first_seed, static_cast<std::uint32_t>(s.post_runs));
      }
    }
    EXPECT_GE(out.post_first_seed, 2147483648u);
    EXPECT_EQ(out.post_fitness.size(), 100u);
  }
}

TEST(EvostickEvolution, SameSeedSameDesignOnAnyThreadCount) {
  auto design = [](std::uint32_t seed, int threads) {
    EvolutionSettings settings;
    settings.budget = 4321;  // 3 generations, 13 post-evaluation runs
    settings.seed = seed;
    settings.threads = threads;
    std::vector<GenerationReport> reports;
    Outcome out = Evolution(settings, noisy_mean_weight).run([&](const GenerationReport& r) {
      reports.push_back(r);
    });
    return std::make_pair(out, reports);
  };
  const auto [one, one_reports] = design(3, 1);
  for (int threads : {1, 2, 5}) {
    const auto [other, other_reports] = design(3, threads);
    EXPECT_EQ(other.best, one.best) << threads;
    EXPECT_EQ(other.best_fitness, one.best_fitness) << threads;
    EXPECT_EQ(other.post_fitness, one.post_fitness) << threads;
    EXPECT_EQ(other.post_first_seed, one.post_first_seed) << threads;
    ASSERT_EQ(other_reports.size(), one_reports.size());
    for (std::size_t g = 0; g < one_reports.size(); ++g) {
      EXPECT_EQ(other_reports[g].seeds, one_reports[g].seeds);
      EXPECT_EQ(other_reports[g].fitness, one_reports[g].fitness);
    }
  }
  const auto [different, different_reports] = design(4, 2);
  EXPECT_NE(different.best, one.best);
  EXPECT_NE(different_reports[0].seeds, one_reports[0].seeds);
}

// A batch evaluator (what MPI spreads, docs/mpi.md) gives the design the Fitness gives.
TEST(EvostickEvolution, ABatchEvaluatorGivesTheSameDesign) {
  EvolutionSettings settings;
  settings.budget = 4321;
  settings.seed = 7;
  settings.threads = 2;
  const Outcome threads = Evolution(settings, noisy_mean_weight).run();
  std::size_t batches = 0, runs = 0;
  settings.batch = [&](const std::vector<GenomeRun>& batch) {
    ++batches;
    runs += batch.size();
    std::vector<double> scores;
    for (const auto& [genome, seed] : batch) scores.push_back(noisy_mean_weight(*genome, seed));
    return scores;
  };
  const Outcome batched = Evolution(settings, noisy_mean_weight).run();
  EXPECT_EQ(batched.best, threads.best);
  EXPECT_EQ(batched.post_fitness, threads.post_fitness);
  EXPECT_EQ(batched.best_per_generation, threads.best_per_generation);
  EXPECT_EQ(batches, 4u);  // 3 generations and the post-evaluation, one batch each
  EXPECT_EQ(static_cast<std::int64_t>(runs), threads.runs);
  // Fewer scores than runs: interrupted, keeping the last finished generation.
  settings.batch = [&](const std::vector<GenomeRun>& batch) {
    return batch.size() == 1000 && batches++ < 5 ? std::vector<double>(1000, 1.0)
                                                 : std::vector<double>{};
  };
  const Outcome cut = Evolution(settings, noisy_mean_weight).run();
  EXPECT_TRUE(cut.interrupted);
  EXPECT_EQ(cut.generations_done, 1);
}

// Resumed from the checkpoint after any generation, a design ends as the uninterrupted one.
TEST(EvostickEvolution, ResumedFromAnyCheckpointTheDesignEndsTheSame) {
  EvolutionSettings settings;
  settings.budget = 4321;  // 3 generations, 13 post-evaluation runs
  settings.seed = 11;
  settings.threads = 2;
  std::vector<Checkpoint> checkpoints;
  std::vector<GenerationReport> reports;
  const Outcome whole = Evolution(settings, noisy_mean_weight)
                            .run([&](const GenerationReport& r) { reports.push_back(r); },
                                 [&](const Checkpoint& c) { checkpoints.push_back(c); });
  ASSERT_TRUE(whole.post_evaluated);
  ASSERT_EQ(checkpoints.size(), 3u);
  for (const Checkpoint& c : checkpoints) {
    SCOPED_TRACE(c.generations_done);
    std::vector<GenerationReport> rest;
    const Outcome resumed = Evolution(settings, noisy_mean_weight)
                                .run([&](const GenerationReport& r) { rest.push_back(r); }, {}, &c);
    EXPECT_EQ(resumed.best, whole.best);
    EXPECT_EQ(resumed.best_fitness, whole.best_fitness);
    EXPECT_EQ(resumed.post_fitness, whole.post_fitness);
    EXPECT_EQ(resumed.post_first_seed, whole.post_first_seed);
    EXPECT_EQ(resumed.runs, whole.runs);
    EXPECT_EQ(resumed.best_per_generation, whole.best_per_generation);
    EXPECT_EQ(resumed.winner_generation_fitness, whole.winner_generation_fitness);
    // Only the generations after the checkpoint run, with the seeds they had.
    ASSERT_EQ(rest.size(), 3u - static_cast<std::size_t>(c.generations_done));
    for (std::size_t k = 0; k < rest.size(); ++k)
      EXPECT_EQ(rest[k].seeds, reports[static_cast<std::size_t>(c.generations_done) + k].seeds);
  }
  // A checkpoint of another design is refused.
  Checkpoint bad = checkpoints.back();
  bad.generations_done = 4;
  EXPECT_THROW(Evolution(settings, noisy_mean_weight).run({}, {}, &bad), Error);
  bad = checkpoints.front();
  bad.rng_state = "not a state";
  EXPECT_THROW(Evolution(settings, noisy_mean_weight).run({}, {}, &bad), Error);
  bad = checkpoints.front();
  bad.population.pop_back();
  EXPECT_THROW(Evolution(settings, noisy_mean_weight).run({}, {}, &bad), Error);
}

TEST(EvostickEvolution, StopFlagInterruptsKeepingTheLastFinishedGeneration) {
  std::atomic<bool> stop{false};
  std::atomic<int> calls{0};
  EvolutionSettings settings;
  settings.budget = 10000;
  settings.seed = 1;
  settings.threads = 2;
  settings.stop = &stop;
  int generations_seen = 0;
  Genome last_best{};
  const Outcome out = Evolution(settings, [&](const Genome& g, std::uint32_t seed) {
                        if (++calls == 2500) stop.store(true);  // during generation 3
                        return mean_weight(g, seed);
                      }).run([&](const GenerationReport& r) {
    ++generations_seen;
    last_best = r.best_genome;
  });
  EXPECT_TRUE(out.interrupted);
  EXPECT_FALSE(out.post_evaluated);
  EXPECT_EQ(generations_seen, 2);
  EXPECT_EQ(out.generations_done, 2);
  EXPECT_TRUE(out.has_best);
  EXPECT_EQ(out.best, last_best);
  EXPECT_LT(calls.load(), 2600);

  // Raised before anything ran: nothing to keep.
  stop.store(true);
  const Outcome none = Evolution(settings, mean_weight).run();
  EXPECT_TRUE(none.interrupted);
  EXPECT_FALSE(none.has_best);
  EXPECT_EQ(none.runs, 0);
}

TEST(EvostickEvolution, FitnessErrorsReachTheCaller) {
  EvolutionSettings settings;
  settings.budget = 1100;
  settings.threads = 2;
  EXPECT_THROW(Evolution(settings,
                         [](const Genome&, std::uint32_t) -> double {
                           throw Error("mission: cannot place robots");
                         })
                   .run(),
               Error);
}

}  // namespace
}  // namespace automode::evostick
