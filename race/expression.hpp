#pragma once
// R expressions as irace uses them in parameter conditions (`| as.numeric(S0) == 0`), in
// forbidden files (`(alpha == 0) & (beta == 0)`) and in dependent domains ("NumStates-2").
//
// Values follow R's atomic vectors: each Value is a vector of one type (logical, number =
// double, or character string) whose elements may be NA. Scalars are vectors of length 1;
// c(...) builds longer ones (for %in%). Semantics copied from R 4.2:
//   - comparisons coerce to the common type (logical < number < string); a number becomes a
//     string with as.character's formatting (1 -> "1", 1e6 -> "1e+06"); strings compare
//     byte-wise (as R does in the C locale; R in another locale may order letters differently);
//     any NA operand gives NA;
//   - x %in% table is never NA: NA matches only NA;
//   - & | ! use three-valued logic (NA & FALSE = FALSE, NA | TRUE = TRUE); && || short-circuit
//     and need length-1 operands (R 4.2 only warns there; we throw);
//   - arithmetic + - * / ^ %% and unary minus on numbers and logicals (NA propagates; strings
//     are an error, as in R);
//   - functions: as.numeric (as.double), as.integer, as.character, as.logical, is.na, c, min,
//     max (na.rm = ), round (x, digits = ), floor, ceiling, trunc, abs, sqrt, exp, log.
// Literals: numbers (1, 1e3, .5, 0x1A, 2L), "strings" and 'strings' with backslash escapes,
// TRUE FALSE T F NA Inf NaN NULL. Names are resolved at evaluation through a callback (a
// parameter's value, NA when the parameter is inactive).
//
// Errors (RaceError): syntax errors name the expression and the 1-based character position; a
// call of a function not in the list above is one of them, found by parse(), not when evaluated.
// Evaluation errors ("a" + 1, !"a", an unknown name when the resolver throws) name the expression.
#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "race/r_data.hpp"

namespace automode::race {

enum class ValueType { kLogical, kNumber, kString };

// One element of a Value. For logicals `number` is 0 or 1. NaN is a number that is not NA
// (is.na(NaN) is still TRUE, as in R).
struct Scalar {
  bool na = true;
  double number = 0.0;
  std::string string;
};

class Value {
 public:
  Value() = default;  // logical(0), i.e. R's NULL for our purposes
  static Value na(ValueType type = ValueType::kLogical);
  static Value logical(bool b);
  static Value number(double x);
  static Value string(std::string s);
  static Value of(ValueType type, std::vector<Scalar> items);

  ValueType type() const { return type_; }
  std::size_t size() const { return items_.size(); }
  const std::vector<Scalar>& items() const { return items_; }
  const Scalar& operator[](std::size_t i) const { return items_[i]; }

  // Length 1 and not NA (for a logical: TRUE or FALSE).
  bool is_scalar() const { return items_.size() == 1; }
  // TRUE exactly: length >= 1 and the first element is a non-NA true value after as.logical.
  // (irace's rule for conditions: TRUE enables, FALSE or NA disables.)
  bool is_true() const;

  // R's as.character / as.numeric / as.logical, element-wise.
  Value as(ValueType type) const;

  // How R prints this value in one line: TRUE/FALSE/NA, numbers as as.character does,
  // strings bare; elements joined by single spaces; "NULL" when empty.
  std::string to_string() const;

  bool operator==(const Value& other) const;

 private:
  ValueType type_ = ValueType::kLogical;
  std::vector<Scalar> items_;
};

// R's as.character(x) for one double (15 significant digits, the shorter of fixed and
// scientific notation, ties to fixed): 1 -> "1", 0.1 -> "0.1", 1e5 -> "1e+05", 1e-4 -> "1e-04".
std::string r_as_character(double x);
// R's format(x, digits = 15, scientific = FALSE): as above but never scientific notation
// (1e-4 -> "0.0001", 1e6 -> "1000000"). This is how irace prints numbers on command lines.
std::string r_format_fixed(double x);
// R's as.numeric("...") for one string: surrounding whitespace allowed, then R's grammar
// (base::parse_r_as_numeric, docs/numbers.md): decimal, hex, Inf/NaN (also inf, infinity,
// nan); NA and anything else is NA (returns false).
bool r_parse_number(std::string_view text, double& out);
// R's round(x, digits) (R >= 4.0 algorithm: the closer of the two candidates, ties to even).
double r_round(double x, int digits);
// round(x, digits) with digits as R takes them, any double (R >= 4.0's fround): NaN digits
// give NaN (x + digits), digits above 323 leave x, digits below -308 give 0, otherwise
// digits rounds to the nearest integer (floor(digits + 0.5)) and r_round applies.
double r_round_digits(double x, double digits);

// Resolves a variable name to its value; throw RaceError for an unknown name.
using Resolver = std::function<Value(const std::string& name)>;

class Expression {
 public:
  struct Node;

  Expression() = default;
  // Throws RaceError("syntax error in expression 'TEXT' at position N: ...").
  static Expression parse(std::string_view text);

  const std::string& text() const { return text_; }
  // Variable names referenced, in order of first appearance, without duplicates
  // (function names and named-argument names are not variables).
  const std::vector<std::string>& variables() const { return variables_; }
  bool empty() const { return root_ == nullptr; }

  Value evaluate(const Resolver& resolve) const;

  // The call R's parse() makes of the text (parentheses kept as calls of `(`; T and F as the
  // symbols they are in R; 2L an integer), for R data files.
  rdata::Value to_r() const;

 private:
  std::string text_;
  std::vector<std::string> variables_;
  std::shared_ptr<const Node> root_;
};

}  // namespace automode::race
