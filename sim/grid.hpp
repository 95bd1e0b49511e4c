#pragma once
// A uniform grid over the arena's bounding square, rebuilt from the robot positions when
// they move (counting sort, no allocation after construction). Neighbour queries visit
// the 3 x 3 cells around a point, so they find every robot within one cell size.
#include <algorithm>
#include <cmath>
#include <vector>

#include "sim/readings.hpp"

namespace automode::sim {

class Grid {
 public:
  Grid() = default;
  Grid(double half_extent, double cell, int robots) { configure(half_extent, cell, robots); }

  // At most kMaxSide cells a side: a larger arena gets larger cells (each still covers at
  // least `cell`, so the 3 x 3 cells around a point still hold everything within `cell`).
  static constexpr int kMaxSide = 1024;

  void configure(double half_extent, double cell, int robots) {
    origin_ = -half_extent;
    cell_ = std::max(cell, 2.0 * half_extent / kMaxSide);
    n_ = std::clamp(static_cast<int>(std::ceil(2.0 * half_extent / cell_)), 1, kMaxSide);
    start_.assign(static_cast<std::size_t>(n_ * n_ + 1), 0);
    cell_of_.assign(static_cast<std::size_t>(robots), 0);
    items_.assign(static_cast<std::size_t>(robots), 0);
  }

  void build(std::span<const Pose> poses) {
    std::fill(start_.begin(), start_.end(), 0);
    for (std::size_t i = 0; i < poses.size(); ++i) {
      const int c = index(poses[i].x, poses[i].y);
      cell_of_[i] = c;
      ++start_[static_cast<std::size_t>(c) + 1];
    }
    for (std::size_t c = 1; c < start_.size(); ++c) start_[c] += start_[c - 1];
    // Fill in robot-id order within each cell (deterministic); uses the next cell's start
    // as a moving cursor, then shifts back.
    for (std::size_t i = 0; i < poses.size(); ++i) {
      items_[static_cast<std::size_t>(start_[static_cast<std::size_t>(cell_of_[i])]++)] =
          static_cast<int>(i);
    }
    for (std::size_t c = start_.size() - 1; c > 0; --c) start_[c] = start_[c - 1];
    start_[0] = 0;
  }

  // Calls f(j) for every robot j in the 3 x 3 cells around (x, y), in a fixed order.
  template <typename F>
  void for_each_near(double x, double y, F&& f) const {
    const int cx = coord(x), cy = coord(y);
    for (int gy = std::max(0, cy - 1); gy <= std::min(n_ - 1, cy + 1); ++gy) {
      for (int gx = std::max(0, cx - 1); gx <= std::min(n_ - 1, cx + 1); ++gx) {
        const auto c = static_cast<std::size_t>(gy * n_ + gx);
        for (int k = start_[c]; k < start_[c + 1]; ++k) f(items_[static_cast<std::size_t>(k)]);
      }
    }
  }

  double cell() const { return cell_; }
  int side() const { return n_; }

 private:
  int coord(double v) const {
    return std::clamp(static_cast<int>(std::floor((v - origin_) / cell_)), 0, n_ - 1);
  }
  int index(double x, double y) const { return coord(y) * n_ + coord(x); }

  double origin_ = 0.0, cell_ = 1.0;
  int n_ = 1;
  std::vector<int> start_, cell_of_, items_;
};

}  // namespace automode::sim
