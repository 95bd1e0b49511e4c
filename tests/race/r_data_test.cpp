// race/r_data against R's own serialization: each value is built as
// tests/data/race/rdata/make.R builds it in R, and serializes to the same bytes as R's
// serialize(x, NULL, xdr = TRUE, version = 2) (R 4.2.2's, stored in serialized.tsv).
#include "race/r_data.hpp"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iterator>
#include <limits>
#include <map>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "race/expression.hpp"

namespace automode::race::rdata {
namespace {

std::map<std::string, std::string> r_serialized() {
  std::map<std::string, std::string> out;
  std::ifstream in(std::string(AUTOMODE_SOURCE_DIR) + "/tests/data/race/rdata/serialized.tsv");
  std::string line;
  std::getline(in, line);  // header
  while (std::getline(in, line)) {
    const std::size_t tab = line.find('\t');
    out[line.substr(0, tab)] = line.substr(tab + 1);
  }
  return out;
}

// expressions.tsv (from make.R): each text and the hexadecimal of the call R's parse() makes.
std::vector<std::pair<std::string, std::string>> r_expressions() {
  std::vector<std::pair<std::string, std::string>> out;
  std::ifstream in(std::string(AUTOMODE_SOURCE_DIR) + "/tests/data/race/rdata/expressions.tsv");
  std::string line;
  std::getline(in, line);  // header
  while (std::getline(in, line)) {
    const std::size_t tab = line.find('\t');
    out.emplace_back(line.substr(0, tab), line.substr(tab + 1));
  }
  return out;
}

std::string unhex(const std::string& digits) {
  std::string out;
  for (std::size_t k = 0; k + 1 < digits.size(); k += 2)
    out.push_back(static_cast<char>(std::stoi(digits.substr(k, 2), nullptr, 16)));
  return out;
}

std::string hex(const std::string& bytes) {
  static const char* const kDigits = "0123456789abcdef";
  std::string out;
  for (unsigned char c : bytes) {
    out.push_back(kDigits[c >> 4]);
    out.push_back(kDigits[c & 15]);
  }
  return out;
}

std::map<std::string, Value> cases() {
  const double inf = std::numeric_limits<double>::infinity();
  return {
      {"named_list", named_list({{"a", integers({1})},
                                 {"b", string("x")},
                                 {"c", reals({1.5, na_real()})},
                                 {"d", logicals({kNaInteger})},
                                 {"e", null()}})},
      {"data_frame", data_frame({{"x", reals({1, 2})}, {"s", strings({"a", "b"})}})},
      {"call",
       call("&", {{"", call("==", {{"", symbol("a")}, {"", string("x")}})},
                  {"", call("%in%", {{"", symbol("b")},
                                     {"", call("c", {{"", string("u")}, {"", string("v")}})}})}})},
      {"named_arguments", call("f", {{"x", real(1)}, {"", real(2)}})},
      {"matrix",
       matrix(reals({1, na_real(), 3, 4}), 2, 2, std::vector<std::optional<std::string>>{"1", "2"},
              std::vector<std::optional<std::string>>{"a", "b"})},
      {"logicals", logicals({1, 0, kNaInteger})},
      {"strings", strings({"\xc3\xa9t\xc3\xa9", std::nullopt, ""})},
      {"integers", integers({-1, kNaInteger, 2147483647})},
      {"special_reals", reals({inf, -inf, std::nan(""), 0.1 + 0.2, -0.0})},
      {"null", null()},
  };
}

TEST(RData, SerializesAsR) {
  const std::map<std::string, Value> cases = automode::race::rdata::cases();
  const std::map<std::string, std::string> r = r_serialized();
  ASSERT_EQ(r.size(), cases.size());
  for (const auto& [name, value] : cases) {
    SCOPED_TRACE(name);
    ASSERT_TRUE(r.count(name));
    EXPECT_EQ(hex(serialize(value)), r.at(name));
  }
}

// Conditions and forbidden expressions become the calls R's parse() makes of them
// (expressions.tsv, from make.R): parentheses, T and Inf as symbols, 2L an integer.
TEST(RData, ExpressionsAreTheCallsRParses) {
  const auto expressions = r_expressions();
  for (const auto& [text, r_hex] : expressions)
    EXPECT_EQ(hex(serialize(Expression::parse(text).to_r())), r_hex) << text;
  EXPECT_EQ(expressions.size(), 12u);
}

TEST(RData, NaRealIsRsNaNotAnyNaN) {
  EXPECT_TRUE(is_na_real(na_real()));
  EXPECT_TRUE(std::isnan(na_real()));
  EXPECT_FALSE(is_na_real(std::nan("")));
  EXPECT_FALSE(is_na_real(1954.0));
}

TEST(RData, AnRdataFileIsTheTaggedPairlistOfItsObjects) {
  const std::string file = rdata_file({{"x", integers({1})}});
  // "RDX2\n", then the stream: a LISTSXP node tagged with the symbol "x", its value, NULL.
  EXPECT_EQ(hex(file), hex("RDX2\n") +
                           "580a0000000200040202000203000000040200000001000400090000000178"
                           "0000000d0000000100000001000000fe");
}

TEST(RData, ShapesAreChecked) {
  EXPECT_THROW(data_frame({{"x", reals({1, 2})}, {"y", reals({1})}}), std::invalid_argument);
  EXPECT_THROW(matrix(reals({1, 2, 3}), 2, 2), std::invalid_argument);
}

// The reader takes back every value R serialized (serialized.tsv, expressions.tsv): read, then
// written again, each gives R's bytes; and what the writer writes reads back the same.
TEST(RData, ReadsBackWhatRAndTheWriterSerialize) {
  for (const auto& [name, r_hex] : r_serialized()) {
    SCOPED_TRACE(name);
    EXPECT_EQ(hex(serialize(deserialize(unhex(r_hex)))), r_hex);
  }
  for (const auto& [text, r_hex] : r_expressions())
    EXPECT_EQ(hex(serialize(deserialize(unhex(r_hex)))), r_hex) << text;
  const Value a = deserialize(serialize(cases().at("named_list")));
  ASSERT_EQ(a.type, Type::kList);
  ASSERT_NE(a.find("c"), nullptr);
  EXPECT_EQ(a.find("c")->reals.at(0), 1.5);
  EXPECT_TRUE(is_na_real(a.find("c")->reals.at(1)));
  EXPECT_EQ(a.find("d")->ints, std::vector<int>{kNaInteger});
  EXPECT_EQ(a.find("e")->type, Type::kNull);
  EXPECT_EQ(a.find("z"), nullptr);
  const auto objects = read_rdata(rdata_file({{"x", integers({1})}, {"y", string("s")}}));
  ASSERT_EQ(objects.size(), 2u);
  EXPECT_EQ(objects[0].first, "x");
  EXPECT_EQ(objects[0].second.ints, std::vector<int>{1});
  EXPECT_EQ(objects[1].first, "y");
  EXPECT_EQ(objects[1].second.strings.at(0), "s");
}

// R's typeof() of a value the reader made.
std::string r_type(const Value& v) {
  switch (v.type) {
    case Type::kNull:
      return "NULL";
    case Type::kLogical:
      return "logical";
    case Type::kInteger:
      return "integer";
    case Type::kReal:
      return "double";
    case Type::kString:
      return "character";
    case Type::kList:
      return "list";
    case Type::kSymbol:
      return "symbol";
    case Type::kCall:
      return "language";
    case Type::kExpression:
      return "expression";
    case Type::kOpaque:
      return *v.strings.at(0);
  }
  return "?";
}

// The lines tests/data/race/rdata/facts.R prints, for a value the reader made.
void facts(const Value& v, const std::string& path, std::vector<std::string>* out) {
  std::string shown;
  const bool atomic = v.type == Type::kReal || v.type == Type::kInteger ||
                      v.type == Type::kLogical || v.type == Type::kString;
  const std::size_t n = atomic ? std::min<std::size_t>(3, v.size()) : 0;
  for (std::size_t k = 0; k < n; ++k) {
    if (k > 0) shown += ',';
    if (v.type == Type::kReal)
      shown += is_na_real(v.reals[k]) ? std::string("NA") : fmt::format("{:.17g}", v.reals[k]);
    else if (v.type == Type::kInteger)
      shown += v.ints[k] == kNaInteger ? std::string("NA") : std::to_string(v.ints[k]);
    else if (v.type == Type::kLogical)
      shown += v.ints[k] == kNaInteger ? "NA" : v.ints[k] != 0 ? "TRUE" : "FALSE";
    else if (v.type == Type::kString)
      shown += v.strings[k].value_or("NA");
  }
  const bool is_environment = v.type == Type::kOpaque && v.strings.at(0) == "environment";
  // R's length() of an environment counts its objects, which the reader does not keep.
  out->push_back(path + "\t" + r_type(v) + "\t" +
                 (is_environment ? std::string("env") : std::to_string(v.size())) + "\t" + shown);
  if (v.type != Type::kList && v.type != Type::kExpression) return;
  const Value* names = v.attribute("names");
  for (std::size_t k = 0; k < v.items.size(); ++k) {
    const bool named = names != nullptr && k < names->strings.size() && names->strings[k] &&
                       !names->strings[k]->empty();
    facts(v.items[k], path + (named ? "$" + *names->strings[k] : fmt::format("[[{}]]", k + 1)),
          out);
  }
}

// The reader reads the gzip-compressed log R irace 3.5 saved (tests/data/race/irace-log/
// r-irace.Rdata), every value as R reads it (r-irace-facts.tsv, from facts.R): its type,
// length and first elements, environments included as opaque values.
TEST(RData, ReadsTheLogRIraceWrote) {
  const std::string data = std::string(AUTOMODE_SOURCE_DIR) + "/tests/data/race";
  const auto objects = read_rdata_file(data + "/irace-log/r-irace.Rdata");
  ASSERT_EQ(objects.size(), 1u);
  EXPECT_EQ(objects[0].first, "iraceResults");
  std::vector<std::string> ours;
  facts(objects[0].second, "iraceResults", &ours);
  std::ifstream in(data + "/rdata/r-irace-facts.tsv");
  std::string line;
  std::getline(in, line);  // header
  std::vector<std::string> r;
  while (std::getline(in, line)) {
    if (line.find("\tenvironment\t") != std::string::npos)
      line = line.substr(0, line.find("\tenvironment\t")) + "\tenvironment\tenv\t";
    r.push_back(line);
  }
  ASSERT_GT(r.size(), 150u);
  EXPECT_EQ(ours.size(), r.size());
  for (std::size_t k = 0; k < std::min(ours.size(), r.size()); ++k) EXPECT_EQ(ours[k], r[k]);
}

// deparse() gives R text that parses (race::Expression, as R's parse()) back to the same call:
// every call R parsed in expressions.tsv, and calls built without their parentheses.
TEST(RData, DeparseGivesTextThatParsesToTheSameCall) {
  for (const auto& [text, r_hex] : r_expressions()) {
    const std::string again = deparse(deserialize(unhex(r_hex)));
    EXPECT_EQ(hex(serialize(Expression::parse(again).to_r())), r_hex) << text << " -> " << again;
  }
  const Value a = symbol("a"), b = symbol("b"), c = symbol("c");
  const auto op = [](const std::string& f, Value x, Value y) {
    return call(f, {{"", std::move(x)}, {"", std::move(y)}});
  };
  EXPECT_EQ(deparse(op("-", op("-", a, b), c)), "a - b - c");
  EXPECT_EQ(deparse(op("-", a, op("-", b, c))), "a - (b - c)");
  EXPECT_EQ(deparse(op("^", a, op("^", b, c))), "a^b^c");
  EXPECT_EQ(deparse(op("^", op("^", a, b), c)), "(a^b)^c");
  EXPECT_EQ(deparse(op("*", op("+", a, b), c)), "(a + b) * c");
  EXPECT_EQ(deparse(op("&", op("==", a, string("x")),
                       op("%in%", b, call("c", {{"", real(1)}, {"", real(0.1)}})))),
            "a == \"x\" & b %in% c(1, 0.1)");
  EXPECT_EQ(deparse(call("!", {{"", op("|", a, b)}})), "!(a | b)");
  EXPECT_EQ(deparse(call("-", {{"", op("^", a, b)}})), "-a^b");
  EXPECT_EQ(deparse(call("f", {{"x", integers({2})}, {"", logicals({kNaInteger})}})),
            "f(x = 2L, NA)");
  EXPECT_EQ(deparse(string("say \"hi\"\\")), "\"say \\\"hi\\\"\\\\\"");
  // Numbers R's parse() never makes a constant of: negative ones read back as `-`(x).
  EXPECT_EQ(deparse(real(-5)), "-5");
  EXPECT_EQ(deparse(op("^", real(-2), real(2))), "(-2)^2");
  EXPECT_EQ(deparse(op("-", a, real(-0.5))), "a - -0.5");
  EXPECT_EQ(deparse(op("==", op("==", a, b), c)), "(a == b) == c");
  EXPECT_EQ(deparse(op("<", symbol("my var"), symbol("_x"))), "`my var` < `_x`");
  EXPECT_THROW(deparse(reals({1, 2})), std::invalid_argument);
  EXPECT_THROW(deparse(op("[", a, real(1))), std::invalid_argument);
}

// Damaged data is an error naming what is wrong, never a crash (fuzzed too: fuzz/rdata).
// gzip as R's save() and gzip(1) write it: members one after the other, each checked; anything
// else after them, a bad check value, a cut and more than the cap are named.
TEST(RData, GunzipReadsMembersAndNamesEveryProblem) {
  std::ifstream in(std::string(AUTOMODE_SOURCE_DIR) + "/tests/data/race/irace-log/r-irace.Rdata",
                   std::ios::binary);
  const std::string raw((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  ASSERT_GT(raw.size(), 100u);
  ASSERT_EQ(raw.substr(0, 2), "\x1f\x8b");
  const std::string once = gunzip(raw, kMaxRDataBytes);
  EXPECT_EQ(once.substr(0, 5), "RDX2\n");
  EXPECT_EQ(gunzip(raw + raw, kMaxRDataBytes), once + once);
  const auto problem = [](const std::string& data, std::size_t cap) {
    try {
      gunzip(data, cap);
    } catch (const std::runtime_error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(problem(raw + "xyz", kMaxRDataBytes), "3 bytes after the gzip data");
  EXPECT_EQ(problem(raw.substr(0, raw.size() / 2), kMaxRDataBytes), "truncated gzip data");
  std::string bad_crc = raw;
  bad_crc[bad_crc.size() - 8] ^= 1;  // the CRC-32 of the trailer
  EXPECT_EQ(problem(bad_crc, kMaxRDataBytes), "incorrect data check");
  EXPECT_EQ(problem(raw, once.size() - 1),
            fmt::format("more than {} bytes once uncompressed, the most an R data file may be",
                        once.size() - 1));
  EXPECT_EQ(problem(raw, once.size()), "no error");
}

TEST(RData, DamagedDataIsAnError) {
  const std::string good = rdata_file({{"x", reals({1, 2, 3})}});
  const auto message = [](const std::string& bytes) {
    try {
      read_rdata(bytes);
    } catch (const std::runtime_error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(message("hello"), "not an R data file (.Rdata as save() writes it, gzip or plain)");
  EXPECT_EQ(message("RDA2\nA\n"),
            "an R data file saved with ascii = TRUE, which is not read: save it with R's defaults");
  EXPECT_EQ(message("RDX2\nA\n"), "not R's XDR serialization format");
  for (std::size_t cut = 5; cut < good.size(); ++cut)
    EXPECT_EQ(message(good.substr(0, cut)), "truncated R data") << cut;
  EXPECT_EQ(message(good + "x"), "bytes after the R objects");
  std::string huge = good;
  // The end of `good`: the vector's flags, its length, 3 doubles, NULL (4 + 4 + 24 + 4 bytes).
  huge[huge.size() - 32] = 0x7f;  // the length's first byte
  EXPECT_EQ(message(huge), "truncated R data");
  std::string unknown = good;
  unknown[unknown.size() - 33] = 99;  // the flags' last byte: the type
  EXPECT_EQ(message(unknown), "unknown R type 99");
  // The header and the object's tag, then lists of one list, 5,000 deep.
  std::string deep = "RDX2\nX\n" + good.substr(7, 12 + 17);
  for (int k = 0; k < 5000; ++k) deep += std::string("\0\0\0\x13\0\0\0\x01", 8);
  EXPECT_EQ(message(deep), "R data nested too deeply");
  const std::string missing = "/no/such/dir/irace.Rdata";
  EXPECT_THROW(
      {
        try {
          read_rdata_file(missing);
        } catch (const std::runtime_error& e) {
          EXPECT_EQ(std::string(e.what()), missing + ": cannot open the Rdata file (no such file)");
          throw;
        }
      },
      std::runtime_error);
}

}  // namespace
}  // namespace automode::race::rdata
