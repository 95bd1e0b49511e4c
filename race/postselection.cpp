#include "race/postselection.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "race/error.hpp"
#include "race/expression.hpp"
#include "race/r_print.hpp"
#include "race/random.hpp"

namespace automode::race {

std::vector<int> postselection_candidates(const IteratedRaceResult& result) {
  std::vector<int> candidates;
  for (const IterationRecord& r : result.iterations)
    for (int id : r.elites)
      if (std::find(candidates.begin(), candidates.end(), id) == candidates.end())
        candidates.push_back(id);
  return candidates;
}

PostselectionResult postselection_race(const Scenario& scenario, const ParameterSpace& space,
                                       const IteratedRaceResult& result,
                                       const std::vector<std::string>& instances,
                                       Evaluator& evaluator,
                                       const std::function<void(const RaceStep&)>& on_step) {
  PostselectionResult ps;
  ps.candidates = postselection_candidates(result);
  if (ps.candidates.size() <= 1)
    throw RaceError(fmt::format(
        "postselection: the number of configurations should be > 1, but the iterations had {} "
        "elite{} in all (as irace 3.5, which stops with this error)",
        ps.candidates.size(), ps.candidates.size() == 1 ? "" : "s"));
  ps.budget = static_cast<std::int64_t>(
      std::ceil(scenario.postselection * static_cast<double>(scenario.max_experiments)));

  // Fresh pairs, as irace's generateInstances: blocks of every instance (shuffled with
  // sampleInstances), each pair with a new seed; enough rows for the whole budget.
  Random rng(kPostselectionSeed);
  std::vector<InstanceSeed> pairs;
  const std::size_t rows_needed = static_cast<std::size_t>(ps.budget);
  while (pairs.size() < rows_needed) {
    std::vector<int> order(instances.size());
    for (std::size_t i = 0; i < order.size(); ++i) order[i] = static_cast<int>(i);
    if (scenario.sample_instances)
      for (std::size_t i = order.size(); i > 1; --i)
        std::swap(order[i - 1], order[rng.uniform_int(static_cast<std::uint32_t>(i))]);
    for (int inst : order) pairs.push_back({inst, rng.instance_seed()});
  }
  std::vector<std::size_t> rows(pairs.size());
  for (std::size_t r = 0; r < rows.size(); ++r) rows[r] = r;

  std::vector<const Candidate*> racers;
  for (int id : ps.candidates)
    racers.push_back(&result.configurations[static_cast<std::size_t>(id - 1)]);
  RaceSettings rs;
  rs.first_test = scenario.first_test;
  rs.each_test = scenario.each_test;
  rs.confidence = scenario.confidence;
  rs.test = parse_test_type(scenario.test_type);
  rs.elitist = false;
  rs.min_survivors = 1;
  rs.max_experiments = ps.budget;
  ResultStore store;
  const RaceContext context{&space, &instances, &pairs, &evaluator};
  ps.outcome =
      run_race(rs, rows, racers, std::vector<bool>(racers.size(), false), store, context, on_step);
  for (int id : ps.candidates) ps.means.push_back(store.mean(id));
  return ps;
}

std::string postselection_header(const PostselectionResult& ps, const Scenario& scenario,
                                 const std::string& log_file) {
  // irace: irace.note, then cat() of each line (hence the blanks before some line ends).
  return fmt::format(
      "# Starting post-selection:\n# Seed:{}\n{}# configurations: {} \n# postselection % {} \n"
      "# scenario experiments: {} \n# available experiments: {} \n# minSurvival: 1\n",
      kPostselectionSeed, log_file.empty() ? "" : fmt::format("# Log file: {} \n", log_file),
      ps.candidates.size(), r_as_character(scenario.postselection), scenario.max_experiments,
      ps.budget);
}

std::string postselection_elites(const PostselectionResult& ps, const Scenario& scenario,
                                 const ParameterSpace& space, const IteratedRaceResult& result) {
  std::string out;
  const bool by_ranks = parse_test_type(scenario.test_type) == TestType::kFriedman;
  out += fmt::format(
      "# Elite configurations (first number is the configuration ID; listed from best to worst "
      "according to the {}):\n",
      by_ranks ? "sum of ranks" : "mean value");
  if (ps.outcome.alive.empty()) return out;
  const int best = ps.outcome.alive.front();
  out += configurations_table(
      space, {best}, {result.configurations[static_cast<std::size_t>(best - 1)].configuration},
      9999);
  return out;
}

std::string postselection_report(const PostselectionResult& ps, const Scenario& scenario,
                                 const ParameterSpace& space, const IteratedRaceResult& result) {
  return postselection_header(ps, scenario) + postselection_elites(ps, scenario, space, result);
}

}  // namespace automode::race
