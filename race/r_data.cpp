#include "race/r_data.hpp"

#include <bit>
#include <cstdint>
#include <cstring>
#include <map>
#include <stdexcept>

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

}  // namespace automode::race::rdata
