// Checks race/statistics against R: every expected value comes from tests/data/r-statistics.R
// (friedman.test, wilcox.test, t.test, p.adjust, psignrank and irace 3.5's own aux2.friedman,
// aux_friedman, aux.ttest and overall.ranks), stored in tests/data/r-statistics.tsv.
#include "race/statistics.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

namespace automode::race {
namespace {

constexpr double kTolerance = 1e-6;

struct Case {
  std::string kind;
  std::string name;
  CostMatrix data;
  std::map<std::string, std::vector<double>> params;
  std::map<std::string, std::vector<double>> expected;

  double param(const std::string& key) const { return params.at(key).at(0); }
  double value(const std::string& key) const { return expected.at(key).at(0); }
  std::vector<std::size_t> indices(const std::string& key) const {
    std::vector<std::size_t> out;
    for (double v : expected.at(key)) out.push_back(static_cast<std::size_t>(v));
    return out;
  }
};

std::vector<std::string> split(const std::string& text, char separator) {
  std::vector<std::string> out;
  std::string item;
  std::istringstream in(text);
  while (std::getline(in, item, separator)) out.push_back(item);
  return out;
}

std::vector<double> numbers(const std::string& text) {
  std::vector<double> out;
  for (const std::string& s : split(text, ',')) out.push_back(std::strtod(s.c_str(), nullptr));
  return out;
}

std::map<std::string, std::vector<double>> key_values(const std::string& text) {
  std::map<std::string, std::vector<double>> out;
  for (const std::string& pair : split(text, ';')) {
    auto eq = pair.find('=');
    if (eq != std::string::npos) out[pair.substr(0, eq)] = numbers(pair.substr(eq + 1));
  }
  return out;
}

std::vector<Case> load(const std::string& kind) {
  std::ifstream in(std::string(AUTOMODE_SOURCE_DIR) + "/tests/data/r-statistics.tsv");
  std::vector<Case> cases;
  std::string line;
  while (std::getline(in, line)) {
    std::vector<std::string> fields = split(line, '\t');
    if (fields.size() < 6 || fields[0] != kind) continue;
    Case c;
    c.kind = fields[0];
    c.name = fields[1];
    std::size_t rows = std::stoul(fields[2]);
    std::size_t cols = std::stoul(fields[3]);
    std::vector<double> values = numbers(fields[4]);
    c.data = CostMatrix(rows, cols);
    for (std::size_t r = 0; r < rows; ++r) {
      for (std::size_t k = 0; k < cols; ++k) c.data(r, k) = values.at(r * cols + k);
    }
    c.params = key_values(fields[5]);
    c.expected = key_values(fields.size() > 6 ? fields[6] : "");
    cases.push_back(std::move(c));
  }
  return cases;
}

// Absolute 1e-6, and relative 1e-6 as well for values far from 0 or tiny p-values.
void expect_close(double actual, double expected, const std::string& what) {
  if (std::isnan(expected)) {
    EXPECT_TRUE(std::isnan(actual)) << what << ": expected NaN, got " << actual;
    return;
  }
  EXPECT_NEAR(actual, expected, kTolerance) << what;
  EXPECT_NEAR(actual, expected, kTolerance * std::fabs(expected) + 1e-300) << what << " (relative)";
}

void expect_all_close(const std::vector<double>& actual, const std::vector<double>& expected,
                      const std::string& what) {
  ASSERT_EQ(actual.size(), expected.size()) << what;
  for (std::size_t i = 0; i < actual.size(); ++i) {
    expect_close(actual[i], expected[i], what + "[" + std::to_string(i) + "]");
  }
}

std::string case_name(const testing::TestParamInfo<Case>& info) { return info.param.name; }

// What gtest shows for a parameter (instead of the struct's bytes).
void PrintTo(const Case& c, std::ostream* os) {
  *os << c.kind << " " << c.name << " (" << c.data.rows() << "x" << c.data.cols() << ")";
}

// ---------------------------------------------------------------------------------------------

class FriedmanVsR : public testing::TestWithParam<Case> {};

TEST_P(FriedmanVsR, StatisticRankSumsConoverAndSurvivors) {
  const Case& c = GetParam();
  FriedmanResult result = friedman_test(c.data, c.param("alpha"));
  expect_close(result.statistic, c.value("statistic"), "statistic");
  expect_close(result.p_value, c.value("p_value"), "p_value");
  expect_all_close(result.rank_sums, c.expected.at("rank_sums"), "rank_sums");
  EXPECT_EQ(result.best, static_cast<std::size_t>(c.value("best")));
  expect_close(result.threshold, c.value("threshold"), "threshold");
  EXPECT_EQ(result.survivors, c.indices("survivors"));
  EXPECT_EQ(result.tested_significant, !std::isnan(c.value("threshold")));
}

INSTANTIATE_TEST_SUITE_P(R, FriedmanVsR, testing::ValuesIn(load("friedman")), case_name);

class WilcoxonVsR : public testing::TestWithParam<Case> {};

TEST_P(WilcoxonVsR, PValuePseudoMedianAndDecision) {
  const Case& c = GetParam();
  std::vector<double> x = c.data.column(0);
  std::vector<double> y = c.data.column(1);
  WilcoxonResult w = wilcoxon_signed_rank_test(x, y);
  expect_close(w.statistic, c.value("statistic"), "V");
  expect_close(w.p_value, c.value("p_value"), "p_value");
  EXPECT_EQ(w.n, static_cast<std::size_t>(c.value("n")));
  EXPECT_EQ(w.exact, c.value("exact") == 1.0);
  expect_close(w.pseudo_median, c.value("pseudo_median"), "pseudo_median");

  TwoColumnResult decision = compare_two(x, y, c.param("alpha"));
  EXPECT_EQ(decision.discarded, static_cast<int>(c.value("discarded")));
  EXPECT_EQ(decision.best, static_cast<int>(c.value("best")));
  EXPECT_EQ(decision.by_dominance, c.value("by_dominance") == 1.0);
}

INSTANTIATE_TEST_SUITE_P(R, WilcoxonVsR, testing::ValuesIn(load("wilcox")), case_name);

class SignedRankCdfVsR : public testing::TestWithParam<Case> {};

TEST_P(SignedRankCdfVsR, MatchesPsignrank) {
  const Case& c = GetParam();
  int n = static_cast<int>(c.param("n"));
  std::vector<double> p;
  for (std::size_t r = 0; r < c.data.rows(); ++r) p.push_back(signed_rank_cdf(c.data(r, 0), n));
  expect_all_close(p, c.expected.at("p"), "psignrank");
}

INSTANTIATE_TEST_SUITE_P(R, SignedRankCdfVsR, testing::ValuesIn(load("psignrank")), case_name);

class PairedTTestVsR : public testing::TestWithParam<Case> {};

TEST_P(PairedTTestVsR, StatisticDfAndPValue) {
  const Case& c = GetParam();
  TTestResult t = paired_t_test(c.data.column(0), c.data.column(1));
  expect_close(t.statistic, c.value("statistic"), "t");
  expect_close(t.df, c.value("df"), "df");
  expect_close(t.p_value, c.value("p_value"), "p_value");
}

INSTANTIATE_TEST_SUITE_P(R, PairedTTestVsR, testing::ValuesIn(load("ttest")), case_name);

class PAdjustVsR : public testing::TestWithParam<Case> {};

TEST_P(PAdjustVsR, NoneHolmBonferroni) {
  const Case& c = GetParam();
  std::vector<double> p = c.data.column(0);
  expect_all_close(p_adjust(p, PAdjust::kNone), c.expected.at("none"), "none");
  expect_all_close(p_adjust(p, PAdjust::kHolm), c.expected.at("holm"), "holm");
  expect_all_close(p_adjust(p, PAdjust::kBonferroni), c.expected.at("bonferroni"), "bonferroni");
}

INSTANTIATE_TEST_SUITE_P(R, PAdjustVsR, testing::ValuesIn(load("padjust")), case_name);

class TTestRaceVsR : public testing::TestWithParam<Case> {};

TEST_P(TTestRaceVsR, MeansPValuesAndSurvivors) {
  const Case& c = GetParam();
  const PAdjust methods[] = {PAdjust::kNone, PAdjust::kHolm, PAdjust::kBonferroni};
  TTestRaceResult result =
      t_test_race(c.data, c.param("alpha"), methods[static_cast<int>(c.param("adjust"))]);
  EXPECT_EQ(result.best, static_cast<std::size_t>(c.value("best")));
  expect_all_close(result.means, c.expected.at("means"), "means");
  expect_all_close(result.p_values, c.expected.at("p_values"), "p_values");
  EXPECT_EQ(result.survivors, c.indices("survivors"));
}

INSTANTIATE_TEST_SUITE_P(R, TTestRaceVsR, testing::ValuesIn(load("ttest_race")), case_name);

class FinalRanksVsR : public testing::TestWithParam<Case> {};

TEST_P(FinalRanksVsR, OverallRanks) {
  const Case& c = GetParam();
  expect_all_close(final_ranks(c.data, RankingTest::kFriedman), c.expected.at("friedman"),
                   "friedman");
  expect_all_close(final_ranks(c.data, RankingTest::kTTest), c.expected.at("ttest"), "ttest");
}

INSTANTIATE_TEST_SUITE_P(R, FinalRanksVsR, testing::ValuesIn(load("ranks")), case_name);

// ---------------------------------------------------------------------------------------------

TEST(RStatisticsData, HasEnoughCasesOfEachKind) {
  EXPECT_GE(load("friedman").size(), 10u);
  EXPECT_GE(load("wilcox").size(), 10u);
  EXPECT_GE(load("ttest").size(), 10u);
  EXPECT_GE(load("ttest_race").size(), 5u);
  EXPECT_GE(load("padjust").size(), 3u);
  EXPECT_GE(load("ranks").size(), 3u);
}

TEST(AverageRanks, TiesShareTheMeanRank) {
  std::vector<double> v = {3.0, 1.0, 3.0, 2.0, 3.0};
  EXPECT_EQ(average_ranks(v), (std::vector<double>{4.0, 1.0, 4.0, 2.0, 4.0}));
}

TEST(CompareTwo, AllEqualDiscardsTheSecondWithoutATest) {
  std::vector<double> a = {1.0, 2.0, 3.0, 4.0, 5.0};
  TwoColumnResult r = compare_two(a, a, 0.05);
  EXPECT_TRUE(r.by_dominance);
  EXPECT_EQ(r.discarded, 1);
  EXPECT_EQ(r.best, 0);
}

TEST(CompareTwo, SecondDominatesFirst) {
  std::vector<double> a = {2.0, 3.0, 4.0, 5.0, 6.0};
  std::vector<double> b = {1.0, 3.0, 2.0, 5.0, 0.0};
  TwoColumnResult r = compare_two(a, b, 0.05);
  EXPECT_TRUE(r.by_dominance);
  EXPECT_EQ(r.discarded, 0);
  EXPECT_EQ(r.best, 1);
  EXPECT_EQ(r.p_value, 0.0);
}

TEST(PairedTTest, EssentiallyConstantDifferencesGiveNaN) {
  std::vector<double> a = {1.0, 2.0, 3.0};
  std::vector<double> b = {0.0, 1.0, 2.0};
  EXPECT_TRUE(std::isnan(paired_t_test(a, b).p_value));
}

TEST(CostMatrix, SubmatrixSelectsRowsAndColumns) {
  CostMatrix m = CostMatrix::from_rows({{1, 2, 3}, {4, 5, 6}, {7, 8, 9}});
  std::vector<std::size_t> cols = {2, 0};
  CostMatrix s = m.submatrix(2, cols);
  ASSERT_EQ(s.rows(), 2u);
  ASSERT_EQ(s.cols(), 2u);
  EXPECT_EQ(s(0, 0), 3);
  EXPECT_EQ(s(1, 1), 4);
  EXPECT_THROW(CostMatrix::from_rows({{1, 2}, {3}}), std::invalid_argument);
}

TEST(FinalOrder, MoreRowsRankFirst) {
  CostMatrix m = CostMatrix::from_rows({{5, 1, 2}, {5, 1, 2}, {5, kNaN, 2}});
  EXPECT_EQ(final_order(m, RankingTest::kFriedman), (std::vector<std::size_t>{2, 0, 1}));
}

// Kendall's W, Spearman's rho and Qvar as irace 3.5's concordance() and dataVariance() give
// them (tests/data/race/concordance/make.R -> values.tsv), and as its race table prints them.
TEST(Concordance, AsIrace) {
  std::ifstream in(std::string(AUTOMODE_SOURCE_DIR) + "/tests/data/race/concordance/values.tsv");
  std::string line;
  std::getline(in, line);  // header
  int cases = 0;
  for (; std::getline(in, line); ++cases) {
    std::vector<std::string> f;
    std::stringstream fields(line);
    for (std::string x; std::getline(fields, x, '\t');) f.push_back(x);
    ASSERT_EQ(f.size(), 8u) << line;
    SCOPED_TRACE(f[0]);
    const std::size_t rows = std::stoul(f[1]), cols = std::stoul(f[2]);
    CostMatrix m(rows, cols);
    std::stringstream values(f[3]);
    std::size_t k = 0;
    for (std::string x; std::getline(values, x, ','); ++k) m(k / cols, k % cols) = std::stod(x);
    ASSERT_EQ(k, rows * cols);
    const Concordance c = concordance(m);
    const double qvar = data_variance(m);
    EXPECT_NEAR(c.kendall_w, std::stod(f[4]), 1e-12);
    EXPECT_NEAR(c.spearman_rho, std::stod(f[5]), 1e-12);
    EXPECT_NEAR(qvar, std::stod(f[6]), 1e-12);
    char printed[64];
    std::snprintf(printed, sizeof printed, "|%+4.2f|%.2f|%.4f|", c.spearman_rho, c.kendall_w, qvar);
    EXPECT_EQ(printed, f[7]);
  }
  EXPECT_EQ(cases, 7);
  EXPECT_TRUE(std::isnan(concordance(CostMatrix(1, 3, 1.0)).kendall_w));
  EXPECT_TRUE(std::isnan(data_variance(CostMatrix(3, 1, 1.0))));
}

}  // namespace
}  // namespace automode::race
