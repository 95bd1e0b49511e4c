#pragma once
// irace's final table of configurations, printed as R prints it (docs/race.md, "End of the
// tuning"): irace 3.5 calls configurations.print(), i.e. print(<data frame>, digits = 15), which
// formats every numeric column with R's formatReal (one common fixed or scientific format per
// column) and prints a character matrix of at most `width` (R's getOption("width"), 80) characters
// per line, wrapping the columns into blocks that each repeat the row names.
//
//          x       y algo  z
//   36 0.9396 -3.0158    a NA
//   44 0.2432 -2.1180    b NA
//
// Row names (configuration IDs) are left-aligned, everything else right-aligned; an inactive
// parameter is NA in a numeric column and <NA> in a character (c / o) column. Columns are in
// irace's order: the hierarchy order of the parameters (ParameterSpace::hierarchy()), fixed
// parameters included. Checked against R's own output (tests/data/race/r-final-table.R).
#include <string>
#include <vector>

#include "race/parameters.hpp"

namespace automode::race {

// R's format() of a numeric vector with `digits` significant digits (1..15): every element
// in the same format and width, right-aligned; NaN stands for NA and prints "NA", infinities
// print "Inf" and "-Inf".
// {2, 1234567, 0.0001} gives {"      2.0000", "1234567.0000", "      0.0001"};
// {1e-4, 0.5, 1} gives {"1e-04", "5e-01", "1e+00"} (scientific when it is narrower).
std::vector<std::string> format_r_numbers(const std::vector<double>& values, int digits = 15);

// One column of a table to print: its name and its cells, one per row (already formatted).
struct RColumn {
  std::string name;
  std::vector<std::string> cells;
};

// R's print of a character matrix with quote = FALSE, right = TRUE: row names left-aligned,
// cells and column names right-aligned, one space between columns, blocks of columns no
// wider than `width`. Every column must have one cell per row name.
std::string print_r_table(const std::vector<std::string>& row_names,
                          const std::vector<RColumn>& columns, int width = 80);

// irace's table of `configurations` (row names = `ids`), as configurations.print() shows it;
// with `parents` (0 = none, NA), as configurations.print(metadata = TRUE) shows it: the .ID.
// column first and the .PARENT. column last.
std::string configurations_table(const ParameterSpace& space, const std::vector<int>& ids,
                                 const std::vector<Configuration>& configurations, int width = 80,
                                 const std::vector<int>* parents = nullptr);

}  // namespace automode::race
