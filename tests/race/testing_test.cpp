// race/testing: which configurations irace 3.5's testing_fromlog tests, and the experiments
// test_configurations runs (docs/race.md, "Testing").
#include "race/testing.hpp"

#include <gtest/gtest.h>

#include <map>
#include <string>
#include <vector>

namespace automode::race {
namespace {

IteratedRaceResult result_with(const std::vector<std::vector<int>>& iteration_elites) {
  IteratedRaceResult r;
  for (std::size_t k = 0; k < iteration_elites.size(); ++k) {
    IterationRecord record;
    record.iteration = static_cast<int>(k) + 1;
    record.elites = iteration_elites[k];
    r.iterations.push_back(record);
  }
  r.elite_ids = iteration_elites.back();
  return r;
}

TEST(Testing, ConfigurationsToTestFollowIrace) {
  const IteratedRaceResult r = result_with({{4, 2, 9}, {2, 11}, {11, 2, 15}});
  EXPECT_EQ(configurations_to_test(r, 1, false), (std::vector<int>{11}));
  EXPECT_EQ(configurations_to_test(r, 2, false), (std::vector<int>{11, 2}));
  EXPECT_EQ(configurations_to_test(r, 5, false), (std::vector<int>{11, 2, 15}));
  EXPECT_EQ(configurations_to_test(r, 0, false), (std::vector<int>{}));
  EXPECT_EQ(configurations_to_test(r, -1, true), (std::vector<int>{}));
  // Iteration elites: the first two of each, duplicates dropped, first occurrence kept.
  EXPECT_EQ(configurations_to_test(r, 2, true), (std::vector<int>{4, 2, 11}));
  EXPECT_EQ(configurations_to_test(r, 1, true), (std::vector<int>{4, 2, 11}));
  EXPECT_EQ(configurations_to_test(r, 3, true), (std::vector<int>{4, 2, 9, 11, 15}));
}

TEST(Testing, EveryConfigurationOnEveryInstanceWithOneSeedPerInstance) {
  const ParameterSpace space = parse_parameters("x \"--x \" r (0, 10)\n", "p.txt", 4);
  IteratedRaceResult r = result_with({{1, 2}});
  for (double x : {1.0, 2.0, 3.0}) {
    Candidate c;
    c.id = static_cast<int>(r.configurations.size()) + 1;
    c.configuration = {Scalar{false, x, {}}};
    r.configurations.push_back(c);
  }
  std::map<std::string, std::uint32_t> seed_of;
  CallbackEvaluator eval(
      [&](const Experiment& e) {
        EXPECT_EQ(e.instance_label, std::to_string(e.instance_index) + "t");
        if (seed_of.count(e.instance_label) > 0) {
          EXPECT_EQ(seed_of[e.instance_label], e.seed);
        }
        seed_of[e.instance_label] = e.seed;
        return Result{(*e.configuration)[0].number * 10 + e.instance_index, {}};
      },
      1);
  const TestingResult t = test_configurations(r, space, {"a", "b"}, {3, 1}, eval, 42);
  EXPECT_EQ(t.ids, (std::vector<int>{3, 1}));
  ASSERT_EQ(t.seeds.size(), 2u);
  EXPECT_NE(t.seeds[0], t.seeds[1]);
  EXPECT_EQ(t.costs, (std::vector<std::vector<double>>{{31, 11}, {32, 12}}));
  // The same seed gives the same test seeds.
  EXPECT_EQ(test_configurations(r, space, {"a", "b"}, {3, 1}, eval, 42).seeds, t.seeds);
  const std::string report = testing_report(t, space, r, 2, false, false);
  EXPECT_EQ(report,
            "\n\n# Testing of elite configurations: 2 \n# Testing iteration configurations: FALSE \n"
            "# Testing configurations (in no particular order): 3 1\n"
            "  x\n3 3\n1 1\n"
            "# Testing results (column number is configuration ID in no particular order):\n"
            "    3  1\n1t 31 11\n2t 32 12\n"
            "# Finished testing\n");
}

}  // namespace
}  // namespace automode::race
