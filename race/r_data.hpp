#pragma once
// R values and R's serialization format (XDR, version 2, as R's save(version = 2) writes it),
// enough to write an .Rdata file that R's load() reads without R being installed
// (docs/race.md, "The irace log"): logical, integer, double and character vectors with NA,
// lists, NULL, symbols, calls (language objects) and attributes (names, class, dim, dimnames,
// row.names). A value with a "class" attribute is written as an R object (data frames and
// factors dispatch as in R).
#include <climits>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace automode::race::rdata {

enum class Type { kNull, kLogical, kInteger, kReal, kString, kList, kSymbol, kCall, kExpression };

inline constexpr int kNaInteger = INT_MIN;  // NA in logical and integer vectors
// R's NA_real_ (a NaN with 1954 in its low word; other NaNs read back as NaN, not NA).
double na_real();
bool is_na_real(double x);

struct Value {
  Type type = Type::kNull;
  std::vector<int> ints;                            // logical (1, 0, kNaInteger) and integer
  std::vector<double> reals;                        // double
  std::vector<std::optional<std::string>> strings;  // character (nullopt = NA); a symbol's name
  std::vector<Value> items;                         // list elements; a call's function, arguments
  std::vector<std::string> tags;                    // a call's argument names ("" = none)
  std::vector<std::pair<std::string, Value>> attributes;

  std::size_t size() const;
  // The value with one more attribute (replacing one of the same name).
  Value with(const std::string& name, Value value) &&;
};

Value null();
Value logicals(std::vector<int> v);
Value logical(bool b);
Value integers(std::vector<int> v);
Value reals(std::vector<double> v);
Value real(double x);
Value strings(std::vector<std::optional<std::string>> v);
Value string(const std::string& s);
Value list(std::vector<Value> items);
// A list with names.
Value named_list(std::vector<std::pair<std::string, Value>> items);
Value symbol(const std::string& name);
// An expression vector (what R's parse() returns), e.g. expression(a == 1).
Value expression(std::vector<Value> items);
// A call: `function` (a symbol) applied to `arguments` (name "" when unnamed).
Value call(const std::string& function, std::vector<std::pair<std::string, Value>> arguments);
// A data frame of equally long columns, rows named 1..n (R's compact row names).
Value data_frame(std::vector<std::pair<std::string, Value>> columns);
// A matrix (column-major values) with optional row and column names.
Value matrix(Value values, int rows, int cols,
             std::optional<std::vector<std::optional<std::string>>> row_names = std::nullopt,
             std::optional<std::vector<std::optional<std::string>>> col_names = std::nullopt);

// R's serialize(x, NULL, xdr = TRUE, version = 2) of one value (R 4.2.2 as the writer).
std::string serialize(const Value& value);
// The contents of an .Rdata file holding `objects` (name, value) as R's
// save(..., version = 2, compress = FALSE) writes it.
std::string rdata_file(const std::vector<std::pair<std::string, Value>>& objects);

}  // namespace automode::race::rdata
