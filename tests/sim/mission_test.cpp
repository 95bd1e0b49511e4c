// The mission files (docs/missions.md): arena geometry, floor, lights, robots and objectives.
#include "sim/mission.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <variant>

#include "tests/support/scenes.hpp"

namespace automode::sim {
namespace {

using testing::mission;

double polygon_area(const Mission& m) {
  double twice = 0.0;
  for (int k = 0; k < m.arena_sides; ++k) twice += cross(m.walls[k].a, m.walls[k].b);
  return 0.5 * twice;
}

TEST(Mission, ArenaIsTheReferenceDodecagon) {
  const Mission m = mission("aggregation");
  EXPECT_EQ(m.arena_sides, 12);
  ASSERT_EQ(m.walls.size(), 12u);
  EXPECT_FALSE(m.has_obstacles);
  EXPECT_NEAR(m.arena_apothem(), 1.2316, 1e-4);
  EXPECT_NEAR(polygon_area(m), 4.88, 0.005);
  for (const Wall& w : m.walls) {
    EXPECT_NEAR((w.b - w.a).norm(), 0.66, 1e-12);
    EXPECT_DOUBLE_EQ(w.half_thickness, 0.005);
    EXPECT_DOUBLE_EQ(w.height, 0.08);
    // Every wall's centre line is at the apothem.
    EXPECT_NEAR(segment_distance(Vec2::Zero(), w.a, w.b), m.arena_apothem(), 1e-12);
  }
}

TEST(Mission, WallsCloseTheArena) {
  const Mission m = mission("aggregation");
  for (int k = 0; k < m.arena_sides; ++k) {
    const Wall& w = m.walls[k];
    const Wall& next = m.walls[(k + 1) % m.arena_sides];
    EXPECT_NEAR((w.b - next.a).norm(), 0.0, 1e-12) << "wall " << k;
  }
}

TEST(Mission, FlatSidesFaceTheAxes) {
  const Mission m = mission("aggregation");
  const double a = m.arena_apothem();
  for (const Vec2& mid : {Vec2(a, 0), Vec2(0, a), Vec2(-a, 0), Vec2(0, -a)}) {
    bool found = false;
    for (const Wall& w : m.walls) found = found || (0.5 * (w.a + w.b) - mid).norm() < 1e-9;
    EXPECT_TRUE(found) << "no wall centred at (" << mid.x() << ", " << mid.y() << ")";
  }
}

TEST(Mission, AggregationNumbers) {
  const Mission m = mission("aggregation");
  EXPECT_EQ(m.name, "aggregation");
  EXPECT_EQ(m.robot_count, 20);
  EXPECT_DOUBLE_EQ(m.placement_radius, 1.2);
  EXPECT_EQ(m.placement_tries, 1000);
  EXPECT_DOUBLE_EQ(m.duration, 250.0);
  EXPECT_TRUE(m.lights.empty());
  const auto* agg = std::get_if<AggregationObjective>(&m.objective);
  ASSERT_NE(agg, nullptr);
  ASSERT_EQ(agg->spots.size(), 2u);
  EXPECT_EQ(agg->spots[0].centre, Vec2(0.55, 0.0));
  EXPECT_EQ(agg->spots[1].centre, Vec2(-0.55, 0.0));
  EXPECT_DOUBLE_EQ(agg->spots[0].radius, 0.3);
  EXPECT_DOUBLE_EQ(agg->spots[1].radius, 0.3);
}

TEST(Mission, PaperAggregationNumbers) {
  const Mission m = mission("aggregation-paper");
  EXPECT_NEAR(polygon_area(m), 4.91, 0.005);
  const auto* agg = std::get_if<AggregationObjective>(&m.objective);
  ASSERT_NE(agg, nullptr);
  ASSERT_EQ(agg->spots.size(), 2u);
  EXPECT_EQ(agg->spots[0].centre, Vec2(0.6, 0.0));
  EXPECT_DOUBLE_EQ(agg->spots[0].radius, 0.35);
  EXPECT_EQ(m.floor_at({0.6 + 0.34, 0.0}), kBlack);
  EXPECT_EQ(m.floor_at({0.6 + 0.36, 0.0}), kGray);
}

TEST(Mission, ForagingNumbers) {
  const Mission m = mission("foraging");
  const auto* fo = std::get_if<ForagingObjective>(&m.objective);
  ASSERT_NE(fo, nullptr);
  ASSERT_EQ(fo->sources.size(), 2u);
  EXPECT_EQ(fo->sources[0].centre, Vec2(0.75, 0.0));
  EXPECT_EQ(fo->sources[1].centre, Vec2(-0.75, 0.0));
  EXPECT_DOUBLE_EQ(fo->sources[0].radius, 0.15);
  EXPECT_TRUE(fo->nest.contains({0.0, -0.6}));
  EXPECT_TRUE(fo->nest.contains({0.3, -1.0}));
  EXPECT_FALSE(fo->nest.contains({0.0, -0.59}));
  ASSERT_EQ(m.lights.size(), 1u);
  EXPECT_EQ(m.lights[0].position, Eigen::Vector3d(0.0, -1.25, 0.75));
  EXPECT_DOUBLE_EQ(m.lights[0].intensity, 5.0);
}

TEST(Mission, GreyLevels) {
  EXPECT_EQ(kBlack, 0.0);
  EXPECT_NEAR(kGray, 0.498, 0.0005);
  EXPECT_EQ(kWhite, 1.0);
}

TEST(Mission, FloorColours) {
  const Mission agg = mission("aggregation");
  EXPECT_EQ(agg.floor_at({0.0, 0.0}), kGray);
  EXPECT_EQ(agg.floor_at({0.55, 0.0}), kBlack);
  EXPECT_EQ(agg.floor_at({-0.55, 0.29}), kBlack);
  EXPECT_EQ(agg.floor_at({-0.55, 0.31}), kGray);
  const Mission fo = mission("foraging");
  EXPECT_EQ(fo.floor_at({0.0, 0.0}), kGray);
  EXPECT_EQ(fo.floor_at({0.0, -0.61}), kWhite);
  EXPECT_EQ(fo.floor_at({0.0, -0.59}), kGray);
  EXPECT_EQ(fo.floor_at({0.75, 0.14}), kBlack);
  EXPECT_EQ(fo.floor_at({-0.75, -0.14}), kBlack);
}

TEST(Mission, LaterPatchesWin) {
  Mission m = mission("aggregation");
  m.patches.push_back({Circle{{0.55, 0.0}, 0.1}, kWhite});
  EXPECT_EQ(m.floor_at({0.55, 0.0}), kWhite);
  EXPECT_EQ(m.floor_at({0.55, 0.2}), kBlack);
  m.patches.push_back({HalfPlane{{0.0, 0.0}, {1.0, 0.0}}, 0.25});
  EXPECT_EQ(m.floor_at({0.55, 0.0}), 0.25);
  EXPECT_EQ(m.floor_at({-0.55, 0.0}), kBlack);
}

TEST(Mission, PolygonContains) {
  const Polygon square{{{0, 0}, {1, 0}, {1, 1}, {0, 1}}};
  EXPECT_TRUE(square.contains({0.5, 0.5}));
  EXPECT_FALSE(square.contains({1.5, 0.5}));
  EXPECT_FALSE(square.contains({0.5, -0.1}));
  // A concave L: the notch is outside; clockwise order works too.
  const Polygon ell{{{0, 0}, {0, 2}, {1, 2}, {1, 1}, {2, 1}, {2, 0}}};
  EXPECT_TRUE(ell.contains({0.5, 1.5}));
  EXPECT_TRUE(ell.contains({1.5, 0.5}));
  EXPECT_FALSE(ell.contains({1.5, 1.5}));
}

}  // namespace
}  // namespace automode::sim
