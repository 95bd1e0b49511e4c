// Light sensors (docs/model.md, "Sensors"): d = distance / intensity, base = exp(-2 d) (0 beyond
// d = 2.5), sensor i gets base (1 - 2 |phi - a_i| / pi) within 90 degrees of the light's
// bearing phi; robots (0.076 m) and walls (0.08 m) on the segment to the light cast shadows.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

#include "sim/world.hpp"
#include "tests/support/scenes.hpp"
#include "tests/support/stats.hpp"

namespace automode::sim {
namespace {

using testing::Scene;

// The clean readings of a robot at `p` for one light, straight from the spec's formula.
std::array<double, 8> expected(const Model& m, const Pose& p, const Light& light) {
  std::array<double, 8> out{};
  const Eigen::Vector3d rel = light.position - Eigen::Vector3d(p.x, p.y, 0.0);
  const double d = rel.norm() / light.intensity;
  if (d > 2.5) return out;
  const double base = std::exp(-2.0 * d);
  const double phi = std::atan2(rel.y(), rel.x()) - p.theta;
  for (int i = 0; i < 8; ++i) {
    const double diff = std::abs(wrap_signed(phi - m.sensor_angles[i]));
    if (diff < kPi / 2) out[i] = std::min(1.0, base * (1.0 - 2.0 * diff / kPi));
  }
  return out;
}

void expect_all_zero(const Readings& r, const char* what) {
  for (int k = 0; k < 8; ++k) EXPECT_EQ(r.light[k], 0.0) << what << ", sensor " << k;
}

TEST(Light, FacingTheForagingLight) {
  const Model model = testing::reference_model();
  const Mission m = testing::mission("foraging");
  const Pose p{0.0, 0.0, -kPi / 2};
  Scene s(m, model, {p});
  const Readings r = s.sense(0);
  // The sensors reported at +-17 degrees.
  EXPECT_NEAR(r.light[0], 0.45, 0.005);
  EXPECT_NEAR(r.light[7], 0.45, 0.005);
  // The sensors at +-50 degrees read less, the others (>= 90 degrees off) nothing.
  EXPECT_NEAR(r.light[1], 0.248, 0.005);
  EXPECT_NEAR(r.light[6], 0.248, 0.005);
  for (int k : {2, 3, 4, 5}) EXPECT_EQ(r.light[k], 0.0) << "sensor " << k;
  const auto want = expected(model, p, m.lights[0]);
  for (int k = 0; k < 8; ++k) EXPECT_NEAR(r.light[k], want[k], 1e-12) << "sensor " << k;
}

TEST(Light, FollowsBearingAndDistance) {
  const Model model = testing::reference_model();
  const Mission m = testing::mission("foraging");
  for (const Pose& p : {Pose{0.0, 0.0, kPi / 2}, Pose{0.0, 0.5, -kPi / 2}, Pose{0.6, 0.3, 0.4},
                        Pose{-0.9, -0.2, 2.5}}) {
    Scene s(m, model, {p});
    const Readings r = s.sense(0);
    const auto want = expected(model, p, m.lights[0]);
    for (int k = 0; k < 8; ++k) EXPECT_NEAR(r.light[k], want[k], 1e-12) << "sensor " << k;
  }
  // Facing away: the light is behind, on the sensors at 150 and 210 degrees.
  Scene away(m, model, {{0.0, 0.0, kPi / 2}});
  const Readings r = away.sense(0);
  EXPECT_NEAR(r.light[3], r.light[4], 1e-3);
  EXPECT_GT(r.light[3], 0.3);
  EXPECT_EQ(r.light[0], 0.0);
  EXPECT_EQ(r.light[7], 0.0);
}

TEST(Light, DimOrOffLightsAddNothing) {
  const Model model = testing::reference_model();
  Mission m = testing::mission("foraging");
  m.lights[0].intensity = 0.5;  // d = 1.4577 / 0.5 = 2.92 > 2.5
  Scene dim(m, model, {{0.0, 0.0, -kPi / 2}});
  expect_all_zero(dim.sense(0), "beyond the cutoff");
  m.lights[0].intensity = 0.0;
  Scene off(m, model, {{0.0, 0.0, -kPi / 2}});
  expect_all_zero(off.sense(0), "intensity 0");
  Scene none(testing::mission("aggregation"), model, {{0.0, 0.0, -kPi / 2}});
  expect_all_zero(none.sense(0), "no light");
}

TEST(Light, LightsAddUpAndClampAtOne) {
  const Model model = testing::reference_model();
  Mission m = testing::mission("foraging");
  m.lights.push_back({Eigen::Vector3d(0.0, 1.25, 0.75), 5.0});
  const Pose p{0.0, 0.0, 0.0};  // lights at +-90 degrees
  Scene s(m, model, {p});
  const Readings r = s.sense(0);
  const auto a = expected(model, p, m.lights[0]);
  const auto b = expected(model, p, m.lights[1]);
  for (int k = 0; k < 8; ++k) EXPECT_NEAR(r.light[k], a[k] + b[k], 1e-12) << "sensor " << k;
  // Two strong lights on the same side sum past 1.
  Mission bright = testing::mission("foraging");
  bright.lights = {{Eigen::Vector3d(0.0, -0.3, 0.1), 50.0},
                   {Eigen::Vector3d(0.0, -0.3, 0.1), 50.0}};
  Scene sb(bright, model, {{0.0, 0.0, -kPi / 2}});
  EXPECT_EQ(sb.sense(0).light[0], 1.0);
}

TEST(Light, RobotBetweenCastsAShadow) {
  const Model model = testing::reference_model();
  const Mission m = testing::mission("foraging");
  // Robot 1 stands 10 cm towards the light: the segment from robot 0's floor point enters
  // it at height 0.039 m, below its 0.076 m top.
  Scene s(m, model, {{0.0, 0.0, -kPi / 2}, {0.0, -0.10, -kPi / 2}});
  expect_all_zero(s.sense(0), "shadowed robot");
  // The robot in front, facing the light too, is lit.
  EXPECT_GT(s.sense(1).light[0], 0.4);
  EXPECT_GT(s.sense(1).light[7], 0.4);
}

TEST(Light, NoShadowAboveOrBesideARobot) {
  const Model model = testing::reference_model();
  const Mission m = testing::mission("foraging");
  const Pose p{0.0, 0.0, -kPi / 2};
  const auto want = expected(model, p, m.lights[0]);
  // 40 cm towards the light the segment passes 0.16 m above the robot; 5 cm aside it misses.
  for (const Pose& other : {Pose{0.0, -0.40, 0.0}, Pose{0.05, -0.10, 0.0}}) {
    Scene s(m, model, {p, other});
    const Readings r = s.sense(0);
    for (int k = 0; k < 8; ++k) EXPECT_NEAR(r.light[k], want[k], 1e-12) << "sensor " << k;
  }
}

TEST(Light, WallCastsAShadow) {
  const Model model = testing::reference_model();
  Mission m = testing::mission("foraging");
  // A low light behind the -y wall: the segment meets the wall at 0.041 m, below its top.
  m.lights = {{Eigen::Vector3d(0.0, -1.5, 0.05), 5.0}};
  Scene behind(m, model, {{0.0, 0.0, -kPi / 2}});
  expect_all_zero(behind.sense(0), "light behind the wall");
  // The same light inside the arena is seen.
  m.lights = {{Eigen::Vector3d(0.0, -1.0, 0.05), 5.0}};
  Scene inside(m, model, {{0.0, 0.0, -kPi / 2}});
  EXPECT_GT(inside.sense(0).light[0], 0.3);
  // An obstacle wall in between casts a shadow too.
  Scene blocked(testing::with_obstacle(m, {-0.3, -0.1}, {0.3, -0.1}), model,
                {{0.0, 0.0, -kPi / 2}});
  expect_all_zero(blocked.sense(0), "obstacle in between");
}

TEST(LightNoise, UniformHalfWidthFiveHundredths) {
  const Model model = testing::reference_model();
  Noise noise = testing::quiet();
  noise.light = true;
  const Mission m = testing::mission("foraging");
  const Pose p{0.0, 0.0, -kPi / 2};
  Scene s(m, model, {p}, noise, 11);
  const double clean = expected(model, p, m.lights[0])[0];  // 0.453
  const int n = 20000;
  std::vector<double> err;
  err.reserve(n);
  int zeros = 0;
  for (int t = 0; t < n; ++t) {
    s->next_step();  // each step draws its own noise
    const Readings r = s.sense(0);
    for (double v : r.light) ASSERT_TRUE(v >= 0.0 && v <= 1.0);
    err.push_back(r.light[0] - clean);
    zeros += r.light[3] == 0.0;
  }
  const auto mo = testing::moments(err);
  EXPECT_NEAR(mo.mean, 0.0, 0.001);
  EXPECT_NEAR(mo.variance, 0.01 / 12, 0.05 * 0.01 / 12);
  EXPECT_GE(mo.min, -0.05);
  EXPECT_LT(mo.min, -0.049);
  EXPECT_LE(mo.max, 0.05);
  EXPECT_GT(mo.max, 0.049);
  // An unlit sensor is clamped at 0 half of the time: Binomial(n, 1/2), sd 71.
  EXPECT_NEAR(zeros, n / 2.0, 5 * 71.0);
}

}  // namespace
}  // namespace automode::sim
