// The planar engine: differential-drive kinematics for disc robots, then position-based
// resolution of overlaps (robot-wall: project out along the wall normal; robot-robot:
// push both apart along the centre line, half each).
#include <algorithm>
#include <cmath>
#include <vector>

#include "sim/grid.hpp"
#include "sim/mission.hpp"
#include "sim/model.hpp"
#include "sim/physics.hpp"

namespace automode::sim {

namespace {

constexpr std::size_t kBruteForceRobots = 48;

class PlanarPhysics final : public Physics {
 public:
  PlanarPhysics(const Mission& mission, const Model& model, int robots)
      : walls_(mission.walls),
        arena_walls_(static_cast<std::size_t>(mission.arena_sides)),
        model_(model) {
    const double clear = mission.arena_apothem() - mission.wall_thickness - 2.0 * model.radius;
    clear2_ = clear > 0.0 ? clear * clear : 0.0;
    double extent = 0.0;
    for (const Wall& w : walls_) extent = std::max({extent, w.a.norm(), w.b.norm()});
    grid_.configure(extent + model.radius, std::max(4.0 * model.radius, 0.1), robots);
  }

  void reset(std::span<const Pose> poses) override { actual_.assign(poses.size(), Wheels{}); }

  void step(std::span<const Wheels> wheels, std::span<Pose> poses) override {
    const int substeps = model_.planar_substeps;
    const double dt = model_.control_step / substeps;
    const std::size_t n = poses.size();
    const bool lag = model_.motor_lag > 0.0;
    const double follow = lag ? std::min(1.0, dt / model_.motor_lag) : 1.0;
    if (lag && actual_.size() != n) actual_.assign(n, Wheels{});
    // The linear motion follows the heading at the start of the tick (as dynamics2d).
    for (int s = 0; s < substeps; ++s) {
      for (std::size_t i = 0; i < n; ++i) {
        Pose& p = poses[i];
        if (s == 0) heading0_[i] = p.theta;
        const Wheels* ws = &wheels[i];
        if (lag) {  // first-order motor lag, per substep
          actual_[i].left += (wheels[i].left - actual_[i].left) * follow;
          actual_[i].right += (wheels[i].right - actual_[i].right) * follow;
          ws = &actual_[i];
        }
        const double v = 0.5 * (ws->left + ws->right);
        const double w = (ws->right - ws->left) / model_.wheel_separation;
        p.x += v * std::cos(heading0_[i]) * dt;
        p.y += v * std::sin(heading0_[i]) * dt;
        p.theta = wrap_signed(p.theta + w * dt);
      }
      resolve(poses);
    }
  }

  void resize(std::size_t n) { heading0_.assign(n, 0.0); }

 private:
  // Largest overlap after one pass over all contacts.
  double resolve_pass(std::span<Pose> poses) {
    const double r = model_.radius;
    const double diameter2 = 4.0 * r * r;
    double worst = 0.0;
    const std::size_t n = poses.size();
    auto contact = [&](std::size_t i, std::size_t j) {
      const double dx = poses[j].x - poses[i].x;
      const double dy = poses[j].y - poses[i].y;
      const double d2 = dx * dx + dy * dy;
      if (d2 >= diameter2) return;
      double d = std::sqrt(d2);
      double ux, uy;
      if (d > 1e-12) {
        ux = dx / d;
        uy = dy / d;
      } else {  // coincident centres: separate along x, deterministically
        ux = 1.0;
        uy = 0.0;
        d = 0.0;
      }
      const double overlap = 2.0 * r - d;
      worst = std::max(worst, overlap);
      const double half = 0.5 * overlap;
      poses[i].x -= ux * half;
      poses[i].y -= uy * half;
      poses[j].x += ux * half;
      poses[j].y += uy * half;
    };
    if (n <= kBruteForceRobots) {  // all pairs beat the grid's bookkeeping for a few robots
      for (std::size_t i = 0; i < n; ++i)
        for (std::size_t j = i + 1; j < n; ++j) contact(i, j);
    } else {
      for (std::size_t i = 0; i < n; ++i) {
        grid_.for_each_near(poses[i].x, poses[i].y, [&](int j) {
          if (static_cast<std::size_t>(j) > i) contact(i, static_cast<std::size_t>(j));
        });
      }
    }
    for (std::size_t i = 0; i < n; ++i) {
      const Vec2 p(poses[i].x, poses[i].y);
      // Far from the rim, only obstacles inside the arena can touch the robot.
      const std::size_t first = p.squaredNorm() < clear2_ ? arena_walls_ : 0;
      for (std::size_t wi = first; wi < walls_.size(); ++wi) {
        const Wall& w = walls_[wi];
        const Vec2 c = segment_closest(p, w.a, w.b);
        const Vec2 d = p - c;
        const double dist = d.norm();
        const double reach = r + w.half_thickness;
        if (dist >= reach) continue;
        Vec2 normal;
        if (dist > 1e-12) {
          normal = d / dist;
        } else {  // centre on the wall line: push towards the arena centre
          normal = -c.normalized();
        }
        const double overlap = reach - dist;
        worst = std::max(worst, overlap);
        poses[i].x += normal.x() * overlap;
        poses[i].y += normal.y() * overlap;
      }
    }
    return worst;
  }

  void resolve(std::span<Pose> poses) {
    if (heading0_.size() != poses.size()) resize(poses.size());
    // Robots move by at most one overlap per pass, far less than a cell: one grid serves
    // all passes of a substep.
    if (poses.size() > kBruteForceRobots) grid_.build(poses);
    for (int it = 0; it < model_.planar_iterations; ++it) {
      if (resolve_pass(poses) <= model_.planar_tolerance) break;
    }
  }

  std::vector<Wall> walls_;
  std::size_t arena_walls_;  // walls_[0, arena_walls_) are the arena's
  double clear2_ = 0.0;      // squared distance from the centre within which no arena wall is near
  const Model& model_;
  Grid grid_;
  std::vector<double> heading0_;
  std::vector<Wheels> actual_;  // wheel speeds under motor lag (Model::motor_lag > 0)
};

}  // namespace

std::unique_ptr<Physics> make_planar_physics(const Mission& mission, const Model& model,
                                             int robots) {
  auto p = std::make_unique<PlanarPhysics>(mission, model, robots);
  p->resize(static_cast<std::size_t>(robots));
  return p;
}

std::unique_ptr<Physics> make_physics(const Mission& mission, const Model& model, int robots) {
  if (model.physics == PhysicsEngine::kBullet) return make_bullet_physics(mission, model, robots);
  return make_planar_physics(mission, model, robots);
}

}  // namespace automode::sim
