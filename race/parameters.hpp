#pragma once
// irace 3.5 parameter files (docs/race.md, "Parameter files"), the configurations they
// describe, forbidden files and configurations files.
//
// A parameter line is `name "switch" type (domain) [| condition]`, '#' starting a comment
// anywhere (even inside quotes, as in irace). Types: c (categorical), o (ordinal), i, r,
// i,log, r,log. Categorical/ordinal values are strings; a single value makes the parameter
// fixed. Numeric bounds are numbers or (irace 3.5 dependent domains) expressions of other
// numeric parameters, quoted or not: (0, "NumStates-2"). Real constant bounds are rounded to
// `digits` decimals at read time; integer bounds must be whole numbers; lower < upper.
//
// Every error is a RaceError "FILE:LINE: problem".
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "race/expression.hpp"

namespace automode::race {

enum class ParameterType { kCategorical, kOrdinal, kInteger, kReal };

// One numeric bound: a constant, or an expression of other numeric parameters.
struct Bound {
  double value = 0.0;  // the constant (unused when `expression` is set)
  std::optional<Expression> expression;
  bool is_expression() const { return expression.has_value(); }
};

struct Parameter {
  std::string name;
  std::string label;  // the "switch", printed immediately before the value; may be empty
  ParameterType type = ParameterType::kCategorical;
  bool log = false;                     // i,log / r,log: sampled uniformly in log space
  std::vector<std::string> values;      // c / o: the domain, in file order
  Bound lower, upper;                   // i / r: the closed interval [lower, upper]
  std::optional<Expression> condition;  // after '|'; none = always active
  bool fixed = false;                   // c / o with a single value
  int line = 0;                         // 1-based line in the file
  std::vector<std::size_t> depends;     // parameters named in the condition or the domain
  int level = 1;                        // irace's hierarchy level: 1 + max level of depends

  bool is_numeric() const {
    return type == ParameterType::kInteger || type == ParameterType::kReal;
  }
  bool is_dependent() const { return lower.is_expression() || upper.is_expression(); }
};

// A configuration: one value per parameter of the space, in the parameter file's order.
// Categorical/ordinal values use Scalar::string, integer/real values Scalar::number;
// Scalar::na marks an inactive (or not yet sampled) parameter.
using Configuration = std::vector<Scalar>;

// The evaluated domain of a numeric parameter in one configuration.
struct Domain {
  bool na = false;  // a parameter it depends on is NA
  double lower = 0.0;
  double upper = 0.0;
};

class ParameterSpace {
 public:
  const std::vector<Parameter>& parameters() const { return parameters_; }
  std::size_t size() const { return parameters_.size(); }
  const Parameter& operator[](std::size_t i) const { return parameters_[i]; }
  // Index of a parameter by name.
  std::optional<std::size_t> find(std::string_view name) const;
  // irace's d: the number of non-fixed parameters.
  std::size_t dimension() const;
  // Parameter indices in sampling order: by hierarchy level, ties in file order.
  const std::vector<std::size_t>& hierarchy() const { return hierarchy_; }
  int digits() const { return digits_; }
  const std::string& source() const { return source_; }

  // A configuration with every parameter NA.
  Configuration empty_configuration() const { return Configuration(parameters_.size()); }
  // The value of parameter p as an expression Value (NA typed by the parameter).
  Value value(const Configuration& config, std::size_t p) const;
  // Evaluates p's condition on `config`: TRUE enables; FALSE or NA disables. Parameters
  // without a condition are always active. Throws RaceError if the condition cannot be
  // evaluated (e.g. "a" + 1).
  bool is_active(const Configuration& config, std::size_t p) const;
  // The [lower, upper] of numeric parameter p in `config`: dependent bounds evaluated
  // (truncated to integers for `i`), NA when a parameter p depends on is NA (irace's rule,
  // which counts the condition's parameters too). Throws RaceError for a non-numeric p or a
  // bound that evaluates to a non-finite number.
  Domain domain(const Configuration& config, std::size_t p) const;
  // The value as irace prints it on a command line: numbers with up to 15 significant digits,
  // never scientific; strings as they are. "NA" for NA.
  std::string format_value(const Configuration& config, std::size_t p) const;
  // irace's buildCommandLine: for each non-NA parameter in file order, label immediately
  // followed by the value; pieces joined by single spaces (irace's own string has one
  // extra leading space, which the shell drops).
  std::string command_line(const Configuration& config) const;

 private:
  friend ParameterSpace parse_parameters(std::string_view, const std::string&, int);
  std::vector<Parameter> parameters_;
  std::vector<std::size_t> hierarchy_;
  int digits_ = 4;
  std::string source_;
};

// Reads an irace 3.5 parameter file. digits in 1..15 (the scenario's `digits`).
ParameterSpace read_parameters(const std::string& path, int digits = 4);
// Same, from text; `source` names it in error messages.
ParameterSpace parse_parameters(std::string_view text, const std::string& source, int digits = 4);

// Forbidden expressions (irace's forbiddenFile): one R logical expression per line.
class Forbidden {
 public:
  struct Rule {
    Expression expression;
    int line = 0;
  };
  Forbidden() = default;
  // Adds a rule; its names must be parameters of `space` (else RaceError).
  void add(Expression expression, int line, const ParameterSpace& space);
  // Forbids `config` itself, as irace's buildForbiddenExp does for a configuration rejected
  // for an infinite cost: every configuration with the same value for each parameter that
  // `config` has a value for (inactive parameters are not compared).
  void add_configuration(const Configuration& config);
  const std::vector<Rule>& rules() const { return rules_; }
  const std::vector<Configuration>& configurations() const { return configurations_; }
  bool empty() const { return rules_.empty() && configurations_.empty(); }
  // True if any rule evaluates to TRUE on `config` (NA counts as not forbidden), or `config`
  // matches a forbidden configuration.
  bool is_forbidden(const ParameterSpace& space, const Configuration& config) const;

 private:
  std::vector<Rule> rules_;
  std::vector<Configuration> configurations_;
};

Forbidden read_forbidden(const std::string& path, const ParameterSpace& space);
Forbidden parse_forbidden(std::string_view text, const std::string& source,
                          const ParameterSpace& space);

// A configurations file (irace's configurationsFile), checked against the space.
struct ConfigurationsFile {
  std::vector<Configuration> configurations;  // in file order, all rows
  std::vector<int> lines;                     // the file line of each row
  std::vector<std::size_t> forbidden;         // indices of rows that are forbidden
};

// Header of parameter names in any order (fixed parameters may be omitted: they get their
// value), one row per configuration, NA for inactive parameters, '#' comments, values may
// be quoted. Errors (RaceError "FILE:LINE: ..."): unknown or duplicated names, missing
// non-fixed parameters, wrong number of fields, values outside the domain, non-integers for
// `i`, values not in a categorical domain, NA for an active parameter, a value for an
// inactive one, duplicated rows. Forbidden rows are kept and listed in `forbidden`.
ConfigurationsFile read_configurations(const std::string& path, const ParameterSpace& space,
                                       const Forbidden& forbidden = {});
ConfigurationsFile parse_configurations(std::string_view text, const std::string& source,
                                        const ParameterSpace& space,
                                        const Forbidden& forbidden = {});

// The most a text file irace reads may hold (docs/inputs.md): parameter, scenario, forbidden
// and configurations files 4 MiB, instance lists (trainInstancesFile) 16 MiB.
inline constexpr std::size_t kMaxTextFileBytes = std::size_t{4} << 20;
inline constexpr std::size_t kMaxInstancesFileBytes = std::size_t{16} << 20;
// Reads a whole text file, a regular file of at most `max_bytes`; `what` names it in errors
// ("parameter file"). RaceError "PATH: cannot open the WHAT (no such file)", "PATH: is a
// directory, not a WHAT", "PATH: not a regular file (a fifo), not a WHAT", "PATH: larger than
// 4 MiB, the most a WHAT may be".
std::string read_text_file(const std::string& path, std::string_view what,
                           std::size_t max_bytes = kMaxTextFileBytes);

}  // namespace automode::race
