#pragma once
// One race (docs/race.md, "One race"): the configurations are run instance by instance (pairs
// of an instance and a seed), and statistically worse ones are discarded, until N_min remain,
// the budget would be exceeded, elitistLimit tests pass without elimination, the pairs run
// out, or every configuration has been rejected for an infinite cost.
#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "race/capping.hpp"
#include "race/evaluator.hpp"
#include "race/sampler.hpp"
#include "race/statistics.hpp"

namespace automode::race {

enum class TestType { kFriedman, kTTest, kTTestHolm, kTTestBonferroni };

// The scenario's testType ("" and "F-test" = Friedman, "t-test", "t-test-holm",
// "t-test-bonferroni"); RaceError otherwise.
TestType parse_test_type(const std::string& name);

// One (instance, seed) pair of irace's list. `instance` is 0-based in the instance list.
struct InstanceSeed {
  int instance = 0;
  std::uint32_t seed = 0;
};

// The costs of all experiments so far, by configuration ID and pair index.
class ResultStore {
 public:
  // NaN when not run.
  double get(int id, std::size_t pair) const;
  bool has(int id, std::size_t pair) const;
  void set(int id, std::size_t pair, double cost);
  // Mean over the pairs the configuration was run on (NaN if none); count in `n`.
  double mean(int id, int* n = nullptr) const;
  // The time of an experiment, bounded by the bound it ran with (capping only; NaN if none).
  double time(int id, std::size_t pair) const;
  void set_time(int id, std::size_t pair, double time);
  // 1 + the largest pair index with a result (the rows of irace's experiments matrix).
  std::size_t pairs_used() const { return pairs_used_; }

 private:
  std::map<int, std::vector<double>> costs_;
  std::map<int, std::vector<double>> times_;
  std::size_t pairs_used_ = 0;
};

struct RaceSettings {
  int first_test = 5;
  int each_test = 1;
  double confidence = 0.95;
  TestType test = TestType::kFriedman;
  bool elitist = true;
  int elitist_limit = 2;  // 0 = no limit
  int min_survivors = 1;  // N_min
  std::int64_t max_experiments = 0;
  CappingSettings capping;
  // Capping: the leading rows (irace's elitistNewInstances) on which the elites run before the
  // race starts, so that the others' first bounds come from them.
  int preliminary_rows = 0;
};

// What the race needs from the outside; none of it is owned.
struct RaceContext {
  const ParameterSpace* space = nullptr;
  const std::vector<std::string>* instances = nullptr;
  const std::vector<InstanceSeed>* pairs = nullptr;
  Evaluator* evaluator = nullptr;
};

// A configuration rejected at once for an infinite cost (irace's immediate rejection).
struct Rejection {
  int configuration_id = 0;
  int instance_index = 0;  // irace's IID (1-based)
  std::string instance;
  std::uint32_t seed = 0;
  double cost = 0.0;  // +Inf or -Inf
};

// One line of irace's race table, reported after every step.
struct RaceStep {
  int step = 0;            // t (1-based row of the race)
  std::size_t pair = 0;    // index in the global pair list (0-based)
  char marker = 'x';  // x no test, - discarded, = none discarded, ! elites kept, . nothing run,
                      // c discarded by capping only
  int alive = 0;
  int best_id = 0;
  double best_mean = 0.0;  // mean of the best over the rows of this race
  std::int64_t experiments = 0;  // used by this race so far
  int run = 0;             // experiments run at this step
  double bound = kNaN;     // capping: the elites' bound the others ran with (NaN = none)
  // irace's table columns over the alive configurations' results so far (NaN before the
  // second row or with one alive): Spearman's rho, Kendall's W, Qvar (statistics.hpp).
  double rho = kNaN, kendall_w = kNaN, qvar = kNaN;
  std::vector<Rejection> rejected;  // configurations rejected at this step
};

// One experiment run (irace's experimentLog row): the pair, the configuration, the time the
// target reported and the bound it ran with (capping's; unset = boundMax or none).
struct LoggedExperiment {
  int iteration = 0;  // set by the iterated race
  std::size_t pair = 0;
  int configuration_id = 0;
  std::optional<double> time;
  std::optional<double> bound;
};

struct RaceOutcome {
  std::vector<int> alive;       // IDs of the surviving configurations, best first
  std::vector<int> rejected;    // IDs rejected for an infinite cost (+-Inf: irace's immediate
                                // rejection; NaN is an error, RaceError)
  std::int64_t experiments = 0;
  // The times the target reported for the experiments run, in the order they were run
  // (irace's experimentLog times; an experiment without one is left out).
  std::vector<double> times;
  std::vector<LoggedExperiment> log;  // every experiment run, in order
  // The best's mean over the rows of the race that hold any result, NaN where it has none
  // (irace's "Best-so-far configuration" line after the race table).
  double best_mean = kNaN;
  int steps = 0;                // rows reached
  std::string stop;             // why the race ended
};

// Races `candidates` (elites first; `elite` marks them) over the pair indices `rows` in that
// order. Pre-existing results in `store` are reused (elitist racing); new ones are stored.
// `on_step` (optional) is called after every step.
RaceOutcome run_race(const RaceSettings& settings, const std::vector<std::size_t>& rows,
                     const std::vector<const Candidate*>& candidates,
                     const std::vector<bool>& elite, ResultStore& store,
                     const RaceContext& context,
                     const std::function<void(const RaceStep&)>& on_step = {});

}  // namespace automode::race
