// Arena (sim/arena.hpp): the arena's walls as half-planes beyond their inner faces. A ray
// from inside leaves through the face it points at, at the distance of plain geometry; far
// from the rim no arena wall is within reach; obstacles are capsules.
#include "sim/arena.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "tests/support/scenes.hpp"

namespace automode::sim {
namespace {

TEST(Arena, RayLeavesThroughTheFaceItPointsAt) {
  const Mission m = testing::mission("aggregation");  // dodecagon, flat side facing +x
  const Arena arena(m);
  ASSERT_EQ(arena.sides(), 12);
  const double face = m.arena_apothem() - m.wall_thickness / 2.0;
  // From (0.2, 0.1) straight along +x: the wall whose normal is +x, at face - 0.2.
  std::size_t east = 0;
  for (std::size_t w = 0; w < 12; ++w)
    if (arena.normal(w).x() > 0.999) east = w;
  const auto t = arena.exit(Vec2(0.2, 0.1), Vec2(1.0, 0.0), east);
  ASSERT_TRUE(t.has_value());
  EXPECT_NEAR(*t, face - 0.2, 1e-12);
  EXPECT_NEAR(arena.inner_face(east), face, 1e-12);
  // Pointing away from a wall: no exit through it.
  EXPECT_FALSE(arena.exit(Vec2(0.2, 0.1), Vec2(-1.0, 0.0), east).has_value());
  // A slanted ray: the distance grows as 1 / cos.
  const double a = 0.4;
  const auto slanted = arena.exit(Vec2(0.0, 0.0), Vec2(std::cos(a), std::sin(a)), east);
  ASSERT_TRUE(slanted.has_value());
  EXPECT_NEAR(*slanted, face / std::cos(a), 1e-12);
  // A start beyond the face reads 0.
  EXPECT_EQ(*arena.exit(Vec2(face + 0.001, 0.0), Vec2(1.0, 0.0), east), 0.0);
}

TEST(Arena, OnlyRimPositionsScanTheArenaWalls) {
  const Mission m = testing::mission("aggregation");
  const Arena arena(m);
  EXPECT_EQ(arena.first_wall_near(Vec2(0.0, 0.0), 0.1), 12u);   // centre: obstacles only
  EXPECT_EQ(arena.first_wall_near(Vec2(1.15, 0.0), 0.1), 0u);   // near the rim: all walls
  std::size_t east = 0;
  for (std::size_t w = 0; w < 12; ++w)
    if (arena.normal(w).x() > 0.999) east = w;
  EXPECT_FALSE(arena.arena_wall_beyond(Vec2(1.15, 0.0), east, 0.1));
  EXPECT_TRUE(arena.arena_wall_beyond(Vec2(0.5, 0.0), east, 0.1));
}

TEST(Arena, ObstaclesAreCapsules) {
  const Mission m = testing::with_obstacle(testing::mission("aggregation"), Vec2(0.5, -0.2),
                                           Vec2(0.5, 0.2), 0.02);
  const Arena arena(m);
  const std::size_t obstacle = m.walls.size() - 1;
  ASSERT_EQ(arena.walls().size(), m.walls.size());
  const Wall& wall = arena.walls()[obstacle];
  const auto t = ray_capsule(Vec2(0.0, 0.0), Vec2(1.0, 0.0), wall);
  ASSERT_TRUE(t.has_value());
  EXPECT_NEAR(*t, 0.49, 1e-12);  // the capsule's face, half the thickness before x = 0.5
  EXPECT_FALSE(ray_capsule(Vec2(0.0, 0.5), Vec2(1.0, 0.0), wall).has_value());
}

}  // namespace
}  // namespace automode::sim
