#pragma once
// R values and R's serialization format (XDR, version 2, as R's save(version = 2) writes it),
// enough to write an .Rdata file that R's load() reads without R being installed
// (docs/race.md, "The irace log"): logical, integer, double and character vectors with NA,
// lists, NULL, symbols, calls (language objects) and attributes (names, class, dim, dimnames,
// row.names). A value with a "class" attribute is written as an R object (data frames and
// factors dispatch as in R). The reader takes back what the writer writes and what R's save()
// writes in an irace log (gzip-compressed or not), modelling environments and functions only
// as opaque values.
#include <climits>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace automode::race::rdata {

enum class Type {
  kNull,
  kLogical,
  kInteger,
  kReal,
  kString,
  kList,
  kSymbol,
  kCall,
  kExpression,
  kOpaque,  // read only: an environment, a function, ... (its R type name in strings[0])
};

inline constexpr int kNaInteger = INT_MIN;  // NA in logical and integer vectors
// R's NA_real_ (a NaN with 1954 in its low word; other NaNs read back as NaN, not NA).
double na_real();
bool is_na_real(double x);

struct Value {
  // Defined in r_data.cpp: `attributes` holds pairs of Value, which clang's libstdc++ cannot
  // instantiate while Value is incomplete.
  Value();
  Value(const Value&);
  Value(Value&&) noexcept;
  Value& operator=(const Value&);
  Value& operator=(Value&&) noexcept;
  ~Value();

  Type type = Type::kNull;
  std::vector<int> ints;                            // logical (1, 0, kNaInteger) and integer
  std::vector<double> reals;                        // double
  std::vector<std::optional<std::string>> strings;  // character (nullopt = NA); a symbol's name
  std::vector<Value> items;                         // list elements; a call's function, arguments
  std::vector<std::string> tags;                    // a call's argument names ("" = none)
  std::vector<std::pair<std::string, Value>> attributes;

  std::size_t size() const;
  // The attribute `name`, nullptr when there is none.
  const Value* attribute(const std::string& name) const;
  // A list's element `name` (by its "names" attribute), nullptr when there is none.
  const Value* find(const std::string& name) const;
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

// R source text for a call as R's parse() makes it (symbols, length-one constants, calls), that
// parses back to the same call: infix and prefix operators by R's precedence, parentheses only
// where the call has its own `(` nodes or the precedence needs them (and around a prefix
// operator on an operator's right, where R would read an extra `(` node of the same value);
// other calls as f(x, n = 1); negative numbers as -x (R reads `-`(x)). Throws
// std::invalid_argument for what no R text gives here: vectors, `[`, `$` and other calls of
// operator names.
std::string deparse(const Value& value);

// Reads what serialize() writes (version 2 or 3, XDR; "X\n" first); environments, functions and
// byte code are read past as opaque values. Throws std::runtime_error naming what is wrong: not
// R's format, truncated, or an R type outside the reader's scope (ALTREP objects, which version 3
// writes for compact sequences: irace 3.5 saves its log with version 2).
Value deserialize(std::string_view bytes);
// Reads the objects (name, value) of an .Rdata file's contents ("RDX2\nX\n" or "RDX3\nX\n").
std::vector<std::pair<std::string, Value>> read_rdata(std::string_view bytes);
// Reads the .Rdata file at `path`, gzip-compressed (as save() writes by default) or not; ascii,
// bzip2 and xz files are refused by name. Only a regular file of at most kMaxRDataFileBytes,
// at most kMaxRDataBytes once uncompressed (docs/inputs.md).
// Throws std::runtime_error "PATH: problem".
inline constexpr std::size_t kMaxRDataFileBytes = std::size_t{256} << 20;
inline constexpr std::size_t kMaxRDataBytes = std::size_t{1} << 30;
std::vector<std::pair<std::string, Value>> read_rdata_file(const std::string& path);
// The bytes of gzip data `raw` (one member or several, one after the other), at most
// `max_bytes` of them. Throws std::runtime_error naming the problem: "truncated gzip data",
// "N bytes after the gzip data", zlib's message for damaged data ("incorrect data check"),
// "more than N MiB once uncompressed, ...".
std::string gunzip(std::string_view raw, std::size_t max_bytes);

}  // namespace automode::race::rdata
