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

// An evaluator that re-evaluates (irace's targetEvaluator): each step hands it every alive
// configuration, the ones with a result marked known; only the others count as experiments,
// and every returned cost replaces the stored one. A step where all alive ones are known
// (the elite's old rows) calls nothing.
class Reevaluating final : public Evaluator {
 public:
  std::vector<std::vector<Experiment>> batches;
  double shift = 0.0;  // added to every cost this evaluator returns
  std::vector<Result> evaluate(const std::vector<Experiment>& batch) override {
    batches.push_back(batch);
    std::vector<Result> out;
    for (const Experiment& e : batch) out.push_back({noise(e) + shift, {}});
    return out;
  }
  bool reevaluates() const override { return true; }
};

TEST(Race, ReevaluatingEvaluatorScoresEveryAliveConfigurationAgain) {
  Fixture f(3, 12);
  ResultStore store;
  // Candidate 1 is the elite with old results on rows 5..9 (raced first), 1000 each.
  for (std::size_t r = 5; r < 10; ++r) store.set(1, r, 1000.0);
  Reevaluating eval;
  eval.shift = 0.5;
  RaceSettings s;
  s.elitist = true;
  s.elitist_limit = 0;
  s.min_survivors = 1;
  s.first_test = 100;  // no test, no stop: every step is seen
  s.max_experiments = 1000;
  const std::vector<std::size_t> rows{5, 6, 7, 8, 9, 0, 1};
  std::vector<RaceStep> steps;
  const RaceOutcome out = run_race(s, rows, f.pointers(), {true, false, false}, store,
                                   {&f.space, &f.instances, &f.pairs, &eval},
                                   [&](const RaceStep& step) { steps.push_back(step); });
  ASSERT_GE(eval.batches.size(), 5u);
  for (std::size_t b = 0; b < eval.batches.size(); ++b) {
    const std::vector<Experiment>& batch = eval.batches[b];
    ASSERT_EQ(batch.size(), 3u) << b;  // all alive, in candidate order
    for (std::size_t k = 0; k < 3; ++k) {
      EXPECT_EQ(batch[k].configuration_id, static_cast<int>(k) + 1);
      EXPECT_EQ(batch[k].seed, batch[0].seed);
    }
    // The elite is known on its old rows only; the new ones never are.
    EXPECT_EQ(batch[0].known, b < 5) << b;
    EXPECT_FALSE(batch[1].known);
    EXPECT_FALSE(batch[2].known);
  }
  // Two experiments a step on the old rows, three after; the costs are the evaluator's.
  ASSERT_GE(steps.size(), 6u);
  EXPECT_EQ(steps[0].run, 2);
  EXPECT_EQ(steps[4].experiments, 10);
  EXPECT_EQ(steps[5].experiments, 13);
  EXPECT_EQ(out.experiments, 2 * 5 + 3 * static_cast<std::int64_t>(eval.batches.size() - 5));
  for (std::size_t r : {5u, 6u, 7u, 8u, 9u}) {
    const InstanceSeed& is = f.pairs[r];
    Experiment e;
    e.configuration_id = 1;
    e.seed = is.seed;
    EXPECT_EQ(store.get(1, r), noise(e) + 0.5) << r;  // 1000 replaced
  }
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
