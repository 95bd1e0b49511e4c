// R expressions: every expected value comes from R itself (tests/data/r-expressions.R writes
// tests/data/r-expressions.tsv), plus syntax errors and name extraction.
#include "race/expression.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <map>
#include <string>
#include <vector>

#include "race/error.hpp"

namespace automode::race {
namespace {

struct Case {
  std::string expression, bindings, type, result;
};

std::vector<Case> read_cases() {
  std::ifstream in(std::string(AUTOMODE_SOURCE_DIR) + "/tests/data/r-expressions.tsv");
  std::vector<Case> cases;
  std::string line;
  std::getline(in, line);  // header
  while (std::getline(in, line)) {
    std::vector<std::string> f;
    std::size_t start = 0;
    while (true) {
      const std::size_t tab = line.find('\t', start);
      f.push_back(line.substr(start, tab == std::string::npos ? std::string::npos : tab - start));
      if (tab == std::string::npos) break;
      start = tab + 1;
    }
    if (f.size() == 4) cases.push_back({f[0], f[1], f[2], f[3]});
  }
  return cases;
}

std::string type_name(ValueType t) {
  switch (t) {
    case ValueType::kLogical:
      return "logical";
    case ValueType::kNumber:
      return "number";
    case ValueType::kString:
      return "string";
  }
  return "?";
}

// "x=1; s=\"a\"" -> variables bound to the value of each right-hand side.
std::map<std::string, Value> bind(const std::string& bindings) {
  std::map<std::string, Value> vars;
  std::size_t start = 0;
  while (start < bindings.size()) {
    std::size_t end = bindings.find(';', start);
    if (end == std::string::npos) end = bindings.size();
    const std::string b = bindings.substr(start, end - start);
    const std::size_t eq = b.find('=');
    std::string name = b.substr(0, eq);
    name.erase(0, name.find_first_not_of(' '));
    name.erase(name.find_last_not_of(' ') + 1);
    vars[name] = Expression::parse(b.substr(eq + 1)).evaluate([](const std::string&) -> Value {
      throw RaceError("no variables in bindings");
    });
    start = end + 1;
  }
  return vars;
}

TEST(Expression, MatchesRTable) {
  const std::vector<Case> cases = read_cases();
  ASSERT_GE(cases.size(), 40u);
  for (const Case& c : cases) {
    SCOPED_TRACE(c.expression + "  with  " + c.bindings);
    const auto vars = bind(c.bindings);
    const Resolver resolve = [&](const std::string& name) -> Value {
      const auto it = vars.find(name);
      if (it == vars.end()) throw RaceError("unknown name " + name);
      return it->second;
    };
    if (c.type == "error") {
      EXPECT_THROW(Expression::parse(c.expression).evaluate(resolve), RaceError);
      continue;
    }
    const Value v = Expression::parse(c.expression).evaluate(resolve);
    EXPECT_EQ(type_name(v.type()), c.type);
    EXPECT_EQ(v.to_string(), c.result);
  }
}

TEST(Expression, VariablesInOrderWithoutDuplicates) {
  const Expression e =
      Expression::parse("as.numeric(C0x0) %in% c(0,1,2,5) & (x > 1 | C0x0 == \"3\") & !T");
  EXPECT_EQ(e.variables(), (std::vector<std::string>{"C0x0", "x"}));
  EXPECT_EQ(Expression::parse("round(a, digits = 2) + max(b, na.rm = TRUE)").variables(),
            (std::vector<std::string>{"a", "b"}));
  EXPECT_EQ(Expression::parse("`weird name` + 1").variables(),
            (std::vector<std::string>{"weird name"}));
}

std::string syntax_error(const std::string& text) {
  try {
    Expression::parse(text);
  } catch (const RaceError& e) {
    return e.what();
  }
  return "no error";
}

TEST(Expression, SyntaxErrorsNameTextAndPosition) {
  EXPECT_EQ(syntax_error("a =="),
            "syntax error in expression 'a ==' at position 5: unexpected end of expression");
  EXPECT_EQ(syntax_error("(a == 1"),
            "syntax error in expression '(a == 1' at position 8: expected ')' but found end of "
            "expression");
  EXPECT_EQ(syntax_error("a == 1 == 2"),
            "syntax error in expression 'a == 1 == 2' at position 8: unexpected '==' "
            "(comparisons do not chain)");
  EXPECT_EQ(syntax_error("foo(a)"),
            "syntax error in expression 'foo(a)' at position 1: unknown function 'foo'");
  EXPECT_EQ(syntax_error("a $ b"),
            "syntax error in expression 'a $ b' at position 3: unexpected character '$'");
  EXPECT_EQ(syntax_error("\"abc"),
            "syntax error in expression '\"abc' at position 1: unterminated string");
  EXPECT_EQ(syntax_error("a %o% b"),
            "syntax error in expression 'a %o% b' at position 3: unsupported operator %o%");
  EXPECT_EQ(syntax_error(""), "syntax error in expression '' at position 1: empty expression");
  EXPECT_EQ(syntax_error("1 2"),
            "syntax error in expression '1 2' at position 3: unexpected number 2");
  EXPECT_EQ(syntax_error("x <- 1"),
            "syntax error in expression 'x <- 1' at position 3: assignment is not allowed");
  EXPECT_EQ(syntax_error("c(1,)"),
            "syntax error in expression 'c(1,)' at position 5: unexpected ')'");
}

TEST(Expression, EvaluationErrorsNameTheExpression) {
  const Resolver none = [](const std::string& n) -> Value { throw RaceError("unknown " + n); };
  try {
    Expression::parse("\"a\" + 1").evaluate(none);
    FAIL();
  } catch (const RaceError& e) {
    EXPECT_EQ(std::string(e.what()), "in expression '\"a\" + 1': non-numeric argument to '+'");
  }
  EXPECT_THROW(Expression::parse("x").evaluate(none), RaceError);
  EXPECT_THROW(Expression::parse("c(1,2) && TRUE").evaluate(none), RaceError);
  EXPECT_THROW(Expression::parse("floor(1, 2)").evaluate(none), RaceError);
}

TEST(Expression, IsTrueIsIraceRule) {
  const Resolver none = [](const std::string&) -> Value { return Value::na(); };
  EXPECT_TRUE(Expression::parse("1 < 2").evaluate(none).is_true());
  EXPECT_FALSE(Expression::parse("1 > 2").evaluate(none).is_true());
  EXPECT_FALSE(Expression::parse("NA > 2").evaluate(none).is_true());
  EXPECT_FALSE(Expression::parse("c()").evaluate(none).is_true());
  EXPECT_TRUE(Expression::parse("1").evaluate(none).is_true());
}

TEST(Expression, RFormatting) {
  EXPECT_EQ(r_as_character(1), "1");
  EXPECT_EQ(r_as_character(1.5), "1.5");
  EXPECT_EQ(r_as_character(1e6), "1e+06");
  EXPECT_EQ(r_as_character(-2.5e-7), "-2.5e-07");
  EXPECT_EQ(r_as_character(1e-300), "1e-300");
  EXPECT_EQ(r_format_fixed(1e-4), "0.0001");
  EXPECT_EQ(r_format_fixed(1e6), "1000000");
  EXPECT_EQ(r_format_fixed(2.0), "2");
  EXPECT_EQ(r_format_fixed(-3.25), "-3.25");
  EXPECT_EQ(r_format_fixed(1.0 / 3.0), "0.333333333333333");
  EXPECT_EQ(r_format_fixed(123456.7890123), "123456.7890123");
  EXPECT_EQ(r_round(0.15, 1), 0.1);
  EXPECT_EQ(r_round(1.23456, 4), 1.2346);
  EXPECT_EQ(r_round(0.00001, 4), 0.0);
  EXPECT_EQ(r_round(2.5, 0), 2.0);
  double x = 0;
  EXPECT_TRUE(r_parse_number(" 1e3 ", x));
  EXPECT_EQ(x, 1000);
  EXPECT_FALSE(r_parse_number("1e", x));
  EXPECT_TRUE(r_parse_number("nan", x));  // R's as.numeric("nan") is NaN (docs/numbers.md)
  EXPECT_TRUE(std::isnan(x));
  EXPECT_FALSE(r_parse_number("", x));
}

}  // namespace
}  // namespace automode::race
