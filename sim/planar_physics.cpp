// The planar engine: differential-drive kinematics for disc robots, then position-based
// resolution of overlaps (robot-wall: project out along the wall normal, the arena's walls
// as the half-planes beyond their inner faces; robot-robot: push both apart along the
// centre line, half each).
#include <algorithm>
#include <cmath>
#include <vector>

#include "sim/arena.hpp"
#include "sim/fast_math.hpp"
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
        arena_(mission),
        model_(model) {
    const double clear = mission.arena_apothem() - mission.wall_thickness - 2.0 * model.radius;
    clear2_ = clear > 0.0 ? clear * clear : 0.0;
    // A robot centre beyond this distance along an arena wall's normal overlaps its face.
    for (std::size_t k = 0; k < arena_walls_; ++k)
      inner_.push_back(arena_.inner_face(k) - model.radius);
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
        if (s == 0) heading0_[i] = sin_cos(p.theta);
        const Wheels* ws = &wheels[i];
        if (lag) {  // first-order motor lag, per substep
          actual_[i].left += (wheels[i].left - actual_[i].left) * follow;
          actual_[i].right += (wheels[i].right - actual_[i].right) * follow;
          ws = &actual_[i];
        }
        const double v = 0.5 * (ws->left + ws->right);
        const double w = (ws->right - ws->left) / model_.wheel_separation;
        p.x += v * heading0_[i].cos * dt;
        p.y += v * heading0_[i].sin * dt;
        p.theta = wrap_signed(p.theta + w * dt);
      }
      resolve(poses);
    }
  }

  void resize(std::size_t n) {
    heading0_.assign(n, SinCos{0.0, 1.0});
    moved_last_.assign(n, 0);
    moved_now_.assign(n, 0);
  }

 private:
  // One pass over the contacts; returns the largest overlap it resolved. The first pass
  // tests every pair and wall; a later one only the pairs and walls of robots that moved
  // since the pair was last tested (in the last pass or earlier in this one): any other
  // pair was apart when last tested and still is, so skipping it changes nothing.
  template <bool kFirst>
  double resolve_pass(std::span<Pose> poses) {
    const double r = model_.radius;
    const double diameter2 = 4.0 * r * r;
    double worst = 0.0;
    const std::size_t n = poses.size();
    std::swap(moved_last_, moved_now_);
    std::fill(moved_now_.begin(), moved_now_.end(), 0);
    auto active = [&](std::size_t i) { return kFirst || moved_last_[i] || moved_now_[i]; };
    auto contact = [&](std::size_t i, std::size_t j) {
      if (!active(i) && !active(j)) return;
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
      moved_now_[i] = moved_now_[j] = 1;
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
      if (!active(i)) continue;
      const Vec2 p(poses[i].x, poses[i].y);
      // Far from the rim, only obstacles inside the arena can touch the robot.
      const bool rim = p.squaredNorm() >= clear2_;
      // The arena is convex and the robot inside it: each arena wall is the half-plane
      // beyond its inner face, and the robot is pushed back along the wall's normal.
      for (std::size_t wi = 0; rim && wi < arena_walls_; ++wi) {
        const Vec2& normal = arena_.normal(wi);
        const double overlap = p.dot(normal) - inner_[wi];
        if (overlap <= 0.0) continue;
        worst = std::max(worst, overlap);
        poses[i].x -= normal.x() * overlap;
        poses[i].y -= normal.y() * overlap;
        moved_now_[i] = 1;
      }
      for (std::size_t wi = arena_walls_; wi < walls_.size(); ++wi) {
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
        moved_now_[i] = 1;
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
      const double worst = it == 0 ? resolve_pass<true>(poses) : resolve_pass<false>(poses);
      if (worst <= model_.planar_tolerance) break;
    }
  }

  std::vector<Wall> walls_;
  std::size_t arena_walls_;  // walls_[0, arena_walls_) are the arena's
  double clear2_ = 0.0;         // squared distance from the centre within which no arena wall is near
  Arena arena_;                 // the arena walls' normals and faces
  std::vector<double> inner_;   // per arena wall: the largest p . normal without overlap
  const Model& model_;
  Grid grid_;
  std::vector<SinCos> heading0_;
  std::vector<unsigned char> moved_last_, moved_now_;  // per robot, in the last / this pass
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
