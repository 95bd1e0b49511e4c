#include "race/ablation.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cmath>
#include <numeric>

#include "race/error.hpp"
#include "race/r_data.hpp"
#include "race/random.hpp"
#include "race/statistics.hpp"

namespace automode::race {

namespace {

bool same(const Scalar& a, const Scalar& b) {
  return !a.na && !b.na && a.number == b.number && a.string == b.string;
}

const Candidate& by_id(const std::vector<Candidate>& all, int id, const char* what) {
  for (const Candidate& c : all)
    if (c.id == id) return c;
  throw RaceError(fmt::format("{} configuration ID ({}) cannot be found in the log", what, id));
}

// The parameters `config` lacks now that it is active, taken from `reference` (irace's
// fixDependenciesWithReference: the first such parameter in file order, again and again);
// false when the reference has no value for one of them.
bool take_activated(const ParameterSpace& space, Configuration& config,
                    const Configuration& reference, std::vector<std::string>& changed) {
  for (bool again = true; again;) {
    again = false;
    for (std::size_t q = 0; q < space.size(); ++q) {
      if (space[q].fixed || !config[q].na || !space.is_active(config, q)) continue;
      if (reference[q].na) return false;
      config[q] = reference[q];
      changed.push_back(space[q].name);
      again = true;
      break;
    }
  }
  return true;
}

// One step's configurations (irace's generateAblation), each `initial` with one of `names`
// set to the target's value.
AblationStep generate(const ParameterSpace& space, const Candidate& initial,
                      const Candidate& target, const std::vector<std::string>& names) {
  AblationStep step;
  step.parameters = names;
  for (const std::string& name : names) {
    const std::size_t p = *space.find(name);
    if (space[p].fixed || !space.is_active(initial.configuration, p)) continue;
    const Scalar& to = target.configuration[p];
    if (to.na || same(initial.configuration[p], to)) continue;
    Candidate c;
    c.parent = initial.id;
    c.configuration = initial.configuration;
    c.configuration[p] = to;
    std::vector<std::string> changed = {name};
    if (!take_activated(space, c.configuration, target.configuration, changed)) continue;
    // Parameters the change deactivates are unset (docs/ablation.md: irace 3.5 keeps them).
    for (std::size_t q : space.hierarchy())
      if (!c.configuration[q].na && !space.is_active(c.configuration, q))
        c.configuration[q] = Scalar{};
    step.candidates.push_back(std::move(c));
    step.changed.push_back(std::move(changed));
  }
  return step;
}

// The index of the best column of `ids` on the ablation's results (irace's overall.ranks, the
// first of equal ranks).
std::size_t best_of(const ResultStore& store, const std::vector<int>& ids, std::size_t pairs,
                    TestType test) {
  CostMatrix costs(pairs, ids.size());
  for (std::size_t p = 0; p < pairs; ++p)
    for (std::size_t c = 0; c < ids.size(); ++c) costs(p, c) = store.get(ids[c], p);
  const std::vector<double> ranks = final_ranks(
      costs, test == TestType::kFriedman ? RankingTest::kFriedman : RankingTest::kTTest);
  return static_cast<std::size_t>(std::min_element(ranks.begin(), ranks.end()) - ranks.begin());
}

}  // namespace

AblationResult run_ablation(const AblationInput& input, const AblationOptions& options,
                            Evaluator& evaluator, const AblationReport& report) {
  const Scenario& s = *input.scenario;
  const ParameterSpace& space = *input.space;
  const std::vector<std::string>& instances = *input.instances;
  if (s.capping)
    throw RaceError("ablation of a capped scenario (capping = 1) is not supported yet");
  if (options.type == AblationOptions::Type::kRacing && options.n_instances != 1)
    throw RaceError("--n-instances has no effect with --type racing");
  if (options.n_instances < 1) throw RaceError("--n-instances must be at least 1");
  if (instances.empty()) throw RaceError("the log has no instances");
  AblationResult result;
  result.source_id = options.src;
  if (options.target) {
    result.target_id = *options.target;
  } else if (input.iteration_elites != nullptr && !input.iteration_elites->empty()) {
    result.target_id = input.iteration_elites->back();
  } else {
    throw RaceError("the log has no iteration elite to take as the target: give --target");
  }
  const Candidate& source = by_id(*input.configurations, options.src, "source");
  Candidate target = by_id(*input.configurations, result.target_id, "target");

  std::vector<std::string> names = options.parameters;
  if (names.empty())
    for (const Parameter& p : space.parameters()) names.push_back(p.name);
  std::vector<std::string> unknown;
  for (const std::string& n : names)
    if (!space.find(n)) unknown.push_back(n);
  if (!unknown.empty())
    throw RaceError(
        fmt::format("parameters not in the parameter space: {}", fmt::join(unknown, ", ")));
  // The parameters whose values differ (both set: irace compares NA as neither equal nor not).
  std::vector<std::string> differing;
  for (const std::string& n : names) {
    const std::size_t p = *space.find(n);
    const Scalar &a = source.configuration[p], &b = target.configuration[p];
    if (!a.na && !b.na && !same(a, b)) differing.push_back(n);
  }
  if (differing.empty())
    throw RaceError("the source and the target are equal on the parameters selected");

  // The instance-seed pairs (irace's generateInstances): blocks of every instance, as many as
  // the instances asked for need (one when deterministic).
  Random rng(options.seed);
  const std::size_t n_inst = instances.size();
  const std::size_t wanted =
      options.type == AblationOptions::Type::kRacing
          ? n_inst
          : static_cast<std::size_t>(options.n_instances) * static_cast<std::size_t>(s.first_test);
  const std::size_t blocks = s.deterministic ? 1 : (wanted + n_inst - 1) / n_inst;
  for (std::size_t b = 0; b < blocks; ++b) {
    std::vector<int> order(n_inst);
    std::iota(order.begin(), order.end(), 0);
    if (s.sample_instances)
      for (std::size_t i = order.size(); i > 1; --i)
        std::swap(order[i - 1], order[rng.uniform_int(static_cast<std::uint32_t>(i))]);
    for (int inst : order) result.pairs.push_back({inst, rng.instance_seed()});
  }
  const std::size_t n_pairs = result.pairs.size();

  Candidate best = source;
  best.id = 1;
  result.configurations.push_back(best);
  result.trajectory.push_back(1);
  if (report.started) report.started(result);

  // The source and the target on every pair, the source's runs first; the target's results
  // are stored under its new ID at the end.
  ResultStore store;
  std::vector<double> target_costs;
  {
    std::vector<Experiment> batch;
    for (const Candidate* c : {&best, &target})
      for (std::size_t p = 0; p < n_pairs; ++p) {
        Experiment e;
        e.configuration_id = c->id;
        e.instance_index = result.pairs[p].instance + 1;
        e.instance = instances[static_cast<std::size_t>(result.pairs[p].instance)];
        e.seed = result.pairs[p].seed;
        e.configuration = &c->configuration;
        e.command_line = space.command_line(c->configuration);
        batch.push_back(std::move(e));
      }
    const std::vector<Result> costs = evaluator.evaluate(batch);
    for (std::size_t p = 0; p < n_pairs; ++p) {
      store.set(1, p, costs[p].cost);
      target_costs.push_back(costs[n_pairs + p].cost);
    }
  }

  // The costs of every configuration so far, from the store.
  const auto fill_costs = [&] {
    result.costs.assign(n_pairs, std::vector<double>(result.configurations.size(), kNaN));
    for (std::size_t p = 0; p < n_pairs; ++p)
      for (std::size_t c = 0; c < result.configurations.size(); ++c)
        result.costs[p][c] = store.get(result.configurations[c].id, p);
  };
  const auto progressed = [&](int best_id) {
    if (!report.progressed) return;
    result.best_id = best_id;
    fill_costs();
    report.progressed(result);
  };
  progressed(1);

  const TestType test = parse_test_type(s.test_type);
  RaceContext context{&space, &instances, &result.pairs, &evaluator};
  std::vector<std::size_t> rows(n_pairs);
  std::iota(rows.begin(), rows.end(), 0);
  int next_id = 2;
  while (differing.size() > 1) {
    AblationStep step = generate(space, best, target, differing);
    if (step.candidates.empty()) {
      result.stopped_early = true;
      break;
    }
    for (Candidate& c : step.candidates) c.id = next_id++;
    if (report.generated) report.generated(step);
    RaceSettings settings;
    settings.first_test =
        options.type == AblationOptions::Type::kFull ? static_cast<int>(n_pairs) : s.first_test;
    settings.each_test = s.each_test;
    settings.confidence = s.confidence;
    settings.test = test;
    settings.elitist = false;
    settings.elitist_limit = s.elitist_limit;
    settings.min_survivors = 1;
    settings.max_experiments = static_cast<std::int64_t>(step.candidates.size() * n_pairs);
    std::vector<const Candidate*> raced;
    std::vector<int> ids;
    for (const Candidate& c : step.candidates) {
      raced.push_back(&c);
      ids.push_back(c.id);
      result.configurations.push_back(c);
    }
    run_race(settings, rows, raced, std::vector<bool>(raced.size(), false), store, context,
             report.race_step);
    step.best = best_of(store, ids, n_pairs, test);
    if (report.chosen) report.chosen(step, best);
    best = step.candidates[step.best];
    result.trajectory.push_back(best.id);
    for (const std::string& n : step.changed[step.best])
      differing.erase(std::remove(differing.begin(), differing.end(), n), differing.end());
    result.steps.push_back(std::move(step));
    progressed(best.id);
  }

  target.id = next_id;
  for (std::size_t p = 0; p < n_pairs; ++p) store.set(target.id, p, target_costs[p]);
  result.configurations.push_back(target);
  result.trajectory.push_back(target.id);
  result.best_id = result.trajectory[best_of(store, result.trajectory, n_pairs, test)];
  fill_costs();
  return result;
}

std::string ablation_log_file(const AblationResult& result, const AblationInput& input,
                              std::uint64_t seed, bool complete) {
  using rdata::Value;
  std::vector<Value> changes;
  for (const AblationStep& step : result.steps) {
    std::vector<Value> per_candidate;
    for (const std::vector<std::string>& c : step.changed)
      per_candidate.push_back(rdata::strings({c.begin(), c.end()}));
    changes.push_back(rdata::list(std::move(per_candidate)));
  }
  const std::size_t rows = result.pairs.size(), cols = result.configurations.size();
  std::vector<double> costs(rows * cols, rdata::na_real());
  std::vector<std::optional<std::string>> row_names, col_names;
  for (std::size_t p = 0; p < rows; ++p) {
    row_names.push_back(std::to_string(p + 1));
    for (std::size_t c = 0; c < cols; ++c)
      if (!std::isnan(result.costs[p][c])) costs[c * rows + p] = result.costs[p][c];
  }
  for (const Candidate& c : result.configurations) col_names.push_back(std::to_string(c.id));
  std::vector<int> instance, pair_seed;
  for (const InstanceSeed& p : result.pairs) {
    instance.push_back(p.instance + 1);
    pair_seed.push_back(static_cast<int>(p.seed));
  }
  std::vector<double> trajectory;
  std::vector<std::optional<std::string>> trajectory_names;
  for (int id : result.trajectory) {
    trajectory.push_back(id);
    trajectory_names.push_back(trajectory_names.empty() ? "source" : "");
  }
  std::vector<Candidate> best;
  for (const Candidate& c : result.configurations)
    if (c.id == result.best_id) best.push_back(c);
  const Value ablog = rdata::named_list(
      {{"changes", rdata::list(std::move(changes))},
       {"configurations", irace_configurations(*input.space, result.configurations)},
       {"experiments", rdata::matrix(rdata::reals(std::move(costs)), static_cast<int>(rows),
                                     static_cast<int>(cols), row_names, col_names)},
       {"instances", rdata::data_frame({{"instance", rdata::integers(std::move(instance))},
                                        {"seed", rdata::integers(std::move(pair_seed))}})},
       {"scenario", irace_scenario(*input.scenario, *input.instances, seed)},
       {"trajectory",
        rdata::reals(std::move(trajectory)).with("names", rdata::strings(trajectory_names))},
       {"best", irace_configurations(*input.space, best)},
       {"complete", rdata::logical(complete)}});
  return rdata::rdata_file({{"ablog", ablog}});
}

}  // namespace automode::race
