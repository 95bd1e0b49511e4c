#pragma once
// Per robot, the robots near it: every robot within `reach` (the range-and-bearing medium)
// and the subset within `close_reach` (proximity rays). Rebuilt after physics when the
// tick needs them, from all pairs for a few robots and from a grid for many.
#include <span>
#include <vector>

#include "sim/grid.hpp"
#include "sim/readings.hpp"

namespace automode::sim {

// Robot `id` seen from a receiver: its position relative to the receiver (m) and the
// squared centre distance (m^2).
struct Neighbour {
  int id;
  double dx, dy, d2;
};

class NeighbourLists {
 public:
  // `half_extent` bounds |x| and |y| of every robot centre (m); reach >= close_reach.
  void configure(double half_extent, double reach, double close_reach, int robots);
  // Rebuilds the lists from the poses (in an order fixed by the poses): the close lists
  // always, the near lists only `with_near` (they cost the most and only the
  // range-and-bearing medium reads them).
  void refresh(std::span<const Pose> poses, bool with_near = true);
  bool has_near() const { return has_near_; }

  std::span<const Neighbour> near(int i) const { return near_[static_cast<std::size_t>(i)]; }
  std::span<const Neighbour> close(int i) const { return close_[static_cast<std::size_t>(i)]; }
  double reach() const { return reach_; }

 private:
  template <typename F>
  void for_each_pair(std::span<const Pose> poses, bool use_grid, F&& pair);

  double reach_ = 0.0, close_reach_ = 0.0;
  bool has_near_ = false;
  Grid grid_;  // cells of reach_
  std::vector<std::vector<Neighbour>> near_, close_;
};

}  // namespace automode::sim
