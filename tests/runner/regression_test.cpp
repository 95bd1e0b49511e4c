// CI regression against fixed seeds: every row of tests/regression/scores.tsv (PFSM,
// mission, seed, exact score as printed) must be reproduced by the automode binary.
// Regenerate deliberately with scripts/update-regression, never from a test.
#include <gtest/gtest.h>

#include <fstream>
#include <set>
#include <sstream>

#include "grammar/codec.hpp"
#include "tests/support/cli.hpp"
#include "tests/support/scenes.hpp"

namespace automode::runner {
namespace {

struct Row {
  std::string mission, seed, score, pfsm;
};

std::vector<Row> rows() {
  std::ifstream in(testing::source_path("tests/regression/scores.tsv"));
  std::vector<Row> out;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#' || line.rfind("mission\t", 0) == 0) continue;
    std::istringstream f(line);
    Row r;
    std::getline(f, r.mission, '\t');
    std::getline(f, r.seed, '\t');
    std::getline(f, r.score, '\t');
    std::getline(f, r.pfsm);
    out.push_back(r);
  }
  return out;
}

TEST(Regression, FileCoversEveryModuleOnBothMissions) {
  // Read from the parsed PFSMs (a text search would match "x0 1 " inside "--n0x0 1 ...").
  const auto all = rows();
  ASSERT_GE(all.size(), 20u);
  for (const char* mission : {"aggregation", "foraging"}) {
    std::set<int> behaviours, conditions;
    for (const Row& r : all) {
      if (r.mission != mission) continue;
      for (const fsm::State& state : grammar::parse(std::string_view(r.pfsm)).states) {
        behaviours.insert(state.behaviour.id);
        for (const fsm::Transition& t : state.transitions) conditions.insert(t.condition.id);
      }
    }
    for (int id = 0; id < 6; ++id) {
      EXPECT_TRUE(behaviours.count(id)) << "behaviour " << id << " on " << mission;
      EXPECT_TRUE(conditions.count(id)) << "condition " << id << " on " << mission;
    }
  }
}

TEST(Regression, EveryRowReproducesExactly) {
  for (const Row& r : rows()) {
    std::vector<std::string> args = {"run", "--quiet", "--mission",
                                     testing::mission_path(r.mission), "--seed", r.seed,
                                     "--fsm-config"};
    for (const auto& w : testing::words(r.pfsm)) args.push_back(w);
    const auto out = testing::run_cli(args);
    EXPECT_EQ(out.status, 0) << out.err;
    EXPECT_EQ(out.out, r.score + "\n") << r.mission << " seed " << r.seed << ": " << r.pfsm;
  }
}

}  // namespace
}  // namespace automode::runner
