#include "runner/numbers.hpp"

#include <fmt/format.h>

#include <cmath>

#include "base/numbers.hpp"
#include "sim/error.hpp"

namespace automode::runner {

// Our grammar (docs/numbers.md): a seed is an integer without a sign.
std::uint32_t parse_seed(std::string_view text, std::string_view what) {
  const auto r = base::parse_integer(text, base::Grammar::kOurs, 0, 4294967295, what,
                                     /*negative_allowed=*/false);
  if (!r) throw Error(r.error);
  return static_cast<std::uint32_t>(r.value);
}

int parse_count(std::string_view text, std::string_view what, int limit) {
  const auto r = base::parse_integer(text, base::Grammar::kOurs, 1, limit, what,
                                     /*negative_allowed=*/false);
  if (!r) throw Error(r.error);
  return static_cast<int>(r.value);
}

double parse_seconds(std::string_view text, std::string_view what) {
  const auto r = base::parse_real(text, base::Grammar::kOurs, 0.0, 1e9, what);
  if (!r) throw Error(r.error);
  return r.value;
}

std::string format_number(double v) { return base::shortest(v); }

std::string human_number(double v) {
  if (v == 0.0) return "0";
  if (std::isnan(v)) return "NaN";
  if (std::isinf(v)) return v > 0 ? "Inf" : "-Inf";
  const double a = std::fabs(v);
  // From 9999.5 on, 4 significant digits would be "1e+04": whole numbers read better.
  if (a >= 9999.5 && a < 1e15) return fmt::format("{:.0f}", v);
  return fmt::format("{:.4g}", v);
}

}  // namespace automode::runner
