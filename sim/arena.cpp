#include "sim/arena.hpp"

namespace automode::sim {

Arena::Arena(const Mission& mission)
    : walls_(&mission.walls),
      sides_(mission.arena_sides),
      apothem_(mission.arena_apothem()),
      half_thickness_(mission.wall_thickness / 2.0) {
  for (int k = 0; k < sides_; ++k) {
    const Wall& w = mission.walls[static_cast<std::size_t>(k)];
    normals_.push_back((0.5 * (w.a + w.b)).normalized());
  }
}

}  // namespace automode::sim
