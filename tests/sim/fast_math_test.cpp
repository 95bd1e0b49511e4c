// sim::sin_cos against the C library: within 2 ulp everywhere it is used (headings in
// [-pi, pi], a few turns beyond, and larger arguments up to 1e5), exact at 0, odd/even
// symmetry, and the C library beyond 1e5.
#include "sim/fast_math.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>

#include "sim/rng.hpp"

namespace automode::sim {
namespace {

// Distance in units in the last place (of the larger magnitude).
double ulps(double got, double want) {
  const double scale = std::max(std::abs(want), 1e-300);
  const int e = std::ilogb(scale);
  return std::abs(got - want) / std::ldexp(1.0, e - 52);
}

TEST(FastMath, SinCosWithinTwoUlpOfLibm) {
  Rng rng(11, 3);
  double worst_sin = 0.0, worst_cos = 0.0;
  for (double range : {3.15, 25.0, 1e5}) {
    for (int k = 0; k < 200000; ++k) {
      const double x = rng.uniform(-range, range);
      const SinCos sc = sin_cos(x);
      // Near a zero of the function an absolute bound of 2 ulp of 1 is what the reduction
      // can give; elsewhere relative.
      const double ds = std::abs(std::sin(x)) < 1e-3 ? std::abs(sc.sin - std::sin(x)) / 0x1p-52
                                                       : ulps(sc.sin, std::sin(x));
      const double dc = std::abs(std::cos(x)) < 1e-3 ? std::abs(sc.cos - std::cos(x)) / 0x1p-52
                                                       : ulps(sc.cos, std::cos(x));
      worst_sin = std::max(worst_sin, ds);
      worst_cos = std::max(worst_cos, dc);
    }
  }
  EXPECT_LE(worst_sin, 2.0);
  EXPECT_LE(worst_cos, 2.0);
  RecordProperty("worst_sin_ulp", std::to_string(worst_sin));
  RecordProperty("worst_cos_ulp", std::to_string(worst_cos));
}

TEST(FastMath, ExactPointsAndSymmetry) {
  EXPECT_EQ(sin_cos(0.0).sin, 0.0);
  EXPECT_EQ(sin_cos(0.0).cos, 1.0);
  Rng rng(12, 3);
  for (int k = 0; k < 10000; ++k) {
    const double x = rng.uniform(0.0, 7.0);
    EXPECT_EQ(sin_cos(-x).sin, -sin_cos(x).sin) << x;
    EXPECT_EQ(sin_cos(-x).cos, sin_cos(x).cos) << x;
  }
  EXPECT_NEAR(sin_cos(M_PI / 2).sin, 1.0, 1e-16);
  EXPECT_NEAR(sin_cos(M_PI).cos, -1.0, 1e-16);
  EXPECT_EQ(sin_cos(1e6).sin, std::sin(1e6));  // beyond the reduction: the C library
  EXPECT_TRUE(std::isnan(sin_cos(NAN).sin));
}

}  // namespace
}  // namespace automode::sim
