// The robot data layer (docs/modules.md, "The data layer"): the ground vote, the proximity and
// light vectors, the neighbour count, the 11-step message buffer and the vector-to-wheels rule.
#include "sim/robot_data.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <numbers>
#include <vector>

#include "sim/model.hpp"
#include "sim/readings.hpp"

namespace automode::sim {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

const Model& model() {
  static const Model m = reference_model();
  return m;
}

Readings blank() {
  Readings r;
  r.ground = {0.5, 0.5, 0.5};
  return r;
}
Readings ground(std::array<double, 3> g) {
  Readings r = blank();
  r.ground = g;
  return r;
}
Vec2 dir(int i) {
  const double a = model().sensor_angles[static_cast<std::size_t>(i)];
  return {std::cos(a), std::sin(a)};
}
// One message's term of A(1): 1 / (1 + range_cm) at its bearing.
Vec2 pull(const RabMessage& m) {
  return Vec2(std::cos(m.bearing()), std::sin(m.bearing())) / (1.0 + m.range);
}

void expect_vec(const Vec2& got, const Vec2& want, double tol = 1e-12) {
  EXPECT_NEAR(got.x(), want.x(), tol);
  EXPECT_NEAR(got.y(), want.y(), tol);
}

// ---- Ground vote ---------------------------------------------------------------------------

TEST(RobotDataGround, FirstStepsAreGray) {
  RobotData d(model());
  EXPECT_EQ(d.ground(), 0.5);
  // All-black readings: 3, 6, 9 values are not more than 10; the 4th step gives 12.
  for (int step = 1; step <= 3; ++step) {
    d.update(ground({0.0, 0.0, 0.0}));
    EXPECT_EQ(d.ground(), 0.5) << "step " << step;
  }
  d.update(ground({0.0, 0.0, 0.0}));
  EXPECT_EQ(d.ground(), 0.0);
}

// Five steps whose 15 values hold `black` values of 0 and `white` values of 1, rest 0.5.
RobotData window_of(int black, int white) {
  std::array<double, 15> v;
  v.fill(0.5);
  for (int k = 0; k < black; ++k) v[static_cast<std::size_t>(k)] = 0.0;
  for (int k = 0; k < white; ++k) v[static_cast<std::size_t>(14 - k)] = 1.0;
  RobotData d(model());
  for (int s = 0; s < 5; ++s)
    d.update(ground({v[static_cast<std::size_t>(3 * s)], v[static_cast<std::size_t>(3 * s + 1)],
                     v[static_cast<std::size_t>(3 * s + 2)]}));
  return d;
}

TEST(RobotDataGround, BlackNeedsMoreThanTenOfFifteen) {
  EXPECT_EQ(window_of(10, 0).ground(), 0.5);
  EXPECT_EQ(window_of(11, 0).ground(), 0.0);
  EXPECT_EQ(window_of(15, 0).ground(), 0.0);
  EXPECT_EQ(window_of(11, 4).ground(), 0.0);
}

TEST(RobotDataGround, WhiteNeedsMoreThanTenOfFifteen) {
  EXPECT_EQ(window_of(0, 10).ground(), 0.5);
  EXPECT_EQ(window_of(0, 11).ground(), 1.0);
  EXPECT_EQ(window_of(0, 15).ground(), 1.0);
  EXPECT_EQ(window_of(4, 11).ground(), 1.0);
  EXPECT_EQ(window_of(5, 10).ground(), 0.5);
  EXPECT_EQ(window_of(0, 0).ground(), 0.5);
}

TEST(RobotDataGround, ThresholdsAreStrict) {
  // Black is < 0.03, white is > 0.85.
  RobotData at_black(model()), below_black(model()), at_white(model()), above_white(model());
  for (int s = 0; s < 5; ++s) {
    at_black.update(ground({0.03, 0.03, 0.03}));
    below_black.update(ground({0.0299, 0.0299, 0.0299}));
    at_white.update(ground({0.85, 0.85, 0.85}));
    above_white.update(ground({0.8501, 0.8501, 0.8501}));
  }
  EXPECT_EQ(at_black.ground(), 0.5);
  EXPECT_EQ(below_black.ground(), 0.0);
  EXPECT_EQ(at_white.ground(), 0.5);
  EXPECT_EQ(above_white.ground(), 1.0);
}

TEST(RobotDataGround, WindowSlidesOverTheLastFiveSteps) {
  RobotData d(model());
  for (int s = 0; s < 5; ++s) d.update(ground({0.0, 0.0, 0.0}));
  ASSERT_EQ(d.ground(), 0.0);
  // Whites replace blacks one step (three values) at a time: 12 black, 9, 6, 3 white = 12.
  const double expected[] = {0.0, 0.5, 0.5, 1.0, 1.0};
  for (double e : expected) {
    d.update(ground({1.0, 1.0, 1.0}));
    EXPECT_EQ(d.ground(), e);
  }
}

// ---- Proximity and light vectors ---------------------------------------------------------

TEST(RobotDataProximity, ReportedSensorAngles) {
  // About 17, 50, 90, 150, 210, 270, 310, 343 degrees (the real e-puck layout, docs/model.md).
  const double deg[] = {17, 50, 90, 150, 210, 270, 310, 343};
  for (int i = 0; i < 8; ++i) {
    const double a = model().sensor_angles[static_cast<std::size_t>(i)];
    EXPECT_NEAR(std::remainder(a - deg[i] * kDeg, 2 * std::numbers::pi), 0.0, 0.1 * kDeg)
        << "sensor " << i;
  }
}

TEST(RobotDataProximity, SingleReadingAtItsReportedAngle) {
  for (int i = 0; i < 8; ++i) {
    Readings r = blank();
    r.proximity[static_cast<std::size_t>(i)] = 0.4;
    RobotData d(model());
    d.update(r);
    expect_vec(d.proximity(), 0.4 * dir(i));
  }
}

TEST(RobotDataProximity, SumIsCappedAtLengthOne) {
  Readings r = blank();
  r.proximity[0] = 1.0;
  r.proximity[1] = 0.8;
  r.proximity[7] = 0.9;
  const Vec2 sum = 1.0 * dir(0) + 0.8 * dir(1) + 0.9 * dir(7);
  ASSERT_GT(sum.norm(), 2.0);
  RobotData d(model());
  d.update(r);
  EXPECT_NEAR(d.proximity().norm(), 1.0, 1e-12);
  expect_vec(d.proximity(), sum / sum.norm());

  // Below the cap the sum is kept as is.
  Readings small = blank();
  small.proximity[0] = 0.6;
  small.proximity[3] = 0.3;
  d.update(small);
  expect_vec(d.proximity(), 0.6 * dir(0) + 0.3 * dir(3));
}

TEST(RobotDataLight, UnitVectorOnlyWhenAReadingExceedsThreshold) {
  RobotData d(model());
  Readings r = blank();
  r.light.fill(0.2);  // none exceeds 0.2
  d.update(r);
  expect_vec(d.light(), Vec2(0, 0), 0.0);

  r = blank();
  r.light[0] = 0.15;
  r.light[1] = 0.19;  // sum longer than 0.2, but no single reading above it
  d.update(r);
  expect_vec(d.light(), Vec2(0, 0), 0.0);

  r = blank();
  r.light[0] = 0.21;
  r.light[1] = 0.1;
  r.light[5] = 0.05;
  d.update(r);
  const Vec2 sum = 0.21 * dir(0) + 0.1 * dir(1) + 0.05 * dir(5);
  EXPECT_NEAR(d.light().norm(), 1.0, 1e-12);
  expect_vec(d.light(), sum / sum.norm());

  r = blank();
  r.light[2] = 0.9;
  d.update(r);
  expect_vec(d.light(), dir(2));
}

// ---- Neighbours and the message buffer ---------------------------------------------------

TEST(RobotDataMessages, NeighboursAreThisStepsSenders) {
  RobotData d(model());
  EXPECT_EQ(d.neighbours(), 0);
  const std::vector<RabMessage> three = {{4, 10.0, 0.1}, {7, 20.0, 1.0}, {9, 3.0, -2.0}};
  Readings r = blank();
  r.messages = three;
  d.update(r);
  EXPECT_EQ(d.neighbours(), 3);
  d.update(blank());
  EXPECT_EQ(d.neighbours(), 0);  // buffered messages are not neighbours
  const std::vector<RabMessage> one = {{7, 12.0, 0.5}};
  r.messages = one;
  d.update(r);
  EXPECT_EQ(d.neighbours(), 1);
}

TEST(RobotDataMessages, AttractionOfOneMessage) {
  const std::vector<RabMessage> m = {{2, 15.0, 0.8}};
  Readings r = blank();
  r.messages = m;
  RobotData d(model());
  d.update(r);
  expect_vec(d.attraction(1.0), pull(m[0]));
  expect_vec(d.attraction(2.5), 2.5 * pull(m[0]));  // alpha is real-valued
  expect_vec(d.attraction(1.0), Vec2(std::cos(0.8), std::sin(0.8)) / 16.0);
}

TEST(RobotDataMessages, BufferKeepsElevenSteps) {
  // A message of step 0 still counts at step 10 and is gone at step 11.
  const std::vector<RabMessage> m = {{3, 10.0, 0.5}};
  Readings r = blank();
  r.messages = m;
  RobotData d(model());
  d.update(r);  // step 0
  expect_vec(d.attraction(1.0), pull(m[0]));
  for (int step = 1; step <= 10; ++step) {
    d.update(blank());
    expect_vec(d.attraction(1.0), pull(m[0]));
  }
  d.update(blank());  // step 11
  expect_vec(d.attraction(1.0), Vec2(0, 0), 0.0);
}

TEST(RobotDataMessages, EntriesOfOneNeighbourFromDifferentStepsAllCount) {
  const std::vector<RabMessage> at0 = {{5, 10.0, 0.5}}, at2 = {{5, 20.0, 1.5}},
                                at4 = {{5, 4.0, -1.0}, {6, 30.0, 2.5}};
  RobotData d(model());
  std::vector<Vec2> expected;
  for (int step = 0; step <= 15; ++step) {
    Readings r = blank();
    if (step == 0) r.messages = at0;
    if (step == 2) r.messages = at2;
    if (step == 4) r.messages = at4;
    d.update(r);
    Vec2 a(0, 0);
    if (step >= 0 && step <= 10) a += pull(at0[0]);
    if (step >= 2 && step <= 12) a += pull(at2[0]);
    if (step >= 4 && step <= 14) a += pull(at4[0]) + pull(at4[1]);
    expect_vec(d.attraction(1.0), a);
    expect_vec(d.attraction(3.0), 3.0 * a);
  }
  expect_vec(d.attraction(1.0), Vec2(0, 0), 0.0);
}

TEST(RobotDataMessages, ResetClearsBufferAndGroundWindow) {
  const std::vector<RabMessage> m = {{3, 10.0, 0.5}};
  Readings r = ground({0.0, 0.0, 0.0});
  r.messages = m;
  RobotData d(model());
  for (int s = 0; s < 5; ++s) d.update(r);
  ASSERT_EQ(d.ground(), 0.0);
  d.reset();
  EXPECT_EQ(d.neighbours(), 0);
  EXPECT_EQ(d.ground(), 0.5);
  d.update(ground({0.0, 0.0, 0.0}));
  EXPECT_EQ(d.ground(), 0.5);  // the window starts empty again
  expect_vec(d.attraction(1.0), Vec2(0, 0), 0.0);
}

// ---- Vector to wheels ----------------------------------------------------------------------

TEST(RobotDataWheels, VectorToWheels) {
  const double v = model().max_wheel_speed;
  ASSERT_EQ(v, 0.12);
  auto expect_wheels = [](Wheels w, double left, double right) {
    EXPECT_NEAR(w.left, left, 1e-12);
    EXPECT_NEAR(w.right, right, 1e-12);
  };
  expect_wheels(wheels_towards(Vec2(1, 0), v), v, v);       // theta = 0
  expect_wheels(wheels_towards(Vec2(-1, 0), v), v, -v);     // theta = pi: spin
  expect_wheels(wheels_towards(Vec2(-2, -0.0), v), v, -v);  // -pi wraps to pi
  expect_wheels(wheels_towards(Vec2(0, 1), v), v * std::cos(std::numbers::pi / 2), v);
  expect_wheels(wheels_towards(Vec2(0, -1), v), v, v * std::cos(1.5 * std::numbers::pi));
  expect_wheels(wheels_towards(Vec2(1, 1), v), v * std::cos(std::numbers::pi / 4), v);
  expect_wheels(wheels_towards(Vec2(-1, 1), v), v * std::cos(0.75 * std::numbers::pi), v);
  expect_wheels(wheels_towards(Vec2(1, -1), v), v, v * std::cos(1.75 * std::numbers::pi));
  expect_wheels(wheels_towards(Vec2(-1, -1), v), v, v * std::cos(1.25 * std::numbers::pi));
  expect_wheels(wheels_towards(Vec2(3, 4), 0.16), 0.16 * 0.6, 0.16);  // speed is a parameter
}

// Without the angle, the side is the one the reference's atan2 gives: a target just left of
// straight behind turns left only once atan2(y, x) no longer rounds to pi.
TEST(RobotDataWheels, StraightBehindSpinsLikeTheReferencesAtan2) {
  const double v = model().max_wheel_speed;
  for (double x : {-1.0, -0.37, -5.0}) {
    for (double slope : {1e-17, 1e-16, 2.5e-16, 3e-16, 3.44e-16, 3.46e-16, 4e-16, 1e-15, 1e-9}) {
      const double y = slope * -x;
      const double theta = wrap_unsigned(std::atan2(y, x));
      const bool left = theta > 0.0 && theta < kPi;  // the reference's rule
      const Wheels w = wheels_towards(Vec2(x, y), v);
      EXPECT_EQ(w.right == v && w.left != v, left) << "x " << x << " y/|x| " << slope;
    }
  }
}

}  // namespace
}  // namespace automode::sim
