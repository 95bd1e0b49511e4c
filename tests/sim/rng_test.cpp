#include "sim/rng.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

namespace automode::sim {
namespace {

TEST(Rng, SameSeedSameStreamSameNumbers) {
  Rng a = Rng::for_stream(7, StreamKind::kRobot, 3);
  Rng b = Rng::for_stream(7, StreamKind::kRobot, 3);
  for (int i = 0; i < 1000; ++i) ASSERT_EQ(a.next_u32(), b.next_u32());
}

// A generator restored from its state draws what the original draws next, the kept normal
// variate included (EvoStick's checkpoints).
TEST(Rng, StateRoundTripsWithTheKeptNormalVariate) {
  Rng a(42, 7);
  for (int k = 0; k < 13; ++k) a.next_u32();
  a.normal(0.0, 1.0);  // keeps the second variate
  Rng b = Rng::from_state(a.state());
  EXPECT_EQ(b.state(), a.state());
  for (int k = 0; k < 100; ++k) {
    EXPECT_EQ(a.normal(1.0, 2.0), b.normal(1.0, 2.0)) << k;
    EXPECT_EQ(a.next_u32(), b.next_u32()) << k;
  }
  EXPECT_THROW(Rng::from_state(""), std::invalid_argument);
  EXPECT_THROW(Rng::from_state("1 2 3 4 5"), std::invalid_argument);
  EXPECT_THROW(Rng::from_state(a.state() + " extra"), std::invalid_argument);
}

TEST(Rng, StreamsDiffer) {
  Rng a = Rng::for_stream(7, StreamKind::kRobot, 3);
  Rng b = Rng::for_stream(7, StreamKind::kRobot, 4);
  Rng c = Rng::for_stream(7, StreamKind::kPerturbation, 3);
  int same_ab = 0, same_ac = 0;
  for (int i = 0; i < 1000; ++i) {
    const auto x = a.next_u32();
    same_ab += x == b.next_u32();
    same_ac += x == c.next_u32();
  }
  EXPECT_LT(same_ab, 3);
  EXPECT_LT(same_ac, 3);
}

TEST(Rng, UniformIntIsUniform) {
  Rng rng(1, 1);
  int counts[7] = {};
  const int n = 70000;
  for (int i = 0; i < n; ++i) ++counts[rng.uniform_int(7)];
  // Each count ~ Binomial(n, 1/7): sd = sqrt(n p (1-p)) = 92.6; allow 4 sd.
  for (int c : counts) EXPECT_NEAR(c, n / 7.0, 4 * 92.6);
}

TEST(Rng, NormalMoments) {
  Rng rng(2, 1);
  const int n = 200000;
  double sum = 0, sum2 = 0;
  for (int i = 0; i < n; ++i) {
    const double x = rng.normal(1.0, 2.0);
    sum += x;
    sum2 += x * x;
  }
  const double mean = sum / n, var = sum2 / n - mean * mean;
  EXPECT_NEAR(mean, 1.0, 4 * 2.0 / std::sqrt(n));
  EXPECT_NEAR(var, 4.0, 4 * 4.0 * std::sqrt(2.0 / n));
}

TEST(Rng, BernoulliFrequency) {
  Rng rng(3, 1);
  const int n = 100000;
  int hits = 0;
  for (int i = 0; i < n; ++i) hits += rng.bernoulli(0.15);
  EXPECT_NEAR(hits / double(n), 0.15, 4 * std::sqrt(0.15 * 0.85 / n));
  EXPECT_FALSE(rng.bernoulli(0.0));
  EXPECT_TRUE(rng.bernoulli(1.0));
}

}  // namespace
}  // namespace automode::sim
