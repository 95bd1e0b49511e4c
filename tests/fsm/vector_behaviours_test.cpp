// The steering behaviours on hand-built data-layer inputs (docs/modules.md, "Behaviours";
// alpha real, used once): the exact wheel speeds of phototaxis L - 5P, anti-phototaxis -L - 5P,
// attraction A(alpha) - 6P and repulsion -A(alpha) - 5P.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "fsm/registry.hpp"
#include "sim/robot_data.hpp"
#include "tests/fsm/fsm_fixtures.hpp"

namespace automode::fsm {
namespace {

using namespace automode::fsm::testing;
using sim::RabMessage;
using sim::Readings;
using sim::Vec2;

constexpr int kPhototaxis = 2;
constexpr int kAntiPhototaxis = 3;
constexpr int kAttraction = 4;
constexpr int kRepulsion = 5;

constexpr double kPi = std::numbers::pi;

sim::Wheels run(int id, std::vector<double> params, const sim::RobotData& data) {
  sim::Rng rng(1, 1);
  auto b = behaviour(id, std::move(params));
  b->reset();
  return b->step(data, rng);
}
sim::Wheels run(int id, std::vector<double> params, const Readings& r) {
  return run(id, std::move(params), fed(r));
}

// How far apart two wheel commands are (to check a test tells two formulas apart).
double gap(const sim::Wheels& a, const sim::Wheels& b) {
  return std::abs(a.left - b.left) + std::abs(a.right - b.right);
}

// Data that heard `messages` this (single) step, with otherwise blank readings.
sim::RobotData heard(const std::vector<RabMessage>& messages, Readings r = blank()) {
  r.messages = messages;
  return fed(r);
}

// ---- Phototaxis: L - 5P -------------------------------------------------------------------

TEST(Phototaxis, LightOnTheLeftTurnsLeft) {
  const auto w = run(kPhototaxis, {}, with_light({{1, 0.6}}));
  // L = unit(a_1), a_1 ~ 50 degrees: right = v̄, left = v̄ cos a_1.
  EXPECT_DOUBLE_EQ(w.right, vbar());
  EXPECT_NEAR(w.left, vbar() * std::cos(model().sensor_angles[1]), 1e-12);
  EXPECT_NEAR(w.left, vbar() * std::cos(50.0 * kPi / 180.0), 1e-5);
}

TEST(Phototaxis, LightOnTheRightTurnsRight) {
  const auto w = run(kPhototaxis, {}, with_light({{6, 0.6}}));
  // a_6 ~ -50 degrees, theta = 2 pi + a_6: left = v̄, right = v̄ cos a_6.
  EXPECT_DOUBLE_EQ(w.left, vbar());
  EXPECT_NEAR(w.right, vbar() * std::cos(model().sensor_angles[6]), 1e-12);
}

TEST(Phototaxis, SeveralLightReadingsGiveTheUnitSum) {
  const Readings r = with_light({{0, 0.9}, {1, 0.3}, {7, 0.1}});
  const Vec2 l = 0.9 * sensor_dir(0) + 0.3 * sensor_dir(1) + 0.1 * sensor_dir(7);
  EXPECT_WHEELS(run(kPhototaxis, {}, r), expected_wheels(l / l.norm()));
}

TEST(Phototaxis, NoReadingAboveThresholdIsNoLight) {
  // Readings of exactly 0.2 do not exceed the threshold: L = 0, target shorter than 0.1.
  Readings r = blank();
  r.light.fill(0.2);
  r.light[1] = 0.15;
  EXPECT_WHEELS(run(kPhototaxis, {}, r), (sim::Wheels{vbar(), vbar()}));
  EXPECT_WHEELS(run(kPhototaxis, {}, blank()), (sim::Wheels{vbar(), vbar()}));
}

TEST(Phototaxis, ObstacleOnTheLeftTurnsRight) {
  const auto w = run(kPhototaxis, {}, with_proximity({{1, 0.5}}));
  // -5P points at a_1 + pi (~230 degrees): left = v̄, right = v̄ cos(a_1 + pi) < 0.
  EXPECT_DOUBLE_EQ(w.left, vbar());
  EXPECT_NEAR(w.right, vbar() * std::cos(model().sensor_angles[1] + kPi), 1e-12);
  EXPECT_LT(w.right, 0.0);
}

TEST(Phototaxis, ObstacleOnTheRightTurnsLeft) {
  const auto w = run(kPhototaxis, {}, with_proximity({{6, 0.5}}));
  // -5P points at a_6 + pi (~130 degrees): right = v̄, left = v̄ cos(a_6 + pi) < 0.
  EXPECT_DOUBLE_EQ(w.right, vbar());
  EXPECT_NEAR(w.left, vbar() * std::cos(model().sensor_angles[6] + kPi), 1e-12);
  EXPECT_LT(w.left, 0.0);
}

TEST(Phototaxis, ObstacleBehindDrivesOn) {
  const auto w = run(kPhototaxis, {}, with_proximity({{3, 0.5}}));
  // -5P points at a_3 - pi (~ -30 degrees): left = v̄, right = v̄ cos(a_3 - pi) ~ 0.87 v̄.
  EXPECT_DOUBLE_EQ(w.left, vbar());
  EXPECT_NEAR(w.right, vbar() * std::cos(model().sensor_angles[3] - kPi), 1e-12);
  EXPECT_NEAR(w.right, vbar() * std::cos(kPi / 6.0), 1e-5);
}

TEST(Phototaxis, ObstacleWeighsFiveTimesTheLight) {
  const Readings r = with_proximity({{1, 0.1}}, with_light({{0, 0.8}}));
  const Vec2 target = light_vector(r) - 5.0 * proximity_vector(r);
  EXPECT_WHEELS(run(kPhototaxis, {}, r), expected_wheels(target));
  // The same with weight 1 would turn the other way: the test tells them apart.
  const Vec2 weight_one = light_vector(r) - proximity_vector(r);
  EXPECT_GT(gap(expected_wheels(target), expected_wheels(weight_one)), 1e-3);
}

TEST(Phototaxis, ProximityVectorIsCappedAtOne) {
  // P before the cap has length ~1.9; capped it is unit length, and L - 5P turns accordingly.
  const Readings r = with_proximity({{6, 1.0}, {7, 1.0}}, with_light({{1, 1.0}}));
  const Vec2 raw = sensor_dir(6) + sensor_dir(7);
  ASSERT_GT(raw.norm(), 1.5);
  const Vec2 target = light_vector(r) - 5.0 * raw / raw.norm();
  EXPECT_WHEELS(run(kPhototaxis, {}, r), expected_wheels(target));
  EXPECT_GT(gap(expected_wheels(target), expected_wheels(light_vector(r) - 5.0 * raw)), 1e-4);
}

TEST(Phototaxis, TargetShorterThanATenthGoesStraight) {
  // |5P| = 0.095 < 0.1: straight; |5P| = 0.105: steers away.
  EXPECT_WHEELS(run(kPhototaxis, {}, with_proximity({{0, 0.019}})), (sim::Wheels{vbar(), vbar()}));
  const auto w = run(kPhototaxis, {}, with_proximity({{0, 0.021}}));
  EXPECT_DOUBLE_EQ(w.left, vbar());
  EXPECT_NEAR(w.right, vbar() * std::cos(model().sensor_angles[0] + kPi), 1e-12);
}

// ---- Anti-phototaxis: -L - 5P -------------------------------------------------------------

TEST(AntiPhototaxis, LightOnTheLeftTurnsRight) {
  const auto w = run(kAntiPhototaxis, {}, with_light({{1, 0.6}}));
  EXPECT_DOUBLE_EQ(w.left, vbar());
  EXPECT_NEAR(w.right, vbar() * std::cos(model().sensor_angles[1] + kPi), 1e-12);
}

TEST(AntiPhototaxis, LightOnTheRightTurnsLeft) {
  const auto w = run(kAntiPhototaxis, {}, with_light({{6, 0.6}}));
  EXPECT_DOUBLE_EQ(w.right, vbar());
  EXPECT_NEAR(w.left, vbar() * std::cos(model().sensor_angles[6] + kPi), 1e-12);
}

TEST(AntiPhototaxis, NoLightGoesStraight) {
  EXPECT_WHEELS(run(kAntiPhototaxis, {}, with_light({{2, 0.2}})), (sim::Wheels{vbar(), vbar()}));
}

TEST(AntiPhototaxis, LightAndObstacle) {
  const Readings r = with_proximity({{1, 0.3}}, with_light({{7, 0.5}, {6, 0.4}}));
  const Vec2 target = -light_vector(r) - 5.0 * proximity_vector(r);
  EXPECT_WHEELS(run(kAntiPhototaxis, {}, r), expected_wheels(target));
  EXPECT_WHEELS(run(kAntiPhototaxis, {}, with_proximity({{6, 0.5}})),
                expected_wheels(-5.0 * 0.5 * sensor_dir(6)));
}

// ---- Attraction: A(alpha) - 6P ------------------------------------------------------------

TEST(Attraction, NeighbourOnTheLeftTurnsLeft) {
  // A = 3 / 21 unit(1.0), length 0.143.
  const auto w = run(kAttraction, {3.0}, heard({{1, 20.0, 1.0}}));
  EXPECT_DOUBLE_EQ(w.right, vbar());
  EXPECT_NEAR(w.left, vbar() * std::cos(1.0), 1e-12);
}

TEST(Attraction, NeighbourOnTheRightTurnsRight) {
  const auto w = run(kAttraction, {3.0}, heard({{1, 20.0, -1.0}}));
  EXPECT_DOUBLE_EQ(w.left, vbar());
  EXPECT_NEAR(w.right, vbar() * std::cos(-1.0), 1e-12);
}

TEST(Attraction, NoNeighbourGoesStraight) {
  EXPECT_WHEELS(run(kAttraction, {5.0}, blank()), (sim::Wheels{vbar(), vbar()}));
}

TEST(Attraction, SeveralNeighboursSum) {
  const std::vector<RabMessage> m = {{1, 10.0, 0.4}, {2, 25.0, 2.5}, {3, 4.0, -2.0}};
  const Vec2 a = pull(2.0, m[0]) + pull(2.0, m[1]) + pull(2.0, m[2]);
  EXPECT_WHEELS(run(kAttraction, {2.0}, heard(m)), expected_wheels(a));
}

TEST(Attraction, ObstacleWeighsSixTimes) {
  const std::vector<RabMessage> m = {{1, 5.0, 1.0}};
  const Readings r = with_proximity({{7, 0.2}});
  const Vec2 target = pull(2.0, m[0]) - 6.0 * proximity_vector(r);
  EXPECT_WHEELS(run(kAttraction, {2.0}, heard(m, r)), expected_wheels(target));
  const Vec2 five = pull(2.0, m[0]) - 5.0 * proximity_vector(r);
  EXPECT_GT(gap(expected_wheels(target), expected_wheels(five)), 1e-3);
}

TEST(Attraction, AlphaIsRealValued) {
  // Range 21: alpha 2 gives |A| = 0.091 < 0.1 (straight), alpha 2.5 gives 0.114 (steers);
  // the reference's truncation of 2.5 to 2 would go straight (docs/modules.md: alpha is
  // real-valued).
  const std::vector<RabMessage> m = {{1, 21.0, 1.2}};
  EXPECT_WHEELS(run(kAttraction, {2.0}, heard(m)), (sim::Wheels{vbar(), vbar()}));
  const auto w = run(kAttraction, {2.5}, heard(m));
  EXPECT_DOUBLE_EQ(w.right, vbar());
  EXPECT_NEAR(w.left, vbar() * std::cos(1.2), 1e-12);
}

TEST(Attraction, NeighbourDirectlyBehindSpinsOnTheSpot) {
  // theta = pi: left = +v̄, right = -v̄.
  const auto w = run(kAttraction, {5.0}, heard({{1, 3.0, kPi}}));
  EXPECT_DOUBLE_EQ(w.left, vbar());
  EXPECT_DOUBLE_EQ(w.right, -vbar());
  const auto w2 = run(kAttraction, {5.0}, heard({{1, 3.0, -kPi}}));
  EXPECT_DOUBLE_EQ(w2.left, vbar());
  EXPECT_DOUBLE_EQ(w2.right, -vbar());
}

TEST(Attraction, BufferedMessagesOfEarlierStepsCount) {
  // One neighbour heard at steps 0 and 3 with different ranges and bearings: both entries pull.
  sim::RobotData data(model());
  const std::vector<RabMessage> first = {{1, 10.0, 0.5}}, second = {{1, 30.0, 2.0}};
  for (int step = 0; step < 6; ++step) {
    Readings r = blank();
    if (step == 0) r.messages = first;
    if (step == 3) r.messages = second;
    data.update(r);
  }
  const Vec2 a = pull(4.0, first[0]) + pull(4.0, second[0]);
  EXPECT_WHEELS(run(kAttraction, {4.0}, data), expected_wheels(a));
}

TEST(Attraction, MessageLastsElevenSteps) {
  sim::RobotData data(model());
  const std::vector<RabMessage> m = {{1, 5.0, 1.0}};
  Readings r = blank();
  r.messages = m;
  data.update(r);                                      // step 0
  for (int k = 1; k <= 10; ++k) data.update(blank());  // steps 1..10
  EXPECT_WHEELS(run(kAttraction, {1.0}, data), expected_wheels(pull(1.0, m[0])));
  data.update(blank());  // step 11: gone
  EXPECT_WHEELS(run(kAttraction, {1.0}, data), (sim::Wheels{vbar(), vbar()}));
}

// ---- Repulsion: -A(alpha) - 5P, alpha once ------------------------------------------------

TEST(Repulsion, NeighbourOnTheLeftTurnsRight) {
  const auto w = run(kRepulsion, {3.0}, heard({{1, 20.0, 1.0}}));
  EXPECT_DOUBLE_EQ(w.left, vbar());
  EXPECT_NEAR(w.right, vbar() * std::cos(1.0 + kPi), 1e-12);
}

TEST(Repulsion, NeighbourOnTheRightTurnsLeft) {
  const auto w = run(kRepulsion, {3.0}, heard({{1, 20.0, -1.0}}));
  EXPECT_DOUBLE_EQ(w.right, vbar());
  EXPECT_NEAR(w.left, vbar() * std::cos(kPi - 1.0), 1e-12);
}

TEST(Repulsion, NoNeighbourGoesStraight) {
  EXPECT_WHEELS(run(kRepulsion, {5.0}, blank()), (sim::Wheels{vbar(), vbar()}));
}

TEST(Repulsion, AlphaEntersOnceAndObstacleWeighsFive) {
  const std::vector<RabMessage> m = {{1, 9.0, 0.2}};
  const Readings r = with_proximity({{1, 0.05}});
  const Vec2 target = -pull(4.0, m[0]) - 5.0 * proximity_vector(r);
  EXPECT_WHEELS(run(kRepulsion, {4.0}, heard(m, r)), expected_wheels(target));
  // The reference's alpha squared (-alpha A - 5P) steers measurably differently.
  const Vec2 squared = -4.0 * pull(4.0, m[0]) - 5.0 * proximity_vector(r);
  EXPECT_GT(gap(expected_wheels(target), expected_wheels(squared)), 1e-3);
  const Vec2 six = -pull(4.0, m[0]) - 6.0 * proximity_vector(r);
  EXPECT_GT(gap(expected_wheels(target), expected_wheels(six)), 1e-3);
}

TEST(Repulsion, AlphaIsRealValued) {
  const std::vector<RabMessage> m = {{1, 21.0, 1.2}};
  EXPECT_WHEELS(run(kRepulsion, {2.0}, heard(m)), (sim::Wheels{vbar(), vbar()}));
  EXPECT_WHEELS(run(kRepulsion, {2.5}, heard(m)), expected_wheels(-pull(2.5, m[0])));
}

TEST(Repulsion, NeighbourDirectlyAheadSpins) {
  // -A points straight back: theta = pi, left = +v̄, right = -v̄.
  const auto w = run(kRepulsion, {1.0}, heard({{1, 2.0, 1e-300}}));
  EXPECT_DOUBLE_EQ(w.left, vbar());
  EXPECT_DOUBLE_EQ(w.right, -vbar());
}

}  // namespace
}  // namespace automode::fsm
