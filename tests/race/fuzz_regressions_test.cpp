// Inputs the fuzz targets of tests/fuzz found (docs/fuzzing.md, "From a crash to a test"):
// each must now get the parser's one-line RaceError instead of a crash or a foreign exception.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <string>

#include "race/error.hpp"
#include "race/expression.hpp"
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

// expression_fuzz: the parser, the evaluator and the tree's destructor recurse, so a deeply
// nested expression overflowed the stack (ASan: stack-overflow in Parser::parse_primary and
// Evaluator::eval). Nesting is now capped at 256 levels with a syntax error.
struct DepthCase {
  std::string text;
  int position;        // where the syntax error points; 0: accepted
  const char* value;   // the value when accepted (every variable is 1)
};

void PrintTo(const DepthCase& c, std::ostream* os) { *os << c.text.substr(0, 12) << "..."; }

std::string repeat(const std::string& s, int n) {
  std::string out;
  for (int i = 0; i < n; ++i) out += s;
  return out;
}

class ExpressionDepth : public ::testing::TestWithParam<DepthCase> {};

TEST_P(ExpressionDepth, IsCappedWithASyntaxError) {
  const DepthCase& c = GetParam();
  std::string result;
  try {
    const Expression e = Expression::parse(c.text);
    result = e.evaluate([](const std::string&) { return Value::number(1); }).to_string();
  } catch (const RaceError& e) {
    result = e.what();
  }
  if (c.position == 0) {
    EXPECT_EQ(result, c.value);
  } else {
    EXPECT_EQ(result, "syntax error in expression '" + c.text + "' at position " +
                          std::to_string(c.position) +
                          ": nested deeper than 256 levels of operators, parentheses and calls");
  }
}

INSTANTIATE_TEST_SUITE_P(
    FuzzRegressions, ExpressionDepth,
    ::testing::Values(DepthCase{repeat("(", 300) + "1" + repeat(")", 300), 86, ""},
                      DepthCase{repeat("-", 300) + "1", 255, ""},
                      DepthCase{repeat("!", 300) + "T", 256, ""},
                      DepthCase{"1" + repeat("+1", 300), 514, ""},
                      DepthCase{repeat("c(", 200) + "1" + repeat(")", 200), 171, ""},
                      DepthCase{"2" + repeat("^2", 300), 509, ""},
                      DepthCase{repeat("(", 80) + "x" + repeat(")", 80), 0, "1"},
                      DepthCase{"x" + repeat("+1", 250), 0, "251"},
                      DepthCase{repeat("-", 250) + "x", 0, "1"}));

}  // namespace
}  // namespace automode::race
