// The six conditions (docs/modules.md, "Conditions"): firing frequencies over 100,000 draws against
// their probabilities (within 4 standard errors, fixed seeds), and never firing off their floor
// colour. Floors read the voted ground value g, driven here by 5 steps of ground readings.
#include "fsm/conditions.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

#include "fsm/registry.hpp"
#include "sim/robot_data.hpp"
#include "tests/fsm/fsm_fixtures.hpp"

namespace automode::fsm {
namespace {

using namespace automode::fsm::testing;

constexpr int kBlackFloor = 0;
constexpr int kGrayFloor = 1;
constexpr int kWhiteFloor = 2;
constexpr int kNeighbourCount = 3;
constexpr int kInvertedNeighbourCount = 4;
constexpr int kFixedProbability = 5;

constexpr int kDraws = 100000;

// Data whose ground window holds 5 steps of the raw ground values `g`.
sim::RobotData on_floor(std::array<double, 3> g) {
  sim::Readings r = blank();
  r.ground = g;
  return fed(r, 5);
}
sim::RobotData black() { return on_floor({0.0, 0.0, 0.0}); }
sim::RobotData gray() { return on_floor({0.5, 0.5, 0.5}); }
sim::RobotData white() { return on_floor({1.0, 1.0, 1.0}); }

// Data that hears `n` distinct senders this step.
sim::RobotData with_neighbours(int n) {
  std::vector<sim::RabMessage> m;
  for (int k = 0; k < n; ++k) m.push_back({k + 1, 10.0 + k, 0.3 + 0.5 * k});
  sim::Readings r = blank();
  r.messages = m;
  return fed(r);
}

int fires(Condition& c, const sim::RobotData& data, std::uint64_t seed, int draws = kDraws) {
  sim::Rng rng(seed, 5);
  int hits = 0;
  for (int k = 0; k < draws; ++k) hits += c.test(data, rng);
  return hits;
}

// Frequency within 4 standard errors of p; exact at p = 0 and p = 1.
void expect_frequency(int hits, double p, int draws = kDraws) {
  const double f = double(hits) / draws;
  if (p == 0.0 || p == 1.0) {
    EXPECT_EQ(f, p);
  } else {
    EXPECT_NEAR(f, p, 4.0 * std::sqrt(p * (1.0 - p) / draws)) << "p = " << p;
  }
}

// z(n) = 1 / (1 + e^{eta (xi - n)}).
double z(double eta, double xi, int n) { return 1.0 / (1.0 + std::exp(eta * (xi - n))); }

TEST(Conditions, FloorDataVotesAsExpected) {
  EXPECT_EQ(black().ground(), 0.0);
  EXPECT_EQ(gray().ground(), 0.5);
  EXPECT_EQ(white().ground(), 1.0);
}

struct FloorCase {
  int id;
  sim::RobotData (*on)();
  std::array<sim::RobotData (*)(), 2> off;
};

TEST(Conditions, FloorsFireWithProbabilityBetaOnTheirColour) {
  const std::vector<FloorCase> cases = {{kBlackFloor, black, {gray, white}},
                                        {kGrayFloor, gray, {black, white}},
                                        {kWhiteFloor, white, {black, gray}}};
  std::uint64_t seed = 100;
  for (const FloorCase& fc : cases) {
    for (double beta : {0.0, 0.1, 0.37, 0.5, 0.9, 1.0}) {
      SCOPED_TRACE(::testing::Message() << "floor " << fc.id << " beta " << beta);
      auto c = condition(fc.id, {beta});
      expect_frequency(fires(*c, fc.on(), ++seed), beta);
    }
  }
}

TEST(Conditions, FloorsNeverFireOffTheirColour) {
  const std::vector<FloorCase> cases = {{kBlackFloor, black, {gray, white}},
                                        {kGrayFloor, gray, {black, white}},
                                        {kWhiteFloor, white, {black, gray}}};
  for (const FloorCase& fc : cases) {
    for (double beta : {0.5, 1.0}) {
      auto c = condition(fc.id, {beta});
      for (auto off : fc.off) EXPECT_EQ(fires(*c, off(), 7), 0) << "floor " << fc.id;
    }
  }
}

TEST(Conditions, FloorsReadTheVotedValueNotTheRawSensors) {
  // Two black sensors and one gray: 10 of 15 values black, not more than 10, so g = gray.
  const sim::RobotData mixed = on_floor({0.0, 0.0, 0.6});
  ASSERT_EQ(mixed.ground(), 0.5);
  EXPECT_EQ(fires(*condition(kBlackFloor, {1.0}), mixed, 1, 1000), 0);
  EXPECT_EQ(fires(*condition(kGrayFloor, {1.0}), mixed, 1, 1000), 1000);
  // Two white sensors and one black: 10 of 15 white: gray too.
  const sim::RobotData mixed_white = on_floor({1.0, 0.0, 1.0});
  ASSERT_EQ(mixed_white.ground(), 0.5);
  EXPECT_EQ(fires(*condition(kWhiteFloor, {1.0}), mixed_white, 1, 1000), 0);
}

TEST(Conditions, FloorOffItsColourDrawsNothing) {
  auto c = condition(kBlackFloor, {0.5});
  const sim::RobotData data = white();
  sim::Rng used(9, 1), fresh(9, 1);
  for (int k = 0; k < 100; ++k) EXPECT_FALSE(c->test(data, used));
  EXPECT_EQ(used.next_u32(), fresh.next_u32());
}

struct NeighbourPoint {
  double eta, xi;
  int n;
};
const std::vector<NeighbourPoint> kNeighbourPoints = {
    {1.0, 5, 5},    // z = 0.5
    {0.0, 7, 2},    // eta = 0: z = 0.5 whatever n
    {0.5, 3, 1},    // z = 1 / (1 + e) = 0.269
    {2.0, 2, 4},    // z = 0.982
    {3.7, 6, 5},    // z = 0.024
    {1.3, 4, 0},    // z = 0.0055
    {0.2, 10, 3},   // z = 0.198
    {20.0, 10, 0},  // z ~ 1e-87
    {5.5, 0, 3},    // z ~ 1 - 7e-8
};

TEST(Conditions, NeighbourProbabilityIsTheLogistic) {
  for (const auto& p : kNeighbourPoints)
    EXPECT_DOUBLE_EQ(neighbour_probability(p.xi, p.eta, p.n), z(p.eta, p.xi, p.n));
  EXPECT_DOUBLE_EQ(neighbour_probability(5, 1.0, 5), 0.5);
  EXPECT_NEAR(neighbour_probability(3, 0.5, 1), 1.0 / (1.0 + std::exp(1.0)), 1e-15);
}

TEST(Conditions, NeighbourCountFiresWithProbabilityZ) {
  std::uint64_t seed = 200;
  for (const auto& p : kNeighbourPoints) {
    SCOPED_TRACE(::testing::Message() << "eta " << p.eta << " xi " << p.xi << " n " << p.n);
    const sim::RobotData data = with_neighbours(p.n);
    ASSERT_EQ(data.neighbours(), p.n);
    auto c = condition(kNeighbourCount, {p.xi, p.eta});
    const double zn = z(p.eta, p.xi, p.n);
    const int hits = fires(*c, data, ++seed);
    if (zn < 1e-9) {
      EXPECT_EQ(hits, 0);
    } else if (zn > 1.0 - 1e-5) {
      EXPECT_GE(hits, kDraws - 5);
    } else {
      expect_frequency(hits, zn);
    }
  }
}

TEST(Conditions, InvertedNeighbourCountFiresWithProbabilityOneMinusZ) {
  std::uint64_t seed = 300;
  for (const auto& p : kNeighbourPoints) {
    SCOPED_TRACE(::testing::Message() << "eta " << p.eta << " xi " << p.xi << " n " << p.n);
    const sim::RobotData data = with_neighbours(p.n);
    auto c = condition(kInvertedNeighbourCount, {p.xi, p.eta});
    const double q = 1.0 - z(p.eta, p.xi, p.n);
    const int hits = fires(*c, data, ++seed);
    if (q < 1e-5) {
      EXPECT_LE(hits, 5);
    } else if (q > 1.0 - 1e-9) {
      EXPECT_EQ(hits, kDraws);
    } else {
      expect_frequency(hits, q);
    }
  }
}

TEST(Conditions, NeighbourCountUsesThisStepsSenders) {
  // Five senders at step 0, one at step 1: n = 1 (the buffer does not count), z(1) = 0.5.
  const std::vector<sim::RabMessage> five = {
      {1, 5.0, 0.1}, {2, 5.0, 0.2}, {3, 5.0, 0.3}, {4, 5.0, 0.4}, {5, 5.0, 0.5}};
  const std::vector<sim::RabMessage> one = {{3, 8.0, -0.4}};
  sim::RobotData data(model());
  sim::Readings r = blank();
  r.messages = five;
  data.update(r);
  r.messages = one;
  data.update(r);
  ASSERT_EQ(data.neighbours(), 1);
  expect_frequency(fires(*condition(kNeighbourCount, {1, 4.0}), data, 400), 0.5);
  expect_frequency(fires(*condition(kInvertedNeighbourCount, {1, 4.0}), data, 401), 0.5);
}

TEST(Conditions, FixedProbabilityFiresWithProbabilityBeta) {
  std::uint64_t seed = 500;
  for (double beta : {0.0, 0.05, 0.3, 0.5, 0.77, 1.0}) {
    SCOPED_TRACE(::testing::Message() << "beta " << beta);
    auto c = condition(kFixedProbability, {beta});
    // Whatever the floor and neighbours.
    expect_frequency(fires(*c, beta < 0.5 ? black() : with_neighbours(3), ++seed), beta);
  }
}

}  // namespace
}  // namespace automode::fsm
