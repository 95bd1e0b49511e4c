// Output for people (runner/console.hpp, runner/numbers.hpp): numbers at 4 significant digits
// on stderr; on a terminal the race's progress is one line rewritten in place with a budget
// bar, and without one it is one line per race step.
#include "runner/console.hpp"

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "runner/numbers.hpp"
#include "tests/support/cli.hpp"
#include "tests/support/text.hpp"

namespace automode::runner {
namespace {

using testing::run_cli;
using testing::run_program;

TEST(HumanNumber, FourSignificantDigits) {
  const std::vector<std::pair<double, std::string>> cases = {
      {0.525, "0.525"},
      {0.23333333, "0.2333"},
      {-0.48750000000000004, "-0.4875"},
      {-21.0, "-21"},
      {1.0, "1"},
      {123.456, "123.5"},
      {9999.0, "9999"},
      {9999.5, "10000"},
      {12345.6, "12346"},
      {-123456.0, "-123456"},
      {1.5e-5, "1.5e-05"},
      {0.0, "0"},
      {-0.0, "0"},
      {1e300, "1e+300"},
  };
  for (const auto& [v, text] : cases) EXPECT_EQ(human_number(v), text) << v;
  EXPECT_EQ(human_number(-9999.5), "-10000");
  EXPECT_EQ(human_number(1.0 / 0.0), "Inf");
  EXPECT_EQ(human_number(-1.0 / 0.0), "-Inf");
  EXPECT_EQ(human_number(0.0 / 0.0), "NaN");
  // Machines keep every digit.
  EXPECT_EQ(format_number(-0.48750000000000004), "-0.48750000000000004");
}

TEST(ConsoleBar, FillsInProportionToTheBudgetUsed) {
  EXPECT_EQ(Console::bar(0, 100, 10), "[..........]");
  EXPECT_EQ(Console::bar(50, 100, 10), "[#####.....]");
  EXPECT_EQ(Console::bar(100, 100, 10), "[##########]");
  EXPECT_EQ(Console::bar(200, 100, 4), "[####]");
  EXPECT_EQ(Console::bar(5, 0, 4), "[....]");
}

const std::string kSynthetic = std::string(AUTOMODE_SOURCE_DIR) + "/tests/data/race/synthetic";

std::vector<std::string> race_args() {
  return {"race",
          "--scenario",
          kSynthetic + "/scenario.txt",
          "--max-experiments",
          "200",
          "--seed",
          "3",
          "--parallel",
          "1"};
}

std::size_t count(const std::string& text, const std::string& part) {
  std::size_t n = 0;
  for (std::size_t at = text.find(part); at != std::string::npos; at = text.find(part, at + 1)) ++n;
  return n;
}

TEST(ConsoleCli, WithoutATerminalEveryRaceStepIsALine) {
  const auto r = run_cli(race_args());
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.err.find('\r'), std::string::npos);
  EXPECT_EQ(r.err.find("\x1b["), std::string::npos);
  std::size_t steps = 0;
  for (const std::string& line : testing::lines_of(r.err)) {
    if (line.rfind("iteration ", 0) != 0 || line.find(" step ") == std::string::npos) continue;
    ++steps;
    EXPECT_EQ(line.find("[#"), std::string::npos) << line;  // no bar in logs
  }
  EXPECT_GT(steps, 3u) << r.err;
  // The elites' means for people, at 4 significant digits at most.
  const std::size_t at = r.err.find("# elite ");
  ASSERT_NE(at, std::string::npos) << r.err;
  const std::string line = r.err.substr(at, r.err.find('\n', at) - at);
  const std::string mean = line.substr(line.find("mean cost ") + 10);
  std::size_t digits = 0;
  for (char c : mean.substr(0, mean.find(' '))) digits += c >= '0' && c <= '9';
  EXPECT_LE(digits, 5u) << line;  // "0.xxxx": a leading zero and 4 significant digits
}

// `script` (util-linux, in every Debian) runs the race on a pseudo-terminal.
TEST(ConsoleCli, OnATerminalTheProgressLineIsRewrittenInPlace) {
  std::string command;
  for (const std::string& a : race_args()) command += " '" + a + "'";
  const auto r = run_program(
      "/usr/bin/script", {"-q", "-e", "-c", std::string(AUTOMODE_BINARY) + command, "/dev/null"},
      {.cwd = testing::fresh_cwd(), .env = {{"TERM", "xterm"}}, .merge_stderr = false});
  ASSERT_EQ(r.status, 0) << r.out << r.err;
  // Each step returns to the start of the line and erases it: many rewrites, each with the bar.
  const std::size_t rewrites = count(r.out, "\r\x1b[K");
  EXPECT_GT(rewrites, 3u) << r.out;
  EXPECT_GT(count(r.out, "] iteration "), 3u) << r.out;
  EXPECT_NE(r.out.find("[#"), std::string::npos) << r.out;
  // The progress updates are not lines of their own: fewer line breaks in the whole output
  // than updates (one line per step would give at least one per update).
  EXPECT_LT(count(r.out, "\n"), rewrites) << r.out;
  // The final sections still reach the terminal.
  EXPECT_NE(r.out.find("# Best configurations as commandlines"), std::string::npos) << r.out;
}

}  // namespace
}  // namespace automode::runner
