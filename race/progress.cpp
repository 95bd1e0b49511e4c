#include "race/progress.hpp"

#include <fmt/format.h>

#include <cmath>
#include <limits>

namespace automode::race {

std::string duration_text(double seconds) {
  if (!std::isfinite(seconds) || seconds < 0) return "?";
  // Tenths only where they mean something; whole units are rounded first, so 59.7 s is "1m00s".
  if (seconds < 9.95) return fmt::format("{:.1f}s", seconds);
  const long long s = std::llround(seconds);
  if (s < 60) return fmt::format("{}s", s);
  if (s < 3600) return fmt::format("{}m{:02}s", s / 60, s % 60);
  return fmt::format("{}h{:02}m", s / 3600, (s % 3600) / 60);
}

double eta_seconds(double elapsed, std::int64_t run, std::int64_t remaining) {
  if (remaining <= 0) return 0.0;
  if (run <= 0 || !std::isfinite(elapsed) || elapsed < 0)
    return std::numeric_limits<double>::quiet_NaN();
  return elapsed / static_cast<double>(run) * static_cast<double>(remaining);
}

}  // namespace automode::race
