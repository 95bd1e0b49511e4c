#include "sim/placement.hpp"

#include <cmath>
#include <string>
#include <utility>

#include "sim/error.hpp"

namespace automode::sim {

std::vector<Pose> place_robots(const Mission& mission, const Model& model, Rng& rng) {
  const double r = model.radius;
  const double big_r = mission.placement_radius;
  const int n = mission.robot_count;
  std::vector<Pose> poses(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    bool placed = false;
    for (int attempt = 0; attempt < mission.placement_tries && !placed; ++attempt) {
      // Uniform over the disc (as the reference loop functions draw it).
      double a = rng.uniform(), b = rng.uniform();
      if (b < a) std::swap(a, b);
      const double angle = b > 0.0 ? 2.0 * kPi * a / b : 0.0;
      const SinCos sc = sin_cos(angle);
      const Pose p{b * big_r * sc.cos, b * big_r * sc.sin,
                   wrap_signed(2.0 * kPi * rng.uniform())};
      const Vec2 c(p.x, p.y);
      bool ok = true;
      for (const Wall& w : mission.walls) {
        if (segment_distance(c, w.a, w.b) < r + w.half_thickness) {
          ok = false;
          break;
        }
      }
      for (int j = 0; j < i && ok; ++j) {
        const double dx = poses[static_cast<std::size_t>(j)].x - p.x;
        const double dy = poses[static_cast<std::size_t>(j)].y - p.y;
        if (dx * dx + dy * dy < 4.0 * r * r) ok = false;
      }
      if (ok) {
        poses[static_cast<std::size_t>(i)] = p;
        placed = true;
      }
    }
    if (!placed) {
      throw Error(mission.source + ": robots.placement: cannot place robot " +
                  std::to_string(i + 1) + " of " + std::to_string(n) + " without overlap in " +
                  std::to_string(mission.placement_tries) + " tries");
    }
  }
  return poses;
}

}  // namespace automode::sim
