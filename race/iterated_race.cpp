#include "race/iterated_race.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <deque>
#include <numeric>
#include <stdexcept>

#include "race/budget.hpp"
#include "race/error.hpp"

namespace automode::race {

namespace {

struct Settings {
  BudgetSettings budget;
  int n_iterations = 0;
  int min_survivors = 0;
  std::int64_t total = 0;     // maxExperiments (0 with a time budget)
  std::int64_t max_time = 0;  // maxTime, seconds
  std::optional<std::int64_t> cap = kMaxConfigurationsPerIteration;
  bool frace = false;
  CappingSettings capping;
};

Settings settings_of(const Scenario& scenario, const ParameterSpace& space,
                     const IteratedRaceOptions& options) {
  if (scenario.max_experiments <= 0 && scenario.max_time <= 0)
    throw RaceError("no budget: set maxExperiments (--max-experiments) or maxTime (--max-time)");
  Settings s;
  s.frace = options.mode == Mode::kFRace;
  if (s.frace && scenario.max_experiments <= 0)
    throw RaceError(
        "F-Race mode needs maxExperiments (its candidates are a sixth of it), not maxTime");
  s.total = scenario.max_experiments;
  s.max_time = scenario.max_experiments > 0 ? 0 : scenario.max_time;
  s.budget.mu = scenario.mu;
  s.budget.first_test = scenario.first_test;
  s.budget.each_test = scenario.each_test;
  s.budget.elitist_new_instances = scenario.elitist_new_instances;
  s.budget.elitist = scenario.elitist && !s.frace;
  if (s.frace && scenario.capping)
    throw RaceError(
        "F-Race mode races without elites, and capping needs them: set capping = 0 "
        "or --mode irace");
  s.capping = capping_settings(scenario);
  const int d = static_cast<int>(std::max<std::size_t>(1, space.dimension()));
  if (s.frace) {
    s.n_iterations = 1;
    s.min_survivors = 1;
    s.cap = std::nullopt;
  } else {
    s.n_iterations = scenario.nb_iterations > 0 ? scenario.nb_iterations : iteration_count(d);
    s.min_survivors = scenario.min_nb_survival > 0 ? scenario.min_nb_survival : min_survivors(d);
    if (options.lift_cap) s.cap = std::nullopt;
  }
  // A time budget is checked once the estimation has measured the time per experiment.
  if (s.max_time == 0)
    if (auto message = check_minimum_budget(s.total, s.budget, s.min_survivors, s.n_iterations))
      throw RaceError(*message);
  return s;
}

std::int64_t ceil_div(std::int64_t a, std::int64_t b) { return (a + b - 1) / b; }

// irace's timeUsed and the experimentLog's times, whose mean is boundEstimate; both summed as
// R sums them (each added vector in long double, then rounded), so that budgets computed from
// them come out as in R to the last bit.
struct TimeAccount {
  double used = 0.0;          // timeUsed (reset to 0 after the estimation when not elitist)
  std::vector<double> times;  // every reported time
  void add(const std::vector<double>& more) {
    long double sum = 0.0L;
    for (double t : more) sum += t;
    used += static_cast<double>(sum);
    times.insert(times.end(), more.begin(), more.end());
  }
  // R's mean(): a long double sum divided by n, refined by a second pass. irace takes
  // boundMax (else 1) when it is not positive. No time at all cannot happen with maxTime (a
  // time is required from every run).
  double bound_estimate(const Scenario& scenario) const {
    if (times.empty()) throw RaceError("maxTime: no experiment reported its time");
    const long double n = static_cast<long double>(times.size());
    long double s = 0.0L;
    for (double t : times) s += t;
    s /= n;
    long double correction = 0.0L;
    for (double t : times) correction += t - s;
    const double mean = static_cast<double>(s + correction / n);
    if (mean > 0) return mean;
    return scenario.bound_max > 0 ? static_cast<double>(scenario.bound_max) : 1.0;
  }
};

// irace's estimation of the time per experiment (docs/race.md, "Time budgets"): rounds of
// configurations (the configurations file's first, then uniform ones) run on the first
// firstTest pairs, until their time reaches ceil(maxTime * budgetEstimation). The
// configurations get IDs 1, 2, ... in `all`; rejected ones are forbidden from then on.
TimeEstimation estimate_time(const Scenario& scenario, const ParameterSpace& space,
                             const Settings& s, const std::vector<Configuration>& initial,
                             const std::vector<std::string>& instances,
                             const std::vector<InstanceSeed>& pairs, Evaluator& evaluator,
                             Random& rng, std::deque<Candidate>& all, ResultStore& store,
                             Forbidden& forbidden, TimeAccount& time, std::size_t* initial_used,
                             std::vector<LoggedExperiment>* log) {
  TimeEstimation e;
  const int ft = scenario.first_test;
  e.instances = ft;
  e.estimation_time = estimation_time(s.max_time, scenario.budget_estimation);
  if (pairs.size() < static_cast<std::size_t>(ft))
    throw RaceError("maxTime: fewer instance-seed pairs than firstTest");
  std::int64_t n = std::min(kMaxConfigurationsPerIteration,
                            estimation_first_configurations(scenario.parallel, ft));
  double bound = 0.0;
  while (true) {
    const std::size_t first = all.size();
    while (static_cast<std::int64_t>(all.size()) < n) {
      Configuration c = *initial_used < initial.size() ? initial[(*initial_used)++]
                                                       : sample_uniform(space, forbidden, rng);
      all.push_back({static_cast<int>(all.size()) + 1, 0, std::move(c)});
    }
    std::vector<Experiment> batch;
    for (int p = 0; p < ft; ++p)
      for (std::size_t k = first; k < all.size(); ++k) {
        Experiment x;
        x.configuration_id = all[k].id;
        x.instance_index = pairs[static_cast<std::size_t>(p)].instance + 1;
        x.instance =
            instances[static_cast<std::size_t>(pairs[static_cast<std::size_t>(p)].instance)];
        x.seed = pairs[static_cast<std::size_t>(p)].seed;
        x.configuration = &all[k].configuration;
        x.command_line = space.command_line(all[k].configuration);
        batch.push_back(std::move(x));
      }
    const std::vector<Result> results = evaluator.evaluate(batch);
    if (results.size() != batch.size())
      throw RaceError(fmt::format("the evaluator returned {} results for {} experiments",
                                  results.size(), batch.size()));
    std::vector<double> times;
    for (std::size_t k = 0; k < batch.size(); ++k) {
      const double cost = results[k].cost;
      if (std::isnan(cost))
        throw RaceError(fmt::format("configuration {} on instance {}: the cost is not a number",
                                    batch[k].configuration_id, batch[k].instance));
      const std::size_t pair = k / (all.size() - first);
      store.set(batch[k].configuration_id, pair, s.capping.on ? apply_par(cost, s.capping) : cost);
      if (s.capping.on && results[k].time)
        store.set_time(batch[k].configuration_id, pair,
                       std::min(*results[k].time, static_cast<double>(s.capping.bound_max)));
      if (results[k].time) times.push_back(*results[k].time);
      log->push_back({0, pair, batch[k].configuration_id, results[k].time, std::nullopt});
      if (std::isinf(cost) && std::find(e.rejected.begin(), e.rejected.end(),
                                        batch[k].configuration_id) == e.rejected.end())
        e.rejected.push_back(batch[k].configuration_id);
    }
    time.add(times);
    e.experiments += static_cast<std::int64_t>(batch.size());
    bound = time.bound_estimate(scenario);
    const std::int64_t more = estimation_more_configurations(
        static_cast<double>(e.estimation_time), time.used, bound, ft, scenario.parallel);
    if (time.used >= static_cast<double>(e.estimation_time) || more <= 0 ||
        n >= kMaxConfigurationsPerIteration)
      break;
    n = std::min(kMaxConfigurationsPerIteration, n + more);
  }
  std::sort(e.rejected.begin(), e.rejected.end());
  for (int id : e.rejected)
    forbidden.add_configuration(all[static_cast<std::size_t>(id - 1)].configuration);
  e.configurations = static_cast<std::int64_t>(all.size());
  e.measured_time = time.used;
  e.bound_estimate = bound;
  // The budget left counts the estimation's time; then, without elitism, irace forgets that
  // time (the first race runs those configurations again, and it does not want it counted
  // twice), so later budgets come out larger.
  e.remaining = time_remaining_budget(s.max_time, time.used, bound);
  if (!scenario.elitist) time.used = 0.0;
  e.time_used = time.used;
  return e;
}

}  // namespace

RacePlan plan_race(const Scenario& scenario, const ParameterSpace& space,
                   std::size_t n_instances, const IteratedRaceOptions& options) {
  const Settings s = settings_of(scenario, space, options);
  RacePlan plan;
  plan.mode = options.mode;
  plan.budget = s.total;
  plan.dimension = static_cast<int>(space.dimension());
  plan.n_iterations = s.n_iterations;
  plan.min_survivors = s.min_survivors;
  plan.instances = n_instances;
  plan.max_time = s.max_time;
  if (s.max_time > 0) return plan;  // the experiments follow from the estimation
  std::int64_t remaining = s.total;
  for (int j = 1; j <= s.n_iterations; ++j) {
    const std::int64_t b = s.frace ? remaining : iteration_budget(remaining, j, s.n_iterations);
    plan.iteration_budgets.push_back(b);
    remaining -= b;
  }
  plan.first_configurations =
      s.frace ? frace_candidates(s.total, s.budget)
              : configurations_for_iteration(plan.iteration_budgets.front(), 1, 0, 0, s.budget,
                                             s.cap);
  if (scenario.nb_configurations > 0 && scenario.nb_configurations <= plan.first_configurations)
    plan.first_configurations = scenario.nb_configurations;
  return plan;
}

IteratedRaceResult iterated_race(const Scenario& scenario, const ParameterSpace& space,
                                 const Forbidden& forbidden,
                                 const std::vector<Configuration>& initial,
                                 const std::vector<std::string>& instances, Evaluator& evaluator,
                                 const IteratedRaceOptions& options,
                                 const std::function<void(const RaceProgress&)>& on_step,
                                 const std::function<void(const IterationRecord&)>& on_iteration,
                                 const std::function<void(const TimeEstimation&)>& on_estimation,
                                 const std::function<void(const IteratedRaceResult&)>& on_result,
                                 const std::function<void(const LoopState&)>& on_loop) {
  if (instances.empty()) throw RaceError("no training instances");
  const Settings s = settings_of(scenario, space, options);
  const auto start = std::chrono::steady_clock::now();
  Random rng(options.seed);

  IteratedRaceResult result;
  result.plan = plan_race(scenario, space, instances.size(), options);

  // The (instance, seed) pairs, in blocks of one permutation of the instances each.
  std::vector<InstanceSeed> pairs;
  auto add_block = [&] {
    std::vector<int> order(instances.size());
    std::iota(order.begin(), order.end(), 0);
    if (scenario.sample_instances)
      for (std::size_t i = order.size(); i > 1; --i)
        std::swap(order[i - 1], order[rng.uniform_int(static_cast<std::uint32_t>(i))]);
    for (int inst : order) pairs.push_back({inst, rng.instance_seed()});
  };
  const std::int64_t n_inst = static_cast<std::int64_t>(instances.size());
  // irace: maxExperiments / N_min pairs, or max(firstTest, instances) with a time budget.
  const std::int64_t initial_pairs = s.max_time > 0
                                         ? std::max<std::int64_t>(scenario.first_test, n_inst)
                                         : ceil_div(s.total, s.min_survivors);
  const std::int64_t initial_blocks = scenario.deterministic ? 1 : ceil_div(initial_pairs, n_inst);
  for (std::int64_t b = 0; b < initial_blocks; ++b) add_block();

  std::deque<Candidate> all;  // stable addresses
  ResultStore store;
  // The forbidden file's rules plus, as in irace, every configuration rejected so far.
  Forbidden active_forbidden = forbidden;
  Model model(space, s.budget.elitist);
  std::vector<const Candidate*> elites;
  std::int64_t used = 0;
  int n_iterations = s.n_iterations;
  const int tn = scenario.elitist_new_instances;
  std::string stop;
  // irace's firstRace: no race has run yet. An iteration skipped for nbConfigurations (not
  // enough budget to race that many) leaves it true, so the next iteration samples uniformly.
  bool first_race = true;
  // The experiments left (irace's remainingBudget); with maxTime it is re-estimated from the
  // time used and the mean time per experiment after every race.
  std::int64_t remaining = s.total;
  TimeAccount time;
  // The configurations of the time estimation that were not rejected: the first race's elites
  // (or, without elitism, its first configurations).
  std::vector<const Candidate*> estimated;
  std::size_t initial_used = 0;  // configurations file rows already raced
  if (s.max_time > 0) {
    TimeEstimation e =
        estimate_time(scenario, space, s, initial, instances, pairs, evaluator, rng, all, store,
                      active_forbidden, time, &initial_used, &result.experiment_log);
    used = e.experiments;
    for (int id : e.rejected) result.rejected.push_back(id);
    for (const Candidate& c : all)
      if (std::find(e.rejected.begin(), e.rejected.end(), c.id) == e.rejected.end())
        estimated.push_back(&c);
    try {
      e.n_iterations = iterations_within_time_budget(e.remaining, s.budget, s.min_survivors,
                                                     n_iterations, e.bound_estimate, e.time_used);
    } catch (const std::invalid_argument& error) {
      throw RaceError(error.what());
    }
    n_iterations = e.n_iterations;
    remaining = e.remaining;
    result.estimation = e;
    if (on_estimation) on_estimation(e);
  }

  // The result's fields that follow from the state so far, with `best` as the elites.
  auto fill = [&](IteratedRaceResult& r, const std::vector<const Candidate*>& best) {
    r.experiments = used;
    r.elite_ids.clear();
    r.elites.clear();
    r.elite_means.clear();
    r.elite_experiments.clear();
    for (const Candidate* e : best) {
      int n = 0;
      r.elite_ids.push_back(e->id);
      r.elites.push_back(e->configuration);
      r.elite_means.push_back(store.mean(e->id, &n));
      r.elite_experiments.push_back(n);
    }
    r.configurations.assign(all.begin(), all.end());
    r.costs.assign(store.pairs_used(), std::vector<double>(all.size(), kNaN));
    for (std::size_t p = 0; p < store.pairs_used(); ++p)
      for (std::size_t c = 0; c < all.size(); ++c)
        r.costs[p][c] = store.get(static_cast<int>(c) + 1, p);
    r.plan.n_iterations = std::max(r.plan.n_iterations, n_iterations);
  };

  // irace's currentBudget and nbConfigurations as last computed, for on_loop.
  std::int64_t last_budget = 0, last_configurations = 0;
  auto loop_event = [&](LoopState::Event event, int j, std::size_t preliminary_elites = 0,
                        int preliminary_rows = 0) {
    if (!on_loop) return;
    LoopState state;
    state.event = event;
    state.iteration = j;
    state.n_iterations = n_iterations;
    state.experiments_used = used;
    if (s.max_time > 0) {
      state.time_used = time.used;
      state.bound_estimate = time.bound_estimate(scenario);
    }
    state.remaining = remaining;
    state.current_budget = last_budget;
    state.elites = static_cast<std::int64_t>(elites.size());
    state.configurations = last_configurations;
    state.preliminary_elites = static_cast<std::int64_t>(preliminary_elites);
    state.preliminary_rows = preliminary_rows;
    state.stop_reason = stop;
    on_loop(state);
  };
  for (int j = 1;; ++j) {
    if (remaining <= 0) {
      stop = "Budget exhausted";
      loop_event(LoopState::Event::kStop, j);
      break;
    }
    if (s.max_time > 0 && time.used >= static_cast<double>(s.max_time)) {
      stop = "Time budget exhausted";
      loop_event(LoopState::Event::kStop, j);
      break;
    }
    if (j > n_iterations) {
      if (scenario.nb_iterations == 0 && !s.frace) {
        n_iterations = j;
      } else {
        stop = "Limit of iterations reached";
        loop_event(LoopState::Event::kStop, j);
        break;
      }
    }
    const std::int64_t budget_j =
        s.frace ? remaining
        : scenario.nb_experiments_per_iteration > 0
            ? std::min<std::int64_t>(scenario.nb_experiments_per_iteration, remaining)
            : iteration_budget(remaining, j, n_iterations);
    const std::int64_t n_elites = first_race ? 0 : static_cast<std::int64_t>(elites.size());
    const std::int64_t t_old = static_cast<std::int64_t>(store.pairs_used());
    std::int64_t n_j = s.frace ? frace_candidates(s.total, s.budget)
                               : configurations_for_race(budget_j, j, first_race, n_elites,
                                                         t_old, s.budget, s.cap);
    last_budget = budget_j;
    last_configurations = n_j;
    if (scenario.nb_configurations > 0) {
      if (scenario.nb_configurations <= n_j) {
        n_j = scenario.nb_configurations;
        last_configurations = n_j;
      } else if (budget_j < remaining) {
        loop_event(LoopState::Event::kSkip, j);
        continue;
      } else {
        stop = "Not enough budget to enforce the value of nbConfigurations";
        loop_event(LoopState::Event::kStop, j);
        break;
      }
    }
    // The first race after a time estimation races its configurations first: the best n_j by
    // irace's overall ranks when there are more, else all of them and new ones.
    std::vector<const Candidate*> carried = first_race ? estimated : elites;
    if (first_race && static_cast<std::int64_t>(carried.size()) > n_j) {
      std::vector<std::size_t> old_rows(store.pairs_used());
      std::iota(old_rows.begin(), old_rows.end(), std::size_t{0});
      CostMatrix m(old_rows.size(), carried.size());
      for (std::size_t r = 0; r < old_rows.size(); ++r)
        for (std::size_t k = 0; k < carried.size(); ++k) m(r, k) = store.get(carried[k]->id, r);
      const bool friedman = parse_test_type(scenario.test_type) == TestType::kFriedman;
      std::vector<const Candidate*> best;
      for (std::size_t k :
           final_order(m, friedman ? RankingTest::kFriedman : RankingTest::kTTest)) {
        if (static_cast<std::int64_t>(best.size()) == n_j) break;
        best.push_back(carried[k]);
      }
      carried = std::move(best);
    }
    // irace's first race skips the "N_j <= E" stop but counts the carried configurations as
    // elites in the first-test check.
    if (auto reason = stop_reason(n_j, first_race ? 1 : j,
                                  first_race ? static_cast<std::int64_t>(carried.size()) : n_elites,
                                  budget_j, s.min_survivors, s.budget)) {
      stop = *reason;
      loop_event(LoopState::Event::kStop, j);
      break;
    }
    const int n_new = static_cast<int>(n_j - static_cast<std::int64_t>(carried.size()));

    // New configurations: the configurations file first, then uniform (the first race) or the
    // model.
    std::vector<Candidate> fresh;
    bool restarted = false;
    if (first_race) {
      for (; initial_used < initial.size(); ++initial_used) {
        if (static_cast<int>(fresh.size()) >= n_new) break;
        fresh.push_back({0, 0, initial[initial_used]});
      }
      while (static_cast<int>(fresh.size()) < n_new)
        fresh.push_back({0, 0, sample_uniform(space, active_forbidden, rng)});
    } else {
      model.update(j, n_iterations, n_new, elites);
      for (int k = 0; k < n_new; ++k) fresh.push_back(model.sample(elites, active_forbidden, rng));
      if (scenario.soft_restart &&
          model.soft_restart(elites, fresh, n_new,
                             scenario.effective_soft_restart_threshold())) {
        restarted = true;
        for (Candidate& c : fresh) c = model.sample(elites, active_forbidden, rng);
      }
    }

    // Enough unused pairs for what remains of the budget.
    if (!scenario.deterministic) {
      const std::int64_t need = ceil_div(remaining, s.min_survivors);
      while (static_cast<std::int64_t>(pairs.size()) - t_old < need) add_block();
    }
    std::vector<std::size_t> rows;
    const std::size_t old = static_cast<std::size_t>(t_old);
    if (s.budget.elitist && (!first_race || !carried.empty())) {
      // The first race after a time estimation has no new pairs first (irace's
      // elitistNewInstances = 0 for the first race).
      const std::size_t first_new =
          std::min(pairs.size(), old + static_cast<std::size_t>(first_race ? 0 : tn));
      for (std::size_t r = old; r < first_new; ++r) rows.push_back(r);
      std::vector<std::size_t> previous(old);
      std::iota(previous.begin(), previous.end(), std::size_t{0});
      if (scenario.sample_instances)
        for (std::size_t i = previous.size(); i > 1; --i)
          std::swap(previous[i - 1], previous[rng.uniform_int(static_cast<std::uint32_t>(i))]);
      rows.insert(rows.end(), previous.begin(), previous.end());
      for (std::size_t r = first_new; r < pairs.size(); ++r) rows.push_back(r);
    } else {
      const std::size_t from = scenario.deterministic ? 0 : old;
      for (std::size_t r = from; r < pairs.size(); ++r) rows.push_back(r);
    }

    std::vector<const Candidate*> racers;
    std::vector<bool> is_elite;
    for (const Candidate* e : carried) {
      racers.push_back(e);
      is_elite.push_back(s.budget.elitist);
    }
    for (Candidate& c : fresh) {
      c.id = static_cast<int>(all.size()) + 1;
      all.push_back(std::move(c));
      racers.push_back(&all.back());
      is_elite.push_back(false);
    }

    RaceSettings rs;
    rs.first_test = scenario.first_test;
    rs.each_test = scenario.each_test;
    rs.confidence = scenario.confidence;
    rs.test = parse_test_type(scenario.test_type);
    rs.elitist = s.budget.elitist;
    rs.elitist_limit = scenario.elitist_limit;
    rs.min_survivors = s.min_survivors;
    rs.max_experiments = budget_j;
    rs.capping = s.capping;
    if (s.capping.on && !first_race && !carried.empty())
      rs.preliminary_rows =
          static_cast<int>(std::min(pairs.size(), old + static_cast<std::size_t>(tn)) - old);
    loop_event(LoopState::Event::kStart, j, rs.preliminary_rows > 0 ? carried.size() : 0,
               rs.preliminary_rows);
    RaceContext context{&space, &instances, &pairs, &evaluator};
    const std::int64_t used_before = used;
    auto report = [&](const RaceStep& step) {
      if (!on_step) return;
      RaceProgress p;
      p.iteration = j;
      p.step = step;
      p.used = used_before + step.experiments;
      p.budget = used_before + remaining;
      p.elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      on_step(p);
    };
    // A non-elitist race starts from nothing, as irace's (no elite data): its configurations
    // run again on pairs they have results for (deterministic scenarios), and the new results
    // replace the old ones.
    ResultStore fresh_store;
    ResultStore& race_store = s.budget.elitist ? store : fresh_store;
    const RaceOutcome out = run_race(rs, rows, racers, is_elite, race_store, context, report);
    if (!s.budget.elitist)
      for (const Candidate* c : racers)
        for (std::size_t p = 0; p < fresh_store.pairs_used(); ++p) {
          if (!fresh_store.has(c->id, p)) continue;
          store.set(c->id, p, fresh_store.get(c->id, p));
          if (!std::isnan(fresh_store.time(c->id, p)))
            store.set_time(c->id, p, fresh_store.time(c->id, p));
        }
    first_race = false;
    used += out.experiments;
    if (s.max_time > 0) {
      time.add(out.times);
      remaining = time_remaining_budget(s.max_time, time.used, time.bound_estimate(scenario));
    } else {
      remaining -= out.experiments;
    }
    result.rejected.insert(result.rejected.end(), out.rejected.begin(), out.rejected.end());
    for (LoggedExperiment e : out.log) {
      e.iteration = j;
      result.experiment_log.push_back(e);
    }
    // irace adds an exact-equality forbidden expression for each: never sampled again.
    for (int id : out.rejected)
      active_forbidden.add_configuration(all[static_cast<std::size_t>(id - 1)].configuration);

    // Elites: the survivors best first, duplicates removed, at most N_min.
    std::vector<const Candidate*> next;
    for (int id : out.alive) {
      const Candidate* c = &all[static_cast<std::size_t>(id - 1)];
      bool duplicate = false;
      for (const Candidate* e : next)
        if (same_configuration(e->configuration, c->configuration)) duplicate = true;
      if (!duplicate) next.push_back(c);
      if (static_cast<int>(next.size()) >= s.min_survivors) break;
    }
    IterationRecord record;
    record.iteration = j;
    record.budget = budget_j;
    record.configurations = n_j;
    record.experiments = out.experiments;
    record.experiments_used = used;
    record.soft_restart = restarted;
    record.race_best_mean = out.best_mean;
    if (s.max_time > 0) {
      record.time_used = time.used;
      record.bound_estimate = time.bound_estimate(scenario);
      record.remaining = remaining;
    }
    for (const Candidate* e : next) {
      record.elites.push_back(e->id);
      record.elite_means.push_back(store.mean(e->id));
    }
    result.iterations.push_back(record);
    if (on_iteration) on_iteration(record);
    if (on_result) {
      IteratedRaceResult so_far = result;
      fill(so_far, next);
      on_result(so_far);
    }
    if (next.empty()) {
      stop = "All configurations were rejected";
      elites.clear();
      break;
    }
    elites = std::move(next);
    model.set_elites(elites);
    if (s.frace) {
      stop = out.stop == "minimum survivors reached" ? "F-Race ended with a single survivor"
                                                      : fmt::format("F-Race ended: {}", out.stop);
      break;
    }
  }

  result.stop_reason = stop;
  fill(result, elites);
  return result;
}

}  // namespace automode::race
