#include "race/iterated_race.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <deque>
#include <numeric>

#include "race/budget.hpp"
#include "race/error.hpp"

namespace automode::race {

namespace {

struct Settings {
  BudgetSettings budget;
  int n_iterations = 0;
  int min_survivors = 0;
  std::int64_t total = 0;
  std::optional<std::int64_t> cap = kMaxConfigurationsPerIteration;
  bool frace = false;
};

Settings settings_of(const Scenario& scenario, const ParameterSpace& space,
                     const IteratedRaceOptions& options) {
  if (scenario.max_experiments <= 0)
    throw RaceError("maxTime budgets are not supported: set maxExperiments (--max-experiments)");
  Settings s;
  s.frace = options.mode == Mode::kFRace;
  s.total = scenario.max_experiments;
  s.budget.mu = scenario.mu;
  s.budget.first_test = scenario.first_test;
  s.budget.each_test = scenario.each_test;
  s.budget.elitist_new_instances = scenario.elitist_new_instances;
  s.budget.elitist = scenario.elitist && !s.frace;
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
  if (auto message =
          check_minimum_budget(s.total, s.budget, s.min_survivors, s.n_iterations))
    throw RaceError(*message);
  return s;
}

std::int64_t ceil_div(std::int64_t a, std::int64_t b) { return (a + b - 1) / b; }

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
                                 const std::function<void(const IterationRecord&)>& on_iteration) {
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
  const std::int64_t initial_blocks =
      scenario.deterministic ? 1 : ceil_div(ceil_div(s.total, s.min_survivors), n_inst);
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

  for (int j = 1;; ++j) {
    const std::int64_t remaining = s.total - used;
    if (remaining <= 0) {
      stop = "Budget exhausted";
      break;
    }
    if (j > n_iterations) {
      if (scenario.nb_iterations == 0 && !s.frace) {
        n_iterations = j;
      } else {
        stop = "Limit of iterations reached";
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
    if (scenario.nb_configurations > 0) {
      if (scenario.nb_configurations <= n_j) {
        n_j = scenario.nb_configurations;
      } else if (budget_j < remaining) {
        continue;
      } else {
        stop = "Not enough budget to enforce the value of nbConfigurations";
        break;
      }
    }
    if (auto reason = stop_reason(n_j, j, n_elites, budget_j, s.min_survivors, s.budget)) {
      stop = *reason;
      break;
    }
    const int n_new = static_cast<int>(first_race ? n_j : n_j - n_elites);

    // New configurations: the configurations file first, then uniform (the first race) or the
    // model.
    std::vector<Candidate> fresh;
    bool restarted = false;
    if (first_race) {
      for (const Configuration& c : initial) {
        if (static_cast<int>(fresh.size()) >= n_new) break;
        fresh.push_back({0, 0, c});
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
    if (s.budget.elitist && !first_race) {
      const std::size_t first_new = std::min(pairs.size(), old + static_cast<std::size_t>(tn));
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
    if (!first_race)
      for (const Candidate* e : elites) {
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
    RaceContext context{&space, &instances, &pairs, &evaluator};
    const std::int64_t used_before = used;
    auto report = [&](const RaceStep& step) {
      if (!on_step) return;
      RaceProgress p;
      p.iteration = j;
      p.step = step;
      p.used = used_before + step.experiments;
      p.budget = s.total;
      p.elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      on_step(p);
    };
    const RaceOutcome out = run_race(rs, rows, racers, is_elite, store, context, report);
    first_race = false;
    used += out.experiments;
    result.rejected.insert(result.rejected.end(), out.rejected.begin(), out.rejected.end());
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
    for (const Candidate* e : next) {
      record.elites.push_back(e->id);
      record.elite_means.push_back(store.mean(e->id));
    }
    result.iterations.push_back(record);
    if (on_iteration) on_iteration(record);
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
  result.experiments = used;
  for (const Candidate* e : elites) {
    int n = 0;
    result.elite_ids.push_back(e->id);
    result.elites.push_back(e->configuration);
    result.elite_means.push_back(store.mean(e->id, &n));
    result.elite_experiments.push_back(n);
  }
  result.configurations.assign(all.begin(), all.end());
  result.plan.n_iterations = std::max(result.plan.n_iterations, n_iterations);
  return result;
}

}  // namespace automode::race
