// race/random: determinism and the exact truncated normal (moments against the closed form).
#include "race/random.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <ostream>
#include <sstream>
#include <string>

namespace automode::race {
namespace {

double phi(double x) { return std::exp(-0.5 * x * x) / std::sqrt(2.0 * M_PI); }
double cdf(double x) { return 0.5 * std::erfc(-x / std::sqrt(2.0)); }

TEST(Random, SameSeedSameSequence) {
  Random a(42), b(42), c(43);
  bool differs = false;
  for (int i = 0; i < 100; ++i) {
    const double x = a.uniform();
    EXPECT_EQ(x, b.uniform());
    differs = differs || x != c.uniform();
  }
  EXPECT_TRUE(differs);
}

TEST(Random, UniformIntAndSeedsInRange) {
  Random r(1);
  int counts[3] = {0, 0, 0};
  for (int i = 0; i < 30000; ++i) ++counts[r.uniform_int(3)];
  for (int c : counts) EXPECT_NEAR(c / 30000.0, 1.0 / 3.0, 0.015);
  for (int i = 0; i < 1000; ++i) {
    const std::uint32_t s = r.instance_seed();
    EXPECT_GE(s, 1u);
    EXPECT_LE(s, 2147483647u);
  }
}

TEST(Random, NormalMoments) {
  Random r(7);
  double sum = 0, sq = 0;
  const int n = 100000;
  for (int i = 0; i < n; ++i) {
    const double x = r.normal(2.0, 3.0);
    sum += x;
    sq += x * x;
  }
  const double mean = sum / n;
  EXPECT_NEAR(mean, 2.0, 0.05);
  EXPECT_NEAR(std::sqrt(sq / n - mean * mean), 3.0, 0.05);
}

struct Case {
  double mean, sd, lo, hi;
};

void PrintTo(const Case& c, std::ostream* os) {
  *os << "N(" << c.mean << ", " << c.sd << ") on [" << c.lo << ", " << c.hi << "]";
}

// A number as gtest name characters: -2.5 is Minus2p5, infinity Inf.
std::string name_part(double x) {
  std::ostringstream text;
  text << x;
  std::string out;
  for (char ch : text.str()) out += ch == '-' ? "Minus" : ch == '.' ? "p" : std::string(1, ch);
  return out == "inf" ? "Inf" : out;
}

// Mean0Sd1From2To3: readable and stable (no index).
std::string case_name(const ::testing::TestParamInfo<Case>& info) {
  const Case& c = info.param;
  return "Mean" + name_part(c.mean) + "Sd" + name_part(c.sd) + "From" + name_part(c.lo) + "To" +
         name_part(c.hi);
}

class TruncatedNormal : public ::testing::TestWithParam<Case> {};

TEST_P(TruncatedNormal, StaysInsideAndMatchesTheMoments) {
  const Case c = GetParam();
  const double a = (c.lo - c.mean) / c.sd, b = (c.hi - c.mean) / c.sd;
  const double z = cdf(b) - cdf(a);
  const double pa = phi(a), pb = std::isinf(b) ? 0.0 : phi(b);
  const double apa = a * pa, bpb = std::isinf(b) ? 0.0 : b * pb;
  const double mean = c.mean + c.sd * (pa - pb) / z;
  const double var =
      c.sd * c.sd * (1.0 + (apa - bpb) / z - ((pa - pb) / z) * ((pa - pb) / z));
  Random r(11);
  const int n = 60000;
  double sum = 0, sq = 0;
  for (int i = 0; i < n; ++i) {
    const double x = r.truncated_normal(c.mean, c.sd, c.lo, c.hi);
    ASSERT_GE(x, c.lo);
    ASSERT_LE(x, c.hi);
    sum += x;
    sq += (x - mean) * (x - mean);
  }
  const double se = std::sqrt(var / n);
  EXPECT_NEAR(sum / n, mean, 5 * se + 1e-12);
  EXPECT_NEAR(sq / n, var, 0.05 * var + 1e-12);
}

INSTANTIATE_TEST_SUITE_P(
    Intervals, TruncatedNormal,
    ::testing::Values(Case{0, 1, -1, 1}, Case{0, 1, -10, 10}, Case{0, 1, 2, 3},
                      Case{0, 1, 5, std::numeric_limits<double>::infinity()},
                      Case{0, 1, -0.1, 0.1}, Case{3, 0.5, 0, 1}, Case{0.5, 0.2, 0, 1},
                      Case{-2, 1, 0, 1}, Case{0, 1, -3, -2.5}),
    case_name);

TEST(TruncatedNormalEdge, ZeroSdReturnsTheClampedMean) {
  Random r(1);
  EXPECT_EQ(r.truncated_normal(5, 0, 0, 1), 1.0);
  EXPECT_EQ(r.truncated_normal(0.5, 0, 0, 1), 0.5);
}

}  // namespace
}  // namespace automode::race
