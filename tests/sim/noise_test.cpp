// The counter-based noise (sim/noise.hpp): a pure function of (seed, robot, device, step,
// channel) whose uniforms, normals and Bernoulli draws have the right moments and
// distribution, and whose neighbouring counters (robots, steps, channels, seeds) are
// uncorrelated. Fixed seeds; tolerances in standard errors.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <vector>

#include "sim/noise.hpp"
#include "tests/support/stats.hpp"

namespace automode::sim {
namespace {

constexpr int kN = 200000;

// Pearson correlation of two equally long samples.
double correlation(const std::vector<double>& a, const std::vector<double>& b) {
  const auto ma = testing::moments(a), mb = testing::moments(b);
  double s = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) s += (a[i] - ma.mean) * (b[i] - mb.mean);
  return s / static_cast<double>(a.size()) / std::sqrt(ma.variance * mb.variance);
}

// Chi-square statistic of the sample in `bins` equal bins of [0, 1).
double chi_square(const std::vector<double>& u, int bins) {
  std::vector<double> count(static_cast<std::size_t>(bins), 0.0);
  for (double x : u) count[static_cast<std::size_t>(x * bins)] += 1.0;
  const double expected = static_cast<double>(u.size()) / bins;
  double chi = 0.0;
  for (double c : count) chi += (c - expected) * (c - expected) / expected;
  return chi;
}

TEST(CounterNoise, IsAPureFunctionOfItsCounters) {
  const CounterNoise a(7), b(7), other(8);
  for (int step : {0, 1, 2499, 1 << 30}) {
    for (std::uint64_t ch : {0ull, 1ull, 7ull, 1ull << 20}) {
      EXPECT_EQ(a.stream(3, NoiseDevice::kGround, step).bits(ch),
                b.stream(3, NoiseDevice::kGround, step).bits(ch));
      EXPECT_NE(a.stream(3, NoiseDevice::kGround, step).bits(ch),
                other.stream(3, NoiseDevice::kGround, step).bits(ch));
      EXPECT_NE(a.stream(3, NoiseDevice::kGround, step).bits(ch),
                a.stream(3, NoiseDevice::kLight, step).bits(ch));
      EXPECT_NE(a.stream(3, NoiseDevice::kGround, step).bits(ch),
                a.stream(4, NoiseDevice::kGround, step).bits(ch));
    }
  }
  // Pinned values: a change of the function changes every run, so it must be deliberate.
  EXPECT_EQ(a.stream(0, NoiseDevice::kProximity, 0).bits(0), 0x77946c724ca25b94ull)
      << std::hex << a.stream(0, NoiseDevice::kProximity, 0).bits(0);
}

TEST(CounterNoise, UniformMomentsAndChiSquare) {
  const CounterNoise noise(1);
  std::vector<double> u;
  for (int step = 0; step < kN / 8; ++step) {
    const NoiseStream s = noise.stream(5, NoiseDevice::kProximity, step);
    for (std::uint64_t ch = 0; ch < 8; ++ch) u.push_back(s.uniform(ch));
  }
  const auto m = testing::moments(u);
  const double n = static_cast<double>(u.size());
  EXPECT_NEAR(m.mean, 0.5, 5.0 * std::sqrt(1.0 / 12.0 / n));
  EXPECT_NEAR(m.variance, 1.0 / 12.0, 5.0 * std::sqrt(1.0 / 180.0 / n));
  EXPECT_GE(m.min, 0.0);
  EXPECT_LT(m.max, 1.0);
  // 100 bins: chi-square with 99 degrees of freedom, mean 99, sd 14; 5 sd either way.
  const double chi = chi_square(u, 100);
  EXPECT_GT(chi, 99.0 - 5.0 * 14.07);
  EXPECT_LT(chi, 99.0 + 5.0 * 14.07);
  // Kolmogorov-Smirnov: sqrt(n) D above 1.95 has probability 0.001.
  EXPECT_LT(std::sqrt(n) * testing::ks_statistic(u, [](double x) { return x; }), 1.95);
}

TEST(CounterNoise, UniformOnAnIntervalStaysInside) {
  const CounterNoise noise(2);
  double lo = 1.0, hi = -1.0;
  for (int step = 0; step < 20000; ++step) {
    const NoiseStream s = noise.stream(0, NoiseDevice::kLight, step);
    for (std::uint64_t ch = 0; ch < 8; ++ch) {
      const double v = s.uniform(ch, -0.05, 0.05);
      lo = std::min(lo, v);
      hi = std::max(hi, v);
    }
  }
  EXPECT_GE(lo, -0.05);
  EXPECT_LT(lo, -0.0499);
  EXPECT_LT(hi, 0.05);
  EXPECT_GT(hi, 0.0499);
}

TEST(CounterNoise, NormalMomentsAndKolmogorovSmirnov) {
  const CounterNoise noise(3);
  std::vector<double> z;
  for (int step = 0; step < kN / 4; ++step) {
    const NoiseStream s = noise.stream(2, NoiseDevice::kRabPacket, step);
    for (std::uint64_t ch = 0; ch < 4; ++ch) z.push_back(s.normal(ch));
  }
  const auto m = testing::moments(z);
  const double n = static_cast<double>(z.size());
  EXPECT_NEAR(m.mean, 0.0, 5.0 / std::sqrt(n));
  EXPECT_NEAR(m.variance, 1.0, 5.0 * std::sqrt(2.0 / n));
  double third = 0.0, fourth = 0.0;
  for (double x : z) third += x * x * x, fourth += x * x * x * x;
  EXPECT_NEAR(third / n, 0.0, 5.0 * std::sqrt(15.0 / n));
  EXPECT_NEAR(fourth / n, 3.0, 5.0 * std::sqrt(96.0 / n));
  EXPECT_LT(std::sqrt(n) * testing::ks_statistic(z, [](double x) {
              return 0.5 * std::erfc(-x / std::sqrt(2.0));
            }),
            1.95);
}

TEST(CounterNoise, BernoulliFrequency) {
  const CounterNoise noise(4);
  for (double p : {0.0, 0.15, 0.5, 0.85, 1.0}) {
    int hits = 0;
    for (int step = 0; step < kN / 20; ++step) {
      const NoiseStream s = noise.stream(1, NoiseDevice::kRabLoss, step);
      for (std::uint64_t sender = 0; sender < 20; ++sender) hits += s.bernoulli(sender, p);
    }
    const double n = kN;
    EXPECT_NEAR(hits / n, p, 5.0 * std::sqrt(p * (1.0 - p) / n) + 1e-12) << "p " << p;
  }
}

// Values at neighbouring counters: robot r and r + 1, step t and t + 1, channel c and
// c + 1, seed s and s + 1. Each correlation within 5 standard errors (1 / sqrt(n)) of 0.
TEST(CounterNoise, NeighbouringCountersAreUncorrelated) {
  const int n = 50000;
  const CounterNoise noise(5), next_seed(6);
  std::vector<double> base, robot, step, channel, seed;
  for (int k = 0; k < n; ++k) {
    const int t = k % 2500, r = k / 2500;
    base.push_back(noise.stream(r, NoiseDevice::kGround, t).uniform(0));
    robot.push_back(noise.stream(r + 1, NoiseDevice::kGround, t).uniform(0));
    step.push_back(noise.stream(r, NoiseDevice::kGround, t + 1).uniform(0));
    channel.push_back(noise.stream(r, NoiseDevice::kGround, t).uniform(1));
    seed.push_back(next_seed.stream(r, NoiseDevice::kGround, t).uniform(0));
  }
  const double bound = 5.0 / std::sqrt(static_cast<double>(n));
  EXPECT_NEAR(correlation(base, robot), 0.0, bound);
  EXPECT_NEAR(correlation(base, step), 0.0, bound);
  EXPECT_NEAR(correlation(base, channel), 0.0, bound);
  EXPECT_NEAR(correlation(base, seed), 0.0, bound);
  // Pairs of successive steps fill the unit square evenly (10 x 10 cells, chi-square with
  // 99 degrees of freedom).
  std::vector<double> cell;
  for (int k = 0; k < n; ++k)
    cell.push_back((std::floor(base[static_cast<std::size_t>(k)] * 10.0) +
                    step[static_cast<std::size_t>(k)]) / 10.0);
  const double chi = chi_square(cell, 100);
  EXPECT_LT(chi, 99.0 + 5.0 * 14.07);
  EXPECT_GT(chi, 99.0 - 5.0 * 14.07);
}

}  // namespace
}  // namespace automode::sim
