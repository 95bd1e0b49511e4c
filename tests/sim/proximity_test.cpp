// Proximity sensors (docs/model.md, "Sensors"): 8 rays from a ring of radius 0.036 m, 5 cm long,
// value 298.701 d^2 - 36.8961 d + 1.08212 clamped to [0, 1], noise U[-0.05, 0.05].
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "sim/world.hpp"
#include "tests/support/scenes.hpp"
#include "tests/support/stats.hpp"

namespace automode::sim {
namespace {

using testing::Scene;

double response(double d) { return std::clamp(298.701 * d * d - 36.8961 * d + 1.08212, 0.0, 1.0); }

// The sensing robot stands at a generic pose, turned so that ray `ray` points along `phi`.
constexpr double kX = 0.2, kY = -0.1, kPhi = 0.7;
Pose sensing_robot(const Model& m, int ray, double phi = kPhi) {
  return {kX, kY, wrap_signed(phi - m.prox_ray_angles[ray])};
}

// Robot 1's surface `gap` metres from the ring, straight ahead of robot 0's ray `ray`.
std::vector<Pose> robot_ahead(const Model& m, int ray, double gap) {
  const Vec2 c = Vec2(kX, kY) + (m.prox_ring_radius + gap + m.radius) * unit(kPhi);
  return {sensing_robot(m, ray), {c.x(), c.y(), 0.0}};
}

// An obstacle wall perpendicular to direction kPhi, its surface `gap` metres from the ring.
Mission wall_ahead(const Model& m, double gap) {
  const double half = 0.005;
  const Vec2 c = Vec2(kX, kY) + (m.prox_ring_radius + gap + half) * unit(kPhi);
  const Vec2 t = unit(kPhi + kPi / 2);
  return testing::with_obstacle(testing::mission("aggregation"), c - 0.2 * t, c + 0.2 * t,
                                2 * half);
}

TEST(ProximityResponse, SpecValues) {
  EXPECT_NEAR(response(0.01), 0.74, 0.01);
  EXPECT_NEAR(response(0.02), 0.46, 0.01);
  EXPECT_NEAR(response(0.03), 0.24, 0.01);
  EXPECT_EQ(response(0.048), 0.0);
}

struct Case {
  int ray;
  double gap;       // m, obstacle surface to ring
  double expected;  // the value
};
void PrintTo(const Case& c, std::ostream* os) {
  *os << "ray " << c.ray << ", gap " << c.gap << " m, expected " << c.expected;
}
std::vector<Case> all_cases() {
  std::vector<Case> out;
  for (int ray = 0; ray < 8; ++ray) {
    out.push_back({ray, 0.01, 0.74});
    out.push_back({ray, 0.02, 0.46});
    out.push_back({ray, 0.03, 0.24});
  }
  return out;
}
std::string case_name(const ::testing::TestParamInfo<Case>& info) {
  return "Ray" + std::to_string(info.param.ray) + "At" +
         std::to_string(static_cast<int>(std::lround(info.param.gap * 100))) + "cm";
}

class ProximityAhead : public ::testing::TestWithParam<Case> {};

TEST_P(ProximityAhead, RobotIsSeenOnItsOwnRayOnly) {
  const Case c = GetParam();
  const Model model = testing::reference_model();
  Scene s(testing::mission("aggregation"), model, robot_ahead(model, c.ray, c.gap));
  const Readings r = s.sense(0);
  EXPECT_NEAR(r.proximity[c.ray], c.expected, 0.01);
  EXPECT_NEAR(r.proximity[c.ray], response(c.gap), 1e-9);
  // A round obstacle straight ahead of one ray misses the rays 45 degrees away.
  for (int k = 0; k < 8; ++k) {
    if (k != c.ray) {
      EXPECT_EQ(r.proximity[k], 0.0) << "ray " << k;
    }
  }
}

TEST_P(ProximityAhead, ObstacleWallIsSeen) {
  const Case c = GetParam();
  const Model model = testing::reference_model();
  Scene s(wall_ahead(model, c.gap), model, {sensing_robot(model, c.ray)});
  const Readings r = s.sense(0);
  EXPECT_NEAR(r.proximity[c.ray], c.expected, 0.01);
  EXPECT_NEAR(r.proximity[c.ray], response(c.gap), 1e-9);
  // Rays 45 degrees off meet the flat wall further away, so they read less.
  EXPECT_LT(r.proximity[(c.ray + 1) % 8], r.proximity[c.ray]);
  EXPECT_LT(r.proximity[(c.ray + 7) % 8], r.proximity[c.ray]);
}

INSTANTIATE_TEST_SUITE_P(Rays, ProximityAhead, ::testing::ValuesIn(all_cases()), case_name);

TEST(Proximity, ArenaWallIsSeen) {
  const Model model = testing::reference_model();
  const Mission m = testing::mission("aggregation");
  // The +x wall's inner face is at apothem - half thickness; ray 0 points at +x.
  const double face = m.arena_apothem() - m.wall_thickness / 2;
  for (double gap : {0.01, 0.02, 0.03}) {
    Scene s(m, model, {{face - model.prox_ring_radius - gap, 0.0, -model.prox_ray_angles[0]}});
    EXPECT_NEAR(s.sense(0).proximity[0], response(gap), 1e-9) << "gap " << gap;
  }
}

TEST(Proximity, NothingWithinRangeReadsZero) {
  const Model model = testing::reference_model();
  // Only the other robot is near, beyond the curve's zero (4.79 cm) or beyond the 5 cm ray.
  for (double gap : {0.0485, 0.049, 0.0499, 0.051, 0.08}) {
    Scene s(testing::mission("aggregation"), model, robot_ahead(model, 0, gap));
    const Readings r = s.sense(0);
    for (int k = 0; k < 8; ++k) EXPECT_EQ(r.proximity[k], 0.0) << "gap " << gap << " ray " << k;
  }
  // Just inside the zero of the curve the reading is small but positive.
  Scene near(testing::mission("aggregation"), model, robot_ahead(model, 0, 0.045));
  EXPECT_NEAR(near.sense(0).proximity[0], response(0.045), 1e-9);
  EXPECT_GT(near.sense(0).proximity[0], 0.02);
  // A lone robot in the middle of the arena.
  Scene alone(testing::mission("aggregation"), model, {{0.0, 0.0, 0.3}});
  for (double v : alone.sense(0).proximity) EXPECT_EQ(v, 0.0);
}

TEST(Proximity, RobotAtTheRingReadsOne) {
  const Model model = testing::reference_model();
  Scene s(testing::mission("aggregation"), model, robot_ahead(model, 3, 0.0));
  EXPECT_EQ(s.sense(0).proximity[3], 1.0);
}

// The reference's ray test reports where a ray enters a body, never a body the ray starts
// inside: a robot overlapping the ring point of a ray is invisible to that ray. (Its
// physics leaves touching robots overlapping by up to about 2 mm, docs/model.md.)
TEST(Proximity, RayStartingInsideARobotDoesNotSeeIt) {
  const Model model = testing::reference_model();
  struct Case {
    double gap;  // m, robot 1's surface beyond the ring along ray 3 (negative: overlapping)
    double expected;
  };
  for (const Case& c : {Case{-0.0001, 0.0}, Case{-0.001, 0.0}, Case{-0.005, 0.0},
                        Case{-0.02, 0.0}, Case{0.0, 1.0}, Case{0.0005, response(0.0005)},
                        Case{0.01, response(0.01)}}) {
    Scene s(testing::mission("aggregation"), model, robot_ahead(model, 3, c.gap));
    EXPECT_NEAR(s.sense(0).proximity[3], c.expected, 1e-12) << "gap " << c.gap;
  }
  // Robots touching face to face: ray 0 (at 11.25 degrees) starts just outside the other
  // robot, so it reads almost 1, although a ray straight ahead would start inside it.
  Scene touching(testing::mission("aggregation"), model,
                 {{0.0, 0.0, 0.0}, {2 * model.radius, 0.0, kPi}});
  EXPECT_GT(touching.sense(0).proximity[0], 0.95);
}

TEST(Proximity, RayStartingInsideAWallDoesNotSeeIt) {
  const Model model = testing::reference_model();
  // The +x arena wall's inner face at x = 1.226: robot 0 faces it with ray 0 along +x.
  const Mission mission = testing::mission("aggregation");
  const double face = mission.arena_apothem() - mission.wall_thickness / 2;
  for (double gap : {-0.002, -0.0005, 0.0, 0.01}) {
    const double x = face - model.prox_ring_radius - gap;
    Scene s(mission, model, {{x, 0.0, -model.prox_ray_angles[0]}});
    const double expected = gap < 0.0 ? 0.0 : response(gap);
    EXPECT_NEAR(s.sense(0).proximity[0], expected, 1e-9) << "gap " << gap;
  }
  // An obstacle wall the ray starts inside of.
  Scene inside(wall_ahead(model, -0.002), model, {sensing_robot(model, 0)});
  EXPECT_EQ(inside.sense(0).proximity[0], 0.0);
  Scene outside(wall_ahead(model, 0.01), model, {sensing_robot(model, 0)});
  EXPECT_NEAR(outside.sense(0).proximity[0], response(0.01), 1e-9);
}

TEST(ProximityNoise, UniformHalfWidthFiveHundredths) {
  const Model model = testing::reference_model();
  Noise noise = testing::quiet();
  noise.proximity = true;
  Scene s(testing::mission("aggregation"), model, robot_ahead(model, 0, 0.02), noise, 7);
  const double clean = response(0.02);  // 0.4637: clamping cannot act within +-0.05
  const int n = 20000;
  std::vector<double> err;
  err.reserve(n);
  for (int t = 0; t < n; ++t) {
    s->next_step();  // each step draws its own noise
    const Readings r = s.sense(0);
    for (double v : r.proximity) ASSERT_TRUE(v >= 0.0 && v <= 1.0);
    err.push_back(r.proximity[0] - clean);
  }
  const auto m = testing::moments(err);
  // U[-0.05, 0.05]: mean 0, sd 0.0289 (so the mean's sd is 0.0002), variance 0.1^2 / 12.
  EXPECT_NEAR(m.mean, 0.0, 0.001);
  EXPECT_NEAR(m.variance, 0.01 / 12, 0.05 * 0.01 / 12);
  EXPECT_GE(m.min, -0.05);
  EXPECT_LT(m.min, -0.049);
  EXPECT_LE(m.max, 0.05);
  EXPECT_GT(m.max, 0.049);
  EXPECT_LT(
      testing::ks_statistic(err, [](double x) { return std::clamp((x + 0.05) / 0.1, 0.0, 1.0); }),
      testing::ks_critical(0.001, err.size()));
}

TEST(ProximityNoise, ClampedToZeroAndOne) {
  const Model model = testing::reference_model();
  Noise noise = testing::quiet();
  noise.proximity = true;
  // Robot 1 at ray 0's ring point (clean reading 1); every other ray sees nothing (clean 0).
  Scene s(testing::mission("aggregation"), model, robot_ahead(model, 0, 0.0), noise, 8);
  const int n = 4000;
  int ones = 0, zeros = 0;
  for (int t = 0; t < n; ++t) {
    s->next_step();  // each step draws its own noise
    const Readings r = s.sense(0);
    for (int k = 0; k < 8; ++k) {
      ASSERT_GE(r.proximity[k], 0.0);
      ASSERT_LE(r.proximity[k], 1.0);
    }
    ones += r.proximity[0] == 1.0;
    for (int k = 1; k < 8; ++k) zeros += r.proximity[k] == 0.0;
  }
  // Half of the noise pushes past the bound and is clamped: Binomial(n, 1/2), sd 32 for
  // n = 4000, sd 84 for 7 n.
  EXPECT_NEAR(ones, n / 2.0, 5 * 32.0);
  EXPECT_NEAR(zeros, 7 * n / 2.0, 5 * 84.0);
}

}  // namespace
}  // namespace automode::sim
