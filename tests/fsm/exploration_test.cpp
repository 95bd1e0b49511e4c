// Exploration (docs/modules.md): straight at v̄; on an obstacle in front (|P| >= 0.1, angle
// in [-pi/2, pi/2]) the detection step still drives straight, then the robot turns on the
// spot away from the obstacle for max(k, 1) steps, k uniform on {0, ..., tau - 1}.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "fsm/registry.hpp"
#include "sim/robot_data.hpp"
#include "tests/fsm/fsm_fixtures.hpp"

namespace automode::fsm {
namespace {

using namespace automode::fsm::testing;

constexpr int kExploration = 0;

enum class Move { kStraight, kTurnLeft, kTurnRight, kOther };

Move classify(const sim::Wheels& w) {
  const double v = vbar();
  if (w.left == v && w.right == v) return Move::kStraight;
  if (w.left == -v && w.right == v) return Move::kTurnLeft;
  if (w.left == v && w.right == -v) return Move::kTurnRight;
  return Move::kOther;
}

// Turn lengths of `draws` avoidances in front of a constant obstacle ahead-left.
std::vector<int> turn_lengths(int tau, int draws, std::uint64_t seed) {
  const sim::RobotData data = fed(with_proximity({{0, 0.5}}));
  auto b = behaviour(kExploration, {double(tau)});
  b->reset();
  sim::Rng rng(seed, 7);
  std::vector<int> lengths;
  lengths.reserve(static_cast<std::size_t>(draws));
  int run = -1;  // -1: before the first detection step
  // Bounded, so that a behaviour that never drives straight again fails instead of hanging.
  for (long step = 0; static_cast<int>(lengths.size()) < draws; ++step) {
    if (step > 2L * draws * (tau + 1)) {
      ADD_FAILURE() << "only " << lengths.size() << " avoidances in " << step << " steps";
      break;
    }
    const Move m = classify(b->step(data, rng));
    if (m == Move::kStraight) {
      if (run >= 0) lengths.push_back(run);
      run = 0;
    } else {
      EXPECT_EQ(m, Move::kTurnRight);
      ++run;
    }
  }
  return lengths;
}

TEST(Exploration, DrivesStraightWithoutObstacle) {
  auto b = behaviour(kExploration, {10});
  b->reset();
  sim::Rng rng(1, 1);
  const sim::RobotData data = fed(blank());
  for (int k = 0; k < 100; ++k) EXPECT_WHEELS(b->step(data, rng), (sim::Wheels{vbar(), vbar()}));
}

TEST(Exploration, DetectionStepDrivesStraightThenTurnsAway) {
  // Obstacle at ~17 degrees (P's angle > 0, on the left): straight, then turn right (+v̄, -v̄).
  auto b = behaviour(kExploration, {10});
  b->reset();
  sim::Rng rng(2, 1);
  const sim::RobotData left = fed(with_proximity({{0, 0.5}}));
  EXPECT_WHEELS(b->step(left, rng), (sim::Wheels{vbar(), vbar()}));
  EXPECT_WHEELS(b->step(left, rng), (sim::Wheels{vbar(), -vbar()}));
}

TEST(Exploration, ObstacleOnTheRightTurnsLeft) {
  // Obstacle at ~ -17 degrees (P's angle < 0): turn left (-v̄, +v̄).
  for (int sensor : {7, 6}) {
    auto b = behaviour(kExploration, {10});
    b->reset();
    sim::Rng rng(3, 1);
    const sim::RobotData right = fed(with_proximity({{sensor, 0.5}}));
    EXPECT_WHEELS(b->step(right, rng), (sim::Wheels{vbar(), vbar()}));
    SCOPED_TRACE(::testing::Message() << "sensor " << sensor);
    EXPECT_WHEELS(b->step(right, rng), (sim::Wheels{-vbar(), vbar()}));
  }
}

TEST(Exploration, ObstacleOnTheLeftSideTurnsRight) {
  // Sensor 1 (~50 degrees) and sensor 2 (exactly 90 degrees, the edge of the front half).
  for (int sensor : {1, 2}) {
    auto b = behaviour(kExploration, {10});
    b->reset();
    sim::Rng rng(4, 1);
    const sim::RobotData left = fed(with_proximity({{sensor, 0.5}}));
    EXPECT_WHEELS(b->step(left, rng), (sim::Wheels{vbar(), vbar()}));
    SCOPED_TRACE(::testing::Message() << "sensor " << sensor);
    EXPECT_WHEELS(b->step(left, rng), (sim::Wheels{vbar(), -vbar()}));
  }
}

TEST(Exploration, NoAvoidanceForObstacleBehind) {
  for (int sensor : {3, 4}) {
    auto b = behaviour(kExploration, {100});
    b->reset();
    sim::Rng rng(5, 1);
    const sim::RobotData behind = fed(with_proximity({{sensor, 1.0}}));
    SCOPED_TRACE(::testing::Message() << "sensor " << sensor);
    for (int k = 0; k < 200; ++k)
      EXPECT_WHEELS(b->step(behind, rng), (sim::Wheels{vbar(), vbar()}));
  }
}

TEST(Exploration, NoAvoidanceForWeakProximity) {
  // |P| = 0.09 < 0.1 straight ahead-left: no avoidance.
  auto b = behaviour(kExploration, {100});
  b->reset();
  sim::Rng rng(6, 1);
  const sim::RobotData weak = fed(with_proximity({{0, 0.09}, {7, 0.0}}));
  ASSERT_LT(weak.proximity().norm(), 0.1);
  for (int k = 0; k < 200; ++k) EXPECT_WHEELS(b->step(weak, rng), (sim::Wheels{vbar(), vbar()}));
}

TEST(Exploration, ThresholdIsOnTheAggregatedVector) {
  // Two readings of 0.06 each (each below 0.1) sum to |P| ~ 0.115 >= 0.1: avoidance.
  auto b = behaviour(kExploration, {10});
  b->reset();
  sim::Rng rng(7, 1);
  const sim::RobotData data = fed(with_proximity({{0, 0.06}, {1, 0.06}}));
  ASSERT_GE(data.proximity().norm(), 0.1);
  EXPECT_WHEELS(b->step(data, rng), (sim::Wheels{vbar(), vbar()}));
  EXPECT_WHEELS(b->step(data, rng), (sim::Wheels{vbar(), -vbar()}));
}

TEST(Exploration, TurnGoesOnWhenTheObstacleIsGone) {
  // The turn length is fixed at detection; the turn finishes, then straight again.
  const sim::RobotData front = fed(with_proximity({{0, 0.5}}));
  const sim::RobotData clear = fed(blank());
  auto b = behaviour(kExploration, {20});
  sim::Rng rng(8, 1);
  int longest = 0;
  for (int trial = 0; trial < 500; ++trial) {
    b->reset();
    ASSERT_EQ(classify(b->step(front, rng)), Move::kStraight);
    int turns = 0;
    while (turns <= 20 && classify(b->step(clear, rng)) == Move::kTurnRight) ++turns;
    EXPECT_GE(turns, 1);
    EXPECT_LE(turns, 19);
    longest = std::max(longest, turns);
    for (int k = 0; k < 3; ++k) EXPECT_EQ(classify(b->step(clear, rng)), Move::kStraight);
  }
  EXPECT_GT(longest, 1);
}

TEST(Exploration, ResetCancelsATurn) {
  // After a detection step at least one turn step is pending; reset() drops it.
  auto b = behaviour(kExploration, {50});
  sim::Rng rng(9, 1);
  const sim::RobotData front = fed(with_proximity({{0, 0.5}}));
  const sim::RobotData clear = fed(blank());
  for (int trial = 0; trial < 20; ++trial) {
    b->reset();
    ASSERT_EQ(classify(b->step(front, rng)), Move::kStraight);
    ASSERT_EQ(classify(b->step(front, rng)), Move::kTurnRight);
    b->reset();
    EXPECT_WHEELS(b->step(clear, rng), (sim::Wheels{vbar(), vbar()}));
  }
}

TEST(Exploration, TauOneAndTwoTurnOneStep) {
  // k in {0} or {0, 1}: max(k, 1) = 1 always.
  for (int tau : {1, 2}) {
    for (int len : turn_lengths(tau, 2000, 10)) EXPECT_EQ(len, 1) << "tau " << tau;
  }
}

// Per-bin check: every count within 4 binomial standard deviations of its expectation.
void expect_bins(const std::vector<int>& counts, const std::vector<double>& probs, int n) {
  ASSERT_EQ(counts.size(), probs.size());
  for (std::size_t i = 0; i < counts.size(); ++i) {
    const double mean = n * probs[i];
    const double sd = std::sqrt(n * probs[i] * (1.0 - probs[i]));
    EXPECT_NEAR(counts[i], mean, 4.0 * sd) << "bin " << i;
  }
}

TEST(Exploration, TurnLengthsTauFive) {
  // max(k, 1), k uniform on {0..4}: P(1) = 2/5, P(2) = P(3) = P(4) = 1/5, never 0 or 5.
  const int n = 10000;
  const auto lengths = turn_lengths(5, n, 11);
  std::vector<int> counts(4, 0);
  for (int len : lengths) {
    ASSERT_GE(len, 1);
    ASSERT_LE(len, 4);
    ++counts[static_cast<std::size_t>(len - 1)];
  }
  expect_bins(counts, {0.4, 0.2, 0.2, 0.2}, n);
}

TEST(Exploration, TurnLengthsTauFifty) {
  // Lengths grouped in bins of five: [1,5] has 2/50 + 4/50, [6,10] .. [41,45] 5/50 each,
  // [46,49] 4/50; 50 never occurs. Mean ((tau - 1) tau / 2 + 1) / tau = 24.52.
  const int tau = 50, n = 10000;
  const auto lengths = turn_lengths(tau, n, 12);
  std::vector<int> counts(10, 0);
  double sum = 0.0;
  int longest = 0;
  for (int len : lengths) {
    ASSERT_GE(len, 1);
    ASSERT_LE(len, tau - 1);
    ++counts[static_cast<std::size_t>((len - 1) / 5)];
    sum += len;
    longest = std::max(longest, len);
  }
  std::vector<double> probs(10, 5.0 / 50.0);
  probs[0] = 6.0 / 50.0;
  probs[9] = 4.0 / 50.0;
  expect_bins(counts, probs, n);
  EXPECT_EQ(longest, tau - 1);

  // Mean and variance of max(k, 1) from the formula.
  double mean = 0.0, second = 0.0;
  for (int k = 0; k < tau; ++k) {
    const double len = std::max(k, 1);
    mean += len / tau;
    second += len * len / tau;
  }
  const double sd = std::sqrt(second - mean * mean);
  EXPECT_NEAR(sum / n, mean, 4.0 * sd / std::sqrt(double(n)));
  EXPECT_NEAR(mean, 24.52, 1e-12);
}

}  // namespace
}  // namespace automode::fsm
