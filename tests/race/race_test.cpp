// race/race: one race (docs/race.md, "One race") on fixed costs, and CallbackEvaluator's thread
// independence.
#include "race/race.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>

#include "race/error.hpp"

namespace automode::race {
namespace {

struct Fixture {
  ParameterSpace space = parse_parameters("x \"--x \" r (0, 100)\n", "t.txt", 4);
  std::vector<std::string> instances{"i1", "i2", "i3"};
  std::vector<InstanceSeed> pairs;
  std::vector<Candidate> candidates;
  Fixture(int n_candidates, int n_pairs) {
    for (int p = 0; p < n_pairs; ++p)
      pairs.push_back({p % 3, static_cast<std::uint32_t>(p + 1)});
    for (int c = 0; c < n_candidates; ++c) {
      Candidate cand{c + 1, 0, space.empty_configuration()};
      cand.configuration[0] = Scalar{false, static_cast<double>(c), ""};
      candidates.push_back(cand);
    }
  }
  std::vector<const Candidate*> pointers() const {
    std::vector<const Candidate*> out;
    for (const Candidate& c : candidates) out.push_back(&c);
    return out;
  }
  std::vector<std::size_t> rows() const {
    std::vector<std::size_t> r(pairs.size());
    for (std::size_t i = 0; i < r.size(); ++i) r[i] = i;
    return r;
  }
};

// Noise in [-1, 1] from the pair's seed and the configuration, the same for any thread.
double noise(const Experiment& e) {
  Random r(e.seed * 7919ULL + static_cast<std::uint64_t>(e.configuration_id));
  return r.uniform(-1.0, 1.0);
}

TEST(Race, DominatedConfigurationGoesAtTheFirstTest) {
  for (int k : {2, 8}) {
    Fixture f(k, 20);
    CallbackEvaluator eval([&](const Experiment& e) {
      return Result{e.configuration_id == k ? 100.0 : noise(e), {}};
    });
    RaceSettings s;
    s.elitist = false;
    s.min_survivors = 1;
    s.max_experiments = 5 * k;  // exactly up to the first test
    ResultStore store;
    const RaceOutcome out = run_race(s, f.rows(), f.pointers(), std::vector<bool>(k, false), store,
                                     {&f.space, &f.instances, &f.pairs, &eval});
    EXPECT_EQ(out.steps, 5) << k;
    EXPECT_EQ(out.experiments, 5 * k);
    EXPECT_EQ(std::count(out.alive.begin(), out.alive.end(), k), 0) << k;
  }
}

TEST(Race, StopsAtTheBudgetAndAtMinimumSurvivors) {
  Fixture f(10, 50);
  std::atomic<int> calls{0};
  CallbackEvaluator eval([&](const Experiment& e) {
    ++calls;
    return Result{noise(e), {}};  // all equal in distribution: few eliminations
  });
  RaceSettings s;
  s.elitist = false;
  s.min_survivors = 2;
  s.max_experiments = 77;
  ResultStore store;
  std::vector<RaceStep> steps;
  const RaceOutcome out =
      run_race(s, f.rows(), f.pointers(), std::vector<bool>(10, false), store,
               {&f.space, &f.instances, &f.pairs, &eval},
               [&](const RaceStep& step) { steps.push_back(step); });
  EXPECT_LE(out.experiments, 77);
  EXPECT_EQ(out.experiments, calls.load());
  ASSERT_FALSE(steps.empty());
  EXPECT_EQ(steps.front().marker, 'x');
  EXPECT_NE(steps[4].marker, 'x');  // tested at the first test
}

TEST(Race, EliteProtectedWhileItHasOldResults) {
  Fixture f(3, 20);
  ResultStore store;
  // Candidate 1 is the elite, terrible on rows 5..9 (its old results), which come first.
  for (std::size_t r = 5; r < 10; ++r) store.set(1, r, 50.0);
  CallbackEvaluator eval([&](const Experiment& e) { return Result{noise(e), {}}; });
  RaceSettings s;
  s.elitist = true;
  s.elitist_limit = 0;
  s.min_survivors = 1;
  s.max_experiments = 1000;
  std::vector<std::size_t> rows{5, 6, 7, 8, 9, 0, 1, 2, 3, 4, 10, 11};
  std::vector<RaceStep> steps;
  const RaceOutcome out = run_race(s, rows, f.pointers(), {true, false, false}, store,
                                   {&f.space, &f.instances, &f.pairs, &eval},
                                   [&](const RaceStep& step) { steps.push_back(step); });
  // Rows 5..9 were run for the two new ones only: 10 experiments for the first five steps.
  ASSERT_GE(steps.size(), 5u);
  EXPECT_EQ(steps[4].experiments, 10);
  // At step 5 the elite's protection has run out: it is discarded there.
  EXPECT_EQ(steps[4].marker, '-');
  EXPECT_EQ(std::count(out.alive.begin(), out.alive.end(), 1), 0);
}

TEST(Race, InfiniteCostRejectsAtOnce) {
  Fixture f(4, 20);
  CallbackEvaluator eval([&](const Experiment& e) {
    return Result{e.configuration_id == 2 ? std::numeric_limits<double>::infinity() : noise(e),
                  {}};
  });
  RaceSettings s;
  s.elitist = false;
  s.max_experiments = 30;
  ResultStore store;
  const RaceOutcome out = run_race(s, f.rows(), f.pointers(), std::vector<bool>(4, false), store,
                                   {&f.space, &f.instances, &f.pairs, &eval});
  EXPECT_EQ(out.rejected, std::vector<int>{2});
  EXPECT_EQ(std::count(out.alive.begin(), out.alive.end(), 2), 0);
  EXPECT_LE(out.experiments, 30);
  EXPECT_GE(out.experiments, 4 + 3 * 4);  // 4 on the first pair, then 3 per pair
}

TEST(CallbackEvaluator, ResultsInBatchOrderForAnyThreadCount) {
  std::vector<Experiment> batch(100);
  for (int i = 0; i < 100; ++i) {
    batch[i].configuration_id = i + 1;
    batch[i].seed = static_cast<std::uint32_t>(1000 + i);
  }
  auto f = [](const Experiment& e) { return Result{noise(e), {}}; };
  CallbackEvaluator one(f, 1), four(f, 4);
  const auto a = one.evaluate(batch), b = four.evaluate(batch);
  for (int i = 0; i < 100; ++i) EXPECT_EQ(a[i].cost, b[i].cost);
  CallbackEvaluator failing([](const Experiment& e) -> Result {
    if (e.configuration_id == 50) throw RaceError("boom");
    return {};
  }, 3);
  EXPECT_THROW(failing.evaluate(batch), RaceError);
}

}  // namespace
}  // namespace automode::race
