#include "race/r_print.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <climits>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "race/error.hpp"

namespace automode::race {
namespace {

// R's format.c: powers of ten as R writes them (double literals widened to long double),
// tbl[k + 1] = 10^k.
constexpr int kKpMax = 27;
const long double kTable[] = {1e-1, 1e00, 1e01, 1e02, 1e03, 1e04, 1e05, 1e06, 1e07, 1e08,
                              1e09, 1e10, 1e11, 1e12, 1e13, 1e14, 1e15, 1e16, 1e17, 1e18,
                              1e19, 1e20, 1e21, 1e22, 1e23, 1e24, 1e25, 1e26, 1e27};

struct Scientific {
  bool neg = false;
  int kpower = 0;  // |x| = alpha 10^kpower, 1 <= alpha < 10
  int nsig = 1;    // significant digits needed (at most `digits`)
  bool rounding_widens = false;
};

// R's scientific() (format.c, long double branch) for 1 <= digits <= 15.
Scientific scientific(double x, int digits) {
  Scientific s;
  if (x == 0.0) return s;
  s.neg = x < 0.0;
  const double r = std::fabs(x);
  int kp = static_cast<int>(std::floor(std::log10(r))) - digits + 1;
  long double r_prec = r;
  if (std::abs(kp) <= kKpMax) {
    if (kp > 0) {
      r_prec /= kTable[kp + 1];
    } else if (kp < 0) {
      r_prec *= kTable[-kp + 1];
    }
  } else {
    r_prec /= std::pow(10.0L, static_cast<long double>(kp));
  }
  if (r_prec < kTable[digits]) {
    r_prec *= 10.0;
    --kp;
  }
  double alpha = static_cast<double>(std::nearbyint(r_prec));
  s.nsig = digits;
  for (int j = 1; j <= digits; ++j) {
    alpha /= 10.0;
    if (alpha == std::floor(alpha)) {
      --s.nsig;
    } else {
      break;
    }
  }
  if (s.nsig == 0) {
    s.nsig = 1;
    kp += 1;
  }
  s.kpower = kp + digits - 1;
  // Scientific notation may round more than fixed (9996 with 3 digits is 1e+04, but 9996).
  const int rgt = std::clamp(digits - s.kpower, 0, kKpMax);
  const double fuzz = 0.5 / static_cast<double>(kTable[1 + rgt]);
  s.rounding_widens = s.kpower > 0 && s.kpower <= kKpMax && r < kTable[s.kpower + 1] - fuzz;
  return s;
}

// Pads `text` on the left (right-aligned) or the right (left-aligned) to `width` characters.
std::string pad(const std::string& text, std::size_t width, bool right) {
  if (text.size() >= width) return text;
  const std::string fill(width - text.size(), ' ');
  return right ? fill + text : text + fill;
}

}  // namespace

std::vector<std::string> format_r_numbers(const std::vector<double>& values, int digits) {
  if (digits < 1 || digits > 15) throw RaceError(fmt::format("digits {} not in 1..15", digits));
  // R's formatReal: one width w, d decimals, and fixed (e = 0) or scientific for all.
  bool na = false, any_finite = false;
  std::size_t special_width = 0;  // NA 2, Inf 3, -Inf 4, as R writes them
  bool neg = false;
  int rgt = INT_MIN, mxl = INT_MIN, mnl = INT_MAX, mxsl = INT_MIN, mxns = INT_MIN;
  for (double x : values) {
    if (!std::isfinite(x)) {
      na = true;
      special_width = std::max<std::size_t>(special_width, std::isnan(x) ? 2 : x > 0 ? 3 : 4);
      continue;
    }
    any_finite = true;
    const Scientific s = scientific(x, digits);
    int left = s.kpower + 1;
    if (s.rounding_widens) --left;
    const int sleft = (s.neg ? 1 : 0) + (left <= 0 ? 1 : left);
    const int right = s.nsig - left;
    if (s.neg) neg = true;
    rgt = std::max(rgt, right);
    mxl = std::max(mxl, left);
    mnl = std::min(mnl, left);
    mxsl = std::max(mxsl, sleft);
    mxns = std::max(mxns, s.nsig);
  }
  int w = 0, d = 0, e = 0;
  if (any_finite) {
    if (mxl < 0) mxsl = 1 + (neg ? 1 : 0);
    if (rgt < 0) rgt = 0;
    const int fixed_width = mxsl + rgt + (rgt != 0 ? 1 : 0);
    e = (mxl > 100 || mnl <= -99) ? 2 : 1;
    d = mxns - 1;
    w = (neg ? 1 : 0) + (d > 0 ? 1 : 0) + d + 4 + e;
    if (fixed_width <= w) {  // R's scipen = 0
      e = 0;
      d = rgt;
      w = fixed_width;
    }
  }
  if (na) w = std::max(w, static_cast<int>(special_width));

  std::vector<std::string> out;
  out.reserve(values.size());
  char buffer[512];
  for (double x : values) {
    if (!std::isfinite(x)) {
      out.push_back(pad(std::isnan(x) ? "NA" : x > 0 ? "Inf" : "-Inf", static_cast<std::size_t>(w),
                        true));
      continue;
    }
    if (e != 0) {
      std::snprintf(buffer, sizeof buffer, d > 0 ? "%#*.*e" : "%*.*e", w, d, x);
    } else {
      std::snprintf(buffer, sizeof buffer, "%*.*f", w, d, x);
    }
    out.emplace_back(buffer);
  }
  return out;
}

std::string print_r_table(const std::vector<std::string>& row_names,
                          const std::vector<RColumn>& columns, int width) {
  std::size_t label_width = 0;
  for (const std::string& name : row_names) label_width = std::max(label_width, name.size());
  // Each column's width includes R's gap of one space.
  std::vector<std::size_t> widths;
  for (const RColumn& column : columns) {
    if (column.cells.size() != row_names.size())
      throw RaceError(fmt::format("column '{}' has {} cells for {} rows", column.name,
                                  column.cells.size(), row_names.size()));
    std::size_t w = column.name.size();
    for (const std::string& cell : column.cells) w = std::max(w, cell.size());
    widths.push_back(w + 1);
  }
  std::string out;
  const std::size_t limit = width > 0 ? static_cast<std::size_t>(width) : 0;
  for (std::size_t first = 0; first < columns.size();) {
    // As R's printMatrix: the first column always, then more while the line stays < width.
    std::size_t end = first, line = label_width;
    do {
      line += widths[end++];
    } while (end < columns.size() && line + widths[end] < limit);
    out += std::string(label_width, ' ');
    for (std::size_t j = first; j < end; ++j) out += pad(columns[j].name, widths[j], true);
    out += '\n';
    for (std::size_t i = 0; i < row_names.size(); ++i) {
      out += pad(row_names[i], label_width, false);
      for (std::size_t j = first; j < end; ++j) out += pad(columns[j].cells[i], widths[j], true);
      out += '\n';
    }
    first = end;
  }
  return out;
}

std::string configurations_table(const ParameterSpace& space, const std::vector<int>& ids,
                                 const std::vector<Configuration>& configurations, int width,
                                 const std::vector<int>* parents) {
  if (ids.size() != configurations.size() || (parents && parents->size() != ids.size()))
    throw RaceError(fmt::format("{} IDs for {} configurations", ids.size(), configurations.size()));
  std::vector<std::string> row_names;
  for (int id : ids) row_names.push_back(std::to_string(id));
  std::vector<RColumn> columns;
  if (parents) columns.push_back({".ID.", row_names});
  for (std::size_t p : space.hierarchy()) {
    const Parameter& parameter = space[p];
    RColumn column{parameter.name, {}};
    if (parameter.is_numeric()) {
      std::vector<double> numbers;
      for (const Configuration& c : configurations)
        numbers.push_back(c[p].na ? std::nan("") : c[p].number);
      column.cells = format_r_numbers(numbers, 15);
    } else {
      for (const Configuration& c : configurations)
        column.cells.push_back(c[p].na ? "<NA>" : c[p].string);
    }
    columns.push_back(std::move(column));
  }
  if (parents) {
    RColumn column{".PARENT.", {}};
    for (int parent : *parents) column.cells.push_back(parent > 0 ? std::to_string(parent) : "NA");
    columns.push_back(std::move(column));
  }
  return print_r_table(row_names, columns, width);
}

}  // namespace automode::race
