#include "race/random.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace automode::race {

namespace {
constexpr double kSqrt2Pi = 2.5066282746310002;
}

Random::Random(std::uint64_t seed) : engine_(seed, 0x5851f42d4c957f2dULL) {}

double Random::uniform() {
  const std::uint64_t hi = engine_() >> 5;  // 27 bits
  const std::uint64_t lo = engine_() >> 6;  // 26 bits
  return static_cast<double>((hi << 26) | lo) * (1.0 / 9007199254740992.0);
}

std::uint32_t Random::uniform_int(std::uint32_t n) {
  // Lemire-free simple rejection: accept draws below the largest multiple of n.
  const std::uint32_t limit = std::numeric_limits<std::uint32_t>::max() -
                              (std::numeric_limits<std::uint32_t>::max() % n + 1) % n;
  for (;;) {
    const std::uint32_t x = engine_();
    if (x <= limit) return x % n;
  }
}

double Random::normal() {
  if (has_spare_) {
    has_spare_ = false;
    return spare_;
  }
  double u, v, s;
  do {
    u = 2.0 * uniform() - 1.0;
    v = 2.0 * uniform() - 1.0;
    s = u * u + v * v;
  } while (s >= 1.0 || s == 0.0);
  const double f = std::sqrt(-2.0 * std::log(s) / s);
  spare_ = v * f;
  has_spare_ = true;
  return u * f;
}

double Random::exponential() {
  double u;
  do u = uniform();
  while (u == 0.0);
  return -std::log(u);
}

double Random::truncated_normal(double mean, double sd, double lo, double hi) {
  if (!(sd > 0.0) || lo >= hi) return std::clamp(mean, lo, hi);
  const double a = (lo - mean) / sd;
  const double b = (hi - mean) / sd;
  const double z = standard_truncated(a, b);
  return std::clamp(mean + sd * z, lo, hi);
}

double Random::standard_truncated(double a, double b) {
  if (a >= 0.0) return positive_tail(a, b);
  if (b <= 0.0) return -positive_tail(-b, -a);
  // The interval contains 0: plain normal rejection when it is wide, else uniform proposals
  // accepted with probability exp(-z^2/2) (Robert 1995, Prop. 2.3).
  if (b - a >= kSqrt2Pi) {
    for (;;) {
      const double z = normal();
      if (z >= a && z <= b) return z;
    }
  }
  for (;;) {
    const double z = uniform(a, b);
    if (uniform() <= std::exp(-0.5 * z * z)) return z;
  }
}

double Random::positive_tail(double a, double b) {
  const double alpha = 0.5 * (a + std::sqrt(a * a + 4.0));
  // Robert's rule: uniform proposals beat the exponential ones on short intervals.
  const double uniform_limit =
      2.0 * std::sqrt(std::exp(1.0)) / (a + std::sqrt(a * a + 4.0)) *
      std::exp(0.25 * (a * a - a * std::sqrt(a * a + 4.0)));
  if (b - a <= uniform_limit) {
    for (;;) {
      const double z = uniform(a, b);
      if (uniform() <= std::exp(0.5 * (a * a - z * z))) return z;
    }
  }
  if (a == 0.0 && b == std::numeric_limits<double>::infinity()) return std::fabs(normal());
  for (;;) {
    const double z = a + exponential() / alpha;
    if (z > b) continue;
    if (uniform() <= std::exp(-0.5 * (z - alpha) * (z - alpha))) return z;
  }
}

}  // namespace automode::race
