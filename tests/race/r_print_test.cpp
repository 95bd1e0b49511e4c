// race/r_print: irace's final table of configurations as R prints it. The expected texts are
// R's own output (R 4.2.2, irace 3.5): format(x, digits = 15) for the numbers, and
// tests/data/race/r-final-table.R for the tables.
#include "race/r_print.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>

#include "race/error.hpp"

namespace automode::race {
namespace {

const std::string kSource = AUTOMODE_SOURCE_DIR;

std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

using Strings = std::vector<std::string>;
const double kNA = std::nan("");

TEST(FormatRNumbers, MatchesRsFormatWithFifteenDigits) {
  // Each line: the vector, then R's format(x, digits = 15).
  EXPECT_EQ(format_r_numbers({2, 1234567, 0.0001}),
            (Strings{"      2.0000", "1234567.0000", "      0.0001"}));
  EXPECT_EQ(format_r_numbers({1e-4, 0.5, 1}), (Strings{"1e-04", "5e-01", "1e+00"}));
  EXPECT_EQ(format_r_numbers({-3.0158, -2.118}), (Strings{"-3.0158", "-2.1180"}));
  EXPECT_EQ(format_r_numbers({0.9396, kNA}), (Strings{"0.9396", "    NA"}));
  EXPECT_EQ(format_r_numbers({kNA, kNA}), (Strings{"NA", "NA"}));
  EXPECT_EQ(format_r_numbers({100000, 3}), (Strings{"1e+05", "3e+00"}));
  EXPECT_EQ(format_r_numbers({123456, 3}), (Strings{"123456", "     3"}));
  EXPECT_EQ(format_r_numbers({0, 0}), (Strings{"0", "0"}));
  EXPECT_EQ(format_r_numbers({-0.5, 10}), (Strings{"-0.5", "10.0"}));
  // R's format(c(1.5, Inf, -Inf, NA), digits = 7) and format(c(1.25, Inf), digits = 7).
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_EQ(format_r_numbers({1.5, inf, -inf, kNA}, 7), (Strings{" 1.5", " Inf", "-Inf", "  NA"}));
  EXPECT_EQ(format_r_numbers({1.25, inf}, 7), (Strings{"1.25", " Inf"}));
  EXPECT_EQ(format_r_numbers({1e15, 1}), (Strings{"1e+15", "1e+00"}));
  EXPECT_EQ(format_r_numbers({0.1 + 0.2}), (Strings{"0.3"}));
  EXPECT_EQ(format_r_numbers({1.0 / 3}), (Strings{"0.333333333333333"}));
  EXPECT_EQ(format_r_numbers({9.9996, 0.0012}), (Strings{"9.9996", "0.0012"}));
  EXPECT_EQ(format_r_numbers({5, -1e-4}), (Strings{" 5e+00", "-1e-04"}));
  EXPECT_EQ(format_r_numbers({1e22}), (Strings{"1e+22"}));
  EXPECT_EQ(format_r_numbers({3.14159265358979, 2}),
            (Strings{"3.14159265358979", "2.00000000000000"}));
  EXPECT_TRUE(format_r_numbers({}).empty());
  EXPECT_THROW(format_r_numbers({1.0}, 16), RaceError);
}

TEST(PrintRTable, RowNamesLeftCellsRightColumnsWrapBelowTheWidth) {
  // Row names 3 wide, columns 2 + 1, 5 + 1 and 1 + 1 wide (one space of gap each): 3 + 3 + 6
  // = 12, and 12 + 2 is not below 14, so "c" starts a second block.
  const std::vector<RColumn> columns = {
      {"a", {"1", "22"}}, {"bbbbb", {"x", "<NA>"}}, {"c", {"3", "4"}}};
  EXPECT_EQ(print_r_table({"7", "123"}, columns, 14),
            "     a bbbbb\n"
            "7    1     x\n"
            "123 22  <NA>\n"
            "    c\n"
            "7   3\n"
            "123 4\n");
  EXPECT_EQ(print_r_table({"7", "123"}, columns, 15),
            "     a bbbbb c\n"
            "7    1     x 3\n"
            "123 22  <NA> 4\n");
  // The first column of a block is printed even when it alone is too wide.
  EXPECT_EQ(print_r_table({"1"}, {{"long-name", {"v"}}}, 4), "  long-name\n1         v\n");
  EXPECT_THROW(print_r_table({"1", "2"}, {{"a", {"1"}}}), RaceError);
}

TEST(ConfigurationsTable, SyntheticSpaceAsIracePrintsIt) {
  // R irace's own final table on tests/data/race/synthetic (seed 1, 300 experiments).
  const ParameterSpace space =
      read_parameters(kSource + "/tests/data/race/synthetic/parameters.txt", 4);
  Configuration a = space.empty_configuration(), b = space.empty_configuration();
  a[0] = {false, 0.9396, ""};
  a[1] = {false, -3.0158, ""};
  a[2] = {false, 0, "a"};
  b[0] = {false, 0.2432, ""};
  b[1] = {false, -2.118, ""};
  b[2] = {false, 0, "a"};
  EXPECT_EQ(configurations_table(space, {36, 44}, {a, b}),
            "        x       y algo  z\n"
            "36 0.9396 -3.0158    a NA\n"
            "44 0.2432 -2.1180    a NA\n");
  EXPECT_THROW(configurations_table(space, {1}, {a, b}), RaceError);
}

TEST(ConfigurationsTable, FormatSpaceMatchesR) {
  // Columns in irace's hierarchy order (fix before k), NA numbers and <NA> strings.
  const ParameterSpace space = read_parameters(kSource + "/tests/data/race/format-parameters.txt");
  ConfigurationsFile file =
      read_configurations(kSource + "/tests/data/race/format-configurations.txt", space);
  ASSERT_EQ(file.configurations.size(), 4u);
  const std::size_t a = *space.find("a");
  file.configurations[2][a] = Scalar{};  // r-final-table.R sets it to NA
  EXPECT_EQ(configurations_table(space, {3, 12, 100, 7}, file.configurations),
            read_text(kSource + "/tests/data/race/format-table.txt"));
}

TEST(ConfigurationsTable, VanillaSpaceWrapsLikeR) {
  const ParameterSpace space = read_parameters(kSource + "/grammar/vanilla.txt", 4);
  ConfigurationsFile file =
      read_configurations(kSource + "/tests/data/race/vanilla-configurations.txt", space);
  ASSERT_GE(file.configurations.size(), 6u);
  file.configurations.resize(6);
  const std::string expected = read_text(kSource + "/tests/data/race/vanilla-table.txt");
  const std::string table =
      configurations_table(space, {17, 3, 120, 45, 8, 1000}, file.configurations);
  EXPECT_EQ(table, expected);
  // Every line within R's width of 80.
  std::istringstream lines(table);
  for (std::string line; std::getline(lines, line);) EXPECT_LT(line.size(), 80u) << line;
}

}  // namespace
}  // namespace automode::race
