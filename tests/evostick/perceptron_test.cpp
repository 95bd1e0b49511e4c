#include "evostick/perceptron.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "sim/model.hpp"
#include "sim/world.hpp"
#include "tests/support/scenes.hpp"

namespace automode::evostick {
namespace {

constexpr double kTol = 1e-12;

sim::Readings blank() { return sim::Readings{}; }

// The data layer after one step of `readings`.
sim::RobotData data_after(const sim::Readings& readings) {
  static const sim::Model model = sim::reference_model();
  sim::RobotData data(model);
  data.reset();
  data.update(readings);
  return data;
}

TEST(Perceptron, ZeroWeightsStopBothWheels) {
  const sim::Model model = sim::reference_model();
  Perceptron p(Genome{}, model);
  sim::Rng rng(1, 1);
  p.reset(rng);
  sim::Readings r = blank();
  r.proximity = {0.3, 0.9, 0.0, 1.0, 0.2, 0.0, 0.5, 0.1};
  r.light = {1, 1, 1, 1, 0, 0, 0, 0};
  r.ground = {0.0, 0.5, 1.0};
  const sim::Wheels w = p.step(r, rng);
  EXPECT_EQ(w.left, 0.0);
  EXPECT_EQ(w.right, 0.0);
}

TEST(Perceptron, SingleProximityWeightDrivesItsWheel) {
  const sim::Model model = sim::reference_model();
  ASSERT_DOUBLE_EQ(model.max_wheel_speed, 0.12);
  Genome g{};
  g[0 * 25 + 0] = 2.0;  // proximity 0 -> left wheel
  Perceptron p(g, model);
  sim::Rng rng(1, 1);
  p.reset(rng);
  sim::Readings r = blank();
  r.proximity[0] = 0.5;
  const sim::Wheels w = p.step(r, rng);
  // o = 1 / (1 + e^-1) = 0.7310585786300049, left = 0.12 (2 o - 1) = 0.12 tanh(1/2).
  EXPECT_NEAR(w.left, 0.12 * (2.0 / (1.0 + std::exp(-1.0)) - 1.0), kTol);
  EXPECT_NEAR(w.left, 0.055454058871201, 1e-12);
  EXPECT_EQ(w.right, 0.0);
}

TEST(Perceptron, WeightIndexIsOutputTimes25PlusInput) {
  const sim::Model model = sim::reference_model();
  Genome g{};
  g[1 * 25 + 3] = -1.0;  // proximity 3 -> right wheel
  g[1 * 25 + 24] = 0.5;  // bias -> right wheel
  sim::Readings r = blank();
  r.proximity[3] = 1.0;
  const sim::Wheels w = network_wheels(g, encode_inputs(data_after(r)), model.max_wheel_speed);
  EXPECT_EQ(w.left, 0.0);
  EXPECT_NEAR(w.right, 0.12 * (2.0 * logistic(-0.5) - 1.0), kTol);
  EXPECT_LT(w.right, 0.0);
}

TEST(Perceptron, OutputsStayWithinTheModelsMaxSpeed) {
  sim::Model model = sim::reference_model();
  model.max_wheel_speed = 0.16;
  Genome g{};
  g.fill(5.0);
  for (std::size_t i = 0; i < kInputs; ++i) g[25 + i] = -5.0;
  sim::Readings r = blank();
  r.proximity.fill(1.0);
  r.light.fill(1.0);
  r.ground = {1, 1, 1};
  const sim::Wheels w = network_wheels(g, encode_inputs(data_after(r)), model.max_wheel_speed);
  EXPECT_NEAR(w.left, 0.16, 1e-12);
  EXPECT_LE(w.left, 0.16);
  EXPECT_NEAR(w.right, -0.16, 1e-12);
  EXPECT_GE(w.right, -0.16);
  EXPECT_EQ(logistic(0.0), 0.5);
}

TEST(PerceptronInputs, RawProximityLightAndBias) {
  sim::Readings r = blank();
  for (std::size_t i = 0; i < 8; ++i) {
    r.proximity[i] = 0.1 * static_cast<double>(i);
    r.light[i] = 1.0 - 0.1 * static_cast<double>(i);
  }
  const Inputs x = encode_inputs(data_after(r));
  for (std::size_t i = 0; i < 8; ++i) {
    EXPECT_EQ(x[i], r.proximity[i]);
    EXPECT_EQ(x[8 + i], r.light[i]);
  }
  EXPECT_EQ(x[19], 0.0);  // no neighbour
  for (std::size_t k = 20; k < 24; ++k) EXPECT_EQ(x[k], 0.0);
  EXPECT_EQ(x[24], 1.0);
}

TEST(PerceptronInputs, GroundMapsEachSensorToTheNearestLevel) {
  EXPECT_EQ(ground_level(0.0), 0.0);
  EXPECT_EQ(ground_level(0.24), 0.0);
  EXPECT_EQ(ground_level(0.25), 0.5);
  EXPECT_EQ(ground_level(0.498), 0.5);
  EXPECT_EQ(ground_level(0.74), 0.5);
  EXPECT_EQ(ground_level(0.75), 1.0);
  EXPECT_EQ(ground_level(1.0), 1.0);
  sim::Readings r = blank();
  r.ground = {0.03, 0.52, 0.97};  // each sensor on its own: no vote over the window
  const Inputs x = encode_inputs(data_after(r));
  EXPECT_EQ(x[16], 0.0);
  EXPECT_EQ(x[17], 0.5);
  EXPECT_EQ(x[18], 1.0);
  r.ground = {0.9, 0.1, 0.45};
  const Inputs y = encode_inputs(data_after(r));
  EXPECT_EQ(y[16], 1.0);
  EXPECT_EQ(y[17], 0.0);
  EXPECT_EQ(y[18], 0.5);
}

TEST(PerceptronInputs, NeighbourInputAtZeroOneAndFive) {
  for (int n : {0, 1, 5}) {
    std::vector<sim::RabMessage> messages;
    for (int s = 0; s < n; ++s) messages.push_back({s + 1, 30.0, 0.5});
    sim::Readings r = blank();
    r.messages = messages;
    const Inputs x = encode_inputs(data_after(r));
    EXPECT_NEAR(x[19], 1.0 - 2.0 / (1.0 + std::exp(static_cast<double>(n))), kTol) << n;
  }
  EXPECT_EQ(neighbour_input(0), 0.0);
  EXPECT_NEAR(neighbour_input(1), 0.46211715726000974, 1e-15);
  EXPECT_NEAR(neighbour_input(5), 0.9866142981514303, 1e-15);
}

TEST(PerceptronInputs, AttractionProjectionsForANeighbourAt0And90And180Degrees) {
  const double range = 10.0;                  // cm
  const double length = 1.0 / (1.0 + range);  // |A(1)| of one message
  const double scaled = 2.0 / (1.0 + std::exp(-length)) - 1.0;
  const double diagonal = scaled * std::sqrt(0.5);  // projection on a direction 45° away
  struct Case {
    double bearing;
    std::array<double, 4> expected;  // 45°, 135°, 225°, 315°
  };
  const Case cases[] = {
      {0.0, {diagonal, 0.0, 0.0, diagonal}},
      {sim::kPi / 2.0, {diagonal, diagonal, 0.0, 0.0}},
      {sim::kPi, {0.0, diagonal, diagonal, 0.0}},
  };
  for (const Case& c : cases) {
    const std::vector<sim::RabMessage> messages{{7, range, c.bearing}};
    sim::Readings r = blank();
    r.messages = messages;
    const Inputs x = encode_inputs(data_after(r));
    for (std::size_t k = 0; k < 4; ++k)
      EXPECT_NEAR(x[20 + k], c.expected[k], 1e-12)
          << "bearing " << c.bearing << " input " << 20 + k;
  }
  // The rescaled length stays below 1 however strong the pull.
  const std::array<double, 4> strong = attraction_inputs(sim::Vec2(100.0, 0.0));
  EXPECT_NEAR(strong[0], std::sqrt(0.5) * (2.0 / (1.0 + std::exp(-100.0)) - 1.0), 1e-12);
  EXPECT_LE(strong[0], std::sqrt(0.5));
  EXPECT_EQ(attraction_inputs(sim::Vec2(0.0, 0.0)), (std::array<double, 4>{}));
}

TEST(PerceptronInputs, ControllerStepUsesTheDataLayerOfItsOwnHistory) {
  const sim::Model model = sim::reference_model();
  Perceptron p(Genome{}, model);
  sim::Rng rng(3, 3);
  p.reset(rng);
  const std::vector<sim::RabMessage> messages{{2, 20.0, 1.0}};
  sim::Readings r = blank();
  r.messages = messages;
  p.step(r, rng);
  // Next step without messages: the neighbour count is 0, but the buffered message still
  // pulls (the data layer keeps 11 steps).
  p.step(blank(), rng);
  EXPECT_EQ(p.inputs()[19], 0.0);
  EXPECT_EQ(p.inputs(), encode_inputs(p.data()));
  EXPECT_GT(p.inputs()[20] + p.inputs()[21], 0.0);
  p.reset(rng);
  p.step(blank(), rng);
  EXPECT_EQ(p.inputs()[20] + p.inputs()[21] + p.inputs()[22] + p.inputs()[23], 0.0);
}

TEST(PerceptronRun, SameSeedSameScoreOnTheMission) {
  const sim::Mission mission = testing::mission("aggregation");
  const sim::Model model = sim::reference_model();
  sim::Rng rng(11, 99);
  Genome g{};
  for (double& w : g) w = rng.uniform(-5.0, 5.0);
  const double a = sim::run(mission, model, perceptron_factory(g), 42).score;
  const double b = sim::run(mission, model, perceptron_factory(g), 42).score;
  EXPECT_EQ(a, b);
  EXPECT_GE(a, 0.0);
  EXPECT_LE(a, 1.0);
}

}  // namespace
}  // namespace automode::evostick
