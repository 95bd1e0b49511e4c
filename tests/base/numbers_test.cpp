#include "base/numbers.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

namespace automode::base {
namespace {

// A value as R's sprintf("%.17g") prints it, or "not a number".
std::string shown(std::optional<double> v) {
  if (!v) return "not a number";
  if (std::isnan(*v)) return "NaN";
  if (std::isinf(*v)) return *v > 0 ? "Inf" : "-Inf";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.17g", *v);
  return buf;
}

struct RRow {
  std::string text, parse, as_numeric;
};

// tests/data/numbers/r-grammar.tsv: what R itself printed (tests/data/numbers/r-grammar.R).
std::vector<RRow> r_rows() {
  std::ifstream in(AUTOMODE_SOURCE_DIR "/tests/data/numbers/r-grammar.tsv");
  std::vector<RRow> rows;
  std::string line;
  std::getline(in, line);  // header
  while (std::getline(in, line)) {
    std::istringstream fields(line);
    RRow row;
    std::getline(fields, row.text, '\t');
    std::getline(fields, row.parse, '\t');
    std::getline(fields, row.as_numeric, '\t');
    rows.push_back(row);
  }
  return rows;
}

TEST(RGrammar, EveryRowAsRReadsIt) {
  const auto rows = r_rows();
  ASSERT_EQ(rows.size(), 33u);
  for (const auto& row : rows) {
    EXPECT_EQ(shown(parse_r_number(row.text)), row.parse) << quoted(row.text);
    EXPECT_EQ(shown(parse_r_as_numeric(row.text)), row.as_numeric) << quoted(row.text);
  }
}

TEST(RGrammar, NegativeZeroKeepsItsSign) { EXPECT_TRUE(std::signbit(*parse_r_number("-0"))); }

// Ours, for the rows of docs/numbers.md: the real it reads (nullopt: refused) and whether it
// is an integer.
struct OursRow {
  std::string text;
  std::optional<double> real;
  bool integer;
  std::string real_error;  // parse_real(text, kOurs, -1e300, 1e300, "x")
};

TEST(OurGrammar, TheTableOfDocsNumbers) {
  const std::vector<OursRow> rows = {
      {"0.5", 0.5, false, ""},
      {".5", std::nullopt, false, "x: \".5\" is not a number"},
      {"1.", std::nullopt, false, "x: \"1.\" is not a number"},
      {"-0", 0.0, false, ""},
      {"01", std::nullopt, false, "x: \"01\" is not a number"},
      {"0x10", std::nullopt, false, "x: \"0x10\" is not a number"},
      {"1e3", 1000.0, false, ""},
      {"1e-04", 0.0001, false, ""},
      {"Inf", std::nullopt, false, "x: \"Inf\" is not a number"},
      {"-Inf", std::nullopt, false, "x: \"-Inf\" is not a number"},
      {"NaN", std::nullopt, false, "x: \"NaN\" is not a number"},
      {"1e309", std::nullopt, false, "x: 1e309 out of range [-1e+300, 1e+300]"},
      {"", std::nullopt, false, "x: \"\" is not a number"},
      {"+1", std::nullopt, false, "x: \"+1\" is not a number"},
      // and a few more
      {"0", 0.0, true, ""},
      {"7", 7.0, true, ""},
      {"-12", -12.0, true, ""},
      {"0.0001", 0.0001, false, ""},
      {"0.00001", 0.00001, false, ""},
      {"1e+05", 100000.0, false, ""},
      {"100000", 100000.0, true, ""},
      {"-0.5", -0.5, false, ""},
      {"1E3", 1000.0, false, ""},
      {"1e", std::nullopt, false, "x: \"1e\" is not a number"},
      {"00", std::nullopt, false, "x: \"00\" is not a number"},
      {"1.5.2", std::nullopt, false, "x: \"1.5.2\" is not a number"},
      {" 1", std::nullopt, false, "x: \" 1\" is not a number"},
      {"--1", std::nullopt, false, "x: \"--1\" is not a number"},
  };
  for (const auto& row : rows) {
    const auto real = parse_real(row.text, Grammar::kOurs, -1e300, 1e300, "x");
    EXPECT_EQ(real.error, row.real_error) << quoted(row.text);
    if (row.real) {
      EXPECT_EQ(real.value, *row.real) << quoted(row.text);
      if (real.value == 0.0) {
        EXPECT_FALSE(std::signbit(real.value)) << quoted(row.text);
      }
    }
    EXPECT_EQ(is_our_real(row.text), row.real.has_value() || row.text == "1e309")
        << quoted(row.text);
    EXPECT_EQ(is_our_integer(row.text, true), row.integer) << quoted(row.text);
  }
}

TEST(OurGrammar, IntegersWithAndWithoutSign) {
  struct Case {
    std::string text;
    bool negative_allowed;
    std::string error;
    std::int64_t value;
  };
  const std::vector<Case> cases = {
      {"5", false, "", 5},
      {"0", false, "", 0},
      {"4294967295", false, "", 4294967295},
      {"4294967296", false, "--seed: 4294967296 out of range [0, 4294967295]", 0},
      {"99999999999999999999", false, "--seed: 99999999999999999999 out of range [0, 4294967295]",
       0},
      {"-1", false, "--seed: \"-1\" is not an integer", 0},
      {"-1", true, "--seed: -1 out of range [0, 4294967295]", 0},
      {"-0", true, "--seed: \"-0\" is not an integer", 0},
      {"+1", false, "--seed: \"+1\" is not an integer", 0},
      {"01", false, "--seed: \"01\" is not an integer", 0},
      {"1e3", false, "--seed: \"1e3\" is not an integer", 0},
      {"1.0", false, "--seed: \"1.0\" is not an integer", 0},
      {"", false, "--seed: \"\" is not an integer", 0},
      {"1\n", false, "--seed: \"1\\n\" is not an integer", 0},
      {"\x01\t\r\"\\", false, "--seed: \"\\x01\\t\\r\\\"\\\\\" is not an integer", 0},
  };
  for (const auto& c : cases) {
    const auto r =
        parse_integer(c.text, Grammar::kOurs, 0, 4294967295, "--seed", c.negative_allowed);
    EXPECT_EQ(r.error, c.error) << quoted(c.text);
    if (c.error.empty()) {
      EXPECT_EQ(r.value, c.value) << quoted(c.text);
    }
  }
}

TEST(RGrammar, IntegersAsRReadsThem) {
  struct Case {
    std::string text;
    std::string error;
    std::int64_t value;
  };
  const std::vector<Case> cases = {
      {"0x10", "", 16},
      {"1e3", "", 1000},
      {"01", "", 1},
      {"16.", "", 16},
      {"-0", "", 0},
      {"+7", "", 7},
      {"1.5", "seed: \"1.5\" is not an integer", 0},
      {"1e18", "seed: 1e18 out of range [0, 2147483647]", 0},
      {"1e309", "seed: 1e309 out of range [0, 2147483647]", 0},
      {"-1", "seed: -1 out of range [0, 2147483647]", 0},
      {"Inf", "seed: Inf out of range [0, 2147483647]", 0},
      {"NaN", "seed: \"NaN\" is not an integer", 0},
      {"NA", "seed: \"NA\" is not an integer", 0},
      {"", "seed: \"\" is not an integer", 0},
  };
  for (const auto& c : cases) {
    const auto r = parse_integer(c.text, Grammar::kR, 0, 2147483647, "seed");
    EXPECT_EQ(r.error, c.error) << quoted(c.text);
    if (c.error.empty()) {
      EXPECT_EQ(r.value, c.value) << quoted(c.text);
    }
  }
}

TEST(RGrammar, RealsAsRReadsThem) {
  struct Case {
    std::string text;
    std::string error;
    double value;
  };
  const std::vector<Case> cases = {
      {".5", "", 0.5},
      {"1.", "", 1.0},
      {"0x10", "", 16.0},
      {"1e-04", "", 0.0001},
      {"Inf", "t: \"Inf\" is not a finite number", 0},
      {"-Inf", "t: \"-Inf\" is not a finite number", 0},
      {"NaN", "t: \"NaN\" is not a finite number", 0},
      {"1e309", "t: 1e309 out of range [0, Inf]", 0},
      {"-0.5", "t: -0.5 out of range [0, Inf]", 0},
      {"x", "t: \"x\" is not a number", 0},
  };
  for (const auto& c : cases) {
    const auto r =
        parse_real(c.text, Grammar::kR, 0.0, std::numeric_limits<double>::infinity(), "t");
    EXPECT_EQ(r.error, c.error) << quoted(c.text);
    if (c.error.empty()) {
      EXPECT_EQ(r.value, c.value) << quoted(c.text);
    }
  }
}

TEST(Quoted, EscapesWhatWouldBreakTheLine) {
  EXPECT_EQ(quoted(""), "\"\"");
  EXPECT_EQ(quoted("a b"), "\"a b\"");
  EXPECT_EQ(quoted("a\nb"), "\"a\\nb\"");
  EXPECT_EQ(quoted("\r\t"), "\"\\r\\t\"");
  EXPECT_EQ(quoted("\x01\x7f"), "\"\\x01\\x7f\"");
  EXPECT_EQ(quoted("\"\\"), "\"\\\"\\\\\"");
}

TEST(Shortest, ReadsBackAndStaysShort) {
  EXPECT_EQ(shortest(0.05), "0.05");
  EXPECT_EQ(shortest(-1e-9), "-1e-09");
  EXPECT_EQ(shortest(1e300), "1e+300");
  EXPECT_EQ(shortest(250.0), "250");
  EXPECT_EQ(shortest(0.1 + 0.2), "0.30000000000000004");
  EXPECT_EQ(shortest(-0.0), "0");
}

TEST(OneLine, EscapesControlCharactersOnly) {
  EXPECT_EQ(one_line("no\nsuch: \"x\"\t\\ \r\x01\x7f."), "no\\nsuch: \"x\"\\t\\ \\r\\x01\\x7f.");
  EXPECT_EQ(one_line("caf\xc3\xa9"), "caf\xc3\xa9");  // UTF-8 stays as it is
}

}  // namespace
}  // namespace automode::base
