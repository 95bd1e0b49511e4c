// NeighbourLists (sim/neighbours.cpp): every pair within reach is listed on both sides with
// its relative position and squared distance, the close lists are the pairs within the
// close reach, the grid (many robots) and all pairs (few) give the same sets, and the near
// lists are skipped when not asked for.
#include "sim/neighbours.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <set>
#include <utility>
#include <vector>

#include "sim/rng.hpp"

namespace automode::sim {
namespace {

std::vector<Pose> scatter(int n, double half, std::uint64_t seed) {
  Rng rng(seed, 9);
  std::vector<Pose> poses;
  for (int i = 0; i < n; ++i) poses.push_back({rng.uniform(-half, half), rng.uniform(-half, half), 0.0});
  return poses;
}

// The pairs (i, j) the lists hold, checked against the poses.
std::set<std::pair<int, int>> pairs(const NeighbourLists& lists, std::span<const Pose> poses,
                                    bool close) {
  std::set<std::pair<int, int>> out;
  for (int i = 0; i < static_cast<int>(poses.size()); ++i) {
    for (const Neighbour& nb : close ? lists.close(i) : lists.near(i)) {
      const Pose& a = poses[static_cast<std::size_t>(i)];
      const Pose& b = poses[static_cast<std::size_t>(nb.id)];
      EXPECT_EQ(nb.dx, b.x - a.x);
      EXPECT_EQ(nb.dy, b.y - a.y);
      EXPECT_EQ(nb.d2, nb.dx * nb.dx + nb.dy * nb.dy);
      out.insert({i, nb.id});
    }
  }
  return out;
}

std::set<std::pair<int, int>> brute(std::span<const Pose> poses, double reach, bool inclusive) {
  std::set<std::pair<int, int>> out;
  for (int i = 0; i < static_cast<int>(poses.size()); ++i) {
    for (int j = 0; j < static_cast<int>(poses.size()); ++j) {
      if (i == j) continue;
      const double dx = poses[static_cast<std::size_t>(j)].x - poses[static_cast<std::size_t>(i)].x;
      const double dy = poses[static_cast<std::size_t>(j)].y - poses[static_cast<std::size_t>(i)].y;
      const double d2 = dx * dx + dy * dy;
      if (inclusive ? d2 <= reach * reach : d2 < reach * reach) out.insert({i, j});
    }
  }
  return out;
}

TEST(NeighbourLists, FewAndManyRobotsListEveryPairWithinReach) {
  for (int n : {2, 20, 48, 49, 300}) {
    const double half = 0.3 * std::sqrt(static_cast<double>(n));
    const std::vector<Pose> poses = scatter(n, half, static_cast<std::uint64_t>(n));
    NeighbourLists lists;
    lists.configure(half + 0.1, 0.77, 0.121, n);
    lists.refresh(poses, true);
    ASSERT_TRUE(lists.has_near());
    EXPECT_EQ(pairs(lists, poses, false), brute(poses, 0.77, false)) << n << " robots";
    // Close pairs: within the close reach and within the near reach.
    EXPECT_EQ(pairs(lists, poses, true), brute(poses, 0.121, true)) << n << " robots";
  }
}

TEST(NeighbourLists, WithoutNearListsTheCloseListsStayTheSame) {
  const std::vector<Pose> poses = scatter(60, 1.0, 5);
  NeighbourLists with, without;
  with.configure(1.1, 0.77, 0.121, 60);
  without.configure(1.1, 0.77, 0.121, 60);
  with.refresh(poses, true);
  without.refresh(poses, false);
  EXPECT_FALSE(without.has_near());
  for (int i = 0; i < 60; ++i) EXPECT_TRUE(without.near(i).empty());
  EXPECT_EQ(pairs(with, poses, true), pairs(without, poses, true));
  EXPECT_FALSE(pairs(with, poses, true).empty());
}

}  // namespace
}  // namespace automode::sim
