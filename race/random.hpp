#pragma once
// The race's own random numbers: one pcg32 engine and our own distributions
// (docs/determinism.md), so a seed gives the same race with every standard library, build
// type and thread count. Not thread-safe: the race draws only from its own thread.
#include <cstdint>

#include <pcg_random.hpp>

namespace automode::race {

class Random {
 public:
  explicit Random(std::uint64_t seed = 0);

  std::uint32_t next_u32() { return engine_(); }
  // Uniform on [0, 1) with 53 random bits (two engine draws).
  double uniform();
  // Uniform on [lo, hi).
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  // Uniform integer in {0, ..., n-1}, unbiased (rejection); n >= 1.
  std::uint32_t uniform_int(std::uint32_t n);
  // A seed as irace draws them for (instance, seed) pairs: uniform in [1, 2^31 - 1].
  std::uint32_t instance_seed() { return 1 + uniform_int(2147483647u); }
  // Standard-normal by the polar method (the second variate is kept for the next call).
  double normal();
  double normal(double mean, double sd) { return mean + sd * normal(); }
  // N(mean, sd) conditioned on [lo, hi] (lo <= hi), by exact rejection sampling (Robert
  // 1995: normal, uniform or translated-exponential proposals depending on the interval).
  // sd <= 0 returns mean clamped to [lo, hi].
  double truncated_normal(double mean, double sd, double lo, double hi);

 private:
  // Standard normal truncated to [a, b].
  double standard_truncated(double a, double b);
  // Standard normal truncated to [a, b] with 0 <= a < b.
  double positive_tail(double a, double b);
  double exponential();  // Exp(1)

  pcg32 engine_;
  double spare_ = 0.0;
  bool has_spare_ = false;
};

}  // namespace automode::race
