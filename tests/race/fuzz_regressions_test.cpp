// Inputs the fuzz targets of tests/fuzz found (docs/fuzzing.md, "From a crash to a test"):
// each must now get the parser's one-line RaceError instead of a crash or a foreign exception.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <string>

#include "race/error.hpp"
#include "race/journal.hpp"

namespace automode::race {
namespace {

std::string parse_journal_error(const std::string& text) {
  try {
    parse_journal(text, "f.jsonl");
  } catch (const RaceError& e) {
    return e.what();
  } catch (const std::exception& e) {
    return std::string("not a RaceError: ") + e.what();
  }
  return "(accepted)";
}

// journal_fuzz: a number beyond double in a journal line escaped parse_journal as
// nlohmann::json's out_of_range (number overflow), which the runner does not catch.
TEST(FuzzRegressions, JournalCrashInputGetsOneLineError) {
  const std::string path = std::string(AUTOMODE_SOURCE_DIR) +
                           "/tests/fuzz/crashes/journal/crash-007ace0fdfbc22439222b5b368d577b4c36cfa1f";
  std::ifstream in(path, std::ios::binary);
  ASSERT_TRUE(in) << path;
  std::stringstream text;
  text << in.rdbuf();
  EXPECT_EQ(parse_journal_error(text.str()),
            "f.jsonl:3: malformed journal line (not JSON: [json.exception.out_of_range.406] "
            "number overflow parsing '94481e400')");
}

struct OverflowCase {
  const char* line;
  const char* number;
};

void PrintTo(const OverflowCase& c, std::ostream* os) { *os << c.line; }

class JournalNumberOverflow : public ::testing::TestWithParam<OverflowCase> {};

TEST_P(JournalNumberOverflow, IsAMalformedLineNamingTheNumber) {
  // A blank first line: the line number counts it, the parser skips it.
  const std::string text = std::string("\n") + GetParam().line + "\n";
  EXPECT_EQ(parse_journal_error(text),
            std::string("f.jsonl:2: malformed journal line (not JSON: "
                        "[json.exception.out_of_range.406] number overflow parsing '") +
                GetParam().number + "')");
}

INSTANTIATE_TEST_SUITE_P(
    FuzzRegressions, JournalNumberOverflow,
    ::testing::Values(
        OverflowCase{R"({"type":"experiment","seed":94481e400})", "94481e400"},
        OverflowCase{R"({"type":"experiment","cost":1e400})", "1e400"},
        OverflowCase{R"({"type":"experiment","cost":-1e400})", "-1e400"},
        OverflowCase{R"({"type":"experiment","time":1E999})", "1E999"},
        OverflowCase{R"({"type":"iteration","elites":[1,2e308]})", "2e308"},
        OverflowCase{R"({"type":"iteration","elite_means":[0.5, 18e307]})", "18e307"}));

}  // namespace
}  // namespace automode::race
