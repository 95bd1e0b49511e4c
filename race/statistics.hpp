#pragma once
// The statistical tests of one race (irace 3.5, docs/race.md, "Elimination"), on matrices of
// costs: rows are instances (race steps), columns are configurations, lower is better.
// Every function reproduces the R function irace calls (friedman.test's statistic with
// irace's Conover post-hoc, wilcox.test(x, y, paired = TRUE, conf.int = TRUE),
// t.test(x, y, paired = TRUE), p.adjust, irace's overall.ranks) to floating-point accuracy;
// tests/data/r-statistics.R produces the expected values with R itself.
//
// Inputs that break a precondition (ragged rows, too few rows or columns, NaN where a
// complete matrix is required) throw std::invalid_argument: they are programming errors,
// not user errors. No function keeps state; all are safe to call from several threads.
#include <cstddef>
#include <limits>
#include <span>
#include <string_view>
#include <vector>

namespace automode::race {

inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// R's mean(x): a long double sum divided by n, refined by the mean of the residuals; NaN for
// no values.
double r_mean(std::span<const double> x);

// Costs of configurations (columns) on instances (rows), stored row-major. A missing
// result is NaN; only final_ranks() accepts missing results.
class CostMatrix {
 public:
  CostMatrix() = default;
  CostMatrix(std::size_t rows, std::size_t cols, double fill = kNaN);
  // Throws std::invalid_argument if the rows differ in length.
  static CostMatrix from_rows(const std::vector<std::vector<double>>& rows);

  std::size_t rows() const { return rows_; }
  std::size_t cols() const { return cols_; }
  double operator()(std::size_t row, std::size_t col) const { return values_[row * cols_ + col]; }
  double& operator()(std::size_t row, std::size_t col) { return values_[row * cols_ + col]; }
  std::vector<double> column(std::size_t col) const;
  // The first n_rows rows of the given columns, in the given order (e.g. the alive
  // configurations on the rows seen so far).
  CostMatrix submatrix(std::size_t n_rows, std::span<const std::size_t> columns) const;

 private:
  std::size_t rows_ = 0;
  std::size_t cols_ = 0;
  std::vector<double> values_;
};

// R's rank(values) with ties.method = "average": ranks from 1, tied values share the mean of
// their ranks. Values must not be NaN.
std::vector<double> average_ranks(std::span<const double> values);

// ---------------------------------------------------------------------------------------------
// Friedman test with Conover's post-hoc (irace's aux2.friedman).

struct FriedmanResult {
  // Tie-corrected Friedman statistic T; NaN when every row is entirely tied.
  double statistic = kNaN;
  // P(chi2_{k-1} > T); NaN when T is NaN.
  double p_value = kNaN;
  // R_i: sum over rows of the within-row rank of column i (1 = lowest cost).
  std::vector<double> rank_sums;
  // Column with the smallest rank sum (the first one on ties).
  std::size_t best = 0;
  // Conover's critical difference; NaN unless p_value < alpha.
  double threshold = kNaN;
  // Columns kept, ascending: all of them unless p_value < alpha; then best and every i
  // with R_i - R_best <= threshold.
  std::vector<std::size_t> survivors;
  // irace's dropped.any: true whenever p_value < alpha (even if the post-hoc keeps all).
  bool tested_significant = false;
};

// Friedman F-test (docs/race.md, "Elimination") on a complete matrix with at least 1 row and 2
// columns, at level alpha = 1 - confidence (irace: 0.05). With a single row the post-hoc has 0
// degrees of freedom and keeps every column.
FriedmanResult friedman_test(const CostMatrix& costs, double alpha);

// ---------------------------------------------------------------------------------------------
// Paired Wilcoxon signed-rank test (R wilcox.test(x, y, paired = TRUE, exact = NULL,
// correct = TRUE, conf.int = TRUE), two-sided, mu = 0).

struct WilcoxonResult {
  // V: sum of the ranks of |d| over the positive differences d = x - y (zeros dropped).
  double statistic = 0.0;
  // Two-sided p-value; NaN when every difference is zero.
  double p_value = kNaN;
  // Number of non-zero differences.
  std::size_t n = 0;
  // True when the exact distribution was used (n < 50, no ties, no zero differences).
  bool exact = false;
  // R's estimate of the (pseudo)median of x - y: the median of the Walsh averages in the
  // exact case, else the root of the standardised statistic found as R's uniroot does
  // (tolerance 1e-4); the midrange if the differences are all equal; NaN if n = 0.
  double pseudo_median = kNaN;
};

// x and y must have the same length, no NaN.
WilcoxonResult wilcoxon_signed_rank_test(std::span<const double> x, std::span<const double> y);

// P(V <= q) for the signed-rank statistic of n untied, non-zero differences (R psignrank
// with lower.tail = TRUE). Exact counting; n up to 1000 is fine.
double signed_rank_cdf(double q, int n);

// The k = 2 step of an F-test race (irace's aux_friedman with two alive columns).
struct TwoColumnResult {
  // Index (0 or 1) of the column discarded, or -1 if both survive.
  int discarded = -1;
  // Index of the better column (the one that stays when one is discarded).
  int best = 0;
  // True when one column was <= the other on every row: the other is discarded with no
  // test (also when all rows are equal: then column 1 goes).
  bool by_dominance = false;
  // The Wilcoxon p-value; 0 when decided by dominance.
  double p_value = 0.0;
  // The Wilcoxon pseudo-median of first - second; NaN when decided by dominance.
  double pseudo_median = kNaN;
};

// Decides between two configurations given their costs on the same rows: dominance
// shortcut, else Wilcoxon; if p < alpha the one with the larger pseudo-median goes (a
// pseudo-median of first - second <= 0 keeps the first).
TwoColumnResult compare_two(std::span<const double> first, std::span<const double> second,
                            double alpha);

// ---------------------------------------------------------------------------------------------
// t-tests.

struct TTestResult {
  double statistic = kNaN;
  double df = kNaN;
  // Two-sided p-value; NaN when R's t.test stops with "data are essentially constant"
  // (standard error < 10 * machine epsilon * |mean difference|).
  double p_value = kNaN;
};

// R t.test(x, y, paired = TRUE): at least 2 rows, equal lengths, no NaN.
TTestResult paired_t_test(std::span<const double> x, std::span<const double> y);

enum class PAdjust { kNone, kHolm, kBonferroni };

// R p.adjust(p, method) for "none", "holm" and "bonferroni".
std::vector<double> p_adjust(std::span<const double> p, PAdjust method);

struct TTestRaceResult {
  // Column with the smallest mean (the first one on ties).
  std::size_t best = 0;
  std::vector<double> means;
  // Adjusted p-value of each column against the best (1 for the best and equal means).
  std::vector<double> p_values;
  // Columns with adjusted p >= alpha, ascending.
  std::vector<std::size_t> survivors;
};

// The t-test variants (docs/race.md, "Elimination"; irace's aux.ttest) on a complete matrix
// with at least 2 rows and 2 columns: "t-test" (kNone), "t-test-holm", "t-test-bonferroni".
TTestRaceResult t_test_race(const CostMatrix& costs, double alpha, PAdjust adjust);

// ---------------------------------------------------------------------------------------------
// The race table's concordance columns (irace's concordance() and dataVariance()).

// Kendall's W and Spearman's rho of a complete matrix, instances (judges) in rows and
// configurations in columns, from the within-row average ranks: W = 1 when every row is
// entirely tied; rho = (n W - 1) / (n - 1). Both NaN with fewer than 2 rows or columns.
struct Concordance {
  double kendall_w = kNaN;
  double spearman_rho = kNaN;
};
Concordance concordance(const CostMatrix& costs);

// irace's Qvar: each row standardised (its mean subtracted, divided by its sd, 1 when 0),
// then the mean over columns of each column's variance; NaN with fewer than 2 rows or columns.
double data_variance(const CostMatrix& costs);

// ---------------------------------------------------------------------------------------------
// After the race (irace's overall.ranks).

enum class RankingTest { kFriedman, kTTest };

// Final rank of each column (lower is better) of a matrix with NaN for missing results:
// columns evaluated on more rows always rank first; within a group of equal counts, rank sums
// over the group's common complete rows (kFriedman) or the average rank of the means over
// those rows (kTTest), offset by the largest rank of the groups before. A single column has
// rank 1. A group with no common complete row gets rank sums 0 (kFriedman) or ranks 1..m in
// column order (kTTest), as R's NaN means would.
std::vector<double> final_ranks(const CostMatrix& costs, RankingTest test);

// Columns ordered from best to worst by final_ranks (stable on ties, as R's order).
std::vector<std::size_t> final_order(const CostMatrix& costs, RankingTest test);

}  // namespace automode::race
