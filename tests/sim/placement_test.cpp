// Initial placement (docs/missions.md, "Robots"): uniform in a disc of radius 1.2 m with uniform
// heading, redrawn on overlap with a robot or a wall.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "sim/rng.hpp"
#include "sim/world.hpp"
#include "tests/support/scenes.hpp"
#include "tests/support/stats.hpp"

namespace automode::sim {
namespace {

void expect_valid_placement(const Mission& m, const Model& model, std::uint32_t seed) {
  World w(m, model, seed);
  ASSERT_EQ(w.robot_count(), m.robot_count);
  const auto& poses = w.poses();
  for (std::size_t i = 0; i < poses.size(); ++i) {
    const Vec2 c(poses[i].x, poses[i].y);
    EXPECT_LE(c.norm(), m.placement_radius) << "seed " << seed << " robot " << i;
    EXPECT_LE(std::abs(poses[i].theta), kPi) << "seed " << seed << " robot " << i;
    for (const Wall& wall : m.walls) {
      ASSERT_GE(segment_distance(c, wall.a, wall.b), model.radius + wall.half_thickness)
          << "seed " << seed << " robot " << i;
    }
    for (std::size_t j = i + 1; j < poses.size(); ++j) {
      ASSERT_GE(std::hypot(poses[i].x - poses[j].x, poses[i].y - poses[j].y), 2 * model.radius)
          << "seed " << seed << " robots " << i << ", " << j;
    }
  }
}

TEST(Placement, TwentyRobotsNeverOverlapEachOtherOrWalls) {
  const Model model = testing::reference_model();
  const Mission agg = testing::mission("aggregation");
  const Mission fo = testing::mission("foraging");
  for (std::uint32_t seed = 0; seed < 1000; ++seed) {
    expect_valid_placement(agg, model, seed);
    expect_valid_placement(fo, model, seed + 1000000);
    if (HasFatalFailure()) return;
  }
}

TEST(Placement, CrowdedArenaStillValid) {
  const Model model = testing::reference_model();
  const Mission m = testing::with_robots(testing::mission("aggregation"), 200);
  for (std::uint32_t seed = 0; seed < 20; ++seed) {
    expect_valid_placement(m, model, seed);
    if (HasFatalFailure()) return;
  }
}

TEST(Placement, SeededAndIndependentOfTheEngine) {
  const Model planar = testing::reference_model();
  const Model bullet = testing::with_engine(planar, PhysicsEngine::kBullet);
  const Mission m = testing::mission("aggregation");
  World a(m, planar, 5), b(m, planar, 5), c(m, bullet, 5), d(m, planar, 6);
  int differ = 0;
  for (int i = 0; i < m.robot_count; ++i) {
    EXPECT_EQ(a.poses()[i].x, b.poses()[i].x);
    EXPECT_EQ(a.poses()[i].y, b.poses()[i].y);
    EXPECT_EQ(a.poses()[i].theta, b.poses()[i].theta);
    EXPECT_EQ(a.poses()[i].x, c.poses()[i].x);
    EXPECT_EQ(a.poses()[i].theta, c.poses()[i].theta);
    differ += a.poses()[i].x != d.poses()[i].x;
  }
  EXPECT_EQ(differ, m.robot_count);
}

// The radius of a uniform point of the disc of radius R that lies at least `a` inside each
// of the 12 walls (a = apothem - wall half thickness - robot radius = 1.1916 m, < R = 1.2):
// at radius s > a the walls cut off the angles within acos(a / s) of each wall's normal, so
// the density is 2 pi s (1 - 12 acos(a / s) / pi), whose integral is exact.
struct TruncatedDisc {
  double a, big_r;
  // Integral of s (1 - 12 acos(a/s) / pi) ds from 0 to rho.
  double mass(double rho) const {
    if (rho <= a) return 0.5 * rho * rho;
    const double h = 0.5 * rho * rho * std::acos(a / rho) - 0.5 * a * std::sqrt(rho * rho - a * a);
    return 0.5 * rho * rho - 12.0 / kPi * h;
  }
  double cdf(double rho) const {
    return rho <= 0 ? 0.0 : rho >= big_r ? 1.0 : mass(rho) / mass(big_r);
  }
};

TruncatedDisc truncated_disc() {
  const Mission m = testing::mission("aggregation");
  const Model model = testing::reference_model();
  return {m.arena_apothem() - m.wall_thickness / 2 - model.radius, m.placement_radius};
}

TEST(Placement, TruncatedDiscCdfMatchesMonteCarlo) {
  const TruncatedDisc disc = truncated_disc();
  EXPECT_NEAR(disc.a, 1.1916, 1e-4);
  EXPECT_DOUBLE_EQ(disc.big_r, 1.2);
  // 10^6 uniform points of the disc, kept when placeable by the walls' own geometry.
  const Mission m = testing::mission("aggregation");
  const Model model = testing::reference_model();
  Rng rng(2024, 77);
  std::vector<double> radii;
  for (int k = 0; k < 1000000; ++k) {
    const Vec2 p(rng.uniform(-1.2, 1.2), rng.uniform(-1.2, 1.2));
    if (p.norm() > 1.2) continue;
    bool ok = true;
    for (const Wall& w : m.walls)
      ok = ok && segment_distance(p, w.a, w.b) >= model.radius + w.half_thickness;
    if (ok) radii.push_back(p.norm());
  }
  // D of 7.8e5 points: sd of the sup about 0.0009; 0.003 tells a wrong formula apart.
  EXPECT_LT(testing::ks_statistic(radii, [&](double r) { return disc.cdf(r); }), 0.003);
  // The truncation removes 0.4 % of the disc.
  EXPECT_NEAR(disc.mass(1.2) / (0.5 * 1.44), 0.9959, 0.0005);
}

TEST(Placement, FirstRobotRadiusIsUniformOverTheTruncatedDisc) {
  const Model model = testing::reference_model();
  const Mission m = testing::mission("aggregation");
  const TruncatedDisc disc = truncated_disc();
  const int n = 10000;
  std::vector<double> radii, headings;
  radii.reserve(n);
  headings.reserve(n);
  for (int seed = 0; seed < n; ++seed) {
    World w(m, model, static_cast<std::uint32_t>(seed));
    radii.push_back(std::hypot(w.poses()[0].x, w.poses()[0].y));
    headings.push_back(w.poses()[0].theta);
  }
  const double critical = testing::ks_critical(0.001, n);  // 0.0195
  EXPECT_NEAR(critical, 0.0195, 0.0001);
  const double d = testing::ks_statistic(radii, [&](double r) { return disc.cdf(r); });
  RecordProperty("ks_radius", std::to_string(d));
  EXPECT_LT(d, critical);
  // The test has power: a radius uniform on [0, R] (not area-uniform) is rejected.
  EXPECT_GT(testing::ks_statistic(radii, [](double r) { return std::min(1.0, r / 1.2); }),
            critical);
  const double dh = testing::ks_statistic(
      headings, [](double t) { return std::clamp((t + kPi) / (2 * kPi), 0.0, 1.0); });
  RecordProperty("ks_heading", std::to_string(dh));
  EXPECT_LT(dh, critical);
}

}  // namespace
}  // namespace automode::sim
