#include "sim/proximity.hpp"

#include <algorithm>

namespace automode::sim {

ProximitySensor::ProximitySensor(const Model& model, const Arena& arena, bool mapped)
    : model_(model), arena_(arena), mapped_(mapped) {
  centres_.reserve(64);
  walls_.reserve(16);
}

double ProximitySensor::ray(const Vec2& origin, const Vec2& dir) const {
  const double range = model_.prox_range;
  double best = range + 1.0;
  for (const Vec2& c : centres_) {
    if (auto t = ray_circle(origin, dir, c, model_.radius); t && *t < best) best = *t;
  }
  for (int w : walls_) {
    const auto t = arena_.ray(origin, dir, static_cast<std::size_t>(w));
    if (t && *t < best) best = *t;
  }
  if (best > range) return 0.0;
  const auto& k = model_.prox_response;
  return std::clamp(k[0] * best * best + k[1] * best + k[2], 0.0, 1.0);
}

void ProximitySensor::raw(const Vec2& p, double c, double s, std::span<const Neighbour> close,
                          std::array<double, 8>& out) {
  centres_.clear();
  walls_.clear();
  for (const Neighbour& nb : close) centres_.emplace_back(p.x() + nb.dx, p.y() + nb.dy);
  const double wall_reach = model_.prox_ring_radius + model_.prox_range;
  const auto& walls = arena_.walls();
  for (std::size_t w = arena_.first_wall_near(p, wall_reach); w < walls.size(); ++w) {
    if (w < static_cast<std::size_t>(arena_.sides())) {
      if (arena_.arena_wall_beyond(p, w, wall_reach)) continue;
    } else if (segment_distance(p, walls[w].a, walls[w].b) >
               wall_reach + walls[w].half_thickness) {
      continue;
    }
    walls_.push_back(static_cast<int>(w));
  }
  for (std::size_t k = 0; k < 8; ++k) {
    const Vec2& rd = model_.prox_ray_dirs[k];
    const Vec2 dir(c * rd.x() - s * rd.y(), s * rd.x() + c * rd.y());
    out[k] = ray(p + model_.prox_ring_radius * dir, dir);
  }
}

void ProximitySensor::read(const Vec2& p, double c, double s, std::span<const Neighbour> close,
                           const NoiseStream* noise, const Perturbation& pt, std::array<double, 8>& out) {
  raw(p, c, s, close, out);
  const double half_width = model_.prox_noise;
  for (std::size_t k = 0; k < 8; ++k) {
    double v = out[k];
    // The map distorts the sensor's response, so it comes before the noise.
    if (mapped_) v = distort(v, pt.proximity_map[k], 1.0);
    if (noise != nullptr) v += noise->uniform(k, -half_width, half_width);
    out[k] = std::clamp(pt.proximity_gain[k] * v + pt.proximity_offset[k], 0.0, 1.0);
  }
}

}  // namespace automode::sim
