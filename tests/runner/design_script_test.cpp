// scripts/design, the README's main job, end to end on a small budget with the built binary
// (--bin: no set-up, no build): the race, the best PFSM, its assessment, its drawing, its run
// as a web page, the journal and the experiments table.
#include <gtest/gtest.h>

#include <string>

#include "tests/support/cli.hpp"
#include "tests/support/temp_dir.hpp"
#include "tests/support/text.hpp"

namespace automode::runner {
namespace {

using testing::read_all;

TEST(DesignScript, LeavesTheBestPfsmItsDrawingAndItsPage) {
  const testing::TempDir dir("design");
  const std::string out = dir.file("design");
  const auto r = testing::run_program(std::string(AUTOMODE_SOURCE_DIR) + "/scripts/design",
                                      {"--budget", "300", "--seed", "2", "--parallel", "2", "--out",
                                       out, "--bin", AUTOMODE_BINARY});
  ASSERT_EQ(r.status, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("best PFSM: --nstates "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("open " + out + "/best.html"), std::string::npos) << r.out;

  const std::string best = read_all(out + "/best.txt");
  EXPECT_EQ(best.rfind("--nstates ", 0), 0u) << best;
  EXPECT_EQ(testing::lines_of(read_all(out + "/assessment.txt")).size(), 30u);
  EXPECT_EQ(read_all(out + "/best.dot").rfind("digraph pfsm", 0), 0u);
  const std::string svg = read_all(out + "/best.svg");
  EXPECT_NE(svg.find("<svg"), std::string::npos) << svg.substr(0, 200);
  EXPECT_NE(svg.find("class=\"node\""), std::string::npos);
  const std::string page = read_all(out + "/best.html");
  EXPECT_NE(page.find("automodeViewer"), std::string::npos);
  EXPECT_EQ(page.find("/*AUTOMODE_TRACE*/"), std::string::npos);
  // The page plays the best PFSM itself.
  EXPECT_NE(page.find(best.substr(0, best.find('\n')).substr(0, 20)), std::string::npos);

  // The journal and its table hold the same experiments.
  std::size_t journaled = 0;
  for (const std::string& line : testing::lines_of(read_all(out + "/race.jsonl")))
    journaled += line.find("\"type\":\"experiment\"") != std::string::npos;
  const auto rows = testing::lines_of(read_all(out + "/race.experiments.csv"));
  ASSERT_FALSE(rows.empty());
  EXPECT_EQ(rows.size() - 1, journaled);
  EXPECT_GT(journaled, 0u);
}

TEST(DesignScript, RefusesABadBinary) {
  const auto r = testing::run_program(std::string(AUTOMODE_SOURCE_DIR) + "/scripts/design",
                                      {"--bin", "/nonexistent/automode"});
  EXPECT_TRUE(
      testing::is_one_line_error(r, "design: --bin /nonexistent/automode: not an executable"));
}

}  // namespace
}  // namespace automode::runner
