// Grid (sim/grid.hpp): the 3 x 3 cells around a point hold every robot within one cell
// size, and a huge arena gets larger cells instead of billions of them.
#include "sim/grid.hpp"

#include <gtest/gtest.h>

#include <set>
#include <vector>

#include "sim/rng.hpp"

namespace automode::sim {
namespace {

TEST(Grid, FindsEveryRobotWithinACell) {
  Rng rng(3, 1);
  std::vector<Pose> poses;
  for (int i = 0; i < 500; ++i) poses.push_back({rng.uniform(-5, 5), rng.uniform(-5, 5), 0});
  Grid grid(5.0, 0.5, 500);
  grid.build(poses);
  for (int i = 0; i < 500; ++i) {
    std::set<int> found;
    grid.for_each_near(poses[static_cast<std::size_t>(i)].x, poses[static_cast<std::size_t>(i)].y,
                       [&](int j) { found.insert(j); });
    for (int j = 0; j < 500; ++j) {
      const double dx = poses[static_cast<std::size_t>(j)].x - poses[static_cast<std::size_t>(i)].x;
      const double dy = poses[static_cast<std::size_t>(j)].y - poses[static_cast<std::size_t>(i)].y;
      if (dx * dx + dy * dy < 0.25) {
        EXPECT_TRUE(found.count(j)) << i << " misses " << j;
      }
    }
  }
}

// Arenas from 1 m to 10^6 m with 0.1 m cells: at most 1024 x 1024 cells, each at least the
// asked size, and the neighbours within the asked size still found.
TEST(Grid, HugeArenasGetLargerCellsNotMoreOfThem) {
  for (double half : {1.0, 100.0, 1000.0, 1e4, 1e6}) {
    Grid grid(half, 0.1, 3);
    EXPECT_LE(grid.side(), Grid::kMaxSide) << half;
    EXPECT_GE(grid.cell(), 0.1) << half;
    EXPECT_GE(grid.side() * grid.cell(), 2.0 * half * (1 - 1e-12)) << half;
    const std::vector<Pose> poses = {{half * 0.5, 0, 0}, {half * 0.5 + 0.05, 0, 0}, {-half, half, 0}};
    grid.build(poses);
    std::set<int> found;
    grid.for_each_near(poses[0].x, poses[0].y, [&](int j) { found.insert(j); });
    EXPECT_TRUE(found.count(1)) << half;
  }
}

}  // namespace
}  // namespace automode::sim
