#include "race/testing.hpp"

#include <fmt/format.h>

#include <algorithm>

#include "race/error.hpp"
#include "race/r_print.hpp"
#include "race/random.hpp"

namespace automode::race {

std::vector<int> configurations_to_test(const IteratedRaceResult& result, int test_nb_elites,
                                        bool iteration_elites) {
  std::vector<int> ids;
  if (test_nb_elites <= 0) return ids;
  auto take = [&](const std::vector<int>& elites) {
    const std::size_t n = std::min(elites.size(), static_cast<std::size_t>(test_nb_elites));
    for (std::size_t k = 0; k < n; ++k)
      if (std::find(ids.begin(), ids.end(), elites[k]) == ids.end()) ids.push_back(elites[k]);
  };
  if (iteration_elites) {
    for (const IterationRecord& r : result.iterations) take(r.elites);
  } else {
    take(result.elite_ids);
  }
  return ids;
}

TestingResult test_configurations(const IteratedRaceResult& result, const ParameterSpace& space,
                                  const std::vector<std::string>& instances,
                                  const std::vector<int>& ids, Evaluator& evaluator,
                                  std::uint64_t seed, const CappingSettings& capping) {
  TestingResult t;
  t.ids = ids;
  t.instances = instances;
  Random rng(seed);
  for (std::size_t i = 0; i < instances.size(); ++i) t.seeds.push_back(rng.instance_seed());
  std::vector<Experiment> batch;
  for (std::size_t i = 0; i < instances.size(); ++i)
    for (int id : ids) {
      if (id < 1 || static_cast<std::size_t>(id) > result.configurations.size())
        throw RaceError(fmt::format("testing: no configuration {}", id));
      const Candidate& c = result.configurations[static_cast<std::size_t>(id - 1)];
      Experiment e;
      e.configuration_id = id;
      e.instance_index = static_cast<int>(i) + 1;
      e.instance_label = fmt::format("{}t", i + 1);
      e.instance = instances[i];
      e.seed = t.seeds[i];
      e.configuration = &c.configuration;
      e.command_line = space.command_line(c.configuration);
      batch.push_back(std::move(e));
    }
  const std::vector<Result> results = evaluator.evaluate(batch);
  t.costs.assign(instances.size(), std::vector<double>(ids.size()));
  for (std::size_t k = 0; k < results.size(); ++k)
    t.costs[k / ids.size()][k % ids.size()] =
        capping.on ? apply_par(results[k].cost, capping) : results[k].cost;
  return t;
}

namespace {

// The tested configurations' table, then the matrix of costs (rows "1t", "2t", ...).
std::string tables(const TestingResult& testing, const ParameterSpace& space,
                   const IteratedRaceResult& result, bool quiet) {
  std::string out;
  std::vector<Configuration> configurations;
  for (int id : testing.ids)
    configurations.push_back(result.configurations[static_cast<std::size_t>(id - 1)].configuration);
  if (!quiet) out += configurations_table(space, testing.ids, configurations, 9999);
  out += "# Testing results (column number is configuration ID in no particular order):\n";
  if (!quiet) {
    std::vector<std::string> rows;
    for (std::size_t i = 0; i < testing.instances.size(); ++i)
      rows.push_back(fmt::format("{}t", i + 1));
    std::vector<RColumn> columns;
    for (std::size_t j = 0; j < testing.ids.size(); ++j) {
      std::vector<double> column;
      for (const auto& row : testing.costs) column.push_back(row[j]);
      columns.push_back({std::to_string(testing.ids[j]), format_r_numbers(column, 7)});
    }
    out += print_r_table(rows, columns, 9999);
  }
  out += "# Finished testing\n";
  return out;
}

}  // namespace

std::string testing_report(const TestingResult& testing, const ParameterSpace& space,
                           const IteratedRaceResult& result, int test_nb_elites,
                           bool iteration_elites, bool quiet) {
  // irace: cat("\n\n# Testing of elite configurations:", n, "\n# Testing iteration
  // configurations:", b, "\n"), hence the blanks before the line ends.
  std::string out = fmt::format(
      "\n\n# Testing of elite configurations: {} \n# Testing iteration configurations: {} \n",
      test_nb_elites, iteration_elites ? "TRUE" : "FALSE");
  if (testing.ids.empty()) return out;
  std::string ids;
  for (int id : testing.ids) ids += fmt::format("{}{}", ids.empty() ? "" : " ", id);
  out += fmt::format("# Testing configurations (in no particular order): {}\n", ids);
  return out + tables(testing, space, result, quiet);
}

std::string only_test_report(const TestingResult& testing, const ParameterSpace& space,
                             const IteratedRaceResult& result, bool quiet) {
  // irace.note("Testing configurations (in the order given as input): \n").
  return "# Testing configurations (in the order given as input): \n" +
         tables(testing, space, result, quiet);
}

}  // namespace automode::race
