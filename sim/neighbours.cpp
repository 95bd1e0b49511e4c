#include "sim/neighbours.hpp"

namespace automode::sim {

namespace {
constexpr int kBruteForceRobots = 48;  // all pairs beat the grid's bookkeeping below this
}

void NeighbourLists::configure(double half_extent, double reach, double close_reach,
                               int robots) {
  reach_ = reach;
  close_reach_ = close_reach;
  // One cell covers `reach`, so the 3 x 3 cells around a robot hold every robot near it.
  grid_.configure(half_extent, reach, robots);
  near_.assign(static_cast<std::size_t>(robots), {});
  for (auto& list : near_) list.reserve(32);
  close_.assign(static_cast<std::size_t>(robots), {});
  for (auto& list : close_) list.reserve(8);
}

void NeighbourLists::refresh(std::span<const Pose> poses) {
  for (auto& list : near_) list.clear();
  for (auto& list : close_) list.clear();
  const double reach2 = reach_ * reach_;
  const double close2 = close_reach_ * close_reach_;
  auto pair = [&](int i, int j) {
    const Pose& pi = poses[static_cast<std::size_t>(i)];
    const Pose& pj = poses[static_cast<std::size_t>(j)];
    const double dx = pj.x - pi.x, dy = pj.y - pi.y;
    const double d2 = dx * dx + dy * dy;
    if (d2 >= reach2) return;
    near_[static_cast<std::size_t>(i)].push_back({j, dx, dy, d2});
    near_[static_cast<std::size_t>(j)].push_back({i, -dx, -dy, d2});
    if (d2 <= close2) {
      close_[static_cast<std::size_t>(i)].push_back({j, dx, dy, d2});
      close_[static_cast<std::size_t>(j)].push_back({i, -dx, -dy, d2});
    }
  };
  const int n = static_cast<int>(poses.size());
  if (n <= kBruteForceRobots) {
    for (int i = 0; i < n; ++i)
      for (int j = i + 1; j < n; ++j) pair(i, j);
    return;
  }
  grid_.build(poses);
  for (int i = 0; i < n; ++i) {
    const Pose& pi = poses[static_cast<std::size_t>(i)];
    grid_.for_each_near(pi.x, pi.y, [&](int j) {
      if (j > i) pair(i, j);
    });
  }
}

}  // namespace automode::sim
