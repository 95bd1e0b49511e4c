// The planar engine: disc robots on a plane, moved as ARGoS's dynamics2d moves them
// (docs/model.md, "Physics"). Each robot is a rigid disc dragged towards its differential-
// drive velocity by a velocity constraint whose impulse is capped (max_force, max_torque per
// substep); contacts are velocity constraints with Coulomb friction, solved by sequential
// impulses with warm starting, and without any positional correction (dynamics2d's collision
// slop exceeds the robots' size). A robot that only drives reaches its commanded speed within
// a few substeps; a robot in contact is held by friction and by the other robot's drive.
#include <algorithm>
#include <cmath>
#include <cstdint>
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

inline Vec2 perp(const Vec2& v) { return Vec2(-v.y(), v.x()); }

// Shortens v to at most `max` long.
inline Vec2 clamp_length(const Vec2& v, double max) {
  const double n2 = v.squaredNorm();
  return n2 > max * max ? Vec2(v * (max / std::sqrt(n2))) : v;
}

class PlanarPhysics final : public Physics {
 public:
  PlanarPhysics(const Mission& mission, const Model& model, int robots)
      : walls_(mission.walls),
        arena_walls_(static_cast<std::size_t>(mission.arena_sides)),
        arena_(mission),
        model_(model),
        inv_mass_(1.0 / model.mass),
        // A solid disc twice the body's radius, as the reference's e-puck model.
        inertia_(0.5 * model.mass * 4.0 * model.radius * model.radius) {
    const double clear = mission.arena_apothem() - mission.wall_thickness - 2.0 * model.radius;
    clear2_ = clear > 0.0 ? clear * clear : 0.0;
    // A robot centre beyond this distance along an arena wall's normal overlaps its face.
    for (std::size_t k = 0; k < arena_walls_; ++k)
      inner_.push_back(arena_.inner_face(k) - model.radius);
    double extent = 0.0;
    for (const Wall& w : walls_) extent = std::max({extent, w.a.norm(), w.b.norm()});
    grid_.configure(extent + model.radius, std::max(4.0 * model.radius, 0.1), robots);
    resize(static_cast<std::size_t>(robots));
  }

  void reset(std::span<const Pose> poses) override {
    resize(poses.size());
    warm_ = false;
  }

  void step(std::span<const Wheels> wheels, std::span<Pose> poses) override {
    const int substeps = model_.planar_substeps;
    const double dt = model_.control_step / substeps;
    const std::size_t n = poses.size();
    if (body_.size() != n) resize(n);
    const bool lag = model_.motor_lag > 0.0;
    const double follow = lag ? std::min(1.0, dt / model_.motor_lag) : 1.0;
    // The drive's linear velocity follows the heading at the start of the tick.
    for (std::size_t i = 0; i < n; ++i) heading0_[i] = sin_cos(poses[i].theta);
    for (int s = 0; s < substeps; ++s) {
      for (std::size_t i = 0; i < n; ++i) {
        const Wheels* ws = &wheels[i];
        if (lag) {  // first-order motor lag, per substep
          actual_[i].left += (wheels[i].left - actual_[i].left) * follow;
          actual_[i].right += (wheels[i].right - actual_[i].right) * follow;
          ws = &actual_[i];
        }
        const double v = 0.5 * (ws->left + ws->right);
        Body& b = body_[i];
        b.target_v = Vec2(v * heading0_[i].cos, v * heading0_[i].sin);
        b.target_w = (ws->right - ws->left) / model_.wheel_separation;
      }
      if (s == 0) broad_phase(poses, model_.control_step);
      substep(poses, dt, (substeps - s) * dt);
    }
  }

 private:
  struct Body {
    Vec2 v{0, 0};           // m/s
    double w = 0.0;         // rad/s
    Vec2 target_v{0, 0};    // the drive's velocity this tick
    double target_w = 0.0;
    Vec2 drive_j{0, 0};     // accumulated drive impulses of the last substep (warm start)
    double drive_jw = 0.0;
    bool touching = false;  // in some contact this substep
  };

  struct Contact {
    std::uint32_t a, b;  // robot a; robot b, or kWall + wall index
    Vec2 n;              // unit normal from a to b
    Vec2 r1, r2;         // contact point relative to a's and b's centre
    double n_mass = 0.0, t_mass = 0.0, friction = 0.0;
    double jn = 0.0, jt = 0.0;  // accumulated normal and friction impulses
  };
  struct Pair {
    std::uint32_t a, b;  // robots a < b, or robot a and wall b
  };
  static constexpr std::uint32_t kWall = 1u << 30;
  static constexpr double kConverged = 1e-5;  // N s

  void resize(std::size_t n) {
    body_.assign(n, Body{});
    heading0_.assign(n, SinCos{0.0, 1.0});
    actual_.assign(n, Wheels{});
    contacts_.clear();
    previous_.clear();
  }

  void substep(std::span<Pose> poses, double dt, double time_left) {
    const std::size_t n = poses.size();
    // The broad phase holds while every robot moves slower than it allowed for.
    for (const Body& b : body_) {
      if (std::abs(b.v.x()) + std::abs(b.v.y()) > speed_bound_ && b.v.norm() > speed_bound_) {
        broad_phase(poses, time_left);
        break;
      }
    }
    // 1. Positions move with the velocities of the last substep (dynamics2d's order).
    for (std::size_t i = 0; i < n; ++i) {
      Body& b = body_[i];
      poses[i].x += b.v.x() * dt;
      poses[i].y += b.v.y() * dt;
      poses[i].theta = wrap_signed(poses[i].theta + b.w * dt);
      b.touching = false;
    }
    // 2. Contacts at the new positions, warm-started from the last substep's.
    std::swap(previous_, contacts_);
    contacts_.clear();
    find_contacts(poses);
    if (warm_) {
      std::size_t k = 0;  // both lists are sorted by (a, b)
      for (Contact& c : contacts_) {
        while (k < previous_.size() &&
               (previous_[k].a < c.a || (previous_[k].a == c.a && previous_[k].b < c.b)))
          ++k;
        if (k < previous_.size() && previous_[k].a == c.a && previous_[k].b == c.b) {
          c.jn = previous_[k].jn;
          c.jt = previous_[k].jt;
          apply(c, c.n * c.jn + perp(c.n) * c.jt);
        }
      }
    }
    const double max_j = model_.max_force * dt, max_jw = model_.max_torque * dt;
    // 3. A robot touching nothing has only its drive: one exact solve (what the iterations
    // would converge to at once). The others: warm start, then sequential impulses.
    for (std::size_t i = 0; i < n; ++i) {
      Body& b = body_[i];
      if (b.touching) {
        if (warm_) {
          b.v += b.drive_j * inv_mass_;
          b.w += b.drive_jw / inertia_;
        }
        continue;
      }
      const Vec2 dv = clamp_length(b.target_v - b.v, max_j * inv_mass_);
      b.v += dv;
      b.drive_j = dv * model_.mass;
      const double dw = std::clamp(b.target_w - b.w, -max_jw / inertia_, max_jw / inertia_);
      b.w += dw;
      b.drive_jw = dw * inertia_;
    }
    if (!contacts_.empty()) {
      touching_.clear();
      for (std::size_t i = 0; i < n; ++i)
        if (body_[i].touching) touching_.push_back(static_cast<std::uint32_t>(i));
      for (int it = 0; it < model_.planar_iterations; ++it) {
        // The largest impulse a pass changes; a pass that changes none by more than
        // kConverged changes no velocity by more than kConverged / mass (2.5e-9 m/s): the
        // later passes would not either, so they are skipped.
        double change = 0.0;
        for (Contact& c : contacts_) change = std::max(change, solve(c));
        for (std::uint32_t i : touching_) {
          Body& b = body_[i];
          const Vec2 old = b.drive_j;
          b.drive_j = clamp_length(old + (b.target_v - b.v) * model_.mass, max_j);
          const Vec2 dj = b.drive_j - old;
          b.v += dj * inv_mass_;
          const double old_w = b.drive_jw;
          b.drive_jw = std::clamp(old_w + (b.target_w - b.w) * inertia_, -max_jw, max_jw);
          b.w += (b.drive_jw - old_w) / inertia_;
          change = std::max({change, std::abs(dj.x()), std::abs(dj.y()),
                             std::abs(b.drive_jw - old_w) / model_.radius});
        }
        if (change <= kConverged) break;
      }
    }
    warm_ = true;
  }

  // Applies impulse j at the contact: -j to robot a, +j to robot b (walls do not move).
  void apply(const Contact& c, const Vec2& j) {
    Body& a = body_[c.a];
    a.v -= j * inv_mass_;
    a.w -= cross(c.r1, j) / inertia_;
    if (c.b < kWall) {
      Body& b = body_[c.b];
      b.v += j * inv_mass_;
      b.w += cross(c.r2, j) / inertia_;
    }
  }

  // One pass of a contact: no approach along the normal (no bounce: elasticity 0), and a
  // friction impulse within friction x the normal impulse. Returns the largest change.
  double solve(Contact& c) {
    const Body& a = body_[c.a];
    Vec2 vr = -(a.v + a.w * perp(c.r1));
    if (c.b < kWall) {
      const Body& b = body_[c.b];
      vr += b.v + b.w * perp(c.r2);
    }
    const Vec2 t = perp(c.n);
    const double jn_old = c.jn;
    c.jn = std::max(jn_old - vr.dot(c.n) * c.n_mass, 0.0);
    const double jn = c.jn - jn_old;
    const double jt_max = c.friction * c.jn;
    const double jt_old = c.jt;
    c.jt = std::clamp(jt_old - vr.dot(t) * c.t_mass, -jt_max, jt_max);
    apply(c, c.n * jn + t * (c.jt - jt_old));
    return std::max(std::abs(jn), std::abs(c.jt - jt_old));
  }

  void add_contact(std::uint32_t a, std::uint32_t b, const Vec2& n, const Vec2& r1,
                   const Vec2& r2, double friction) {
    Contact c;
    c.a = a;
    c.b = b;
    c.n = n;
    c.r1 = r1;
    c.r2 = r2;
    c.friction = friction;
    const bool robot = b < kWall;
    const Vec2 t = perp(n);
    const double rn1 = cross(r1, n), rt1 = cross(r1, t);
    const double rn2 = robot ? cross(r2, n) : 0.0, rt2 = robot ? cross(r2, t) : 0.0;
    const double inv_b = robot ? inv_mass_ : 0.0, inv_ib = robot ? 1.0 / inertia_ : 0.0;
    c.n_mass = 1.0 / (inv_mass_ + inv_b + rn1 * rn1 / inertia_ + rn2 * rn2 * inv_ib);
    c.t_mass = 1.0 / (inv_mass_ + inv_b + rt1 * rt1 / inertia_ + rt2 * rt2 * inv_ib);
    contacts_.push_back(c);
    body_[a].touching = true;
    if (robot) body_[b].touching = true;
  }

  // The broad phase, once per tick and again if a robot gets faster than it allowed for:
  // the robot pairs and robot-wall pairs that can touch before the tick ends, each robot
  // moving at most `reach_` (its speed bound x the time left). A superset of the contacts,
  // in the (a, b) order the narrow phase emits them in, so the contacts are the same as
  // from testing every pair every substep.
  void broad_phase(std::span<const Pose> poses, double time_left) {
    const double r = model_.radius;
    const std::size_t n = poses.size();
    speed_bound_ = 0.0;
    for (const Body& b : body_) {
      // A spinning robot's surface can drag another robot up to its rim speed.
      speed_bound_ = std::max({speed_bound_, b.v.norm() + std::abs(b.w) * r,
                               b.target_v.norm() + std::abs(b.target_w) * r});
    }
    speed_bound_ = speed_bound_ * 1.25 + 1e-3;
    reach_ = speed_bound_ * time_left;
    const double cut = 2.0 * r + 2.0 * reach_;
    const double cut2 = cut * cut;
    pairs_.clear();
    wall_pairs_.clear();
    auto consider = [&](std::size_t i, std::size_t j) {
      const double dx = poses[j].x - poses[i].x, dy = poses[j].y - poses[i].y;
      if (dx * dx + dy * dy < cut2)
        pairs_.push_back({static_cast<std::uint32_t>(i), static_cast<std::uint32_t>(j)});
    };
    const double rim = std::sqrt(clear2_) - reach_;
    const double rim2 = rim > 0.0 ? rim * rim : 0.0;
    const bool grid = n > kBruteForceRobots && cut <= grid_.cell();
    if (grid) grid_.build(poses);
    for (std::size_t i = 0; i < n; ++i) {
      if (grid) {
        near_.clear();
        grid_.for_each_near(poses[i].x, poses[i].y, [&](int j) {
          if (static_cast<std::size_t>(j) > i) near_.push_back(j);
        });
        std::sort(near_.begin(), near_.end());
        for (int j : near_) consider(i, static_cast<std::size_t>(j));
      } else {
        for (std::size_t j = i + 1; j < n; ++j) consider(i, j);
      }
      const Vec2 p(poses[i].x, poses[i].y);
      const auto a = static_cast<std::uint32_t>(i);
      if (p.squaredNorm() >= rim2) {
        for (std::size_t w = 0; w < arena_walls_; ++w)
          if (p.dot(arena_.normal(w)) - inner_[w] > -reach_)
            wall_pairs_.push_back({a, static_cast<std::uint32_t>(w)});
      }
      for (std::size_t w = arena_walls_; w < walls_.size(); ++w) {
        const Wall& wall = walls_[w];
        if (segment_distance(p, wall.a, wall.b) < r + wall.half_thickness + reach_)
          wall_pairs_.push_back({a, static_cast<std::uint32_t>(w)});
      }
    }
  }

  // The narrow phase: every overlapping pair of the broad phase's, sorted by (a, b).
  void find_contacts(std::span<const Pose> poses) {
    const double r = model_.radius;
    const double diameter2 = 4.0 * r * r;
    std::size_t k = 0;  // next wall pair
    auto walls_until = [&](std::uint32_t a) {  // the wall contacts of robots before a
      for (; k < wall_pairs_.size() && wall_pairs_[k].a < a; ++k) wall(wall_pairs_[k], poses);
    };
    for (const Pair& pr : pairs_) {
      walls_until(pr.a);
      const Vec2 d(poses[pr.b].x - poses[pr.a].x, poses[pr.b].y - poses[pr.a].y);
      const double d2 = d.squaredNorm();
      if (d2 >= diameter2) continue;
      const double dist = std::sqrt(d2);
      const Vec2 u = dist > 1e-12 ? Vec2(d / dist) : Vec2(1.0, 0.0);
      // The contact point halfway through the overlap.
      const double depth = 2.0 * r - dist;
      const Vec2 r1 = u * (r - 0.5 * depth);
      add_contact(pr.a, pr.b, u, r1, r1 - d, model_.planar_robot_friction);
    }
    walls_until(kWall);
  }

  void wall(const Pair& pr, std::span<const Pose> poses) {
    const double r = model_.radius;
    const Vec2 p(poses[pr.a].x, poses[pr.a].y);
    const std::size_t w = pr.b;
    Vec2 normal;
    double depth;
    if (w < arena_walls_) {
      normal = arena_.normal(w);
      depth = p.dot(normal) - inner_[w];
    } else {
      const Wall& wl = walls_[w];
      const Vec2 d = segment_closest(p, wl.a, wl.b) - p;
      const double dist = d.norm();
      normal = dist > 1e-12 ? Vec2(d / dist) : Vec2(p.normalized());
      depth = r + wl.half_thickness - dist;
    }
    if (depth <= 0.0) return;
    add_contact(pr.a, kWall + pr.b, normal, normal * (r - 0.5 * depth), Vec2(0, 0),
                model_.planar_wall_friction);
  }

  std::vector<Wall> walls_;
  std::size_t arena_walls_;  // walls_[0, arena_walls_) are the arena's
  double clear2_ = 0.0;      // squared distance from the centre within which no arena wall is near
  Arena arena_;              // the arena walls' normals and faces
  std::vector<double> inner_;  // per arena wall: the largest p . normal without overlap
  const Model& model_;
  double inv_mass_, inertia_;
  Grid grid_;
  std::vector<int> near_;
  std::vector<Pair> pairs_, wall_pairs_;  // the broad phase's
  double speed_bound_ = 0.0, reach_ = 0.0;
  std::vector<Body> body_;
  std::vector<SinCos> heading0_;
  std::vector<Wheels> actual_;  // wheel speeds under motor lag (Model::motor_lag > 0)
  std::vector<Contact> contacts_, previous_;
  std::vector<std::uint32_t> touching_;  // robots in some contact this substep
  bool warm_ = false;  // the first substep after a reset has nothing to warm-start from
};

}  // namespace

std::unique_ptr<Physics> make_planar_physics(const Mission& mission, const Model& model,
                                             int robots) {
  return std::make_unique<PlanarPhysics>(mission, model, robots);
}

std::unique_ptr<Physics> make_physics(const Mission& mission, const Model& model, int robots) {
  if (model.physics == PhysicsEngine::kBullet) return make_bullet_physics(mission, model, robots);
  return make_planar_physics(mission, model, robots);
}

}  // namespace automode::sim
