#include "race/statistics.hpp"

#include <algorithm>
#include <boost/math/distributions/chi_squared.hpp>
#include <boost/math/distributions/normal.hpp>
#include <boost/math/distributions/students_t.hpp>
#include <cfloat>
#include <cmath>
#include <map>
#include <numbers>
#include <numeric>
#include <stdexcept>

namespace automode::race {

double r_mean(std::span<const double> x) {
  if (x.empty()) return kNaN;
  long double n = static_cast<long double>(x.size());
  long double s = 0.0L;
  for (double v : x) s += v;
  s /= n;
  if (std::isfinite(static_cast<double>(s))) {
    long double t = 0.0L;
    for (double v : x) t += v - s;
    s += t / n;
  }
  return static_cast<double>(s);
}

namespace {

void require(bool condition, const char* message) {
  if (!condition) throw std::invalid_argument(message);
}

void require_complete(const CostMatrix& costs, const char* message) {
  for (std::size_t r = 0; r < costs.rows(); ++r) {
    for (std::size_t c = 0; c < costs.cols(); ++c) require(!std::isnan(costs(r, c)), message);
  }
}

// R's var(): two-pass with the same refined mean, long double accumulation.
double r_var(std::span<const double> x) {
  if (x.size() < 2) return kNaN;
  long double mean = r_mean(x);
  long double sum = 0.0L;
  for (double v : x) sum += (v - mean) * (v - mean);
  return static_cast<double>(sum / static_cast<long double>(x.size() - 1));
}

// R's colMeans(): long double sum, no refinement.
double r_col_mean(std::span<const double> x) {
  long double s = 0.0L;
  for (double v : x) s += v;
  return static_cast<double>(s / static_cast<long double>(x.size()));
}

// Sum over tie groups of (t^3 - t) for a vector of average ranks.
double tie_correction(std::vector<double> ranks) {
  std::sort(ranks.begin(), ranks.end());
  double total = 0.0;
  for (std::size_t i = 0; i < ranks.size();) {
    std::size_t j = i;
    while (j < ranks.size() && ranks[j] == ranks[i]) ++j;
    double t = static_cast<double>(j - i);
    total += t * t * t - t;
    i = j;
  }
  return total;
}

// Counts of each value of the signed-rank statistic for n untied values, up to u / 2 (the
// distribution is symmetric), as R's csignrank fills them.
std::vector<double> signed_rank_counts(int n) {
  int u = n * (n + 1) / 2;
  int c = u / 2;
  std::vector<double> w(static_cast<std::size_t>(c) + 1, 0.0);
  w[0] = 1.0;
  if (c >= 1) w[1] = 1.0;
  for (int j = 2; j <= n; ++j) {
    int end = std::min(j * (j + 1) / 2, c);
    for (int i = end; i >= j; --i)
      w[static_cast<std::size_t>(i)] += w[static_cast<std::size_t>(i - j)];
  }
  return w;
}

// R's psignrank(x, n, lower.tail) (log.p = FALSE), same branches so the rounding matches.
double signed_rank_probability(double x, int n, bool lower_tail) {
  double nn = n;
  x = std::nearbyint(x + 1e-7);
  if (x < 0.0) return lower_tail ? 0.0 : 1.0;
  if (x >= nn * (nn + 1) / 2) return lower_tail ? 1.0 : 0.0;
  std::vector<double> w = signed_rank_counts(n);
  int u = n * (n + 1) / 2;
  int c = u / 2;
  auto count = [&](int k) {
    if (k < 0 || k > u) return 0.0;
    if (k > c) k = u - k;
    if (n == 1) return 1.0;
    return w[static_cast<std::size_t>(k)];
  };
  double f = std::exp(-nn * std::numbers::ln2);
  double p = 0.0;
  if (x <= nn * (nn + 1) / 4) {
    for (int i = 0; i <= static_cast<int>(x); ++i) p += count(i) * f;
  } else {
    x = nn * (nn + 1) / 2 - x;
    for (int i = 0; i < static_cast<int>(x); ++i) p += count(i) * f;
    lower_tail = !lower_tail;
  }
  return lower_tail ? p : (0.5 - p + 0.5);
}

double r_median_sorted(const std::vector<double>& sorted) {
  std::size_t m = sorted.size();
  if (m % 2 == 1) return sorted[m / 2];
  long double a = sorted[m / 2 - 1];
  long double b = sorted[m / 2];
  return static_cast<double>((a + b) / 2.0L);
}

// The standardised signed-rank statistic of x - d as wilcox.test's W(d) (no continuity
// correction: R switches it off before estimating the pseudo-median).
double standardised_statistic(std::span<const double> x, double d, bool correct) {
  std::vector<double> xd;
  xd.reserve(x.size());
  for (double v : x) {
    if (v - d != 0.0) xd.push_back(v - d);
  }
  double nx = static_cast<double>(xd.size());
  std::vector<double> abs_xd(xd.size());
  std::transform(xd.begin(), xd.end(), abs_xd.begin(), [](double v) { return std::fabs(v); });
  std::vector<double> dr = average_ranks(abs_xd);
  long double positive = 0.0L;
  for (std::size_t i = 0; i < xd.size(); ++i) {
    if (xd[i] > 0) positive += dr[i];
  }
  double zd = static_cast<double>(positive) - nx * (nx + 1) / 4;
  double sigma = std::sqrt(nx * (nx + 1) * (2 * nx + 1) / 24 - tie_correction(dr) / 48);
  double correction = 0.0;
  if (correct) correction = (zd > 0) ? 0.5 : (zd < 0 ? -0.5 : 0.0);
  return (zd - correction) / sigma;
}

// R's R_zeroin2 (Brent's root finder as in R's uniroot), with fa = f(a), fb = f(b).
template <typename F>
double r_zeroin2(double ax, double bx, double fa, double fb, F&& f, double tol, int max_iter) {
  double a = ax, b = bx;
  double c = a, fc = fa;
  if (fa == 0.0) return a;
  if (fb == 0.0) return b;
  int maxit = max_iter + 1;
  while (maxit--) {
    double prev_step = b - a;
    if (std::fabs(fc) < std::fabs(fb)) {
      a = b;
      b = c;
      c = a;
      fa = fb;
      fb = fc;
      fc = fa;
    }
    double tol_act = 2 * DBL_EPSILON * std::fabs(b) + tol / 2;
    double new_step = (c - b) / 2;
    if (std::fabs(new_step) <= tol_act || fb == 0.0) return b;
    if (std::fabs(prev_step) >= tol_act && std::fabs(fa) > std::fabs(fb)) {
      double t1, cb, t2, p, q;
      cb = c - b;
      if (a == c) {
        t1 = fb / fa;
        p = cb * t1;
        q = 1.0 - t1;
      } else {
        q = fa / fc;
        t1 = fb / fc;
        t2 = fb / fa;
        p = t2 * (cb * q * (q - t1) - (b - a) * (t1 - 1.0));
        q = (q - 1.0) * (t1 - 1.0) * (t2 - 1.0);
      }
      if (p > 0.0) {
        q = -q;
      } else {
        p = -p;
      }
      if (p < (0.75 * cb * q - std::fabs(tol_act * q) / 2) && p < std::fabs(prev_step * q / 2)) {
        new_step = p / q;
      }
    }
    if (std::fabs(new_step) < tol_act) new_step = new_step > 0.0 ? tol_act : -tol_act;
    a = b;
    fa = fb;
    b += new_step;
    fb = f(b);
    if ((fb > 0 && fc > 0) || (fb < 0 && fc < 0)) {
      c = a;
      fc = fa;
    }
  }
  return b;
}

// Student t: two-sided p of a statistic, 2 * pt(-|t|, df).
double two_sided_t(double t, double df) {
  boost::math::students_t dist(df);
  return 2 * boost::math::cdf(dist, -std::fabs(t));
}

// R's all.equal.numeric(target, current) for two scalars, default tolerance.
bool r_all_equal(double target, double current) {
  if (target == current) return true;
  const double tolerance = std::sqrt(DBL_EPSILON);
  double scale = std::fabs(target);
  if (!(std::isfinite(scale) && scale > tolerance)) scale = 1.0;
  double xy = std::fabs(target - current) / scale;
  return !(std::isnan(xy) || xy > tolerance);
}

}  // namespace

// ---------------------------------------------------------------------------------------------

CostMatrix::CostMatrix(std::size_t rows, std::size_t cols, double fill)
    : rows_(rows), cols_(cols), values_(rows * cols, fill) {}

CostMatrix CostMatrix::from_rows(const std::vector<std::vector<double>>& rows) {
  CostMatrix m(rows.size(), rows.empty() ? 0 : rows.front().size());
  for (std::size_t r = 0; r < rows.size(); ++r) {
    require(rows[r].size() == m.cols_, "CostMatrix::from_rows: rows differ in length");
    std::copy(rows[r].begin(), rows[r].end(), m.values_.begin() + static_cast<long>(r * m.cols_));
  }
  return m;
}

std::vector<double> CostMatrix::column(std::size_t col) const {
  std::vector<double> out(rows_);
  for (std::size_t r = 0; r < rows_; ++r) out[r] = (*this)(r, col);
  return out;
}

CostMatrix CostMatrix::submatrix(std::size_t n_rows, std::span<const std::size_t> columns) const {
  require(n_rows <= rows_, "CostMatrix::submatrix: too many rows");
  CostMatrix m(n_rows, columns.size());
  for (std::size_t j = 0; j < columns.size(); ++j) {
    require(columns[j] < cols_, "CostMatrix::submatrix: column out of range");
    for (std::size_t r = 0; r < n_rows; ++r) m(r, j) = (*this)(r, columns[j]);
  }
  return m;
}

std::vector<double> average_ranks(std::span<const double> values) {
  std::vector<std::size_t> order(values.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return values[a] < values[b]; });
  std::vector<double> ranks(values.size());
  for (std::size_t i = 0; i < order.size();) {
    std::size_t j = i;
    while (j < order.size() && values[order[j]] == values[order[i]]) ++j;
    // Positions i..j-1 (0-based) share the mean of ranks i+1..j.
    double rank = (static_cast<double>(i + 1) + static_cast<double>(j)) / 2.0;
    for (std::size_t p = i; p < j; ++p) ranks[order[p]] = rank;
    i = j;
  }
  return ranks;
}

// ---------------------------------------------------------------------------------------------

Concordance concordance(const CostMatrix& costs) {
  require_complete(costs, "concordance: missing result");
  Concordance out;
  const std::size_t n_rows = costs.rows(), k_cols = costs.cols();
  if (n_rows <= 1 || k_cols <= 1) return out;
  const double n = static_cast<double>(n_rows), k = static_cast<double>(k_cols);
  std::vector<long double> rank_sums(k_cols, 0.0L);
  long double ties = 0.0L;
  bool all_tied = true;
  for (std::size_t r = 0; r < n_rows; ++r) {
    std::vector<double> row(k_cols);
    for (std::size_t c = 0; c < k_cols; ++c) row[c] = costs(r, c);
    std::vector<double> ranks = average_ranks(row);
    for (std::size_t c = 0; c < k_cols; ++c) rank_sums[c] += ranks[c];
    std::sort(ranks.begin(), ranks.end());
    for (std::size_t i = 0; i < k_cols;) {
      std::size_t j = i;
      while (j < k_cols && ranks[j] == ranks[i]) ++j;
      const double u = static_cast<double>(j - i);
      ties += u * u * u - u;
      if (j - i != k_cols) all_tied = false;
      i = j;
    }
  }
  if (all_tied) {
    out.kendall_w = 1.0;
  } else {
    long double spread = 0.0L;
    for (long double r : rank_sums) {
      const double d = static_cast<double>(r) - n * (k + 1) / 2;
      spread += d * d;
    }
    out.kendall_w = 12 * static_cast<double>(spread) /
                    (n * n * (k * k * k - k) - n * static_cast<double>(ties));
  }
  out.spearman_rho = (n * out.kendall_w - 1) / (n - 1);
  return out;
}

double data_variance(const CostMatrix& costs) {
  require_complete(costs, "data_variance: missing result");
  const std::size_t n_rows = costs.rows(), k_cols = costs.cols();
  if (n_rows <= 1 || k_cols <= 1) return kNaN;
  CostMatrix z(n_rows, k_cols);
  for (std::size_t r = 0; r < n_rows; ++r) {
    std::vector<double> row(k_cols);
    for (std::size_t c = 0; c < k_cols; ++c) row[c] = costs(r, c);
    const double mean = r_col_mean(row);  // R's rowMeans()
    double sd = std::sqrt(r_var(row));
    if (sd == 0) sd = 1;
    for (std::size_t c = 0; c < k_cols; ++c) z(r, c) = (row[c] - mean) / sd;
  }
  std::vector<double> variances;
  for (std::size_t c = 0; c < k_cols; ++c) variances.push_back(r_var(z.column(c)));
  return r_mean(variances);
}

FriedmanResult friedman_test(const CostMatrix& costs, double alpha) {
  require(costs.rows() >= 1 && costs.cols() >= 2, "friedman_test: needs >= 1 row, >= 2 columns");
  require_complete(costs, "friedman_test: missing result");
  const std::size_t n_rows = costs.rows();
  const std::size_t k_cols = costs.cols();
  const double n = static_cast<double>(n_rows);
  const double k = static_cast<double>(k_cols);

  std::vector<long double> sums(k_cols, 0.0L);
  long double squared_ranks = 0.0L;
  double ties = 0.0;
  std::vector<double> row(k_cols);
  for (std::size_t r = 0; r < n_rows; ++r) {
    for (std::size_t c = 0; c < k_cols; ++c) row[c] = costs(r, c);
    std::vector<double> ranks = average_ranks(row);
    for (std::size_t c = 0; c < k_cols; ++c) {
      sums[c] += ranks[c];
      squared_ranks += static_cast<long double>(ranks[c]) * ranks[c];
    }
    ties += tie_correction(ranks);
  }

  FriedmanResult result;
  result.rank_sums.assign(sums.begin(), sums.end());
  const std::vector<double>& rank_sums = result.rank_sums;
  std::vector<std::size_t> order(k_cols);
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return rank_sums[a] < rank_sums[b]; });
  result.best = order.front();

  long double deviation = 0.0L;
  long double sum_r2 = 0.0L;
  for (double rs : rank_sums) {
    double d = rs - n * (k + 1) / 2;
    deviation += static_cast<long double>(d) * d;
    sum_r2 += static_cast<long double>(rs) * rs;
  }
  double denominator = n * k * (k + 1) - ties / (k - 1);
  result.statistic = (12 * static_cast<double>(deviation)) / denominator;
  if (!std::isnan(result.statistic)) {
    boost::math::chi_squared dist(k - 1);
    result.p_value = boost::math::cdf(boost::math::complement(dist, result.statistic));
  }

  if (!std::isnan(result.p_value) && result.p_value < alpha && n_rows >= 2) {
    result.tested_significant = true;
    double df = (n - 1) * (k - 1);
    boost::math::students_t t_dist(df);
    double a = static_cast<double>(squared_ranks);
    result.threshold =
        boost::math::quantile(t_dist, 1 - alpha / 2) *
        std::pow(2 * (n * a - static_cast<double>(sum_r2)) / ((n - 1) * (k - 1)), 0.5);
    std::vector<bool> keep(k_cols, false);
    keep[result.best] = true;
    for (std::size_t j = 1; j < k_cols; ++j) {
      if (std::fabs(rank_sums[order[j]] - rank_sums[order[0]]) > result.threshold) break;
      keep[order[j]] = true;
    }
    for (std::size_t c = 0; c < k_cols; ++c) {
      if (keep[c]) result.survivors.push_back(c);
    }
  } else {
    result.survivors.resize(k_cols);
    std::iota(result.survivors.begin(), result.survivors.end(), std::size_t{0});
  }
  return result;
}

// ---------------------------------------------------------------------------------------------

double signed_rank_cdf(double q, int n) {
  require(n >= 1, "signed_rank_cdf: n must be >= 1");
  return signed_rank_probability(q, n, true);
}

WilcoxonResult wilcoxon_signed_rank_test(std::span<const double> x, std::span<const double> y) {
  require(x.size() == y.size(), "wilcoxon_signed_rank_test: lengths differ");
  std::vector<double> d;
  d.reserve(x.size());
  bool zeroes = false;
  for (std::size_t i = 0; i < x.size(); ++i) {
    require(!std::isnan(x[i]) && !std::isnan(y[i]), "wilcoxon_signed_rank_test: NaN");
    double diff = x[i] - y[i];
    if (diff == 0.0) {
      zeroes = true;
    } else {
      d.push_back(diff);
    }
  }
  WilcoxonResult result;
  result.n = d.size();
  const double n = static_cast<double>(d.size());
  if (d.empty()) return result;

  std::vector<double> abs_d(d.size());
  std::transform(d.begin(), d.end(), abs_d.begin(), [](double v) { return std::fabs(v); });
  std::vector<double> ranks = average_ranks(abs_d);
  long double v = 0.0L;
  for (std::size_t i = 0; i < d.size(); ++i) {
    if (d[i] > 0) v += ranks[i];
  }
  result.statistic = static_cast<double>(v);
  double ties_sum = tie_correction(ranks);
  bool ties = ties_sum > 0.0;

  if (d.size() < 50 && !ties && !zeroes) {
    result.exact = true;
    int nn = static_cast<int>(d.size());
    double p = result.statistic > n * (n + 1) / 4
                   ? signed_rank_probability(result.statistic - 1, nn, false)
                   : signed_rank_probability(result.statistic, nn, true);
    result.p_value = std::min(2 * p, 1.0);
    // Hodges-Lehmann: median of the Walsh averages (x_i + x_j) / 2, i <= j.
    std::vector<double> walsh;
    walsh.reserve(d.size() * (d.size() + 1) / 2);
    for (std::size_t i = 0; i < d.size(); ++i) {
      for (std::size_t j = 0; j <= i; ++j) walsh.push_back(d[j] + d[i]);
    }
    std::sort(walsh.begin(), walsh.end());
    for (double& w : walsh) w /= 2;
    result.pseudo_median = r_median_sorted(walsh);
    return result;
  }

  double z = result.statistic - n * (n + 1) / 4;
  double sigma = std::sqrt(n * (n + 1) * (2 * n + 1) / 24 - ties_sum / 48);
  double correction = z > 0 ? 0.5 : (z < 0 ? -0.5 : 0.0);
  z = (z - correction) / sigma;
  boost::math::normal normal;
  result.p_value = 2 * std::min(boost::math::cdf(normal, z),
                                boost::math::cdf(boost::math::complement(normal, z)));

  double mu_min = *std::min_element(d.begin(), d.end());
  double mu_max = *std::max_element(d.begin(), d.end());
  double w_min = standardised_statistic(d, mu_min, true);
  double w_max = std::isfinite(w_min) ? standardised_statistic(d, mu_max, true) : kNaN;
  if (!std::isfinite(w_max)) {
    result.pseudo_median = (mu_min + mu_max) / 2;
    return result;
  }
  auto w = [&](double at) { return standardised_statistic(d, at, false); };
  result.pseudo_median = r_zeroin2(mu_min, mu_max, w(mu_min), w(mu_max), w, 1e-4, 1000);
  return result;
}

TwoColumnResult compare_two(std::span<const double> first, std::span<const double> second,
                            double alpha) {
  require(first.size() == second.size() && !first.empty(), "compare_two: bad lengths");
  TwoColumnResult result;
  bool first_le = true;
  bool second_le = true;
  for (std::size_t i = 0; i < first.size(); ++i) {
    if (!(first[i] <= second[i])) first_le = false;
    if (!(second[i] <= first[i])) second_le = false;
  }
  if (first_le || second_le) {
    result.by_dominance = true;
    result.best = first_le ? 0 : 1;
    result.discarded = 1 - result.best;
    return result;
  }
  WilcoxonResult w = wilcoxon_signed_rank_test(first, second);
  result.p_value = w.p_value;
  result.pseudo_median = w.pseudo_median;
  result.best = w.pseudo_median <= 0 ? 0 : 1;
  if (w.p_value < alpha) result.discarded = 1 - result.best;
  return result;
}

// ---------------------------------------------------------------------------------------------

TTestResult paired_t_test(std::span<const double> x, std::span<const double> y) {
  require(x.size() == y.size() && x.size() >= 2, "paired_t_test: needs >= 2 equal-length rows");
  std::vector<double> d(x.size());
  for (std::size_t i = 0; i < x.size(); ++i) d[i] = x[i] - y[i];
  double mean = r_mean(d);
  double var = r_var(d);
  double n = static_cast<double>(d.size());
  TTestResult result;
  result.df = n - 1;
  double stderr_ = std::sqrt(var / n);
  if (stderr_ < 10 * DBL_EPSILON * std::fabs(mean)) return result;
  result.statistic = mean / stderr_;
  result.p_value = two_sided_t(result.statistic, result.df);
  return result;
}

std::vector<double> p_adjust(std::span<const double> p, PAdjust method) {
  std::vector<double> out(p.begin(), p.end());
  const double n = static_cast<double>(p.size());
  switch (method) {
    case PAdjust::kNone:
      break;
    case PAdjust::kBonferroni:
      for (double& v : out) v = std::min(1.0, n * v);
      break;
    case PAdjust::kHolm: {
      std::vector<std::size_t> order(p.size());
      std::iota(order.begin(), order.end(), std::size_t{0});
      std::stable_sort(order.begin(), order.end(),
                       [&](std::size_t a, std::size_t b) { return p[a] < p[b]; });
      double running_max = -INFINITY;
      for (std::size_t i = 0; i < order.size(); ++i) {
        running_max = std::max(running_max, (n - static_cast<double>(i)) * p[order[i]]);
        out[order[i]] = std::min(1.0, running_max);
      }
      break;
    }
  }
  return out;
}

TTestRaceResult t_test_race(const CostMatrix& costs, double alpha, PAdjust adjust) {
  require(costs.rows() >= 2 && costs.cols() >= 2, "t_test_race: needs >= 2 rows, >= 2 columns");
  require_complete(costs, "t_test_race: missing result");
  const std::size_t k = costs.cols();
  TTestRaceResult result;
  std::vector<std::vector<double>> columns(k);
  for (std::size_t c = 0; c < k; ++c) {
    columns[c] = costs.column(c);
    result.means.push_back(r_col_mean(columns[c]));
  }
  result.best = static_cast<std::size_t>(
      std::min_element(result.means.begin(), result.means.end()) - result.means.begin());
  const std::vector<double>& best = columns[result.best];
  const double var_best = r_var(best);

  // p = 1 for means equal to the best's, else 0 unless a t-test is meaningful.
  std::vector<double> p(k);
  for (std::size_t c = 0; c < k; ++c) {
    p[c] = r_all_equal(result.means[result.best], result.means[c]) ? 1.0 : 0.0;
    if (p[c] == 1.0) continue;
    if (std::min(var_best, r_var(columns[c])) < 10 * DBL_EPSILON) continue;
    bool best_le_everywhere = true;
    for (std::size_t r = 0; r < costs.rows(); ++r) {
      if (!(best[r] <= columns[c][r])) best_le_everywhere = false;
    }
    if (best_le_everywhere) continue;
    // irace wraps t.test in try(): "essentially constant" data leave p at 0.
    double t_p = paired_t_test(best, columns[c]).p_value;
    if (!std::isnan(t_p)) p[c] = t_p;
  }
  result.p_values = p_adjust(p, adjust);
  for (std::size_t c = 0; c < k; ++c) {
    if (!(result.p_values[c] < alpha)) result.survivors.push_back(c);
  }
  return result;
}

// ---------------------------------------------------------------------------------------------

std::vector<double> final_ranks(const CostMatrix& costs, RankingTest test) {
  const std::size_t k = costs.cols();
  if (k == 1) return {1.0};
  std::vector<std::size_t> counts(k, 0);
  for (std::size_t c = 0; c < k; ++c) {
    for (std::size_t r = 0; r < costs.rows(); ++r) counts[c] += std::isnan(costs(r, c)) ? 0 : 1;
  }
  std::map<std::size_t, std::vector<std::size_t>, std::greater<>> groups;
  for (std::size_t c = 0; c < k; ++c) groups[counts[c]].push_back(c);

  std::vector<double> ranks(k, INFINITY);
  double last = 0.0;
  for (const auto& [count, confs] : groups) {
    std::vector<double> r(confs.size(), 1.0);
    if (confs.size() > 1) {
      std::vector<std::vector<double>> complete;
      for (std::size_t row = 0; row < costs.rows(); ++row) {
        std::vector<double> values;
        for (std::size_t c : confs) values.push_back(costs(row, c));
        if (std::none_of(values.begin(), values.end(), [](double v) { return std::isnan(v); })) {
          complete.push_back(std::move(values));
        }
      }
      if (test == RankingTest::kFriedman) {
        std::vector<long double> sums(confs.size(), 0.0L);
        for (const auto& values : complete) {
          std::vector<double> row_ranks = average_ranks(values);
          for (std::size_t j = 0; j < confs.size(); ++j) sums[j] += row_ranks[j];
        }
        r.assign(sums.begin(), sums.end());
      } else if (complete.empty()) {
        std::iota(r.begin(), r.end(), 1.0);
      } else {
        std::vector<double> means(confs.size());
        for (std::size_t j = 0; j < confs.size(); ++j) {
          long double s = 0.0L;
          for (const auto& values : complete) s += values[j];
          means[j] = static_cast<double>(s / static_cast<long double>(complete.size()));
        }
        r = average_ranks(means);
      }
    }
    for (double& v : r) v += last;
    last = *std::max_element(r.begin(), r.end());
    for (std::size_t j = 0; j < confs.size(); ++j) ranks[confs[j]] = r[j];
  }
  return ranks;
}

std::vector<std::size_t> final_order(const CostMatrix& costs, RankingTest test) {
  std::vector<double> ranks = final_ranks(costs, test);
  std::vector<std::size_t> order(ranks.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return ranks[a] < ranks[b]; });
  return order;
}

}  // namespace automode::race
