// Ground sensors (docs/model.md, "Sensors"): three sensors at robot-frame offsets (0.03, +0.009),
// (0.03, 0), (0.03, -0.009) read the grey level under them (black 0, gray 0.498, white 1).
#include <gtest/gtest.h>

#include <array>
#include <vector>

#include "sim/world.hpp"
#include "tests/support/scenes.hpp"
#include "tests/support/stats.hpp"

namespace automode::sim {
namespace {

using testing::Scene;

struct Case {
  const char* what;
  Pose pose;
  std::array<double, 3> ground;  // left, centre, right
};

// The foraging floor: gray, a white nest y <= -0.6, black sources r = 0.15 at (+-0.75, 0).
TEST(Ground, EachSensorSeesTheFloorUnderItsOwnOffset) {
  const Model model = testing::reference_model();
  const Mission m = testing::mission("foraging");
  const Case cases[] = {
      // Along the top edge of the source at (0.75, 0), heading -x: the disc is on the left.
      {"source edge, disc on the left", {0.78, 0.146, kPi}, {kBlack, kBlack, kGray}},
      {"source edge, centre outside", {0.78, 0.154, kPi}, {kBlack, kGray, kGray}},
      // Heading +x: the disc is on the right.
      {"source edge, disc on the right", {0.72, 0.146, 0.0}, {kGray, kBlack, kBlack}},
      // Along the nest edge y = -0.6.
      {"nest edge, nest on the right", {0.0, -0.596, 0.0}, {kGray, kGray, kWhite}},
      {"nest edge, nest on the left", {0.0, -0.604, kPi}, {kWhite, kWhite, kGray}},
      // The sensors are 3 cm ahead of the centre: over black while the centre is on gray.
      {"facing the source", {0.75, 0.17, -kPi / 2}, {kBlack, kBlack, kBlack}},
      {"facing away from the source", {0.75, 0.17, kPi / 2}, {kGray, kGray, kGray}},
      {"facing the nest", {0.0, -0.58, -kPi / 2}, {kWhite, kWhite, kWhite}},
      {"on the source", {-0.75, 0.0, 1.0}, {kBlack, kBlack, kBlack}},
      {"in the middle", {0.0, 0.0, 2.0}, {kGray, kGray, kGray}},
      {"in the nest", {0.2, -0.9, -1.0}, {kWhite, kWhite, kWhite}},
  };
  for (const Case& c : cases) {
    Scene s(m, model, {c.pose});
    const Readings r = s.sense(0);
    for (int k = 0; k < 3; ++k) EXPECT_EQ(r.ground[k], c.ground[k]) << c.what << ", sensor " << k;
  }
}

TEST(Ground, LevelsAreBlackGrayWhite) {
  const Model model = testing::reference_model();
  const Mission m = testing::mission("foraging");
  Scene black(m, model, {{0.75, 0.0, 0.0}});
  Scene gray(m, model, {{0.0, 0.0, 0.0}});
  Scene white(m, model, {{0.0, -0.9, 0.0}});
  EXPECT_EQ(black.sense(0).ground[1], 0.0);
  EXPECT_NEAR(gray.sense(0).ground[1], 0.498, 0.0005);
  EXPECT_EQ(white.sense(0).ground[1], 1.0);
}

TEST(Ground, PolygonPatch) {
  const Model model = testing::reference_model();
  Mission m = testing::mission("aggregation");
  m.patches.push_back({Polygon{{{-0.2, -0.2}, {0.2, -0.2}, {0.2, 0.2}, {-0.2, 0.2}}}, 0.25});
  // Heading +y along the square's right edge x = 0.2: left sensor inside, right outside.
  Scene s(m, model, {{0.2, 0.0, kPi / 2}});
  const Readings r = s.sense(0);
  EXPECT_EQ(r.ground[0], 0.25);
  EXPECT_EQ(r.ground[2], kGray);
}

TEST(GroundNoise, UniformHalfWidthFiveHundredths) {
  const Model model = testing::reference_model();
  Noise noise = testing::quiet();
  noise.ground = true;
  const Mission m = testing::mission("foraging");
  // Three robots: on black, on gray, on white.
  Scene s(m, model, {{0.75, 0.0, 0.0}, {0.0, 0.0, 0.0}, {0.0, -0.9, 0.0}}, noise, 5);
  const int n = 10000;
  std::vector<double> err;
  int black_zero = 0, white_one = 0;
  for (int t = 0; t < n; ++t) {
    s->next_step();  // each step draws its own noise
    const Readings b = s.sense(0), g = s.sense(1), w = s.sense(2);
    for (const Readings* r : {&b, &g, &w}) {
      for (double v : r->ground) ASSERT_TRUE(v >= 0.0 && v <= 1.0);
    }
    for (double v : g.ground) err.push_back(v - kGray);
    for (double v : b.ground) black_zero += v == 0.0;
    for (double v : w.ground) white_one += v == 1.0;
  }
  const auto mo = testing::moments(err);
  EXPECT_NEAR(mo.mean, 0.0, 0.001);
  EXPECT_NEAR(mo.variance, 0.01 / 12, 0.05 * 0.01 / 12);
  EXPECT_GE(mo.min, -0.05);
  EXPECT_LT(mo.min, -0.049);
  EXPECT_LE(mo.max, 0.05);
  EXPECT_GT(mo.max, 0.049);
  // Black and white are clamped half of the time: Binomial(3 n, 1/2), sd 87.
  EXPECT_NEAR(black_zero, 1.5 * n, 5 * 87.0);
  EXPECT_NEAR(white_one, 1.5 * n, 5 * 87.0);
}

}  // namespace
}  // namespace automode::sim

namespace automode::sim {
namespace {

// The sensor's flat copy of the patches and its one-lookup path (all three sensors on one
// patch) read exactly what Mission::floor_at gives at each sensor, everywhere: random poses
// over both missions' arenas, the patch rims included.
TEST(GroundSensor, FastPathsReadWhatTheMissionDefines) {
  const Model model = testing::reference_model();
  Rng rng(31, 7);
  for (const char* name : {"aggregation", "foraging"}) {
    const Mission m = testing::mission(name);
    const GroundSensor sensor(m, model);
    const Perturbation identity;
    int rims = 0;
    for (int k = 0; k < 100000; ++k) {
      const Vec2 p(rng.uniform(-1.2, 1.2), rng.uniform(-1.2, 1.2));
      const double theta = rng.uniform(-kPi, kPi);
      const double c = std::cos(theta), s = std::sin(theta);
      std::array<double, 3> got{};
      sensor.read(p, c, s, nullptr, identity, got);
      std::array<double, 3> want{};
      for (std::size_t j = 0; j < 3; ++j) {
        const Vec2& o = model.ground_offsets[j];
        want[j] = m.floor_at(Vec2(p.x() + c * o.x() - s * o.y(), p.y() + s * o.x() + c * o.y()));
        ASSERT_EQ(sensor.floor_at(p.x() + c * o.x() - s * o.y(), p.y() + s * o.x() + c * o.y()),
                  want[j]);
      }
      ASSERT_EQ(got, want) << name << " at " << p.transpose() << " heading " << theta;
      rims += want[0] != want[1] || want[1] != want[2];
    }
    EXPECT_GT(rims, 50) << name << ": the sample must cross patch rims";
  }
}

}  // namespace
}  // namespace automode::sim
