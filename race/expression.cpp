#include "race/expression.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <utility>

#include "base/numbers.hpp"
#include "race/error.hpp"

namespace automode::race {

// ---------------------------------------------------------------------------------------------
// Values

Value Value::na(ValueType type) { return of(type, {Scalar{}}); }
Value Value::logical(bool b) { return of(ValueType::kLogical, {Scalar{false, b ? 1.0 : 0.0, {}}}); }
Value Value::number(double x) { return of(ValueType::kNumber, {Scalar{false, x, {}}}); }
Value Value::string(std::string s) {
  return of(ValueType::kString, {Scalar{false, 0.0, std::move(s)}});
}
Value Value::of(ValueType type, std::vector<Scalar> items) {
  Value v;
  v.type_ = type;
  v.items_ = std::move(items);
  return v;
}

namespace {

// R's as.logical on a string.
Scalar string_to_logical(const std::string& s) {
  if (s == "TRUE" || s == "true" || s == "T" || s == "True") return {false, 1.0, {}};
  if (s == "FALSE" || s == "false" || s == "F" || s == "False") return {false, 0.0, {}};
  return {};
}

Scalar convert(const Scalar& x, ValueType from, ValueType to) {
  if (x.na || from == to) {
    Scalar r = x;
    if (x.na) r = Scalar{};
    return r;
  }
  switch (to) {
    case ValueType::kString:
      if (from == ValueType::kLogical) return {false, 0.0, x.number != 0.0 ? "TRUE" : "FALSE"};
      return {false, 0.0, r_as_character(x.number)};
    case ValueType::kNumber:
      if (from == ValueType::kLogical) return {false, x.number, {}};
      {
        double d = 0.0;
        if (r_parse_number(x.string, d)) return {false, d, {}};
        return {};
      }
    case ValueType::kLogical:
      if (from == ValueType::kNumber) {
        if (std::isnan(x.number)) return {};
        return {false, x.number != 0.0 ? 1.0 : 0.0, {}};
      }
      return string_to_logical(x.string);
  }
  return {};
}

}  // namespace

Value Value::as(ValueType type) const {
  std::vector<Scalar> out;
  out.reserve(items_.size());
  for (const Scalar& x : items_) out.push_back(convert(x, type_, type));
  return of(type, std::move(out));
}

bool Value::is_true() const {
  if (items_.empty()) return false;
  if (type_ == ValueType::kString) return false;  // irace would stop; treat as not TRUE
  const Scalar s = convert(items_[0], type_, ValueType::kLogical);
  return !s.na && s.number != 0.0;
}

std::string Value::to_string() const {
  if (items_.empty()) return "NULL";
  std::string out;
  for (std::size_t i = 0; i < items_.size(); ++i) {
    if (i) out += ' ';
    const Scalar& x = items_[i];
    if (x.na) {
      out += "NA";
    } else if (type_ == ValueType::kLogical) {
      out += x.number != 0.0 ? "TRUE" : "FALSE";
    } else if (type_ == ValueType::kNumber) {
      out += r_as_character(x.number);
    } else {
      out += x.string;
    }
  }
  return out;
}

bool Value::operator==(const Value& other) const {
  if (type_ != other.type_ || items_.size() != other.items_.size()) return false;
  for (std::size_t i = 0; i < items_.size(); ++i) {
    const Scalar& a = items_[i];
    const Scalar& b = other.items_[i];
    if (a.na != b.na) return false;
    if (a.na) continue;
    if (type_ == ValueType::kString) {
      if (a.string != b.string) return false;
    } else if (!(a.number == b.number || (std::isnan(a.number) && std::isnan(b.number)))) {
      return false;
    }
  }
  return true;
}

// ---------------------------------------------------------------------------------------------
// Number formatting and parsing as R does it

namespace {

// Decomposes |x| into 15 significant digits: the digit string without trailing zeros (nsig
// digits) and the decimal exponent.
void significant_digits(double x, std::string& digits, int& exponent) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.14e", std::fabs(x));
  // buf = "d.dddddddddddddde[+-]XX"
  std::string s(buf);
  const auto e = s.find('e');
  digits = s.substr(0, 1) + s.substr(2, e - 2);
  exponent = std::atoi(s.c_str() + e + 1);
  while (digits.size() > 1 && digits.back() == '0') digits.pop_back();
}

std::string fixed_from_digits(bool negative, const std::string& digits, int exponent) {
  const int nsig = static_cast<int>(digits.size());
  const int decimals = std::max(0, nsig - 1 - exponent);
  std::string out = negative ? "-" : "";
  if (exponent >= 0) {
    for (int i = 0; i <= exponent; ++i) out += i < nsig ? digits[static_cast<std::size_t>(i)] : '0';
    if (decimals > 0) out += '.' + digits.substr(static_cast<std::size_t>(exponent + 1));
  } else {
    out += "0.";
    out.append(static_cast<std::size_t>(-exponent - 1), '0');
    out += digits;
  }
  return out;
}

std::string special(double x) {
  if (std::isnan(x)) return "NaN";
  return x > 0 ? "Inf" : "-Inf";
}

}  // namespace

std::string r_as_character(double x) {
  if (!std::isfinite(x)) return special(x);
  if (x == 0.0) return "0";
  std::string digits;
  int exponent = 0;
  significant_digits(x, digits, exponent);
  const bool negative = x < 0;
  const int nsig = static_cast<int>(digits.size());
  const int neg = negative ? 1 : 0;
  const int sci_width = neg + (nsig > 1 ? nsig + 1 : 1) + (std::abs(exponent) >= 100 ? 5 : 4);
  const int decimals = std::max(0, nsig - 1 - exponent);
  const int int_digits = exponent >= 0 ? exponent + 1 : 1;
  const int fixed_width = neg + int_digits + (decimals > 0 ? decimals + 1 : 0);
  if (fixed_width <= sci_width) return fixed_from_digits(negative, digits, exponent);
  std::string out = negative ? "-" : "";
  out += digits[0];
  if (nsig > 1) out += '.' + digits.substr(1);
  out += fmt::format("e{}{:02d}", exponent < 0 ? '-' : '+', std::abs(exponent));
  return out;
}

std::string r_format_fixed(double x) {
  if (!std::isfinite(x)) return special(x);
  if (x == 0.0) return "0";
  std::string digits;
  int exponent = 0;
  significant_digits(x, digits, exponent);
  return fixed_from_digits(x < 0, digits, exponent);
}

bool r_parse_number(std::string_view text, double& out) {
  std::size_t b = 0;
  std::size_t e = text.size();
  while (b < e && std::isspace(static_cast<unsigned char>(text[b]))) ++b;
  while (e > b && std::isspace(static_cast<unsigned char>(text[e - 1]))) --e;
  // R's grammar (docs/numbers.md), as as.numeric() reads it.
  const auto d = base::parse_r_as_numeric(text.substr(b, e - b));
  if (!d) return false;
  out = *d;
  return true;
}

double r_round(double x, int digits) {
  if (std::isnan(x) || !std::isfinite(x) || x == 0.0) return x;
  if (digits == 0) return std::nearbyint(x);
  const double sign = x < 0 ? -1.0 : 1.0;
  x = std::fabs(x);
  // Already exact at this many digits: nothing to round (R's DBL_DIG check).
  if (digits + (std::logb(x) + 0.5) * 0.301029995663981195 > 15) return sign * x;
  // Beyond 10^308 (tiny x, up to 323 digits) the power is applied in two factors, as R does.
  const double pow10 = std::pow(10.0, std::min(digits, 308));
  const double extra = std::pow(10.0, std::max(digits - 308, 0));
  const double x10 = pow10 * x * extra;
  const double i10 = std::floor(x10);
  const double xd = i10 / pow10 / extra;
  const double xu = std::ceil(x10) / pow10 / extra;
  const double du = xu - x;
  const double dd = x - xd;
  return sign * ((du < dd || (du == dd && std::fmod(i10, 2.0) == 1.0)) ? xu : xd);
}

double r_round_digits(double x, double digits) {
  if (std::isnan(x) || std::isnan(digits)) return x + digits;
  if (!std::isfinite(x) || digits > 323 || x == 0.0) return x;
  if (digits < -308) return 0.0;
  return r_round(x, static_cast<int>(std::floor(digits + 0.5)));
}

// ---------------------------------------------------------------------------------------------
// Syntax tree

struct Expression::Node {
  enum class Kind { kLiteral, kVariable, kUnary, kBinary, kCall };
  Kind kind = Kind::kLiteral;
  std::string op;  // operator, variable or function name
  Value literal;
  std::vector<std::shared_ptr<const Node>> args;
  std::vector<std::string> arg_names;  // for calls: "" for positional arguments
  int depth = 1;                       // levels of the tree from this node down
};

namespace {

using NodePtr = std::shared_ptr<const Expression::Node>;
using Node = Expression::Node;

enum class Tok { kNumber, kString, kName, kOp, kLParen, kRParen, kComma, kAssign, kEnd };

struct Token {
  Tok kind = Tok::kEnd;
  std::string text;  // operator spelling, name, or string contents
  double number = 0.0;
  std::size_t pos = 0;  // 0-based offset in the expression
};

class Parser {
 public:
  explicit Parser(std::string_view text) : text_(text) { tokenize(); }

  NodePtr parse_all(std::vector<std::string>& variables) {
    variables_ = &variables;
    if (peek().kind == Tok::kEnd) fail(peek(), "empty expression");
    NodePtr root = parse_or();
    if (peek().kind != Tok::kEnd) fail(peek(), "unexpected " + describe(peek()));
    return root;
  }

 private:
  [[noreturn]] void fail_at(std::size_t pos, const std::string& what) const {
    throw RaceError(
        fmt::format("syntax error in expression '{}' at position {}: {}", text_, pos + 1, what));
  }
  [[noreturn]] void fail(const Token& t, const std::string& what) const { fail_at(t.pos, what); }

  static std::string describe(const Token& t) {
    switch (t.kind) {
      case Tok::kEnd:
        return "end of expression";
      case Tok::kString:
        return "string \"" + t.text + "\"";
      case Tok::kNumber:
        return "number " + t.text;
      case Tok::kName:
        return "name '" + t.text + "'";
      default:
        return "'" + t.text + "'";
    }
  }

  void tokenize() {
    std::size_t i = 0;
    const std::size_t n = text_.size();
    auto is_name_start = [](char c) {
      return std::isalpha(static_cast<unsigned char>(c)) || c == '.' || c == '_';
    };
    auto is_name_char = [](char c) {
      return std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '_';
    };
    while (i < n) {
      const char c = text_[i];
      if (std::isspace(static_cast<unsigned char>(c))) {
        ++i;
        continue;
      }
      Token t;
      t.pos = i;
      const bool dot_number =
          c == '.' && i + 1 < n && std::isdigit(static_cast<unsigned char>(text_[i + 1]));
      if (std::isdigit(static_cast<unsigned char>(c)) || dot_number) {
        std::size_t j = i;
        if (c == '0' && j + 1 < n && (text_[j + 1] == 'x' || text_[j + 1] == 'X')) {
          j += 2;
          while (j < n && std::isxdigit(static_cast<unsigned char>(text_[j]))) ++j;
        } else {
          while (j < n && std::isdigit(static_cast<unsigned char>(text_[j]))) ++j;
          if (j < n && text_[j] == '.') {
            ++j;
            while (j < n && std::isdigit(static_cast<unsigned char>(text_[j]))) ++j;
          }
          if (j < n && (text_[j] == 'e' || text_[j] == 'E')) {
            std::size_t k = j + 1;
            if (k < n && (text_[k] == '+' || text_[k] == '-')) ++k;
            if (k < n && std::isdigit(static_cast<unsigned char>(text_[k]))) {
              while (k < n && std::isdigit(static_cast<unsigned char>(text_[k]))) ++k;
              j = k;
            } else {
              fail_at(j, "malformed number exponent");
            }
          }
        }
        t.kind = Tok::kNumber;
        t.text = std::string(text_.substr(i, j - i));
        if (!r_parse_number(t.text, t.number)) fail_at(i, "malformed number '" + t.text + "'");
        if (j < n && text_[j] == 'L') {  // integer suffix, kept in the spelling
          ++j;
          t.text.push_back('L');
        }
        if (j < n && is_name_char(text_[j])) fail_at(j, "unexpected symbol after number");
        i = j;
      } else if (is_name_start(c)) {
        std::size_t j = i;
        while (j < n && is_name_char(text_[j])) ++j;
        t.kind = Tok::kName;
        t.text = std::string(text_.substr(i, j - i));
        i = j;
      } else if (c == '"' || c == '\'') {
        std::size_t j = i + 1;
        std::string s;
        while (j < n && text_[j] != c) {
          if (text_[j] == '\\' && j + 1 < n) {
            const char e = text_[j + 1];
            s += e == 'n' ? '\n' : e == 't' ? '\t' : e;
            j += 2;
          } else {
            s += text_[j++];
          }
        }
        if (j >= n) fail_at(i, "unterminated string");
        t.kind = Tok::kString;
        t.text = s;
        i = j + 1;
      } else if (c == '`') {
        const std::size_t j = text_.find('`', i + 1);
        if (j == std::string_view::npos) fail_at(i, "unterminated backquoted name");
        t.kind = Tok::kName;
        t.text = std::string(text_.substr(i + 1, j - i - 1));
        i = j + 1;
      } else if (c == '(') {
        t.kind = Tok::kLParen;
        t.text = "(";
        ++i;
      } else if (c == ')') {
        t.kind = Tok::kRParen;
        t.text = ")";
        ++i;
      } else if (c == ',') {
        t.kind = Tok::kComma;
        t.text = ",";
        ++i;
      } else if (c == '%') {
        const std::size_t j = text_.find('%', i + 1);
        if (j == std::string_view::npos) fail_at(i, "unterminated %operator%");
        t.kind = Tok::kOp;
        t.text = std::string(text_.substr(i, j - i + 1));
        if (t.text != "%%" && t.text != "%in%" && t.text != "%/%") {
          fail_at(i, "unsupported operator " + t.text);
        }
        i = j + 1;
      } else {
        static const char* const kOps[] = {"==", "!=", "<=", ">=", "&&", "||", "<-", "<", ">",
                                           "&",  "|",  "!",  "+",  "-",  "*",  "/",  "^", "="};
        bool found = false;
        for (const char* op : kOps) {
          const std::string_view o(op);
          if (text_.substr(i, o.size()) == o) {
            t.kind = o == "=" ? Tok::kAssign : Tok::kOp;
            t.text = std::string(o);
            i += o.size();
            found = true;
            break;
          }
        }
        if (!found) fail_at(i, fmt::format("unexpected character '{}'", c));
        if (t.text == "<-") fail_at(t.pos, "assignment is not allowed");
      }
      tokens_.push_back(t);
    }
    Token end;
    end.pos = n;
    tokens_.push_back(end);
  }

  const Token& peek() const { return tokens_[next_]; }
  Token take() { return tokens_[next_++]; }
  bool at_op(std::string_view op) const { return peek().kind == Tok::kOp && peek().text == op; }

  // Parser, evaluator and destructor recurse over the tree: deeper nesting than this (a
  // fuzzed "((((...", "- - - ...", "1+1+...+1") overflowed the stack. No irace condition or
  // domain comes near it (docs/fuzzing.md).
  static constexpr int kMaxDepth = 256;
  void check_depth(int depth) const {
    if (depth > kMaxDepth) {
      fail(peek(), fmt::format("nested deeper than {} levels of operators, parentheses and calls",
                               kMaxDepth));
    }
  }
  struct Descent {
    explicit Descent(Parser& p) : parser(p) { parser.check_depth(++parser.nesting_); }
    ~Descent() { --parser.nesting_; }
    Parser& parser;
  };
  NodePtr make_binary(const std::string& op, NodePtr a, NodePtr b) const {
    auto n = std::make_shared<Node>();
    n->kind = Node::Kind::kBinary;
    n->op = op;
    n->depth = 1 + std::max(a->depth, b->depth);
    check_depth(n->depth);
    n->args = {std::move(a), std::move(b)};
    return n;
  }
  NodePtr make_unary(const std::string& op, NodePtr a) const {
    auto n = std::make_shared<Node>();
    n->kind = Node::Kind::kUnary;
    n->op = op;
    n->depth = 1 + a->depth;
    check_depth(n->depth);
    n->args = {std::move(a)};
    return n;
  }

  NodePtr parse_or() {
    const Descent descent(*this);
    NodePtr left = parse_and();
    while (at_op("|") || at_op("||")) {
      const std::string op = take().text;
      left = make_binary(op, left, parse_and());
    }
    return left;
  }
  NodePtr parse_and() {
    NodePtr left = parse_not();
    while (at_op("&") || at_op("&&")) {
      const std::string op = take().text;
      left = make_binary(op, left, parse_not());
    }
    return left;
  }
  NodePtr parse_not() {
    const Descent descent(*this);
    if (at_op("!")) {
      take();
      return make_unary("!", parse_not());
    }
    return parse_comparison();
  }
  NodePtr parse_comparison() {
    NodePtr left = parse_additive();
    static const char* const kCmp[] = {"==", "!=", "<", "<=", ">", ">="};
    for (const char* op : kCmp) {
      if (at_op(op)) {
        take();
        NodePtr right = parse_additive();
        for (const char* op2 : kCmp) {
          if (at_op(op2))
            fail(peek(), "unexpected '" + peek().text + "' (comparisons do not chain)");
        }
        return make_binary(op, left, right);
      }
    }
    return left;
  }
  NodePtr parse_additive() {
    NodePtr left = parse_multiplicative();
    while (at_op("+") || at_op("-")) {
      const std::string op = take().text;
      left = make_binary(op, left, parse_multiplicative());
    }
    return left;
  }
  NodePtr parse_multiplicative() {
    NodePtr left = parse_special();
    while (at_op("*") || at_op("/")) {
      const std::string op = take().text;
      left = make_binary(op, left, parse_special());
    }
    return left;
  }
  NodePtr parse_special() {
    NodePtr left = parse_unary();
    while (peek().kind == Tok::kOp && peek().text.front() == '%') {
      const std::string op = take().text;
      left = make_binary(op, left, parse_unary());
    }
    return left;
  }
  NodePtr parse_unary() {
    const Descent descent(*this);
    if (at_op("-") || at_op("+")) {
      const std::string op = take().text;
      return make_unary(op, parse_unary());
    }
    // R lets '!' start an operand anywhere; it then takes a whole comparison.
    if (at_op("!")) return parse_not();
    return parse_power();
  }
  NodePtr parse_power() {
    NodePtr base = parse_primary();
    if (at_op("^")) {
      take();
      return make_binary("^", base, parse_unary());  // right-associative, 2^-1 allowed
    }
    return base;
  }
  NodePtr parse_primary() {
    const Token t = take();
    auto lit = [](Value v) {
      auto n = std::make_shared<Node>();
      n->kind = Node::Kind::kLiteral;
      n->literal = std::move(v);
      return n;
    };
    switch (t.kind) {
      case Tok::kNumber: {
        auto n = std::make_shared<Node>();
        n->kind = Node::Kind::kLiteral;
        n->literal = Value::number(t.number);
        n->op = t.text;  // R's parse keeps 2L an integer
        return n;
      }
      case Tok::kString:
        return lit(Value::string(t.text));
      case Tok::kLParen: {
        NodePtr inner = parse_or();
        if (peek().kind != Tok::kRParen) fail(peek(), "expected ')' but found " + describe(peek()));
        take();
        return make_unary("(", std::move(inner));  // R keeps it: a call of `(`
      }
      case Tok::kName: {
        if (peek().kind == Tok::kLParen) return parse_call(t);
        // The spelling stays in `op`: T and F are symbols in R's parse tree.
        auto named = [&](Value v) {
          auto n = std::make_shared<Node>();
          n->kind = Node::Kind::kLiteral;
          n->literal = std::move(v);
          n->op = t.text;
          return n;
        };
        if (t.text == "TRUE" || t.text == "T") return named(Value::logical(true));
        if (t.text == "FALSE" || t.text == "F") return named(Value::logical(false));
        if (t.text == "NA") return named(Value::na());
        if (t.text == "NULL") return named(Value());
        if (t.text == "Inf") return named(Value::number(std::numeric_limits<double>::infinity()));
        if (t.text == "NaN") return named(Value::number(std::numeric_limits<double>::quiet_NaN()));
        if (t.text == "NA_real_") return named(Value::na(ValueType::kNumber));
        if (t.text == "NA_character_") return named(Value::na(ValueType::kString));
        auto n = std::make_shared<Node>();
        n->kind = Node::Kind::kVariable;
        n->op = t.text;
        if (std::find(variables_->begin(), variables_->end(), t.text) == variables_->end()) {
          variables_->push_back(t.text);
        }
        return n;
      }
      default:
        fail(t, "unexpected " + describe(t));
    }
  }
  NodePtr parse_call(const Token& name) {
    static const char* const kFunctions[] = {
        "as.numeric", "as.double", "as.integer", "as.character", "as.logical", "is.na",
        "c",          "min",       "max",        "round",        "floor",      "ceiling",
        "trunc",      "abs",       "sqrt",       "exp",          "log",        "paste",
        "paste0",     "file.path"};
    if (std::none_of(std::begin(kFunctions), std::end(kFunctions),
                     [&](const char* f) { return name.text == f; })) {
      fail(name, "unknown function '" + name.text + "'");
    }
    take();  // (
    auto n = std::make_shared<Node>();
    n->kind = Node::Kind::kCall;
    n->op = name.text;
    if (peek().kind == Tok::kRParen) {
      take();
      return n;
    }
    while (true) {
      std::string arg_name;
      if ((peek().kind == Tok::kName || peek().kind == Tok::kString) &&
          tokens_[next_ + 1].kind == Tok::kAssign) {
        arg_name = take().text;
        take();  // =
      }
      n->arg_names.push_back(arg_name);
      n->args.push_back(parse_or());
      n->depth = std::max(n->depth, 1 + n->args.back()->depth);
      check_depth(n->depth);
      if (peek().kind == Tok::kComma) {
        take();
        continue;
      }
      if (peek().kind == Tok::kRParen) {
        take();
        break;
      }
      fail(peek(), "expected ',' or ')' but found " + describe(peek()));
    }
    return n;
  }

  std::string_view text_;
  std::vector<Token> tokens_;
  std::size_t next_ = 0;
  std::vector<std::string>* variables_ = nullptr;
  int nesting_ = 0;  // parse_or / parse_unary calls in progress
};

// ---------------------------------------------------------------------------------------------
// Evaluation

class Evaluator {
 public:
  Evaluator(const std::string& text, const Resolver& resolve) : text_(text), resolve_(resolve) {}

  Value eval(const Node& n) {
    switch (n.kind) {
      case Node::Kind::kLiteral:
        return n.literal;
      case Node::Kind::kVariable:
        return resolve_(n.op);
      case Node::Kind::kUnary:
        return unary(n.op, eval(*n.args[0]));
      case Node::Kind::kBinary:
        return binary(n);
      case Node::Kind::kCall:
        return call(n);
    }
    return {};
  }

 private:
  [[noreturn]] void fail(const std::string& what) const {
    throw RaceError(fmt::format("in expression '{}': {}", text_, what));
  }

  static std::size_t result_length(const Value& a, const Value& b) {
    if (a.size() == 0 || b.size() == 0) return 0;
    return std::max(a.size(), b.size());
  }

  Value numeric_operand(const Value& v, const std::string& op) const {
    if (v.type() == ValueType::kString) fail("non-numeric argument to '" + op + "'");
    return v.as(ValueType::kNumber);
  }

  Value unary(const std::string& op, const Value& v) const {
    if (op == "(") return v;
    if (op == "!") {
      if (v.type() == ValueType::kString) fail("invalid argument type to '!'");
      Value l = v.as(ValueType::kLogical);
      std::vector<Scalar> out = l.items();
      for (Scalar& s : out) {
        if (!s.na) s.number = s.number != 0.0 ? 0.0 : 1.0;
      }
      return Value::of(ValueType::kLogical, std::move(out));
    }
    Value x = numeric_operand(v, "unary " + op);
    std::vector<Scalar> out = x.items();
    if (op == "-") {
      for (Scalar& s : out) s.number = -s.number;
    }
    return Value::of(ValueType::kNumber, std::move(out));
  }

  Value logical_operand(const Value& v, const std::string& op) const {
    if (v.type() == ValueType::kString) {
      fail("operations are possible only for numeric or logical types ('" + op + "')");
    }
    return v.as(ValueType::kLogical);
  }

  // Three-valued AND/OR of two logical scalars.
  static Scalar and_or(bool is_and, const Scalar& a, const Scalar& b) {
    const bool dominant = !is_and;  // the value that decides alone: FALSE for &, TRUE for |
    auto is = [](const Scalar& s, bool v) { return !s.na && (s.number != 0.0) == v; };
    if (is(a, dominant) || is(b, dominant)) return {false, dominant ? 1.0 : 0.0, {}};
    if (a.na || b.na) return {};
    return {false, dominant ? 0.0 : 1.0, {}};
  }

  Value binary(const Node& n) {
    const std::string& op = n.op;
    if (op == "&&" || op == "||") {
      const bool is_and = op == "&&";
      const Value a = logical_operand(eval(*n.args[0]), op);
      if (a.size() != 1) fail("'" + op + "' needs a left operand of length 1");
      if (!a[0].na && (a[0].number != 0.0) != is_and) return Value::logical(!is_and);
      const Value b = logical_operand(eval(*n.args[1]), op);
      if (b.size() != 1) fail("'" + op + "' needs a right operand of length 1");
      return Value::of(ValueType::kLogical, {and_or(is_and, a[0], b[0])});
    }
    const Value a = eval(*n.args[0]);
    const Value b = eval(*n.args[1]);
    const std::size_t len = result_length(a, b);
    std::vector<Scalar> out(len);
    if (op == "&" || op == "|") {
      const Value la = logical_operand(a, op);
      const Value lb = logical_operand(b, op);
      for (std::size_t i = 0; i < len; ++i) {
        out[i] = and_or(op == "&", la[i % la.size()], lb[i % lb.size()]);
      }
      return Value::of(ValueType::kLogical, std::move(out));
    }
    if (op == "%in%") {
      const ValueType t = std::max(a.type(), b.type());
      const Value x = a.as(t);
      const Value table = b.as(t);
      std::vector<Scalar> res(a.size());
      for (std::size_t i = 0; i < x.size(); ++i) {
        bool found = false;
        for (const Scalar& y : table.items()) {
          if (x[i].na || y.na) {
            found = x[i].na && y.na;
          } else if (t == ValueType::kString) {
            found = x[i].string == y.string;
          } else {
            found = x[i].number == y.number || (std::isnan(x[i].number) && std::isnan(y.number));
          }
          if (found) break;
        }
        res[i] = {false, found ? 1.0 : 0.0, {}};
      }
      return Value::of(ValueType::kLogical, std::move(res));
    }
    if (op == "==" || op == "!=" || op == "<" || op == "<=" || op == ">" || op == ">=") {
      const ValueType t = std::max({a.type(), b.type(), ValueType::kNumber});
      const Value x = a.as(t);
      const Value y = b.as(t);
      for (std::size_t i = 0; i < len; ++i) {
        const Scalar& u = x[i % x.size()];
        const Scalar& v = y[i % y.size()];
        if (u.na || v.na) continue;
        int c = 0;  // -1, 0, 1; 2 = unordered (NaN)
        if (t == ValueType::kString) {
          c = u.string < v.string ? -1 : u.string == v.string ? 0 : 1;
        } else {
          if (std::isnan(u.number) || std::isnan(v.number)) continue;  // NA
          c = u.number < v.number ? -1 : u.number == v.number ? 0 : 1;
        }
        bool r = false;
        if (op == "==") r = c == 0;
        if (op == "!=") r = c != 0;
        if (op == "<") r = c < 0;
        if (op == "<=") r = c <= 0;
        if (op == ">") r = c > 0;
        if (op == ">=") r = c >= 0;
        out[i] = {false, r ? 1.0 : 0.0, {}};
      }
      return Value::of(ValueType::kLogical, std::move(out));
    }
    // Arithmetic.
    const Value x = numeric_operand(a, op);
    const Value y = numeric_operand(b, op);
    for (std::size_t i = 0; i < len; ++i) {
      const Scalar& u = x[i % x.size()];
      const Scalar& v = y[i % y.size()];
      if (u.na || v.na) continue;
      double r = 0.0;
      if (op == "+")
        r = u.number + v.number;
      else if (op == "-")
        r = u.number - v.number;
      else if (op == "*")
        r = u.number * v.number;
      else if (op == "/")
        r = u.number / v.number;
      else if (op == "^")
        r = std::pow(u.number, v.number);
      else if (op == "%/%")
        r = std::floor(u.number / v.number);
      else if (op == "%%") {
        if (v.number == 0.0) {
          r = std::numeric_limits<double>::quiet_NaN();
        } else {
          r = u.number - std::floor(u.number / v.number) * v.number;
        }
      }
      out[i] = {false, r, {}};
    }
    return Value::of(ValueType::kNumber, std::move(out));
  }

  Value call(const Node& n) {
    const std::string& f = n.op;
    std::vector<Value> args;
    std::vector<std::string> names;
    for (std::size_t i = 0; i < n.args.size(); ++i) {
      args.push_back(eval(*n.args[i]));
      names.push_back(n.arg_names[i]);
    }
    auto need = [&](std::size_t lo, std::size_t hi) {
      if (args.size() < lo || args.size() > hi) {
        fail(fmt::format("{}() takes {} argument{}, {} given", f,
                         lo == hi ? std::to_string(lo) : fmt::format("{} to {}", lo, hi),
                         hi == 1 ? "" : "s", args.size()));
      }
    };
    if (f == "paste" || f == "paste0" || f == "file.path") {
      // R's paste(..., sep = " ", collapse = NULL), paste0 (sep = ""), file.path (sep = "/",
      // and any zero-length part makes the result zero-length): parts as.character, recycled.
      std::string sep = f == "paste" ? " " : f == "paste0" ? "" : "/";
      std::optional<std::string> collapse;
      std::vector<Value> parts;
      auto one_string = [&](const Value& v, const std::string& what) {
        if (v.size() != 1 || v[0].na || v.type() != ValueType::kString)
          fail(fmt::format("invalid '{}' argument to {}()", what, f));
        return v[0].string;
      };
      for (std::size_t i = 0; i < args.size(); ++i) {
        if (names[i] == (f == "file.path" ? "fsep" : "sep") && f != "paste0") {
          sep = one_string(args[i], names[i]);
        } else if (names[i] == "collapse" && f != "file.path") {
          collapse = one_string(args[i], "collapse");
        } else if (!names[i].empty()) {
          fail("unused argument '" + names[i] + "' to " + f + "()");
        } else {
          parts.push_back(args[i].as(ValueType::kString));
        }
      }
      std::size_t n = 0;
      bool empty_part = false;
      for (const Value& p : parts) {
        n = std::max(n, p.size());
        empty_part = empty_part || p.size() == 0;
      }
      if (f == "file.path" && empty_part) n = 0;
      std::erase_if(parts, [](const Value& p) { return p.size() == 0; });
      std::vector<Scalar> out;
      for (std::size_t i = 0; i < n; ++i) {
        std::string joined;
        for (std::size_t k = 0; k < parts.size(); ++k) {
          const Scalar& x = parts[k][i % parts[k].size()];
          joined += (k == 0 ? "" : sep) + (x.na ? std::string("NA") : x.string);
        }
        out.push_back({false, 0.0, std::move(joined)});
      }
      if (collapse) {
        std::string all;
        for (std::size_t i = 0; i < out.size(); ++i) all += (i == 0 ? "" : *collapse) + out[i].string;
        out.assign(1, Scalar{false, 0.0, std::move(all)});
      }
      return Value::of(ValueType::kString, std::move(out));
    }
    if (f == "c" || f == "min" || f == "max") {
      bool na_rm = false;
      std::vector<Value> parts;
      for (std::size_t i = 0; i < args.size(); ++i) {
        if (names[i] == "na.rm" && f != "c") {
          na_rm = args[i].is_true();
        } else if (!names[i].empty() && f != "c") {
          fail("unused argument '" + names[i] + "' to " + f + "()");
        } else {
          parts.push_back(args[i]);
        }
      }
      ValueType t = ValueType::kLogical;
      for (const Value& p : parts) t = std::max(t, p.type());
      std::vector<Scalar> all;
      for (const Value& p : parts) {
        const Value q = p.as(t);
        all.insert(all.end(), q.items().begin(), q.items().end());
      }
      if (f == "c") return Value::of(t, std::move(all));
      if (na_rm) {
        std::erase_if(all, [&](const Scalar& s) {
          return s.na || (t != ValueType::kString && std::isnan(s.number));
        });
      }
      const bool is_min = f == "min";
      if (t == ValueType::kLogical) t = ValueType::kNumber;  // min(TRUE) is 1
      if (all.empty()) {
        if (t == ValueType::kString) fail("no non-missing arguments to " + f + "()");
        return Value::number(is_min ? std::numeric_limits<double>::infinity()
                                    : -std::numeric_limits<double>::infinity());
      }
      Scalar best = all[0];
      for (const Scalar& s : all) {
        if (s.na) return Value::na(t);
        if (t != ValueType::kString && std::isnan(s.number)) return Value::number(s.number);
        const bool better = t == ValueType::kString
                                ? (is_min ? s.string < best.string : s.string > best.string)
                                : (is_min ? s.number < best.number : s.number > best.number);
        if (better) best = s;
      }
      return Value::of(t, {best});
    }
    if (f == "round") {
      need(1, 2);
      // R: any double digits (r_round_digits); NA digits make every result NA.
      Scalar digits{false, 0.0, {}};
      if (args.size() == 2) {
        const Value d = numeric_operand(args[1], "round");
        if (d.size() != 1) fail("invalid 'digits' for round(): one number expected");
        digits = d[0];
      }
      Value x = numeric_operand(args[0], f);
      std::vector<Scalar> out = x.items();
      for (Scalar& s : out) {
        if (digits.na) s.na = true;
        if (!s.na) s.number = r_round_digits(s.number, digits.number);
      }
      return Value::of(ValueType::kNumber, std::move(out));
    }
    need(1, 1);
    const Value& x = args[0];
    if (f == "as.numeric" || f == "as.double") return x.as(ValueType::kNumber);
    if (f == "as.integer") {
      std::vector<Scalar> out = x.as(ValueType::kNumber).items();
      for (Scalar& s : out) {
        if (s.na) continue;
        if (!std::isfinite(s.number) || std::fabs(s.number) > 2147483647.0) {
          s = Scalar{};
        } else {
          s.number = std::trunc(s.number);
        }
      }
      return Value::of(ValueType::kNumber, std::move(out));
    }
    if (f == "as.character") return x.as(ValueType::kString);
    if (f == "as.logical") return x.as(ValueType::kLogical);
    if (f == "is.na") {
      std::vector<Scalar> out;
      for (const Scalar& s : x.items()) {
        const bool na = s.na || (x.type() != ValueType::kString && std::isnan(s.number));
        out.push_back({false, na ? 1.0 : 0.0, {}});
      }
      return Value::of(ValueType::kLogical, std::move(out));
    }
    // One-argument maths.
    Value v = numeric_operand(x, f);
    std::vector<Scalar> out = v.items();
    for (Scalar& s : out) {
      if (s.na) continue;
      double& d = s.number;
      if (f == "floor")
        d = std::floor(d);
      else if (f == "ceiling")
        d = std::ceil(d);
      else if (f == "trunc")
        d = std::trunc(d);
      else if (f == "abs")
        d = std::fabs(d);
      else if (f == "sqrt")
        d = std::sqrt(d);
      else if (f == "exp")
        d = std::exp(d);
      else if (f == "log")
        d = std::log(d);
    }
    return Value::of(ValueType::kNumber, std::move(out));
  }

  const std::string& text_;
  const Resolver& resolve_;
};

}  // namespace

Expression Expression::parse(std::string_view text) {
  Expression e;
  e.text_ = std::string(text);
  Parser parser(e.text_);
  e.root_ = parser.parse_all(e.variables_);
  return e;
}

namespace {

rdata::Value literal_to_r(const Node& n) {
  if (n.op == "T" || n.op == "F") return rdata::symbol(n.op);  // variables in R, not constants
  const Value& v = n.literal;
  if (v.size() == 0) return rdata::null();
  const Scalar& x = v[0];
  switch (v.type()) {
    case ValueType::kLogical:
      return rdata::logicals({x.na ? rdata::kNaInteger : static_cast<int>(x.number)});
    case ValueType::kNumber:
      if (x.na) return rdata::real(rdata::na_real());
      if (!n.op.empty() && n.op.back() == 'L' && std::trunc(x.number) == x.number &&
          std::abs(x.number) <= 2147483647.0)
        return rdata::integers({static_cast<int>(x.number)});
      return rdata::real(x.number);
    case ValueType::kString:
      return x.na ? rdata::strings({std::nullopt}) : rdata::string(x.string);
  }
  return rdata::null();
}

rdata::Value node_to_r(const Node& n) {
  switch (n.kind) {
    case Node::Kind::kLiteral:
      return literal_to_r(n);
    case Node::Kind::kVariable:
      return rdata::symbol(n.op);
    case Node::Kind::kUnary:
    case Node::Kind::kBinary:
    case Node::Kind::kCall: {
      std::vector<std::pair<std::string, rdata::Value>> args;
      for (std::size_t k = 0; k < n.args.size(); ++k)
        args.emplace_back(k < n.arg_names.size() ? n.arg_names[k] : "", node_to_r(*n.args[k]));
      return rdata::call(n.op, std::move(args));
    }
  }
  return rdata::null();
}

}  // namespace

rdata::Value Expression::to_r() const { return root_ ? node_to_r(*root_) : rdata::null(); }

Value Expression::evaluate(const Resolver& resolve) const {
  if (!root_) return Value();
  Evaluator ev(text_, resolve);
  return ev.eval(*root_);
}

}  // namespace automode::race
