#include "race/parameters.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <fstream>
#include <functional>
#include <set>
#include <sstream>

#include "base/files.hpp"
#include "base/numbers.hpp"
#include "race/error.hpp"

namespace automode::race {

std::string read_text_file(const std::string& path, std::string_view what, std::size_t max_bytes) {
  // Only a regular file of bounded size (docs/inputs.md): a device or a fifo would be read
  // until memory runs out.
  base::FileText file = base::read_regular_file(path, max_bytes);
  const std::string problem = base::file_problem(path, file, what, max_bytes);
  if (!problem.empty()) throw RaceError(problem);
  return std::move(file.text);
}

namespace {

bool is_space(char c) { return std::isspace(static_cast<unsigned char>(c)) != 0; }

std::string_view trim(std::string_view s) {
  while (!s.empty() && is_space(s.front())) s.remove_prefix(1);
  while (!s.empty() && is_space(s.back())) s.remove_suffix(1);
  return s;
}

std::vector<std::string_view> split_lines(std::string_view text) {
  std::vector<std::string_view> lines;
  std::size_t start = 0;
  while (start <= text.size()) {
    std::size_t end = text.find('\n', start);
    if (end == std::string_view::npos) end = text.size();
    std::string_view line = text.substr(start, end - start);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    lines.push_back(line);
    if (end == text.size()) break;
    start = end + 1;
  }
  return lines;
}

std::string_view strip_comment(std::string_view line) {
  const std::size_t hash = line.find('#');
  return hash == std::string_view::npos ? line : line.substr(0, hash);
}

// Reads one parameter line; `fail` throws with the file and line.
class LineParser {
 public:
  LineParser(std::string_view line, std::function<void(const std::string&)> fail)
      : s_(line), fail_(std::move(fail)) {}

  Parameter parse(int digits) {
    Parameter p;
    skip_space();
    std::size_t n = 0;
    while (n < s_.size() &&
           (std::isalnum(static_cast<unsigned char>(s_[n])) || s_[n] == '.' || s_[n] == '_')) {
      ++n;
    }
    if (n == 0 || (n < s_.size() && !is_space(s_[n]) && s_[n] != '"')) {
      fail_("parameter name must be alphanumeric (letters, digits, '.' and '_'), at: " +
            std::string(rest()));
    }
    p.name = std::string(s_.substr(0, n));
    s_.remove_prefix(n);
    skip_space();

    // Switch: a double-quoted string, possibly empty.
    if (s_.empty() || s_.front() != '"') {
      fail_("parameter switch must be a double-quoted string, at: " + std::string(rest()));
    }
    const std::size_t close = s_.find('"', 1);
    if (close == std::string_view::npos) {
      fail_(
          "parameter switch must be a double-quoted string (missing closing quote; note that "
          "'#' starts a comment even inside quotes), at: " +
          std::string(rest()));
    }
    p.label = std::string(s_.substr(1, close - 1));
    s_.remove_prefix(close + 1);
    skip_space();

    // Type.
    const std::string_view type_start = s_;
    if (s_.empty() || std::string_view("ciro").find(s_.front()) == std::string_view::npos) {
      fail_type(type_start);
    }
    const char t = s_.front();
    s_.remove_prefix(1);
    if (s_.substr(0, 4) == ",log") {
      if (t == 'c' || t == 'o') fail_("',log' is only allowed for types 'i' and 'r'");
      p.log = true;
      s_.remove_prefix(4);
    }
    if (!s_.empty() && !is_space(s_.front()) && s_.front() != '(') fail_type(type_start);
    p.type = t == 'c'   ? ParameterType::kCategorical
             : t == 'o' ? ParameterType::kOrdinal
             : t == 'i' ? ParameterType::kInteger
                        : ParameterType::kReal;
    skip_space();

    // Domain.
    if (s_.empty() || s_.front() != '(') {
      fail_("allowed values must be a list within parentheses, at: " + std::string(rest()));
    }
    if (p.is_numeric()) {
      parse_bounds(p, digits);
    } else {
      parse_values(p);
    }
    skip_space();

    // Condition.
    if (!s_.empty()) {
      if (s_.front() != '|') {
        fail_("expected '|' before condition, at: " + std::string(rest()));
      }
      const std::string_view cond = trim(s_.substr(1));
      if (cond.empty()) fail_("expected condition after '|'");
      try {
        p.condition = Expression::parse(cond);
      } catch (const RaceError& e) {
        fail_(std::string("invalid condition after '|': ") + e.what());
      }
    }
    return p;
  }

 private:
  void skip_space() {
    while (!s_.empty() && is_space(s_.front())) s_.remove_prefix(1);
  }
  std::string_view rest() const { return trim(s_); }
  [[noreturn]] void fail_type(std::string_view at) {
    fail_("parameter type must be one of c, o, i, r, i,log, r,log (no spaces in ',log'), at: " +
          std::string(trim(at)));
    throw RaceError("unreachable");
  }

  // c / o: quoted or unquoted values; an unquoted value keeps its trailing spaces except the
  // last one (irace's quirk: `(a , b )` gives "a " and "b").
  void parse_values(Parameter& p) {
    const std::string_view whole = s_;
    s_.remove_prefix(1);  // (
    while (true) {
      skip_space();
      std::string value;
      bool quoted = false;
      if (!s_.empty() && s_.front() == '"') {
        const std::size_t close = s_.find('"', 1);
        if (close == std::string_view::npos) fail_("unterminated quoted value in domain");
        value = std::string(s_.substr(1, close - 1));
        s_.remove_prefix(close + 1);
        skip_space();
        quoted = true;
      } else {
        std::size_t n = 0;
        while (n < s_.size() && s_[n] != ',' && s_[n] != ')' && s_[n] != '"') ++n;
        value = std::string(s_.substr(0, n));
        s_.remove_prefix(n);
      }
      if (s_.empty()) {
        fail_("allowed values must be a list within parentheses (missing ')'), at: " +
              std::string(trim(whole)));
      }
      if (s_.front() == '"') fail_("misplaced quote in domain: " + std::string(trim(whole)));
      const bool last = s_.front() == ')';
      if (last && !quoted) value = std::string(trim(value));
      if (!quoted && trim(value).empty()) {
        fail_("empty value in domain (quote it as \"\" if meant): " + std::string(trim(whole)));
      }
      // A configurations file, ours or irace's (read.table), reads NA as R's missing value,
      // so a value "NA" could not be read back as itself (docs/race.md, "Parameter files").
      if (value == "NA") {
        fail_(
            fmt::format("value \"NA\" of parameter '{}' is R's missing value (a configurations "
                        "file would read it as not active); rename it",
                        p.name));
      }
      if (std::find(p.values.begin(), p.values.end(), value) != p.values.end()) {
        fail_(fmt::format("duplicated values (\"{}\") for parameter '{}'", value, p.name));
      }
      p.values.push_back(value);
      s_.remove_prefix(1);
      if (last) break;
    }
    p.fixed = p.values.size() == 1;
  }

  // i / r: exactly two bounds, each a number or an expression (quoted or not).
  void parse_bounds(Parameter& p, int digits) {
    const std::string_view whole = s_;
    s_.remove_prefix(1);  // (
    std::vector<std::string> items;
    std::vector<bool> quoted;
    std::string current;
    bool was_quoted = false;
    int depth = 0;
    while (true) {
      if (s_.empty()) {
        fail_("allowed values must be a list within parentheses (missing ')'), at: " +
              std::string(trim(whole)));
      }
      const char c = s_.front();
      if (c == '"' || c == '\'') {
        const std::size_t close = s_.find(c, 1);
        if (close == std::string_view::npos) fail_("unterminated quoted bound in domain");
        if (!trim(current).empty()) fail_("misplaced quote in domain: " + std::string(trim(whole)));
        current = std::string(s_.substr(1, close - 1));
        was_quoted = true;
        s_.remove_prefix(close + 1);
        continue;
      }
      if (depth == 0 && (c == ',' || c == ')')) {
        items.push_back(std::string(trim(current)));
        quoted.push_back(was_quoted);
        current.clear();
        was_quoted = false;
        s_.remove_prefix(1);
        if (c == ')') break;
        continue;
      }
      if (was_quoted && !is_space(c)) {
        fail_("unexpected text after quoted bound: " + std::string(trim(whole)));
      }
      if (c == '(') ++depth;
      if (c == ')') --depth;
      current += c;
      s_.remove_prefix(1);
    }
    const std::string range = std::string(trim(whole.substr(0, whole.size() - s_.size())));
    if (items.size() != 2) {
      fail_(fmt::format("incorrect numeric range {} for parameter '{}': two bounds needed", range,
                        p.name));
    }
    Bound* bounds[2] = {&p.lower, &p.upper};
    for (int k = 0; k < 2; ++k) {
      const std::string& item = items[static_cast<std::size_t>(k)];
      if (item.empty()) fail_(fmt::format("empty bound in numeric range {}", range));
      double x = 0.0;
      if (r_parse_number(item, x) && std::isfinite(x)) {
        bounds[k]->value = x;
        continue;
      }
      Expression e;
      try {
        e = Expression::parse(item);
      } catch (const RaceError& err) {
        fail_(fmt::format("invalid bound in numeric range {}: {}", range, err.what()));
      }
      if (e.variables().empty()) {
        // A constant expression such as (0, 2^10).
        Value v;
        try {
          v = e.evaluate([](const std::string&) -> Value { return {}; });
        } catch (const RaceError& err) {
          fail_(fmt::format("invalid bound in numeric range {}: {}", range, err.what()));
        }
        if (v.type() == ValueType::kString || v.size() != 1 || v[0].na ||
            !std::isfinite(v[0].number)) {
          fail_(fmt::format("bound '{}' in numeric range {} is not a finite number", item, range));
        }
        bounds[k]->value = v[0].number;
        continue;
      }
      bounds[k]->expression = std::move(e);
    }
    if (p.log && p.is_dependent()) {
      fail_(fmt::format("parameter '{}' of type 'log' cannot have a dependent domain {}", p.name,
                        range));
    }
    if (!p.lower.is_expression() && !p.upper.is_expression()) {
      if (p.type == ParameterType::kInteger) {
        if (p.lower.value != std::floor(p.lower.value) ||
            p.upper.value != std::floor(p.upper.value)) {
          fail_(fmt::format("for parameter type 'i' values must be integers {} for parameter '{}'",
                            range, p.name));
        }
      } else {
        p.lower.value = r_round(p.lower.value, digits);
        p.upper.value = r_round(p.upper.value, digits);
      }
      if (!(p.lower.value < p.upper.value)) {
        fail_(fmt::format(
            "lower bound must be smaller than upper bound in numeric range {} for "
            "parameter '{}'{}",
            range, p.name,
            p.type == ParameterType::kReal
                ? fmt::format(" (after rounding to {} digits: {}, {})", digits,
                              r_as_character(p.lower.value), r_as_character(p.upper.value))
                : std::string()));
      }
      if (p.log && p.lower.value <= 0.0) {
        fail_(
            fmt::format("the domain {} of parameter '{}' of type 'log' must be positive "
                        "(it cannot contain zero)",
                        range, p.name));
      }
    } else {
      for (Bound* b : bounds) {
        if (!b->is_expression() && p.type == ParameterType::kReal) {
          b->value = r_round(b->value, digits);
        }
        if (!b->is_expression() && p.type == ParameterType::kInteger &&
            b->value != std::floor(b->value)) {
          fail_(fmt::format("for parameter type 'i' values must be integers {} for parameter '{}'",
                            range, p.name));
        }
      }
    }
  }

  std::string_view s_;
  std::function<void(const std::string&)> fail_;
};

}  // namespace

// ---------------------------------------------------------------------------------------------

ParameterSpace parse_parameters(std::string_view text, const std::string& source, int digits) {
  if (digits < 1 || digits > 15) {
    throw RaceError(fmt::format("{}: digits must be in 1..15, not {}", source, digits));
  }
  ParameterSpace space;
  space.source_ = source;
  space.digits_ = digits;
  auto& params = space.parameters_;
  const auto lines = split_lines(text);
  for (std::size_t i = 0; i < lines.size(); ++i) {
    const int line_no = static_cast<int>(i) + 1;
    const std::string_view line = trim(strip_comment(lines[i]));
    if (line.empty()) continue;
    auto fail = [&](const std::string& what) {
      throw RaceError(fmt::format("{}:{}: {}", source, line_no, what));
    };
    Parameter p = LineParser(line, fail).parse(digits);
    p.line = line_no;
    for (const Parameter& q : params) {
      if (q.name == p.name) {
        fail(fmt::format("duplicated parameter name '{}' (first defined on line {})", p.name,
                         q.line));
      }
    }
    params.push_back(std::move(p));
  }
  if (params.empty()) throw RaceError(source + ": no parameter defined");

  // Resolve the names in conditions and dependent domains.
  for (Parameter& p : params) {
    auto fail = [&](const std::string& what) {
      throw RaceError(fmt::format("{}:{}: {}", source, p.line, what));
    };
    auto add = [&](const std::string& name, bool from_domain) {
      const auto q = space.find(name);
      if (!q) {
        fail(fmt::format("parameter '{}' depends on '{}', which is not defined", p.name, name));
      }
      if (from_domain && !params[*q].is_numeric()) {
        fail(fmt::format("domain of parameter '{}' depends on non-numerical parameter '{}'", p.name,
                         name));
      }
      if (*q == static_cast<std::size_t>(&p - params.data())) {
        fail(fmt::format("parameter '{}' depends on itself", p.name));
      }
      if (std::find(p.depends.begin(), p.depends.end(), *q) == p.depends.end()) {
        p.depends.push_back(*q);
      }
    };
    if (p.condition) {
      for (const std::string& v : p.condition->variables()) add(v, false);
    }
    for (const Bound* b : {&p.lower, &p.upper}) {
      if (b->is_expression()) {
        for (const std::string& v : b->expression->variables()) add(v, true);
      }
    }
  }

  // Hierarchy levels by depth-first search; a parameter met again while open is a cycle.
  std::vector<int> state(params.size(), 0);  // 0 new, 1 open, 2 done
  std::function<int(std::size_t)> level = [&](std::size_t i) -> int {
    if (state[i] == 2) return params[i].level;
    if (state[i] == 1) {
      throw RaceError(fmt::format(
          "{}:{}: a cycle in the conditions and/or dependent domains involves parameter '{}'",
          source, params[i].line, params[i].name));
    }
    state[i] = 1;
    int l = 1;
    for (std::size_t d : params[i].depends) l = std::max(l, level(d) + 1);
    params[i].level = l;
    state[i] = 2;
    return l;
  };
  for (std::size_t i = 0; i < params.size(); ++i) level(i);
  space.hierarchy_.resize(params.size());
  for (std::size_t i = 0; i < params.size(); ++i) space.hierarchy_[i] = i;
  std::stable_sort(space.hierarchy_.begin(), space.hierarchy_.end(),
                   [&](std::size_t a, std::size_t b) { return params[a].level < params[b].level; });
  return space;
}

ParameterSpace read_parameters(const std::string& path, int digits) {
  return parse_parameters(read_text_file(path, "parameter file"), path, digits);
}

std::optional<std::size_t> ParameterSpace::find(std::string_view name) const {
  for (std::size_t i = 0; i < parameters_.size(); ++i) {
    if (parameters_[i].name == name) return i;
  }
  return std::nullopt;
}

std::size_t ParameterSpace::dimension() const {
  return static_cast<std::size_t>(std::count_if(parameters_.begin(), parameters_.end(),
                                                [](const Parameter& p) { return !p.fixed; }));
}

Value ParameterSpace::value(const Configuration& config, std::size_t p) const {
  const Parameter& param = parameters_[p];
  const ValueType type = param.is_numeric() ? ValueType::kNumber : ValueType::kString;
  const Scalar& s = config[p];
  if (s.na) return Value::na(type);
  return param.is_numeric() ? Value::number(s.number) : Value::string(s.string);
}

namespace {

Resolver resolver_for(const ParameterSpace& space, const Configuration& config) {
  return [&space, &config](const std::string& name) -> Value {
    const auto q = space.find(name);
    if (!q) throw RaceError("unknown parameter '" + name + "'");
    return space.value(config, *q);
  };
}

}  // namespace

bool ParameterSpace::is_active(const Configuration& config, std::size_t p) const {
  const Parameter& param = parameters_[p];
  if (!param.condition) return true;
  return param.condition->evaluate(resolver_for(*this, config)).is_true();
}

Domain ParameterSpace::domain(const Configuration& config, std::size_t p) const {
  const Parameter& param = parameters_[p];
  if (!param.is_numeric()) {
    throw RaceError(fmt::format("parameter '{}' has no numeric domain", param.name));
  }
  Domain d;
  d.lower = param.lower.value;
  d.upper = param.upper.value;
  if (!param.is_dependent()) return d;
  for (std::size_t q : param.depends) {
    if (config[q].na) {
      d.na = true;
      return d;
    }
  }
  const Resolver resolve = resolver_for(*this, config);
  double* out[2] = {&d.lower, &d.upper};
  const Bound* bounds[2] = {&param.lower, &param.upper};
  for (int k = 0; k < 2; ++k) {
    if (!bounds[k]->is_expression()) continue;
    const Value v = bounds[k]->expression->evaluate(resolve);
    if (v.type() == ValueType::kString || v.size() != 1 || v[0].na || !std::isfinite(v[0].number)) {
      throw RaceError(fmt::format("{}:{}: bound '{}' of parameter '{}' evaluates to {}", source_,
                                  param.line, bounds[k]->expression->text(), param.name,
                                  v.to_string()));
    }
    // irace truncates dependent integer bounds (as.integer).
    *out[k] = param.type == ParameterType::kInteger ? std::trunc(v[0].number) : v[0].number;
  }
  return d;
}

std::string ParameterSpace::format_value(const Configuration& config, std::size_t p) const {
  const Scalar& s = config[p];
  if (s.na) return "NA";
  return parameters_[p].is_numeric() ? r_format_fixed(s.number) : s.string;
}

std::string ParameterSpace::command_line(const Configuration& config) const {
  std::string out;
  bool first = true;
  for (std::size_t p = 0; p < parameters_.size(); ++p) {
    if (config[p].na) continue;
    if (!first) out += ' ';
    first = false;
    out += parameters_[p].label;
    out += format_value(config, p);
  }
  return out;
}

// ---------------------------------------------------------------------------------------------
// Forbidden

void Forbidden::add(Expression expression, int line, const ParameterSpace& space) {
  for (const std::string& v : expression.variables()) {
    if (!space.find(v)) {
      throw RaceError(fmt::format("forbidden expression '{}' names '{}', which is not a parameter",
                                  expression.text(), v));
    }
  }
  rules_.push_back({std::move(expression), line});
}

void Forbidden::add_configuration(const Configuration& config) {
  configurations_.push_back(config);
}

bool Forbidden::is_forbidden(const ParameterSpace& space, const Configuration& config) const {
  for (const Configuration& f : configurations_) {
    bool same = f.size() == config.size();
    for (std::size_t p = 0; same && p < f.size(); ++p) {
      if (f[p].na) continue;
      same = !config[p].na && f[p].number == config[p].number && f[p].string == config[p].string;
    }
    if (same) return true;
  }
  if (rules_.empty()) return false;
  const Resolver resolve = resolver_for(space, config);
  for (const Rule& r : rules_) {
    if (r.expression.evaluate(resolve).is_true()) return true;
  }
  return false;
}

Forbidden parse_forbidden(std::string_view text, const std::string& source,
                          const ParameterSpace& space) {
  Forbidden f;
  const auto lines = split_lines(text);
  for (std::size_t i = 0; i < lines.size(); ++i) {
    const int line_no = static_cast<int>(i) + 1;
    const std::string_view line = trim(strip_comment(lines[i]));
    if (line.empty()) continue;
    try {
      f.add(Expression::parse(line), line_no, space);
    } catch (const RaceError& e) {
      throw RaceError(fmt::format("{}:{}: {}", source, line_no, e.what()));
    }
  }
  return f;
}

Forbidden read_forbidden(const std::string& path, const ParameterSpace& space) {
  return parse_forbidden(read_text_file(path, "forbidden file"), path, space);
}

// ---------------------------------------------------------------------------------------------
// Configurations file

namespace {

// Splits a read.table line into fields: whitespace-separated, "double" or 'single' quoted.
// `quoted` tells which fields were quoted (a quoted "NA" is still NA in read.table; we keep
// R's rule: na.strings applies to the field text).
std::vector<std::string> split_fields(std::string_view line,
                                      const std::function<void(const std::string&)>& fail) {
  std::vector<std::string> fields;
  std::size_t i = 0;
  while (true) {
    while (i < line.size() && is_space(line[i])) ++i;
    if (i >= line.size()) break;
    const char c = line[i];
    if (c == '"' || c == '\'') {
      const std::size_t close = line.find(c, i + 1);
      if (close == std::string_view::npos) fail("unterminated quoted field");
      fields.emplace_back(line.substr(i + 1, close - i - 1));
      i = close + 1;
    } else {
      std::size_t j = i;
      while (j < line.size() && !is_space(line[j])) ++j;
      fields.emplace_back(line.substr(i, j - i));
      i = j;
    }
  }
  return fields;
}

}  // namespace

ConfigurationsFile parse_configurations(std::string_view text, const std::string& source,
                                        const ParameterSpace& space, const Forbidden& forbidden) {
  ConfigurationsFile result;
  const auto lines = split_lines(text);
  std::vector<std::size_t> columns;  // column -> parameter index
  bool have_header = false;
  int header_line = 0;
  for (std::size_t i = 0; i < lines.size(); ++i) {
    const int line_no = static_cast<int>(i) + 1;
    auto fail = [&](const std::string& what) {
      throw RaceError(fmt::format("{}:{}: {}", source, line_no, what));
    };
    const std::string_view line = trim(strip_comment(lines[i]));
    if (line.empty()) continue;
    const std::vector<std::string> fields = split_fields(line, fail);
    if (!have_header) {
      have_header = true;
      header_line = line_no;
      for (const std::string& name : fields) {
        const auto p = space.find(name);
        if (!p) fail(fmt::format("'{}' is not a parameter of {}", name, space.source()));
        if (std::find(columns.begin(), columns.end(), *p) != columns.end()) {
          fail(fmt::format("parameter '{}' appears twice in the header", name));
        }
        columns.push_back(*p);
      }
      for (std::size_t p = 0; p < space.size(); ++p) {
        if (!space[p].fixed && std::find(columns.begin(), columns.end(), p) == columns.end()) {
          fail(fmt::format("parameter '{}' is missing from the header", space[p].name));
        }
      }
      continue;
    }
    if (fields.size() != columns.size()) {
      fail(fmt::format("{} values for the {} columns of the header (line {})", fields.size(),
                       columns.size(), header_line));
    }
    Configuration config = space.empty_configuration();
    std::vector<bool> given(space.size(), false);
    std::vector<std::string> raw(space.size());
    for (std::size_t c = 0; c < columns.size(); ++c) {
      const std::size_t p = columns[c];
      given[p] = true;
      raw[p] = fields[c];
      if (fields[c] == "NA") continue;
      if (space[p].is_numeric()) {
        double x = 0.0;
        if (!r_parse_number(fields[c], x) || !std::isfinite(x)) {
          fail(fmt::format("value '{}' of parameter '{}' is not a number", fields[c],
                           space[p].name));
        }
        config[p] = Scalar{false, x, {}};
      } else {
        config[p] = Scalar{false, 0.0, fields[c]};
      }
    }
    for (std::size_t p = 0; p < space.size(); ++p) {
      if (!given[p]) config[p] = Scalar{false, 0.0, space[p].values.front()};  // a fixed one
    }
    // Check in hierarchy order, as a sampled configuration would be built.
    for (std::size_t p : space.hierarchy()) {
      const Parameter& param = space[p];
      const Scalar& v = config[p];
      const std::string shown = given[p] ? raw[p] : v.string;
      if (!space.is_active(config, p)) {
        if (!v.na) {
          fail(
              fmt::format("parameter '{}' is not active (its condition '{}' is not TRUE) so its "
                          "value must be NA, not '{}'",
                          param.name, param.condition->text(), shown));
        }
        continue;
      }
      if (v.na) fail(fmt::format("parameter '{}' is active but its value is NA", param.name));
      if (param.is_numeric()) {
        const Domain d = space.domain(config, p);
        if (d.na) {
          fail(fmt::format("the domain of parameter '{}' depends on an inactive parameter",
                           param.name));
        }
        if (v.number < d.lower || v.number > d.upper) {
          fail(fmt::format("value {} of parameter '{}' is not within its range [{}, {}]", shown,
                           param.name, r_format_fixed(d.lower), r_format_fixed(d.upper)));
        }
        if (param.type == ParameterType::kInteger && v.number != std::floor(v.number)) {
          fail(fmt::format("value {} of integer parameter '{}' is not an integer", shown,
                           param.name));
        }
      } else if (std::find(param.values.begin(), param.values.end(), v.string) ==
                 param.values.end()) {
        std::string valid;
        for (const std::string& s : param.values) valid += (valid.empty() ? "" : ", ") + s;
        fail(fmt::format("value '{}' of parameter '{}' is not among its values ({})", shown,
                         param.name, valid));
      }
    }
    for (std::size_t k = 0; k < result.configurations.size(); ++k) {
      bool same = true;
      for (std::size_t p = 0; p < space.size() && same; ++p) {
        const Scalar& a = result.configurations[k][p];
        const Scalar& b = config[p];
        same = a.na == b.na &&
               (a.na || (space[p].is_numeric() ? a.number == b.number : a.string == b.string));
      }
      if (same) fail(fmt::format("duplicated configuration (same as line {})", result.lines[k]));
    }
    if (forbidden.is_forbidden(space, config)) {
      result.forbidden.push_back(result.configurations.size());
    }
    result.configurations.push_back(std::move(config));
    result.lines.push_back(line_no);
  }
  if (!have_header) throw RaceError(source + ": no header line of parameter names");
  return result;
}

ConfigurationsFile read_configurations(const std::string& path, const ParameterSpace& space,
                                       const Forbidden& forbidden) {
  return parse_configurations(read_text_file(path, "configurations file"), path, space, forbidden);
}

}  // namespace automode::race
