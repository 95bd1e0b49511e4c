// race/r_data against R's own serialization: each value is built as
// tests/data/race/rdata/make.R builds it in R, and serializes to the same bytes as R's
// serialize(x, NULL, xdr = TRUE, version = 2) (R 4.2.2's, stored in serialized.tsv).
#include "race/r_data.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <limits>
#include <map>
#include <string>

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

std::string hex(const std::string& bytes) {
  static const char* const kDigits = "0123456789abcdef";
  std::string out;
  for (unsigned char c : bytes) {
    out.push_back(kDigits[c >> 4]);
    out.push_back(kDigits[c & 15]);
  }
  return out;
}

TEST(RData, SerializesAsR) {
  const double inf = std::numeric_limits<double>::infinity();
  const std::map<std::string, Value> cases = {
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
  std::ifstream in(std::string(AUTOMODE_SOURCE_DIR) + "/tests/data/race/rdata/expressions.tsv");
  std::string line;
  std::getline(in, line);  // header
  int n = 0;
  while (std::getline(in, line)) {
    const std::size_t tab = line.find('\t');
    const std::string text = line.substr(0, tab);
    SCOPED_TRACE(text);
    EXPECT_EQ(hex(serialize(Expression::parse(text).to_r())), line.substr(tab + 1));
    ++n;
  }
  EXPECT_EQ(n, 12);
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

}  // namespace
}  // namespace automode::race::rdata
