#include "race/r_data.hpp"

#include <fmt/format.h>
#include <zlib.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <map>
#include <stdexcept>
#include <string_view>

#include "base/files.hpp"

namespace automode::race::rdata {

namespace {

// SEXP types and flag bits of R's serialization (R Internals, "Serialization Formats").
constexpr int kSymSxp = 1, kListSxp = 2, kLangSxp = 6, kCharSxp = 9, kLglSxp = 10, kIntSxp = 13,
              kRealSxp = 14, kStrSxp = 16, kVecSxp = 19, kExprSxp = 20, kNilValue = 254,
              kRefSxp = 255;
constexpr int kIsObject = 1 << 8, kHasAttributes = 1 << 9, kHasTag = 1 << 10;
constexpr int kUtf8 = 1 << 3, kAscii = 1 << 6;  // CHARSXP levels: the string's encoding

constexpr std::uint64_t kNaRealBits = 0x7FF00000000007A2ULL;

class Writer {
 public:
  std::string out;

 private:
  std::map<std::string, int> references_;

 public:
  void integer(std::int32_t v) {
    const auto u = static_cast<std::uint32_t>(v);
    for (int shift = 24; shift >= 0; shift -= 8)
      out.push_back(static_cast<char>((u >> shift) & 0xFF));
  }
  void real(double x) {
    const auto u = std::bit_cast<std::uint64_t>(x);
    for (int shift = 56; shift >= 0; shift -= 8)
      out.push_back(static_cast<char>((u >> shift) & 0xFF));
  }
  void length(std::size_t n) {
    if (n > static_cast<std::size_t>(INT32_MAX)) throw std::length_error("R vector too long");
    integer(static_cast<std::int32_t>(n));
  }
  void chars(const std::optional<std::string>& s) {
    if (!s) {
      integer(kCharSxp);
      integer(-1);
      return;
    }
    bool ascii = true;
    for (char c : *s) ascii = ascii && static_cast<unsigned char>(c) < 0x80;
    integer(kCharSxp | ((ascii ? kAscii : kUtf8) << 12));
    length(s->size());
    out += *s;
  }
  // A symbol is written once; later occurrences refer to it by its position in the stream's
  // reference table (from 1), as R writes them.
  void symbol(const std::string& name) {
    if (auto it = references_.find(name); it != references_.end()) {
      integer((it->second << 8) | kRefSxp);
      return;
    }
    integer(kSymSxp);
    chars(name);
    references_.emplace(name, static_cast<int>(references_.size()) + 1);
  }
  void attributes(const Value& v) {
    for (const auto& [name, value] : v.attributes) {
      integer(kListSxp | kHasTag);
      symbol(name);
      item(value);
    }
    integer(kNilValue);
  }
  int flags(int type, const Value& v) const {
    int f = type;
    if (!v.attributes.empty()) f |= kHasAttributes;
    for (const auto& a : v.attributes)
      if (a.first == "class") f |= kIsObject;
    return f;
  }
  void item(const Value& v) {
    switch (v.type) {
      case Type::kNull:
        integer(kNilValue);
        return;
      case Type::kSymbol:
        symbol(*v.strings.at(0));
        return;
      case Type::kCall:
        call(v);
        return;
      case Type::kLogical:
      case Type::kInteger:
        integer(flags(v.type == Type::kLogical ? kLglSxp : kIntSxp, v));
        length(v.ints.size());
        for (int x : v.ints) integer(x);
        break;
      case Type::kReal:
        integer(flags(kRealSxp, v));
        length(v.reals.size());
        for (double x : v.reals) real(x);
        break;
      case Type::kString:
        integer(flags(kStrSxp, v));
        length(v.strings.size());
        for (const auto& s : v.strings) chars(s);
        break;
      case Type::kList:
      case Type::kExpression:
        integer(flags(v.type == Type::kList ? kVecSxp : kExprSxp, v));
        length(v.items.size());
        for (const Value& x : v.items) item(x);
        break;
      case Type::kOpaque:
        throw std::invalid_argument("an opaque R value (" + v.strings.at(0).value_or("") +
                                    ") cannot be written");
    }
    if (!v.attributes.empty()) attributes(v);
  }
  // A call is a LANGSXP node (the function) followed by LISTSXP nodes (the arguments).
  void call(const Value& v) {
    if (v.items.empty()) throw std::invalid_argument("an R call needs a function");
    integer(flags(kLangSxp, v));
    if (!v.attributes.empty()) attributes(v);
    item(v.items[0]);
    for (std::size_t k = 1; k < v.items.size(); ++k) {
      const bool tagged = k < v.tags.size() && !v.tags[k].empty();
      integer(kListSxp | (tagged ? kHasTag : 0));
      if (tagged) symbol(v.tags[k]);
      item(v.items[k]);
    }
    integer(kNilValue);
  }
};

std::vector<std::optional<std::string>> optional_strings(const std::vector<std::string>& v) {
  return {v.begin(), v.end()};
}

}  // namespace

double na_real() { return std::bit_cast<double>(kNaRealBits); }

bool is_na_real(double x) {
  return (std::bit_cast<std::uint64_t>(x) & 0xFFFFFFFFULL) == 1954 && x != x;
}

Value::Value() = default;
Value::Value(const Value&) = default;
Value::Value(Value&&) noexcept = default;
Value& Value::operator=(const Value&) = default;
Value& Value::operator=(Value&&) noexcept = default;
Value::~Value() = default;

std::size_t Value::size() const {
  switch (type) {
    case Type::kNull:
      return 0;
    case Type::kLogical:
    case Type::kInteger:
      return ints.size();
    case Type::kReal:
      return reals.size();
    case Type::kString:
      return strings.size();
    case Type::kList:
    case Type::kExpression:
    case Type::kCall:
    case Type::kOpaque:
      return items.size();
    case Type::kSymbol:
      return 1;
  }
  return 0;
}

Value Value::with(const std::string& name, Value value) && {
  for (auto& a : attributes)
    if (a.first == name) {
      a.second = std::move(value);
      return std::move(*this);
    }
  attributes.emplace_back(name, std::move(value));
  return std::move(*this);
}

const Value* Value::attribute(const std::string& name) const {
  for (const auto& a : attributes)
    if (a.first == name) return &a.second;
  return nullptr;
}

const Value* Value::find(const std::string& name) const {
  const Value* names = attribute("names");
  if (names == nullptr || names->type != Type::kString) return nullptr;
  for (std::size_t k = 0; k < names->strings.size() && k < items.size(); ++k)
    if (names->strings[k] == name) return &items[k];
  return nullptr;
}

Value null() { return {}; }

Value logicals(std::vector<int> v) {
  Value x;
  x.type = Type::kLogical;
  x.ints = std::move(v);
  return x;
}
Value logical(bool b) { return logicals({b ? 1 : 0}); }

Value integers(std::vector<int> v) {
  Value x;
  x.type = Type::kInteger;
  x.ints = std::move(v);
  return x;
}

Value reals(std::vector<double> v) {
  Value x;
  x.type = Type::kReal;
  x.reals = std::move(v);
  return x;
}
Value real(double v) { return reals({v}); }

Value strings(std::vector<std::optional<std::string>> v) {
  Value x;
  x.type = Type::kString;
  x.strings = std::move(v);
  return x;
}
Value string(const std::string& s) { return strings({s}); }

Value list(std::vector<Value> items) {
  Value x;
  x.type = Type::kList;
  x.items = std::move(items);
  return x;
}

Value named_list(std::vector<std::pair<std::string, Value>> items) {
  std::vector<Value> values;
  std::vector<std::string> names;
  for (auto& [name, value] : items) {
    names.push_back(name);
    values.push_back(std::move(value));
  }
  return list(std::move(values)).with("names", strings(optional_strings(names)));
}

Value symbol(const std::string& name) {
  Value x;
  x.type = Type::kSymbol;
  x.strings = {name};
  return x;
}

Value expression(std::vector<Value> items) {
  Value x = list(std::move(items));
  x.type = Type::kExpression;
  return x;
}

Value call(const std::string& function, std::vector<std::pair<std::string, Value>> arguments) {
  Value x;
  x.type = Type::kCall;
  x.items.push_back(symbol(function));
  x.tags.emplace_back();
  for (auto& [name, value] : arguments) {
    x.tags.push_back(name);
    x.items.push_back(std::move(value));
  }
  return x;
}

Value data_frame(std::vector<std::pair<std::string, Value>> columns) {
  const int rows = columns.empty() ? 0 : static_cast<int>(columns.front().second.size());
  for (const auto& c : columns)
    if (static_cast<int>(c.second.size()) != rows)
      throw std::invalid_argument("data frame columns of different lengths");
  return named_list(std::move(columns))
      .with("class", string("data.frame"))
      .with("row.names", integers({kNaInteger, -rows}));
}

Value matrix(Value values, int rows, int cols,
             std::optional<std::vector<std::optional<std::string>>> row_names,
             std::optional<std::vector<std::optional<std::string>>> col_names) {
  if (values.size() != static_cast<std::size_t>(rows) * static_cast<std::size_t>(cols))
    throw std::invalid_argument("matrix values do not fill its dimensions");
  Value m = std::move(values).with("dim", integers({rows, cols}));
  if (row_names || col_names)
    m = std::move(m).with("dimnames", list({row_names ? strings(*row_names) : null(),
                                            col_names ? strings(*col_names) : null()}));
  return m;
}

std::string serialize(const Value& value) {
  Writer w;
  w.out = "X\n";
  w.integer(2);                         // format version
  w.integer((4 << 16) | (2 << 8) | 2);  // written by R 4.2.2
  w.integer((2 << 16) | (3 << 8) | 0);  // readable by R >= 2.3.0
  w.item(value);
  return w.out;
}

std::string rdata_file(const std::vector<std::pair<std::string, Value>>& objects) {
  // save() serializes a pairlist of the objects, tagged with their names.
  Writer w;
  w.out = "RDX2\nX\n";
  w.integer(2);
  w.integer((4 << 16) | (2 << 8) | 2);
  w.integer((2 << 16) | (3 << 8) | 0);
  for (const auto& [name, value] : objects) {
    w.integer(kListSxp | kHasTag);
    w.symbol(name);
    w.item(value);
  }
  w.integer(kNilValue);
  return w.out;
}

namespace {

// R's operator precedence (?Syntax), higher binds tighter; atoms and calls are above all.
constexpr int kAtom = 100;

int binary_precedence(const std::string& op) {
  if (op == "^") return 14;
  if (op == ":") return 12;
  if (op.size() >= 2 && op.front() == '%' && op.back() == '%') return 11;
  if (op == "*" || op == "/") return 10;
  if (op == "+" || op == "-") return 9;
  if (op == "<" || op == ">" || op == "<=" || op == ">=" || op == "==" || op == "!=") return 8;
  if (op == "&" || op == "&&") return 6;
  if (op == "|" || op == "||") return 5;
  return 0;
}

int unary_precedence(const std::string& op) {
  if (op == "-" || op == "+") return 13;
  if (op == "!") return 7;
  return 0;
}

const std::string* function_name(const Value& v) {
  if (v.type != Type::kCall || v.items.empty() || v.items[0].type != Type::kSymbol) return nullptr;
  return &*v.items[0].strings.at(0);
}

bool is_binary(const Value& v) {
  const std::string* f = function_name(v);
  return f != nullptr && v.items.size() == 3 && binary_precedence(*f) > 0;
}

bool is_unary(const Value& v) {
  const std::string* f = function_name(v);
  return f != nullptr && v.items.size() == 2 && unary_precedence(*f) > 0;
}

bool is_negative_constant(const Value& v) {
  return (v.type == Type::kReal && v.reals.size() == 1 && std::signbit(v.reals[0]) &&
          !std::isnan(v.reals[0])) ||
         (v.type == Type::kInteger && v.ints.size() == 1 && v.ints[0] < 0 &&
          v.ints[0] != kNaInteger);
}

int precedence(const Value& v) {
  if (is_binary(v)) return binary_precedence(*function_name(v));
  if (is_unary(v)) return unary_precedence(*function_name(v));
  if (is_negative_constant(v)) return unary_precedence("-");  // written -x
  return kAtom;
}

bool is_comparison(const std::string& op) { return binary_precedence(op) == 8; }

// A name R's parser reads as a symbol without backquotes.
bool is_syntactic(const std::string& name) {
  if (name.empty() || name == "...") return !name.empty();
  const unsigned char first = static_cast<unsigned char>(name[0]);
  if (!(std::isalpha(first) || first == '.')) return false;
  if (first == '.' && name.size() > 1 && std::isdigit(static_cast<unsigned char>(name[1])))
    return false;
  for (char c : name)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '_')) return false;
  static const char* const kReserved[] = {
      "if",   "else",  "repeat", "while",       "function", "for",
      "next", "break", "in",     "TRUE",        "FALSE",    "NULL",
      "Inf",  "NaN",   "NA",     "NA_integer_", "NA_real_", "NA_character_"};
  for (const char* r : kReserved)
    if (name == r) return false;
  return true;
}

std::string symbol_text(const std::string& name) {
  if (is_syntactic(name) || name == "Inf" || name == "NaN" || name == "T" || name == "F")
    return name;
  std::string out = "`";
  for (char c : name) {
    if (c == '`' || c == '\\') out += '\\';
    out += c;
  }
  return out + "`";
}

// Only the escapes race::Expression reads back (quote, backslash, newline, tab): base::quoted
// also writes \\r and \\xNN, which the expression parser would not read back as the same text.
std::string quoted(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') {
      out += '\\';
      out += c;
    } else if (c == '\n') {
      out += "\\n";
    } else if (c == '\t') {
      out += "\\t";
    } else {
      out += c;
    }
  }
  return out + "\"";
}

std::string constant(const Value& v) {
  if (v.size() != 1 || !v.attributes.empty())
    throw std::invalid_argument("R source has no constant of length " + std::to_string(v.size()));
  switch (v.type) {
    case Type::kLogical:
      return v.ints[0] == kNaInteger ? "NA" : v.ints[0] != 0 ? "TRUE" : "FALSE";
    case Type::kInteger:
      return v.ints[0] == kNaInteger ? "NA_integer_" : std::to_string(v.ints[0]) + "L";
    case Type::kReal: {
      const double x = v.reals[0];
      if (is_na_real(x)) return "NA_real_";
      if (x != x) return "NaN";
      if (x == std::numeric_limits<double>::infinity()) return "Inf";
      if (x == -std::numeric_limits<double>::infinity()) return "-Inf";
      // The shortest text that reads back as the same double (a negative one reads back as
      // R's call `-`(x), the same number).
      char buffer[32];
      for (int digits = 1; digits <= 17; ++digits) {
        std::snprintf(buffer, sizeof buffer, "%.*g", digits, x);
        if (std::strtod(buffer, nullptr) == x) break;
      }
      return buffer;
    }
    case Type::kString:
      return v.strings[0] ? quoted(*v.strings[0]) : "NA_character_";
    default:
      throw std::invalid_argument("not an R constant");
  }
}

std::string deparse_item(const Value& v) {
  switch (v.type) {
    case Type::kNull:
      return "NULL";
    case Type::kSymbol:
      return symbol_text(*v.strings.at(0));
    case Type::kCall:
      break;
    default:
      return constant(v);
  }
  if (v.items.empty()) throw std::invalid_argument("an R call needs a function");
  const std::string* name = function_name(v);
  if (name != nullptr && !is_syntactic(*name) && *name != "(" && !is_binary(v) && !is_unary(v))
    throw std::invalid_argument("deparse: no R text for a call of " + *name);
  const std::string* f = function_name(v);
  if (f != nullptr && *f == "(" && v.items.size() == 2) return "(" + deparse_item(v.items[1]) + ")";
  if (is_binary(v)) {
    const int p = binary_precedence(*f);
    const bool right_assoc = *f == "^";
    const int left = precedence(v.items[1]), right = precedence(v.items[2]);
    std::string a = deparse_item(v.items[1]), b = deparse_item(v.items[2]);
    // Comparisons do not chain in R (a == b == c is an error): an equal one on the left too.
    if (left < p || (left == p && (right_assoc || is_comparison(*f)))) a = "(" + a + ")";
    if (right < p || (right == p && !right_assoc)) b = "(" + b + ")";
    const bool tight = *f == "^" || *f == ":";
    return a + (tight ? *f : " " + *f + " ") + b;
  }
  if (is_unary(v)) {
    std::string a = deparse_item(v.items[1]);
    if (precedence(v.items[1]) < unary_precedence(*f)) a = "(" + a + ")";
    return *f + a;
  }
  std::string out = f != nullptr ? *f : "(" + deparse_item(v.items[0]) + ")";
  out += '(';
  for (std::size_t k = 1; k < v.items.size(); ++k) {
    if (k > 1) out += ", ";
    if (k < v.tags.size() && !v.tags[k].empty()) out += v.tags[k] + " = ";
    out += deparse_item(v.items[k]);
  }
  return out + ")";
}

}  // namespace

std::string deparse(const Value& value) { return deparse_item(value); }

namespace {

// The other SEXP types and special codes the reader meets (R Internals, "Serialization Formats").
constexpr int kNilSxp = 0, kClosSxp = 3, kEnvSxp = 4, kPromSxp = 5, kSpecialSxp = 7,
              kBuiltinSxp = 8, kCplxSxp = 15, kDotSxp = 17, kBcodeSxp = 21, kExtptrSxp = 22,
              kWeakrefSxp = 23, kRawSxp = 24, kS4Sxp = 25, kGlobalEnv = 253, kUnboundValue = 252,
              kMissingArg = 251, kBaseNamespace = 250, kNamespaceSxp = 249, kPackageSxp = 248,
              kPersistSxp = 247, kEmptyEnv = 242, kBaseEnv = 241, kAltrepSxp = 238, kBcRepDef = 244,
              kBcRepRef = 243, kAttrLangSxp = 240, kAttrListSxp = 239;
// Nesting beyond this is refused, not a stack overflow (a sanitizer build has large frames);
// irace logs nest a few levels, a condition of 100 chained terms 100.
constexpr int kMaxDepth = 400;

Value opaque(const std::string& kind) {
  Value x;
  x.type = Type::kOpaque;
  x.strings = {kind};
  return x;
}

class Reader {
 public:
  explicit Reader(std::string_view bytes) : bytes_(bytes) {}

  std::size_t at() const { return at_; }
  bool done() const { return at_ == bytes_.size(); }

  std::string_view take(std::size_t n) {
    if (bytes_.size() - at_ < n) throw std::runtime_error("truncated R data");
    const std::string_view out = bytes_.substr(at_, n);
    at_ += n;
    return out;
  }
  std::int32_t integer() {
    const std::string_view b = take(4);
    std::uint32_t u = 0;
    for (char c : b) u = (u << 8) | static_cast<unsigned char>(c);
    return static_cast<std::int32_t>(u);
  }
  double real() {
    const std::string_view b = take(8);
    std::uint64_t u = 0;
    for (char c : b) u = (u << 8) | static_cast<unsigned char>(c);
    return std::bit_cast<double>(u);
  }
  // A length; every element takes at least `element_bytes` bytes of what is left, so a longer
  // length is a damaged stream (and never a huge allocation).
  std::size_t length(std::size_t element_bytes = 1) {
    const std::int32_t n = integer();
    if (n == -1) throw std::runtime_error("R long vectors are not supported");
    if (n < 0) throw std::runtime_error("a negative R length");
    if (static_cast<std::size_t>(n) > (bytes_.size() - at_) / element_bytes)
      throw std::runtime_error("truncated R data");
    return static_cast<std::size_t>(n);
  }

  // The header after "X\n": format version 2 or 3 (3 names the native encoding).
  void header() {
    if (take(2) != "X\n") throw std::runtime_error("not R's XDR serialization format");
    const std::int32_t version = integer();
    integer();  // written by R version
    integer();  // readable by R version
    if (version == 3) {
      const std::size_t n = length();
      take(n);  // native encoding
    } else if (version != 2) {
      throw std::runtime_error("R serialization version " + std::to_string(version) +
                               " is not supported (2 and 3 are)");
    }
  }

  Value item(int depth = 0) { return item_with_flags(integer(), depth); }

  // A pairlist's nodes (LISTSXP), the first node's flags read: (tag, value) in order.
  std::vector<std::pair<std::string, Value>> pairlist(int flags, int depth) {
    std::vector<std::pair<std::string, Value>> out;
    while ((flags & 0xFF) == kListSxp) {
      if (flags & kHasAttributes) item(depth + 1);  // a pairlist node's own attributes
      std::string tag;
      if (flags & kHasTag) tag = symbol_name(item(depth + 1));
      Value value = item(depth + 1);
      out.emplace_back(std::move(tag), std::move(value));
      flags = integer();
    }
    if ((flags & 0xFF) != kNilValue) throw std::runtime_error("a dotted R pairlist");
    return out;
  }

 private:
  std::string_view bytes_;
  std::size_t at_ = 0;
  std::vector<Value> references_;

  static std::string symbol_name(const Value& v) {
    if (v.type != Type::kSymbol) throw std::runtime_error("an R tag that is not a symbol");
    return *v.strings.at(0);
  }

  std::optional<std::string> chars() {
    const std::int32_t flags = integer();
    if ((flags & 0xFF) != kCharSxp) throw std::runtime_error("an R string that is not a CHARSXP");
    const std::int32_t n = integer();
    if (n == -1) return std::nullopt;
    if (n < 0) throw std::runtime_error("a negative R string length");
    return std::string(take(static_cast<std::size_t>(n)));
  }

  std::vector<std::pair<std::string, Value>> attributes(int depth) {
    return pairlist(integer(), depth);
  }

  void read_attributes(int flags, Value* v, int depth) {
    if (flags & kHasAttributes) v->attributes = attributes(depth);
  }

  // Compiled code (the functions of an environment R saved): read past, not modelled.
  void byte_code(int depth) {
    if (depth > kMaxDepth) throw std::runtime_error("R data nested too deeply");
    item(depth + 1);  // the instructions
    const std::size_t n = length(4);
    for (std::size_t k = 0; k < n; ++k) {
      const int type = integer();
      if (type == kBcodeSxp)
        byte_code(depth + 1);
      else
        byte_code_language(type, depth + 1);
    }
  }
  void byte_code_language(int type, int depth) {
    if (depth > kMaxDepth) throw std::runtime_error("R data nested too deeply");
    if (type == kBcRepRef) {
      integer();
      return;
    }
    if (type != kBcRepDef && type != kLangSxp && type != kListSxp && type != kAttrLangSxp &&
        type != kAttrListSxp) {
      item(depth + 1);
      return;
    }
    if (type == kBcRepDef) {
      integer();  // position
      type = integer();
    }
    if (type == kAttrLangSxp || type == kAttrListSxp) item(depth + 1);
    item(depth + 1);                           // tag
    byte_code_language(integer(), depth + 1);  // car
    byte_code_language(integer(), depth + 1);  // cdr
  }

  Value item_with_flags(std::int32_t flags, int depth) {
    if (depth > kMaxDepth) throw std::runtime_error("R data nested too deeply");
    const int type = flags & 0xFF;
    switch (type) {
      case kNilValue:
      case kNilSxp:
        return null();
      case kEmptyEnv:
        return opaque("emptyenv");
      case kBaseEnv:
        return opaque("baseenv");
      case kGlobalEnv:
        return opaque("globalenv");
      case kUnboundValue:
        return opaque("unbound");
      case kMissingArg:
        return opaque("missing");
      case kBaseNamespace:
        return opaque("namespace:base");
      case kRefSxp: {
        int index = flags >> 8;
        if (index == 0) index = integer();
        if (index < 1 || static_cast<std::size_t>(index) > references_.size())
          throw std::runtime_error("an R reference to nothing");
        return references_[static_cast<std::size_t>(index) - 1];
      }
      case kPersistSxp:
      case kNamespaceSxp:
      case kPackageSxp: {
        if (integer() != 0) throw std::runtime_error("a damaged R name vector");
        const std::size_t n = length(8);
        for (std::size_t k = 0; k < n; ++k) chars();
        references_.push_back(opaque(type == kPackageSxp ? "package" : "namespace"));
        return references_.back();
      }
      case kSymSxp: {
        const std::optional<std::string> name = chars();
        references_.push_back(symbol(name.value_or("NA")));
        return references_.back();
      }
      case kEnvSxp: {
        integer();  // locked
        // Referred to before its contents are read; those are not modelled.
        const std::size_t slot = references_.size();
        references_.push_back(opaque("environment"));
        for (int k = 0; k < 4; ++k) item(depth + 1);  // enclosure, frame, hash table, attributes
        return references_[slot];
      }
      case kListSxp: {
        std::vector<std::pair<std::string, Value>> nodes = pairlist(flags, depth);
        Value v = named_list(std::move(nodes));
        return v;
      }
      case kLangSxp: {
        Value v;
        v.type = Type::kCall;
        if (flags & kHasAttributes) v.attributes = attributes(depth);
        if (flags & kHasTag) item(depth + 1);
        v.items.push_back(item(depth + 1));
        v.tags.emplace_back();
        const std::int32_t next = integer();
        if ((next & 0xFF) == kListSxp) {
          for (auto& [tag, value] : pairlist(next, depth)) {
            v.tags.push_back(std::move(tag));
            v.items.push_back(std::move(value));
          }
        } else if ((next & 0xFF) != kNilValue) {
          throw std::runtime_error("a damaged R call");
        }
        return v;
      }
      case kClosSxp:
      case kPromSxp:
      case kDotSxp: {
        if (flags & kHasAttributes) item(depth + 1);
        if (flags & kHasTag) item(depth + 1);
        item(depth + 1);
        item(depth + 1);
        return opaque(type == kClosSxp ? "closure" : type == kPromSxp ? "promise" : "...");
      }
      case kSpecialSxp:
      case kBuiltinSxp: {
        const std::size_t n = length();
        take(n);
        Value out = opaque("builtin");
        read_attributes(flags, &out, depth);
        return out;
      }
      case kCharSxp:
        throw std::runtime_error("an R CHARSXP outside a character vector");
      case kLglSxp:
      case kIntSxp: {
        const std::size_t n = length(4);
        std::vector<int> v(n);
        for (int& x : v) x = integer();
        Value out = type == kLglSxp ? logicals(std::move(v)) : integers(std::move(v));
        read_attributes(flags, &out, depth);
        return out;
      }
      case kRealSxp: {
        const std::size_t n = length(8);
        std::vector<double> v(n);
        for (double& x : v) x = real();
        Value out = reals(std::move(v));
        read_attributes(flags, &out, depth);
        return out;
      }
      case kCplxSxp:
      case kRawSxp: {
        const std::size_t n = length(type == kCplxSxp ? 16 : 1);
        take(type == kCplxSxp ? 16 * n : n);
        Value out = opaque(type == kCplxSxp ? "complex" : "raw");
        read_attributes(flags, &out, depth);
        return out;
      }
      case kStrSxp: {
        const std::size_t n = length(8);
        std::vector<std::optional<std::string>> v;
        v.reserve(n);
        for (std::size_t k = 0; k < n; ++k) v.push_back(chars());
        Value out = strings(std::move(v));
        read_attributes(flags, &out, depth);
        return out;
      }
      case kVecSxp:
      case kExprSxp: {
        const std::size_t n = length(4);
        std::vector<Value> v;
        v.reserve(n);
        for (std::size_t k = 0; k < n; ++k) v.push_back(item(depth + 1));
        Value out = type == kVecSxp ? list(std::move(v)) : expression(std::move(v));
        read_attributes(flags, &out, depth);
        return out;
      }
      case kExtptrSxp: {
        const std::size_t slot = references_.size();
        references_.push_back(opaque("externalptr"));
        item(depth + 1);  // protected value
        item(depth + 1);  // tag
        if (flags & kHasAttributes) attributes(depth);
        return references_[slot];
      }
      case kWeakrefSxp: {
        references_.push_back(opaque("weakref"));
        if (flags & kHasAttributes) attributes(depth);
        return references_.back();
      }
      case kS4Sxp: {
        Value out = opaque("S4");
        read_attributes(flags, &out, depth);
        return out;
      }
      case kBcodeSxp: {
        integer();  // the number of shared language cells
        byte_code(depth + 1);
        Value out = opaque("bytecode");
        read_attributes(flags, &out, depth);
        return out;
      }
      case kAltrepSxp:
        throw std::runtime_error("R ALTREP objects are not supported (save with version = 2)");
      default:
        throw std::runtime_error("unknown R type " + std::to_string(type));
    }
  }
};

}  // namespace

Value deserialize(std::string_view bytes) {
  Reader r(bytes);
  r.header();
  Value v = r.item();
  if (!r.done()) throw std::runtime_error("bytes after the R value");
  return v;
}

std::vector<std::pair<std::string, Value>> read_rdata(std::string_view bytes) {
  if (bytes.substr(0, 5) == "RDA2\n" || bytes.substr(0, 5) == "RDA3\n" ||
      bytes.substr(0, 5) == "RDB2\n" || bytes.substr(0, 5) == "RDB3\n")
    throw std::runtime_error(
        "an R data file saved with ascii = TRUE, which is not read: save it "
        "with R's defaults");
  if (bytes.substr(0, 5) != "RDX2\n" && bytes.substr(0, 5) != "RDX3\n")
    throw std::runtime_error("not an R data file (.Rdata as save() writes it, gzip or plain)");
  Reader r(bytes.substr(5));
  r.header();
  std::vector<std::pair<std::string, Value>> objects = r.pairlist(r.integer(), 0);
  if (!r.done()) throw std::runtime_error("bytes after the R objects");
  return objects;
}

std::string gunzip(std::string_view raw, std::size_t max_bytes) {
  if (raw.size() > std::numeric_limits<uInt>::max())
    throw std::runtime_error("more than 4 GiB of gzip data, the most read at once");
  std::string bytes;
  z_stream z{};
  if (inflateInit2(&z, 15 + 16) != Z_OK) throw std::runtime_error("cannot inflate");
  z.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(raw.data()));
  z.avail_in = static_cast<uInt>(raw.size());
  char buffer[1 << 16];
  std::string problem;
  while (problem.empty()) {
    z.next_out = reinterpret_cast<Bytef*>(buffer);
    z.avail_out = sizeof buffer;
    const int code = inflate(&z, Z_NO_FLUSH);
    const std::size_t produced = sizeof buffer - z.avail_out;
    // Refused before it is kept: a small bomb never costs more than the cap.
    if (bytes.size() + produced > max_bytes) {
      problem = fmt::format("more than {} once uncompressed, the most an R data file may be",
                            max_bytes % (std::size_t{1} << 20) == 0
                                ? fmt::format("{} MiB", max_bytes >> 20)
                                : fmt::format("{} bytes", max_bytes));
      break;
    }
    bytes.append(buffer, produced);
    if (code == Z_STREAM_END && z.avail_in == 0) break;
    if (code == Z_STREAM_END) {
      // Another member follows (as gzip -c a b > c writes), or bytes that are none.
      if (z.avail_in < 2 || z.next_in[0] != 0x1f || z.next_in[1] != 0x8b)
        problem = fmt::format("{} bytes after the gzip data", z.avail_in);
      else
        inflateReset(&z);
    } else if (code == Z_BUF_ERROR && z.avail_in == 0) {
      problem = "truncated gzip data";
    } else if (code != Z_OK) {
      problem = z.msg != nullptr ? z.msg : "damaged gzip data";
    }
  }
  inflateEnd(&z);
  if (!problem.empty()) throw std::runtime_error(problem);
  return bytes;
}

std::vector<std::pair<std::string, Value>> read_rdata_file(const std::string& path) {
  // Only a regular file (docs/inputs.md): /dev/zero or a fifo would be read until memory runs
  // out, or forever.
  base::FileText file = base::read_regular_file(path, kMaxRDataFileBytes);
  if (const std::string problem = base::file_problem(path, file, "Rdata file", kMaxRDataFileBytes);
      !problem.empty())
    throw std::runtime_error(problem);
  const std::string& raw = file.text;
  if (raw.starts_with("BZh") || raw.starts_with(std::string_view("\xfd"
                                                                 "7zXZ\0",
                                                                 6)))
    throw std::runtime_error(path +
                             ": a bzip2 or xz-compressed R data file, which is not read: "
                             "save it with R's default compress = TRUE (gzip)");
  if (!raw.starts_with("\x1f\x8b")) {
    try {
      return read_rdata(raw);
    } catch (const std::runtime_error& e) {
      throw std::runtime_error(path + ": " + e.what());
    }
  }
  std::string bytes;
  try {
    bytes = gunzip(raw, kMaxRDataBytes);
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(path + ": " + e.what());
  }
  try {
    return read_rdata(bytes);
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(path + ": " + e.what());
  }
}

}  // namespace automode::race::rdata
