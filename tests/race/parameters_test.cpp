// irace 3.5 parameter files, forbidden files and configurations files (docs/race.md, "Parameter
// files").
#include "race/parameters.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "race/error.hpp"
#include "tests/support/temp_dir.hpp"

namespace automode::race {
namespace {

namespace fs = std::filesystem;

const std::string kSource = AUTOMODE_SOURCE_DIR;

// Writes `text` to a fresh file in a per-test temporary directory and returns its path.
std::string write_temp(const std::string& name, const std::string& text) {
  const fs::path path = fs::path(testing::test_dir().path()) / name;
  std::ofstream(path) << text;
  return path.string();
}

std::string error_of(const std::string& text, int digits = 4) {
  try {
    parse_parameters(text, "p.txt", digits);
  } catch (const RaceError& e) {
    return e.what();
  }
  return "no error";
}

// irace's buildCommandLine starts its string with one space.
std::string without_leading_space(const std::string& line) {
  return !line.empty() && line[0] == ' ' ? line.substr(1) : line;
}

std::vector<std::string> read_lines(const std::string& path) {
  std::ifstream in(path);
  std::vector<std::string> lines;
  std::string line;
  while (std::getline(in, line)) lines.push_back(line);
  return lines;
}

TEST(ParameterReader, EveryTypeAndDomainForm) {
  const std::string path = write_temp("params.txt", R"P(# a comment line
algo   "--algo "  c (acs, "very low", as , mmas )  # trailing comment
level  "--level=" o ("low", medium, high)
ants   "--ants "  i (5, 100)
alpha  "--alpha " r (0.00001, 1.23456)
rho    "--rho "   r,log (0.01, 1)
q0     ""         i,log (1, 1000) | algo == "acs"

fixed  "--fixed " c (fsm-config)
beta   "--beta "  i (1, "min(ants, 10)")
gamma  "-g"       r (alpha, alpha + 10)
delta  "-d"       r ("alpha", "2 * alpha + 1") | as.numeric(ants) > 10 & algo %in% c("acs", "mmas ")
)P");
  const ParameterSpace s = read_parameters(path);
  ASSERT_EQ(s.size(), 10u);
  EXPECT_EQ(s.dimension(), 9u);
  EXPECT_EQ(s.source(), path);
  const Parameter& algo = s[0];
  EXPECT_EQ(algo.name, "algo");
  EXPECT_EQ(algo.label, "--algo ");
  EXPECT_EQ(algo.type, ParameterType::kCategorical);
  // Unquoted values keep trailing spaces except the last one (irace's quirk, measured).
  EXPECT_EQ(algo.values, (std::vector<std::string>{"acs", "very low", "as ", "mmas"}));
  EXPECT_EQ(algo.line, 2);
  EXPECT_FALSE(algo.condition);
  EXPECT_EQ(s[1].type, ParameterType::kOrdinal);
  EXPECT_EQ(s[1].values, (std::vector<std::string>{"low", "medium", "high"}));
  EXPECT_EQ(s[2].type, ParameterType::kInteger);
  EXPECT_EQ(s[2].lower.value, 5);
  EXPECT_EQ(s[2].upper.value, 100);
  // Real bounds rounded to digits at read time (measured: (0.00001, 1.23456) -> (0, 1.2346)).
  EXPECT_EQ(s[3].lower.value, 0.0);
  EXPECT_EQ(s[3].upper.value, 1.2346);
  EXPECT_TRUE(s[4].log);
  EXPECT_EQ(s[4].type, ParameterType::kReal);
  EXPECT_TRUE(s[5].log);
  EXPECT_EQ(s[5].type, ParameterType::kInteger);
  EXPECT_EQ(s[5].label, "");
  ASSERT_TRUE(s[5].condition);
  EXPECT_EQ(s[5].condition->text(), "algo == \"acs\"");
  EXPECT_EQ(s[5].line, 7);
  EXPECT_TRUE(s[6].fixed);
  EXPECT_EQ(s[6].values, std::vector<std::string>{"fsm-config"});
  EXPECT_EQ(s[6].line, 9);
  // Dependent domains, quoted and unquoted, with nested commas.
  EXPECT_FALSE(s[7].lower.is_expression());
  ASSERT_TRUE(s[7].upper.is_expression());
  EXPECT_EQ(s[7].upper.expression->text(), "min(ants, 10)");
  EXPECT_TRUE(s[7].is_dependent());
  EXPECT_EQ(s[8].lower.expression->text(), "alpha");
  EXPECT_EQ(s[8].upper.expression->text(), "alpha + 10");
  EXPECT_EQ(s[9].lower.expression->text(), "alpha");
  EXPECT_EQ(s[9].upper.expression->text(), "2 * alpha + 1");
  EXPECT_EQ(s[9].depends, (std::vector<std::size_t>{2, 0, 3}));
  // Hierarchy: level 1 in file order, then level 2 in file order.
  EXPECT_EQ(s[5].level, 2);
  EXPECT_EQ(s[9].level, 2);
  EXPECT_EQ(s.hierarchy(), (std::vector<std::size_t>{0, 1, 2, 3, 4, 6, 5, 7, 8, 9}));
  EXPECT_EQ(s.find("gamma"), std::optional<std::size_t>(8));
  EXPECT_FALSE(s.find("nope"));
}

TEST(ParameterReader, HierarchyLevelsFollowChains) {
  const ParameterSpace s = parse_parameters(R"(
c "-c" c (x, y) | b == "1"
b "-b" c (0, 1) | a > 1
a "-a" i (0, 3)
d "-d" i (0, "a")
)",
                                            "p.txt");
  EXPECT_EQ(s[0].level, 3);
  EXPECT_EQ(s[1].level, 2);
  EXPECT_EQ(s[2].level, 1);
  EXPECT_EQ(s[3].level, 2);
  EXPECT_EQ(s.hierarchy(), (std::vector<std::size_t>{2, 1, 3, 0}));
}

TEST(ParameterReader, DigitsRoundRealBounds) {
  const ParameterSpace s = parse_parameters("x \"-x\" r (0.123456, 0.98765)\n", "p.txt", 2);
  EXPECT_EQ(s[0].lower.value, 0.12);
  EXPECT_EQ(s[0].upper.value, 0.99);
  EXPECT_EQ(s.digits(), 2);
}

TEST(ParameterReader, VanillaGrammar) {
  const std::string path = kSource + "/grammar/vanilla.txt";
  const ParameterSpace s = read_parameters(path);
  ASSERT_EQ(s.size(), 133u);
  EXPECT_EQ(s.dimension(), 133u);
  // Count what the file says: lines with a condition, lines with a dependent domain.
  std::size_t bars = 0, dependent_lines = 0;
  for (const std::string& line : read_lines(path)) {
    const std::string code = line.substr(0, line.find('#'));
    if (code.find('|') != std::string::npos) ++bars;
    if (code.find("\"NumStates-2\"") != std::string::npos) ++dependent_lines;
  }
  const auto conditions = static_cast<std::size_t>(
      std::count_if(s.parameters().begin(), s.parameters().end(),
                    [](const Parameter& p) { return p.condition.has_value(); }));
  const auto dependent =
      static_cast<std::size_t>(std::count_if(s.parameters().begin(), s.parameters().end(),
                                             [](const Parameter& p) { return p.is_dependent(); }));
  EXPECT_EQ(conditions, bars);
  EXPECT_EQ(conditions, 132u);
  EXPECT_EQ(dependent, dependent_lines);
  EXPECT_EQ(dependent, 16u);

  const std::size_t nstates = *s.find("NumStates");
  const std::size_t n0 = *s.find("NumConnections0");
  const std::size_t n0x0 = *s.find("N0x0");
  EXPECT_EQ(s.hierarchy().front(), nstates);
  EXPECT_EQ(s[nstates].level, 1);
  EXPECT_EQ(s[n0].level, 2);
  EXPECT_EQ(s[n0x0].level, 3);
  EXPECT_EQ(s[n0x0].upper.expression->text(), "NumStates-2");
  EXPECT_EQ(s[*s.find("P0x0")].level, 4);  // NumStates -> NumConnections0 -> C0x0 -> P0x0
  // Every level as irace computes it.
  const auto levels = read_lines(kSource + "/tests/data/race/vanilla-hierarchy.txt");
  ASSERT_EQ(levels.size(), s.size());
  for (std::size_t p = 0; p < s.size(); ++p) {
    EXPECT_EQ(levels[p], s[p].name + " " + std::to_string(s[p].level));
  }

  // Conditions and dependent domains on a partial configuration.
  Configuration c = s.empty_configuration();
  c[nstates] = Scalar{false, 3, {}};
  EXPECT_TRUE(s.is_active(c, n0));
  EXPECT_FALSE(s.is_active(c, n0x0));  // NumConnections0 is NA
  EXPECT_TRUE(s.domain(c, n0x0).na);
  c[n0] = Scalar{false, 2, {}};
  EXPECT_TRUE(s.is_active(c, n0x0));
  const Domain d = s.domain(c, n0x0);
  EXPECT_FALSE(d.na);
  EXPECT_EQ(d.lower, 0);
  EXPECT_EQ(d.upper, 1);
  EXPECT_FALSE(s.is_active(c, *s.find("N0x2")));
  const std::size_t c0x0 = *s.find("C0x0");
  const std::size_t p0x0 = *s.find("P0x0");
  c[c0x0] = Scalar{false, 0, "5"};
  EXPECT_TRUE(s.is_active(c, p0x0));
  EXPECT_FALSE(s.is_active(c, *s.find("B0x0")));
  c[c0x0] = Scalar{false, 0, "3"};
  EXPECT_FALSE(s.is_active(c, p0x0));
  EXPECT_TRUE(s.is_active(c, *s.find("B0x0")));
  const Domain fixed_domain = s.domain(c, *s.find("W0x0"));
  EXPECT_EQ(fixed_domain.lower, 0);
  EXPECT_EQ(fixed_domain.upper, 20);
}

TEST(ParameterReader, IntegerDependentBoundsAreTruncated) {
  const ParameterSpace s =
      parse_parameters("a \"-a\" r (0, 10)\nb \"-b\" i (0, \"a / 2\")\n", "p.txt");
  Configuration c = s.empty_configuration();
  c[0] = Scalar{false, 7.9, {}};
  EXPECT_EQ(s.domain(c, 1).upper, 3);
  c[0] = Scalar{false, 1.0, {}};
  EXPECT_EQ(s.domain(c, 1).upper, 0);
}

TEST(ParameterReader, CommandLinesMatchIraceOnVanilla) {
  const ParameterSpace s = read_parameters(kSource + "/grammar/vanilla.txt");
  const ConfigurationsFile f =
      read_configurations(kSource + "/tests/data/race/vanilla-configurations.txt", s);
  const std::vector<std::string> expected =
      read_lines(kSource + "/tests/data/race/vanilla-command-lines.txt");
  ASSERT_EQ(f.configurations.size(), 20u);
  ASSERT_EQ(expected.size(), 20u);
  EXPECT_TRUE(f.forbidden.empty());
  for (std::size_t k = 0; k < expected.size(); ++k) {
    EXPECT_EQ(s.command_line(f.configurations[k]), without_leading_space(expected[k]))
        << "row " << k + 1;
  }
}

TEST(ParameterReader, CommandLineNumberFormattingMatchesIrace) {
  const ParameterSpace s = read_parameters(kSource + "/tests/data/race/format-parameters.txt");
  const ConfigurationsFile f =
      read_configurations(kSource + "/tests/data/race/format-configurations.txt", s);
  const std::vector<std::string> expected =
      read_lines(kSource + "/tests/data/race/format-command-lines.txt");
  ASSERT_EQ(f.configurations.size(), expected.size());
  for (std::size_t k = 0; k < expected.size(); ++k) {
    EXPECT_EQ(s.command_line(f.configurations[k]), without_leading_space(expected[k]))
        << "row " << k + 1;
  }
  EXPECT_EQ(s.format_value(f.configurations[2], 4), "NA");
}

struct BadFile {
  const char* text;
  const char* message;
};

TEST(ParameterReader, MalformedFilesGiveFileLineAndProblem) {
  const BadFile cases[] = {
      {"a \"--a \" r (1, 1)\n",
       "p.txt:1: lower bound must be smaller than upper bound in numeric range (1, 1) for "
       "parameter 'a' (after rounding to 4 digits: 1, 1)"},
      {"a \"--a \" r (0.00001, 0.00002)\n",
       "p.txt:1: lower bound must be smaller than upper bound in numeric range (0.00001, 0.00002) "
       "for parameter 'a' (after rounding to 4 digits: 0, 0)"},
      {"\n\na \"--a \" c (x, x)\n", "p.txt:3: duplicated values (\"x\") for parameter 'a'"},
      {"a \"--a \" i (1.5, 3)\n",
       "p.txt:1: for parameter type 'i' values must be integers (1.5, 3) for parameter 'a'"},
      {"a \"--a \" i (3, 1)\n",
       "p.txt:1: lower bound must be smaller than upper bound in numeric range (3, 1) for "
       "parameter 'a'"},
      {"a \"--a \" i,log (0, 3)\n",
       "p.txt:1: the domain (0, 3) of parameter 'a' of type 'log' must be positive (it cannot "
       "contain zero)"},
      {"a \"--a \" c (x) | b == 1\nb \"--b\" i (1,3) | a == \"x\"\n",
       "p.txt:1: a cycle in the conditions and/or dependent domains involves parameter 'a'"},
      {"a \"--a \" c (x) | zz == 1\n",
       "p.txt:1: parameter 'a' depends on 'zz', which is not defined"},
      {"a --a c (x)\n", "p.txt:1: parameter switch must be a double-quoted string, at: --a c (x)"},
      {"a \"--a #x\" c (x,y)\n",
       "p.txt:1: parameter switch must be a double-quoted string (missing closing quote; note "
       "that '#' starts a comment even inside quotes), at: \"--a"},
      {"a \"--a\" q (x)\n",
       "p.txt:1: parameter type must be one of c, o, i, r, i,log, r,log (no spaces in ',log'), "
       "at: q (x)"},
      {"a \"--a\" i, log (1, 3)\n",
       "p.txt:1: parameter type must be one of c, o, i, r, i,log, r,log (no spaces in ',log'), "
       "at: i, log (1, 3)"},
      {"a \"--a\" c,log (x, y)\n", "p.txt:1: ',log' is only allowed for types 'i' and 'r'"},
      {"a \"--a\" i (1,2,3)\n",
       "p.txt:1: incorrect numeric range (1,2,3) for parameter 'a': two bounds needed"},
      {"a \"--a\" c x,y\n", "p.txt:1: allowed values must be a list within parentheses, at: x,y"},
      {"a \"--a\" c (x,y\n",
       "p.txt:1: allowed values must be a list within parentheses (missing ')'), at: (x,y"},
      {"a \"--a\" c (x,y) junk\n", "p.txt:1: expected '|' before condition, at: junk"},
      {"a \"--a\" c (x,y)\na \"--b\" c (x,y)\n",
       "p.txt:2: duplicated parameter name 'a' (first defined on line 1)"},
      {"a \"--a\" i (1, \"b\")\nb \"--b\" c (1,2)\n",
       "p.txt:1: domain of parameter 'a' depends on non-numerical parameter 'b'"},
      {"a \"--a\" c (x,y) | \n", "p.txt:1: expected condition after '|'"},
      {"a \"--a\" c (x,y) | a ==\n",
       "p.txt:1: invalid condition after '|': syntax error in expression 'a ==' at position 5: "
       "unexpected end of expression"},
      {"a \"--a\" i (1, \"a+1\")\n", "p.txt:1: parameter 'a' depends on itself"},
      {"a \"--a\" i (1, 3) | b == 1\nb \"--b\" i (1, \"a+1\")\n",
       "p.txt:1: a cycle in the conditions and/or dependent domains involves parameter 'a'"},
      {"a \"--a\" r,log (1, \"b\")\nb \"-b\" r (2, 3)\n",
       "p.txt:1: parameter 'a' of type 'log' cannot have a dependent domain (1, \"b\")"},
      {"a \"--a\" c (x, NA)\n",
       "p.txt:1: value \"NA\" of parameter 'a' is R's missing value (a configurations file "
       "would read it as not active); rename it"},
      {"a \"--a\" o (\"NA\", y)\n",
       "p.txt:1: value \"NA\" of parameter 'a' is R's missing value (a configurations file "
       "would read it as not active); rename it"},
      {"a \"--a\" c (x, NA )\n",
       "p.txt:1: value \"NA\" of parameter 'a' is R's missing value (a configurations file "
       "would read it as not active); rename it"},
      {"a \"--a\" c (x,,y)\n",
       "p.txt:1: empty value in domain (quote it as \"\" if meant): (x,,y)"},
      {"a \"--a\" i (1, \"b +\")\nb \"-b\" i (1, 2)\n",
       "p.txt:1: invalid bound in numeric range (1, \"b +\"): syntax error in expression 'b +' at "
       "position 4: unexpected end of expression"},
      {"a-b \"--a\" c (x)\n",
       "p.txt:1: parameter name must be alphanumeric (letters, digits, '.' and '_'), at: a-b "
       "\"--a\" c (x)"},
      {"# only comments\n\n", "p.txt: no parameter defined"},
  };
  for (const BadFile& c : cases) {
    EXPECT_EQ(error_of(c.text), c.message) << c.text;
  }
  EXPECT_EQ(error_of("a \"-a\" i (1, 2)\n", 0), "p.txt: digits must be in 1..15, not 0");
  try {
    read_parameters("/nonexistent/params.txt");
    ADD_FAILURE() << "read a missing parameter file";
  } catch (const RaceError& e) {
    EXPECT_EQ(std::string(e.what()),
              "/nonexistent/params.txt: cannot open the parameter file (no such file)");
  }
}

TEST(ParameterReader, QuotedValuesMayBeEmptyOrHoldCommas) {
  const ParameterSpace s = parse_parameters("a \"\" c (\"\", \"x, y\", z)\n", "p.txt");
  EXPECT_EQ(s[0].values, (std::vector<std::string>{"", "x, y", "z"}));
}

// --- forbidden files --------------------------------------------------------------------------

const char* const kSmall = R"(
algo  "--algo " c (acs, as, mmas)
alpha "--alpha " r (0, 5)
beta  "--beta "  r (0, 10)
ants  "--ants "  i (1, 10) | algo != "as"
top   "--top "   i (0, "ants - 1") | algo == "mmas"
)";

TEST(ForbiddenReader, AcceptsGoodFileAndEvaluates) {
  const ParameterSpace s = parse_parameters(kSmall, "small.txt");
  const std::string path = write_temp("forbidden.txt",
                                      "# no zero pheromone\n"
                                      "(alpha == 0.0) & (beta == 0.0)   # both zero\n"
                                      "\n"
                                      "algo == \"mmas\" & ants < 2\n");
  const Forbidden f = read_forbidden(path, s);
  ASSERT_EQ(f.rules().size(), 2u);
  EXPECT_EQ(f.rules()[0].line, 2);
  EXPECT_EQ(f.rules()[1].line, 4);
  Configuration c = s.empty_configuration();
  c[0] = Scalar{false, 0, "as"};
  c[1] = Scalar{false, 0, {}};
  c[2] = Scalar{false, 0, {}};
  EXPECT_TRUE(f.is_forbidden(s, c));
  c[2] = Scalar{false, 1, {}};
  EXPECT_FALSE(f.is_forbidden(s, c));
  c[0] = Scalar{false, 0, "mmas"};  // ants NA: NA counts as not forbidden
  EXPECT_FALSE(f.is_forbidden(s, c));
  c[3] = Scalar{false, 1, {}};
  EXPECT_TRUE(f.is_forbidden(s, c));
}

TEST(ForbiddenReader, RejectsBadLines) {
  const ParameterSpace s = parse_parameters(kSmall, "small.txt");
  try {
    parse_forbidden("alpha == 0\n(beta == 1\n", "f.txt", s);
    FAIL();
  } catch (const RaceError& e) {
    EXPECT_EQ(std::string(e.what()),
              "f.txt:2: syntax error in expression '(beta == 1' at position 11: expected ')' "
              "but found end of expression");
  }
  try {
    parse_forbidden("gamma > 1\n", "f.txt", s);
    FAIL();
  } catch (const RaceError& e) {
    EXPECT_EQ(std::string(e.what()),
              "f.txt:1: forbidden expression 'gamma > 1' names 'gamma', which is not a parameter");
  }
}

// --- configurations files ---------------------------------------------------------------------

TEST(ConfigurationsReader, AcceptsGoodFileInAnyColumnOrder) {
  const ParameterSpace s =
      parse_parameters(std::string(kSmall) + "fix \"--fix \" c (1)\n", "small.txt");
  const Forbidden f = parse_forbidden("(alpha == 0) & (beta == 0)\n", "f.txt", s);
  const std::string path = write_temp("conf.txt",
                                      "# initial configurations\n"
                                      "beta alpha  algo   top ants\n"
                                      "1    2.5    acs    NA  3     # a comment\n"
                                      "0    0      \"as\" NA  NA\n"
                                      "10   5      mmas   4   5\n");
  const ConfigurationsFile c = read_configurations(path, s, f);
  ASSERT_EQ(c.configurations.size(), 3u);
  EXPECT_EQ(c.lines, (std::vector<int>{3, 4, 5}));
  EXPECT_EQ(c.forbidden, std::vector<std::size_t>{1});
  EXPECT_EQ(s.command_line(c.configurations[0]),
            "--algo acs --alpha 2.5 --beta 1 --ants 3 --fix 1");
  EXPECT_EQ(s.command_line(c.configurations[2]),
            "--algo mmas --alpha 5 --beta 10 --ants 5 --top 4 --fix 1");
  EXPECT_TRUE(c.configurations[1][3].na);
}

TEST(ConfigurationsReader, RejectsEachKindOfBadRow) {
  const ParameterSpace s =
      parse_parameters(std::string(kSmall) + "fix \"--fix \" c (1)\n", "small.txt");
  const std::string header = "algo alpha beta ants top\n";
  const BadFile cases[] = {
      {"algo alpha beta ants top gamma\n", "c.txt:1: 'gamma' is not a parameter of small.txt"},
      {"algo alpha beta ants\n", "c.txt:1: parameter 'top' is missing from the header"},
      {"algo alpha alpha beta ants top\n",
       "c.txt:1: parameter 'alpha' appears twice in the header"},
      {"acs 1 1 3\n", "c.txt:2: 4 values for the 5 columns of the header (line 1)"},
      {"acs 6 1 3 NA\n", "c.txt:2: value 6 of parameter 'alpha' is not within its range [0, 5]"},
      {"acs 1 1 3.5 NA\n", "c.txt:2: value 3.5 of integer parameter 'ants' is not an integer"},
      {"acs x 1 3 NA\n", "c.txt:2: value 'x' of parameter 'alpha' is not a number"},
      {"ant 1 1 3 NA\n",
       "c.txt:2: value 'ant' of parameter 'algo' is not among its values (acs, as, mmas)"},
      {"acs 1 1 NA NA\n", "c.txt:2: parameter 'ants' is active but its value is NA"},
      {"as 1 1 3 NA\n",
       "c.txt:2: parameter 'ants' is not active (its condition 'algo != \"as\"' is not TRUE) so "
       "its value must be NA, not '3'"},
      {"mmas 1 1 3 3\n", "c.txt:2: value 3 of parameter 'top' is not within its range [0, 2]"},
      {"acs 1 1 3 NA\nas 1 2 NA NA\nacs 1.0 1 3 NA\n",
       "c.txt:4: duplicated configuration (same as line 2)"},
      {"acs \"1 1 3 NA\n", "c.txt:2: unterminated quoted field"},
  };
  for (const BadFile& c : cases) {
    const std::string text = std::string(c.text).starts_with("algo") ? c.text : header + c.text;
    try {
      parse_configurations(text, "c.txt", s);
      ADD_FAILURE() << "no error for " << text;
    } catch (const RaceError& e) {
      EXPECT_EQ(std::string(e.what()), c.message) << text;
    }
  }
  try {
    parse_configurations("# nothing\n", "c.txt", s);
    ADD_FAILURE();
  } catch (const RaceError& e) {
    EXPECT_EQ(std::string(e.what()), "c.txt: no header line of parameter names");
  }
}

TEST(ConfigurationsReader, FixedParameterGivenWithAnotherValueIsRejected) {
  const ParameterSpace s = parse_parameters("a \"-a\" i (1, 3)\nfix \"--fix \" c (1.0)\n", "p.txt");
  EXPECT_NO_THROW(parse_configurations("a fix\n2 1.0\n", "c.txt", s));
  EXPECT_THROW(parse_configurations("a fix\n2 1\n", "c.txt", s), RaceError);
}

}  // namespace
}  // namespace automode::race
