#include "sim/neighbours.hpp"

#include <cmath>
#include <limits>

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
  close_.assign(static_cast<std::size_t>(robots), {});
  // Room for every other robot when they are few: no reallocation in the tick.
  const auto room = static_cast<std::size_t>(robots <= kBruteForceRobots ? robots : 32);
  for (auto& list : near_) list.reserve(room);
  for (auto& list : close_) list.reserve(room < 8 ? room : 8);
}

template <typename F>
void NeighbourLists::for_each_pair(std::span<const Pose> poses, bool use_grid, F&& pair) {
  const int n = static_cast<int>(poses.size());
  if (!use_grid) {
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

void NeighbourLists::refresh(std::span<const Pose> poses, bool with_near) {
  for (auto& list : close_) list.clear();
  for (auto& list : near_) list.clear();
  const double close2 = close_reach_ * close_reach_;
  // Near pairs are those below `reach`; close pairs those within `close_reach`: without near
  // lists, d2 >= the next double above close2 is d2 > close2.
  const double reach2 =
      with_near ? reach_ * reach_ : std::nextafter(close2, std::numeric_limits<double>::infinity());
  const bool use_grid = static_cast<int>(poses.size()) > kBruteForceRobots;
  for_each_pair(poses, use_grid, [&](int i, int j) {
    const Pose& pi = poses[static_cast<std::size_t>(i)];
    const Pose& pj = poses[static_cast<std::size_t>(j)];
    const double dx = pj.x - pi.x, dy = pj.y - pi.y;
    const double d2 = dx * dx + dy * dy;
    if (d2 >= reach2) return;
    if (with_near) {
      near_[static_cast<std::size_t>(i)].push_back({j, dx, dy, d2});
      near_[static_cast<std::size_t>(j)].push_back({i, -dx, -dy, d2});
    }
    if (d2 <= close2) {
      close_[static_cast<std::size_t>(i)].push_back({j, dx, dy, d2});
      close_[static_cast<std::size_t>(j)].push_back({i, -dx, -dy, d2});
    }
  });
  has_near_ = with_near;
}

}  // namespace automode::sim
