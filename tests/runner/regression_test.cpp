// CI regression against fixed seeds: every row of tests/regression/scores.tsv (PFSM,
// mission, seed, exact score as printed) must be reproduced by the automode binary.
// Regenerate deliberately with scripts/update-regression, never from a test.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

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
  const auto all = rows();
  ASSERT_GE(all.size(), 20u);
  for (const char* mission : {"aggregation", "foraging"}) {
    for (int b = 0; b < 6; ++b) {
      bool found = false;
      for (const Row& r : all)
        found = found || (r.mission == mission &&
                          (" " + r.pfsm + " ").find("--s0 " + std::to_string(b) + " ") !=
                              std::string::npos) ||
                (r.mission == mission && r.pfsm.find("--s1 " + std::to_string(b) + " ") !=
                                             std::string::npos);
      EXPECT_TRUE(found) << "behaviour " << b << " on " << mission;
    }
    for (int c = 0; c < 6; ++c) {
      bool found = false;
      for (const Row& r : all)
        found = found || (r.mission == mission &&
                          r.pfsm.find("x0 " + std::to_string(c) + " ") != std::string::npos);
      EXPECT_TRUE(found) << "condition " << c << " on " << mission;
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
