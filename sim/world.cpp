#include "sim/world.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "sim/error.hpp"

namespace automode::sim {

namespace {

using Clock = std::chrono::steady_clock;

// Accumulates the time of a scope into `slot` when profiling is on.
class Section {
 public:
  Section(bool on, std::chrono::nanoseconds& slot) : on_(on), slot_(slot) {
    if (on_) start_ = Clock::now();
  }
  ~Section() {
    if (on_) slot_ += Clock::now() - start_;
  }

 private:
  bool on_;
  std::chrono::nanoseconds& slot_;
  Clock::time_point start_;
};

double clamp01(double v) { return std::clamp(v, 0.0, 1.0); }

constexpr int kBruteForceRobots = 48;

}  // namespace

World::World(const Mission& mission, const Model& model, std::uint32_t seed, Noise noise)
    : mission_(mission),
      model_(model),
      seed_(seed),
      noise_(noise),
      medium_rng_(Rng::for_stream(seed, StreamKind::kMedium)) {
  const int n = mission.robot_count;
  steps_total_ = static_cast<int>(std::llround(mission.duration / model.control_step));
  poses_.resize(static_cast<std::size_t>(n));
  wheels_.assign(static_cast<std::size_t>(n), Wheels{});
  inbox_.resize(static_cast<std::size_t>(n));
  for (auto& box : inbox_) box.reserve(16);
  near_centres_.reserve(64);
  neighbours_.resize(static_cast<std::size_t>(n));
  for (auto& list : neighbours_) list.reserve(32);
  close_.resize(static_cast<std::size_t>(n));
  for (auto& list : close_) list.reserve(8);
  near_walls_.reserve(16);
  carrying_.assign(static_cast<std::size_t>(n), 0);
  robot_rng_.reserve(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) robot_rng_.push_back(Rng::for_stream(seed, StreamKind::kRobot, i));

  // Fixed perturbations: each robot from its own stream, so they never shift another
  // stream's draws (and the reference model draws none).
  perturbed_ = switches_of(model.perturbation);
  perturbations_.assign(static_cast<std::size_t>(n), Perturbation{});
  if (perturbed_.any()) {
    for (int i = 0; i < n; ++i) {
      Rng rng = Rng::for_stream(seed, StreamKind::kPerturbation, i);
      perturbations_[static_cast<std::size_t>(i)] = draw_perturbation(model.perturbation, rng);
    }
  }
  sensors_perturbed_ = perturbed_.ground_affine || perturbed_.light_affine ||
                       perturbed_.proximity_affine || perturbed_.proximity_map;
  wheels_perturbed_ = perturbed_.wheel_map || perturbed_.wheel_gain;
  rab_perturbed_ = perturbed_.rab_range_map || perturbed_.rab_range_gain ||
                   perturbed_.rab_bearing_offset || model.rab_bearing_noise > 0.0 ||
                   model.rab_position_noise > 0.0 || model.rab_range_noise.enabled;

  double extent = 0.0;
  for (const Wall& w : mission.walls) extent = std::max({extent, w.a.norm(), w.b.norm()});
  // One cell covers the range-and-bearing range, so the 3 x 3 cells around a robot hold
  // every robot it can hear, see or touch.
  const double reach = std::max(model.rab_range, model.prox_ring_radius + model.prox_range) +
                       2.0 * model.radius;
  grid_.configure(extent + model.radius, reach, n);
  neighbour_reach_ = reach;

  apothem_ = mission.arena_apothem();
  for (int k = 0; k < mission.arena_sides; ++k) {
    const Wall& w = mission.walls[static_cast<std::size_t>(k)];
    wall_normals_.push_back((0.5 * (w.a + w.b)).normalized());
  }

  Rng placement = Rng::for_stream(seed, StreamKind::kPlacement);
  place_robots(placement);
  physics_ = make_physics(mission, model, n);
  physics_->reset(poses_);
  refresh_neighbours();
}

World::~World() = default;

void World::place_robots(Rng& rng) {
  const double r = model_.radius;
  const double big_r = mission_.placement_radius;
  const int n = robot_count();
  for (int i = 0; i < n; ++i) {
    bool placed = false;
    for (int attempt = 0; attempt < mission_.placement_tries && !placed; ++attempt) {
      // Uniform over the disc (as the reference loop functions draw it).
      double a = rng.uniform(), b = rng.uniform();
      if (b < a) std::swap(a, b);
      const double angle = b > 0.0 ? 2.0 * kPi * a / b : 0.0;
      const Pose p{b * big_r * std::cos(angle), b * big_r * std::sin(angle),
                   wrap_signed(2.0 * kPi * rng.uniform())};
      const Vec2 c(p.x, p.y);
      bool ok = true;
      for (const Wall& w : mission_.walls) {
        if (segment_distance(c, w.a, w.b) < r + w.half_thickness) {
          ok = false;
          break;
        }
      }
      for (int j = 0; j < i && ok; ++j) {
        const double dx = poses_[j].x - p.x, dy = poses_[j].y - p.y;
        if (dx * dx + dy * dy < 4.0 * r * r) ok = false;
      }
      if (ok) {
        poses_[static_cast<std::size_t>(i)] = p;
        placed = true;
      }
    }
    if (!placed) {
      throw Error(mission_.source + ": robots.placement: cannot place robot " +
                  std::to_string(i + 1) + " of " + std::to_string(n) + " without overlap in " +
                  std::to_string(mission_.placement_tries) + " tries");
    }
  }
}

void World::set_poses(const std::vector<Pose>& poses) {
  if (poses.size() != poses_.size())
    throw std::invalid_argument("World::set_poses: " + std::to_string(poses.size()) +
                                " poses for " + std::to_string(poses_.size()) + " robots");
  poses_ = poses;
  physics_->reset(poses_);
  refresh_neighbours();
}

void World::set_controllers(const ControllerFactory& factory) {
  controllers_.clear();
  for (int i = 0; i < robot_count(); ++i) {
    controllers_.push_back(factory(i, model_));
    controllers_.back()->reset(robot_rng_[static_cast<std::size_t>(i)]);
  }
}

void World::command(int i, Wheels w) {
  if (wheels_perturbed_) {
    const Perturbation& pt = perturbations_[static_cast<std::size_t>(i)];
    if (perturbed_.wheel_map) {
      w.left = distort(w.left, pt.wheel_map[0], model_.max_wheel_speed);
      w.right = distort(w.right, pt.wheel_map[1], model_.max_wheel_speed);
    }
    if (perturbed_.wheel_gain) {
      w.left *= pt.wheel_gain[0];
      w.right *= pt.wheel_gain[1];
    }
  }
  if (noise_.wheels && model_.wheel_noise > 0.0) {
    Rng& rng = robot_rng_[static_cast<std::size_t>(i)];
    w.left *= 1.0 + rng.normal(0.0, model_.wheel_noise);
    w.right *= 1.0 + rng.normal(0.0, model_.wheel_noise);
  }
  wheels_[static_cast<std::size_t>(i)] = w;
}

void World::physics_step() {
  Section s(profiling_, profile_.physics);
  physics_->step(wheels_, poses_);
  refresh_neighbours();
}

void World::refresh_neighbours() {
  for (auto& list : neighbours_) list.clear();
  for (auto& list : close_) list.clear();
  const double reach2 = neighbour_reach_ * neighbour_reach_;
  const double close_reach = model_.prox_ring_radius + model_.prox_range + model_.radius;
  const double close2 = close_reach * close_reach;
  auto pair = [&](int i, int j) {
    const Pose& pi = poses_[static_cast<std::size_t>(i)];
    const Pose& pj = poses_[static_cast<std::size_t>(j)];
    const double dx = pj.x - pi.x, dy = pj.y - pi.y;
    const double d2 = dx * dx + dy * dy;
    if (d2 >= reach2) return;
    neighbours_[static_cast<std::size_t>(i)].push_back({j, dx, dy, d2});
    neighbours_[static_cast<std::size_t>(j)].push_back({i, -dx, -dy, d2});
    if (d2 <= close2) {
      close_[static_cast<std::size_t>(i)].push_back({j, dx, dy, d2});
      close_[static_cast<std::size_t>(j)].push_back({i, -dx, -dy, d2});
    }
  };
  const int n = robot_count();
  if (n <= kBruteForceRobots) {  // all pairs beat the grid's bookkeeping for a few robots
    for (int i = 0; i < n; ++i)
      for (int j = i + 1; j < n; ++j) pair(i, j);
    return;
  }
  grid_.build(poses_);
  for (int i = 0; i < n; ++i) {
    const Pose& pi = poses_[static_cast<std::size_t>(i)];
    grid_.for_each_near(pi.x, pi.y, [&](int j) {
      if (j > i) pair(i, j);
    });
  }
}

void World::route_messages() {
  Section s(profiling_, profile_.sensors);
  // The reference's loop carries no test of the pseudo-reality features.
  if (rab_perturbed_ || perturbed_.rab_loss_offset || !model_.rab_loss_by_distance.empty()) {
    route<true>();
  } else {
    route<false>();
  }
}

template <bool kPerturbed>
void World::route() {
  const double range2 = model_.rab_range * model_.rab_range;
  const double r2 = model_.radius * model_.radius;
  const bool by_distance = kPerturbed && !model_.rab_loss_by_distance.empty();
  const bool reference_lossy = noise_.rab_loss && model_.rab_loss > 0.0;
  for (int i = 0; i < robot_count(); ++i) {
    auto& box = inbox_[static_cast<std::size_t>(i)];
    box.clear();
    const Pose& pi = poses_[static_cast<std::size_t>(i)];
    const auto& near = neighbours_[static_cast<std::size_t>(i)];
    double loss = model_.rab_loss;
    bool lossy = reference_lossy;
    if constexpr (kPerturbed) {
      if (perturbed_.rab_loss_offset)
        loss = clamp01(loss + perturbations_[static_cast<std::size_t>(i)].rab_loss_offset);
      lossy = noise_.rab_loss && (loss > 0.0 || by_distance);
    }
    for (const Neighbour& nb : near) {
      if (nb.d2 >= range2) continue;
      // Loss is independent of line of sight: draw it first and skip the geometry of the
      // messages that are lost anyway.
      if constexpr (kPerturbed) {
        if (lossy &&
            medium_rng_.bernoulli(by_distance ? loss_probability(i, std::sqrt(nb.d2)) : loss))
          continue;
      } else {
        if (lossy && medium_rng_.bernoulli(loss)) continue;
      }
      // Only robots closer than the sender can stand between it and the receiver.
      bool blocked = false;
      for (const Neighbour& k : near) {
        if (k.id == nb.id || k.d2 >= nb.d2) continue;
        // Does the disc of k cut the segment receiver -> sender?
        const double proj = k.dx * nb.dx + k.dy * nb.dy;
        if (proj <= 0.0) continue;  // behind the receiver: it would overlap it
        if (k.d2 - proj * proj / nb.d2 < r2) {
          blocked = true;
          break;
        }
      }
      if (!blocked && mission_.has_obstacles) {
        const Vec2 a(pi.x, pi.y), b(pi.x + nb.dx, pi.y + nb.dy);
        for (std::size_t w = static_cast<std::size_t>(mission_.arena_sides);
             w < mission_.walls.size() && !blocked; ++w) {
          auto t = ray_capsule(a, b - a, mission_.walls[w]);
          blocked = t && *t <= 1.0;
        }
      }
      if (blocked) continue;
      if constexpr (kPerturbed) {
        if (rab_perturbed_) {
          box.push_back(perturbed_message(i, nb));
          continue;
        }
      }
      box.push_back({nb.id, 100.0 * std::sqrt(nb.d2) - model_.rab_range_offset,
                     wrap_signed(std::atan2(nb.dy, nb.dx) - pi.theta)});
    }
  }
}

double World::loss_probability(int receiver, double distance) const {
  const auto& points = model_.rab_loss_by_distance;
  double p = points.back()[1];
  if (distance <= points.front()[0]) {
    p = points.front()[1];
  } else {
    for (std::size_t k = 1; k < points.size(); ++k) {
      if (distance < points[k][0]) {
        const auto& a = points[k - 1];
        const auto& b = points[k];
        p = a[1] + (b[1] - a[1]) * (distance - a[0]) / (b[0] - a[0]);
        break;
      }
    }
  }
  if (perturbed_.rab_loss_offset)
    p += perturbations_[static_cast<std::size_t>(receiver)].rab_loss_offset;
  return clamp01(p);
}

namespace {

// ARGoS's Interpolate (R§5.5): linear through the table's column `col`, the first and last
// segments extended beyond the ends.
double interpolate(const std::vector<std::array<double, 3>>& table, std::size_t col, double x) {
  std::size_t k = 1;
  while (k + 1 < table.size() && table[k][0] < x) ++k;
  const auto& a = table[k - 1];
  const auto& b = table[k];
  return a[col] + (b[col] - a[col]) * (x - a[0]) / (b[0] - a[0]);
}

}  // namespace

// The reference message, then in this order (each only when on): the sender's position
// jitter, the empirical range noise, the receiver's range map and range gain, its bearing
// offset and the bearing noise. Per-packet draws come from the medium's stream.
RabMessage World::perturbed_message(int i, const Neighbour& nb) {
  const Perturbation& pt = perturbations_[static_cast<std::size_t>(i)];
  double x = nb.dx, y = nb.dy, distance = 0.0;
  if (model_.rab_position_noise > 0.0) {
    const double length = medium_rng_.normal(0.0, model_.rab_position_noise);
    const double inclination = medium_rng_.uniform(0.0, kPi);
    const double azimuth = medium_rng_.uniform(0.0, 2.0 * kPi);
    x += length * std::sin(inclination) * std::cos(azimuth);
    y += length * std::sin(inclination) * std::sin(azimuth);
    const double z = length * std::cos(inclination);
    distance = std::sqrt(x * x + y * y + z * z);
  } else {
    distance = std::sqrt(nb.d2);
  }
  double range = 100.0 * distance - model_.rab_range_offset;
  if (model_.rab_range_noise.enabled) {
    const RangeNoiseModel& rn = model_.rab_range_noise;
    const double mu = interpolate(rn.table, 1, range);
    const double sigma = interpolate(rn.table, 2, range);
    const double power = std::exp(medium_rng_.normal(mu, sigma));
    range = std::max(std::exp(rn.a + rn.b * power), 0.0);
  }
  if (perturbed_.rab_range_map) range = distort(range, pt.rab_range_map, 100.0);
  if (perturbed_.rab_range_gain) range *= pt.rab_range_gain;
  double bearing = std::atan2(y, x) - poses_[static_cast<std::size_t>(i)].theta;
  if (perturbed_.rab_bearing_offset) bearing += pt.rab_bearing_offset;
  if (model_.rab_bearing_noise > 0.0) {
    double noise = 0.0;
    do {
      noise = medium_rng_.normal(0.0, model_.rab_bearing_noise);
    } while (std::abs(noise) > model_.rab_bearing_noise_limit);
    bearing += noise;
  }
  return {nb.id, range, wrap_signed(bearing)};
}

// The arena is a convex polygon and the robots are inside: a ray from inside leaves it
// through the nearest inner face it points at, so an arena wall is a half-plane test.
std::optional<double> World::arena_exit(const Vec2& origin, const Vec2& dir, int wall) const {
  const Vec2& n = wall_normals_[static_cast<std::size_t>(wall)];
  const double dn = dir.dot(n);
  if (dn <= 0.0) return std::nullopt;
  const double gap = apothem_ - mission_.walls[static_cast<std::size_t>(wall)].half_thickness -
                     origin.dot(n);
  return gap <= 0.0 ? 0.0 : gap / dn;
}

double World::proximity_ray(const Vec2& origin, const Vec2& dir) const {
  const double range = model_.prox_range;
  double best = range + 1.0;
  for (const Vec2& c : near_centres_) {
    if (auto t = ray_circle(origin, dir, c, model_.radius); t && *t < best) best = *t;
  }
  for (int w : near_walls_) {
    const auto t = w < mission_.arena_sides
                       ? arena_exit(origin, dir, w)
                       : ray_capsule(origin, dir, mission_.walls[static_cast<std::size_t>(w)]);
    if (t && *t < best) best = *t;
  }
  if (best > range) return 0.0;
  const auto& c = model_.prox_response;
  return clamp01(c[0] * best * best + c[1] * best + c[2]);
}

void World::gather_near(int i) {
  near_centres_.clear();
  near_walls_.clear();
  const Pose& pi = poses_[static_cast<std::size_t>(i)];
  const Vec2 p(pi.x, pi.y);
  for (const Neighbour& nb : close_[static_cast<std::size_t>(i)])
    near_centres_.emplace_back(pi.x + nb.dx, pi.y + nb.dy);
  const double wall_reach = model_.prox_ring_radius + model_.prox_range;
  // p . n <= |p| for every wall: far from the rim no arena wall can be in reach.
  const double rim = apothem_ - mission_.wall_thickness / 2.0 - wall_reach;
  const std::size_t first =
      rim > 0.0 && p.squaredNorm() < rim * rim ? static_cast<std::size_t>(mission_.arena_sides) : 0;
  for (std::size_t w = first; w < mission_.walls.size(); ++w) {
    const Wall& wall = mission_.walls[w];
    if (w < static_cast<std::size_t>(mission_.arena_sides)) {
      // Distance to the inner face's line.
      if (apothem_ - wall.half_thickness - p.dot(wall_normals_[w]) > wall_reach) continue;
    } else if (segment_distance(p, wall.a, wall.b) > wall_reach + wall.half_thickness) {
      continue;
    }
    near_walls_.push_back(static_cast<int>(w));
  }
}

bool World::light_blocked(int i, const Eigen::Vector3d& light) const {
  const Pose& pi = poses_[static_cast<std::size_t>(i)];
  const Vec2 p(pi.x, pi.y);
  const Vec2 d = light.head<2>() - p;  // segment p + t d, t in [0, 1], height t * light.z
  const double lz = light.z();
  const double horizontal = d.norm();
  // A body of height h blocks when the segment enters its footprint below h.
  auto blocks = [&](std::optional<double> t, double h) {
    return t && *t <= 1.0 && *t * lz < h;
  };
  // Only bodies within this horizontal distance can be entered low enough.
  auto reach_for = [&](double h) { return lz > h ? horizontal * h / lz : horizontal; };
  const double robot_reach = reach_for(model_.height) + model_.radius;
  auto test_robot = [&](const Vec2& c) {
    return (c - p).squaredNorm() <= robot_reach * robot_reach &&
           blocks(ray_circle(p, d, c, model_.radius), model_.height);
  };
  if (robot_reach < neighbour_reach_) {
    for (const Neighbour& nb : neighbours_[static_cast<std::size_t>(i)]) {
      if (test_robot(Vec2(pi.x + nb.dx, pi.y + nb.dy))) return true;
    }
  } else {
    for (int j = 0; j < robot_count(); ++j) {
      if (j != i && test_robot(Vec2(poses_[static_cast<std::size_t>(j)].x,
                                    poses_[static_cast<std::size_t>(j)].y)))
        return true;
    }
  }
  const double wall_reach = reach_for(mission_.wall_height);
  const double rim = apothem_ - mission_.wall_thickness / 2.0 - wall_reach;
  const std::size_t first =
      rim > 0.0 && p.squaredNorm() < rim * rim ? static_cast<std::size_t>(mission_.arena_sides) : 0;
  for (std::size_t w = first; w < mission_.walls.size(); ++w) {
    const Wall& wall = mission_.walls[w];
    if (w < static_cast<std::size_t>(mission_.arena_sides)) {
      if (apothem_ - wall.half_thickness - p.dot(wall_normals_[w]) > wall_reach) continue;
      if (blocks(arena_exit(p, d, static_cast<int>(w)), wall.height)) return true;
    } else if (blocks(ray_capsule(p, d, wall), wall.height)) {
      return true;
    }
  }
  return false;
}

void World::sense(int i, Readings& out) {
  Section s(profiling_, profile_.sensors);
  // The reference's loops carry no test of the pseudo-reality features.
  if (sensors_perturbed_) {
    sense_robot<true>(i, out);
  } else {
    sense_robot<false>(i, out);
  }
}

// Gains and offsets act on the noisy reading before clamping (SPEC §10): with kPerturbed,
// v = clamp(gain v + offset) where the reference has v = clamp(v).
template <bool kPerturbed>
void World::sense_robot(int i, Readings& out) {
  const Pose& pi = poses_[static_cast<std::size_t>(i)];
  Rng& rng = robot_rng_[static_cast<std::size_t>(i)];
  const Perturbation& pt = perturbations_[static_cast<std::size_t>(i)];
  const Vec2 p(pi.x, pi.y);
  const double c = std::cos(pi.theta), sn = std::sin(pi.theta);
  auto bias = [](bool on, double v, double gain, double offset) {
    return on ? gain * v + offset : v;
  };

  // Sensors update in ARGoS's alphabetical order (ground, light, proximity): only the
  // order of the noise draws depends on it.
  for (std::size_t k = 0; k < 3; ++k) {
    const Vec2& o = model_.ground_offsets[k];
    const Vec2 q(p.x() + c * o.x() - sn * o.y(), p.y() + sn * o.x() + c * o.y());
    double v = mission_.floor_at(q);
    if constexpr (kPerturbed) {
      if (noise_.ground && model_.ground_noise > 0.0)
        v += rng.uniform(-model_.ground_noise, model_.ground_noise);
      v = clamp01(bias(perturbed_.ground_affine, v, pt.ground_gain[k], pt.ground_offset[k]));
    } else {
      if (noise_.ground && model_.ground_noise > 0.0)
        v = clamp01(v + rng.uniform(-model_.ground_noise, model_.ground_noise));
    }
    out.ground[k] = v;
  }

  out.light.fill(0.0);
  for (const Light& light : mission_.lights) {
    if (!(light.intensity > 0.0)) continue;
    if (light_blocked(i, light.position)) continue;
    const Eigen::Vector3d rel = light.position - Eigen::Vector3d(p.x(), p.y(), 0.0);
    const double d = rel.norm() / light.intensity;
    if (d > model_.light_cutoff) continue;
    const double base = std::exp(-model_.light_decay * d);
    const double phi = wrap_signed(std::atan2(rel.y(), rel.x()) - pi.theta);
    for (std::size_t k = 0; k < 8; ++k) {
      const double diff = std::abs(wrap_signed(phi - model_.sensor_angles[k]));
      if (diff < kPi / 2.0) out.light[k] += base * (1.0 - 2.0 * diff / kPi);
    }
  }
  for (std::size_t k = 0; k < 8; ++k) {
    double& v = out.light[k];
    if (noise_.light && model_.light_noise > 0.0)
      v += rng.uniform(-model_.light_noise, model_.light_noise);
    if constexpr (kPerturbed)
      v = bias(perturbed_.light_affine, v, pt.light_gain[k], pt.light_offset[k]);
    v = clamp01(v);
  }

  gather_near(i);
  for (std::size_t k = 0; k < 8; ++k) {
    const Vec2& rd = model_.prox_ray_dirs[k];
    const Vec2 dir(c * rd.x() - sn * rd.y(), sn * rd.x() + c * rd.y());
    const Vec2 origin = p + model_.prox_ring_radius * dir;
    double v = proximity_ray(origin, dir);
    if constexpr (kPerturbed) {
      // The map distorts the sensor's response, so it comes before the noise.
      if (perturbed_.proximity_map) v = distort(v, pt.proximity_map[k], 1.0);
      if (noise_.proximity && model_.prox_noise > 0.0)
        v += rng.uniform(-model_.prox_noise, model_.prox_noise);
      v = clamp01(
          bias(perturbed_.proximity_affine, v, pt.proximity_gain[k], pt.proximity_offset[k]));
    } else {
      if (noise_.proximity && model_.prox_noise > 0.0)
        v = clamp01(v + rng.uniform(-model_.prox_noise, model_.prox_noise));
    }
    out.proximity[k] = v;
  }

  out.messages = inbox_[static_cast<std::size_t>(i)];
}

void World::update_objective() {
  if (const auto* fo = std::get_if<ForagingObjective>(&mission_.objective)) {
    for (std::size_t i = 0; i < poses_.size(); ++i) {
      const Vec2 p(poses_[i].x, poses_[i].y);
      bool in_source = false;
      for (const Circle& s : fo->sources) in_source = in_source || s.contains(p);
      if (in_source) {
        carrying_[i] = 1;
      } else if (fo->nest.contains(p)) {
        deliveries_ += carrying_[i];
        carrying_[i] = 0;
      }
    }
  }
}

double World::score() const {
  if (const auto* agg = std::get_if<AggregationObjective>(&mission_.objective)) {
    std::vector<int> counts(agg->spots.size(), 0);
    for (const Pose& pose : poses_) {
      const Vec2 p(pose.x, pose.y);
      for (std::size_t s = 0; s < agg->spots.size(); ++s) {
        if (agg->spots[s].contains(p)) {
          ++counts[s];
          break;
        }
      }
    }
    const int best = *std::max_element(counts.begin(), counts.end());
    return static_cast<double>(best) / static_cast<double>(robot_count());
  }
  return static_cast<double>(deliveries_);
}

void World::tick() {
  physics_step();
  route_messages();
  Readings readings;
  for (int i = 0; i < robot_count(); ++i) {
    sense(i, readings);
    Wheels w;
    {
      Section s(profiling_, profile_.controllers);
      w = controllers_[static_cast<std::size_t>(i)]->step(readings,
                                                         robot_rng_[static_cast<std::size_t>(i)]);
    }
    command(i, w);
  }
  {
    Section s(profiling_, profile_.other);
    update_objective();
  }
  ++step_;
}

void World::run_to_end() {
  while (step_ < steps_total_) tick();
}

RunResult run(const Mission& mission, const Model& model, const ControllerFactory& factory,
              std::uint32_t seed, const RunOptions& options) {
  World world(mission, model, seed, options.noise);
  world.enable_profile(options.profile);
  world.set_controllers(factory);
  RunResult result;
  if (options.trace) {
    result.trace.reserve(static_cast<std::size_t>(world.steps_total()) + 1);
    result.trace.push_back(world.poses());
  }
  while (world.steps_done() < world.steps_total()) {
    world.tick();
    if (options.trace) result.trace.push_back(world.poses());
  }
  result.score = world.score();
  result.profile = world.profile();
  return result;
}

}  // namespace automode::sim
