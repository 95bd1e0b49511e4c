#include "grammar/irace_parameters.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "grammar/codec.hpp"
#include "sim/error.hpp"

namespace automode::grammar {
namespace {

// The parameter lines of a parameter file, each with its runs of spaces collapsed to one.
std::vector<std::string> parameter_lines(const std::string& file) {
  std::vector<std::string> lines;
  std::istringstream in(file);
  for (std::string line; std::getline(in, line);) {
    if (line.empty() || line[0] == '#') continue;
    std::string collapsed;
    for (char c : line) {
      if (c == ' ' && !collapsed.empty() && collapsed.back() == ' ') continue;
      collapsed += c;
    }
    lines.push_back(collapsed);
  }
  return lines;
}

bool contains(const std::vector<std::string>& lines, const std::string& line) {
  return std::find(lines.begin(), lines.end(), line) != lines.end();
}

TEST(IraceParameters, CheckedInVanillaFileIsCurrent) {
  std::ifstream file(AUTOMODE_SOURCE_DIR "/grammar/vanilla.txt");
  ASSERT_TRUE(file) << "missing grammar/vanilla.txt";
  std::stringstream content;
  content << file.rdbuf();
  EXPECT_EQ(content.str(), irace_parameters(4, 4))
      << "regenerate grammar/vanilla.txt with `automode grammar --states 4 --transitions 4`";
}

TEST(IraceParameters, VanillaSpaceHas133Parameters) {
  // NumStates + 4 states x (S, RWM, ATT, REP, NumConnections + 4 transitions x
  // (N, C, P, B, W, BI, WI)).
  EXPECT_EQ(parameter_lines(irace_parameters(4, 4)).size(), 1u + 4u * (5u + 4u * 7u));
}

TEST(IraceParameters, VanillaLinesMatchTheReferenceGrammar) {
  const std::vector<std::string> lines = parameter_lines(irace_parameters(4, 4));
  for (const char* expected : {
           R"(NumStates "--nstates " i (1,4))",
           R"(S0 "--s0 " c (0,1,2,3,4,5) | as.numeric(NumStates) > 0)",
           R"(RWM0 "--rwm0 " i (1,100) | as.numeric(S0) == 0)",
           R"(ATT1 "--att1 " r (1,5) | as.numeric(S1) == 4)",
           R"(REP3 "--rep3 " r (1,5) | as.numeric(S3) == 5)",
           R"(NumConnections0 "--n0 " i (1,4) | as.numeric(NumStates) > 1)",
           R"(NumConnections1 "--n1 " i (1,4) | as.numeric(NumStates) > 1)",
           R"(NumConnections2 "--n2 " i (1,4) | as.numeric(NumStates) > 2)",
           R"(N0x0 "--n0x0 " i (0,"NumStates-2") | as.numeric(NumConnections0) > 0)",
           R"(C2x3 "--c2x3 " c (0,1,2,3,4,5) | as.numeric(NumConnections2) > 3)",
           R"(P0x0 "--p0x0 " r (0,1) | as.numeric(C0x0) %in% c(0,1,2,5))",
           R"(B1x2 "--p1x2 " i (0,10) | as.numeric(C1x2) == 3)",
           R"(W1x2 "--w1x2 " r (0,20) | as.numeric(C1x2) == 3)",
           R"(BI3x3 "--p3x3 " i (0,10) | as.numeric(C3x3) == 4)",
           R"(WI3x3 "--w3x3 " r (0,20) | as.numeric(C3x3) == 4)",
       }) {
    EXPECT_TRUE(contains(lines, expected)) << expected;
  }
  // File order: a state's behaviour parameters, then its transitions, as in a command line.
  EXPECT_EQ(lines[1].substr(0, 3), "S0 ");
  EXPECT_EQ(lines[5].substr(0, 16), "NumConnections0 ");
  EXPECT_EQ(lines.back().substr(0, 6), "WI3x3 ");
}

TEST(IraceParameters, SmallerSpaces) {
  // irace 3.5 rejects numeric parameters with equal bounds, so a count that can only be 1
  // is a fixed categorical.
  const std::vector<std::string> one = parameter_lines(irace_parameters(1, 4));
  EXPECT_EQ(one, (std::vector<std::string>{
                     R"(NumStates "--nstates " c (1))",
                     R"(S0 "--s0 " c (0,1,2,3,4,5) | as.numeric(NumStates) > 0)",
                     R"(RWM0 "--rwm0 " i (1,100) | as.numeric(S0) == 0)",
                     R"(ATT0 "--att0 " r (1,5) | as.numeric(S0) == 4)",
                     R"(REP0 "--rep0 " r (1,5) | as.numeric(S0) == 5)",
                 }));
  const std::vector<std::string> two = parameter_lines(irace_parameters(2, 1));
  EXPECT_EQ(two.size(), 1u + 2u * (5u + 7u));
  EXPECT_TRUE(contains(two, R"(NumStates "--nstates " i (1,2))"));
  EXPECT_TRUE(contains(two, R"(NumConnections1 "--n1 " c (1) | as.numeric(NumStates) > 1)"));
  EXPECT_FALSE(
      contains(two, R"(N0x1 "--n0x1 " i (0,"NumStates-2") | as.numeric(NumConnections0) > 1)"));
}

TEST(IraceParameters, RejectsSpacesTheStringCannotExpress) {
  EXPECT_THROW(irace_parameters(0, 4), Error);
  EXPECT_THROW(irace_parameters(5, 4), Error);
  EXPECT_THROW(irace_parameters(4, 0), Error);
  EXPECT_THROW(irace_parameters(4, 5), Error);
}

}  // namespace
}  // namespace automode::grammar
