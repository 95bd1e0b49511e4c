#pragma once
// The walls of a mission as rays and sensors meet them: the arena is a convex regular
// polygon, so a ray from inside leaves it through the nearest inner face it points at (a
// half-plane test per arena wall); obstacles inside it are capsules.
#include <optional>
#include <vector>

#include "sim/geometry.hpp"
#include "sim/mission.hpp"

namespace automode::sim {

class Arena {
 public:
  explicit Arena(const Mission& mission);

  int sides() const { return sides_; }
  const std::vector<Wall>& walls() const { return *walls_; }

  // Index of the first wall a body within `reach` of p may touch: far from the rim no arena
  // wall can be in reach (p . n <= |p| for every wall), so the scan starts at the obstacles.
  std::size_t first_wall_near(const Vec2& p, double reach) const {
    const double rim = apothem_ - half_thickness_ - reach;
    return rim > 0.0 && p.squaredNorm() < rim * rim ? static_cast<std::size_t>(sides_) : 0;
  }
  // Whether arena wall w's inner face is farther than `reach` from p.
  bool arena_wall_beyond(const Vec2& p, std::size_t w, double reach) const {
    return apothem_ - (*walls_)[w].half_thickness - p.dot(normals_[w]) > reach;
  }
  // Ray parameter t >= 0 at which origin + t dir leaves the arena's inside through arena
  // wall w's face, or none.
  // Arena wall w's outward unit normal, and the distance from the centre to its inner face.
  const Vec2& normal(std::size_t w) const { return normals_[w]; }
  double inner_face(std::size_t w) const { return apothem_ - (*walls_)[w].half_thickness; }
  std::optional<double> exit(const Vec2& origin, const Vec2& dir, std::size_t w) const {
    const Vec2& n = normals_[w];
    const double dn = dir.dot(n);
    if (dn <= 0.0) return std::nullopt;
    const double gap = apothem_ - (*walls_)[w].half_thickness - origin.dot(n);
    return gap <= 0.0 ? 0.0 : gap / dn;
  }

 private:
  const std::vector<Wall>* walls_;
  int sides_;
  double apothem_;
  double half_thickness_;     // of the arena walls
  std::vector<Vec2> normals_;  // outward unit normal of each arena wall
};

}  // namespace automode::sim
