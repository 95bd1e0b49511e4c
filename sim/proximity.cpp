#include "sim/proximity.hpp"

#include <algorithm>
#include <cmath>

namespace automode::sim {

void ProximitySensor::raw(const Vec2& p, double c, double s, std::span<const Neighbour> close,
                          std::array<double, 8>& out) {
  out.fill(0.0);
  walls_.clear();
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
  // Most steps nothing is in reach: every ray reads 0.
  if (close.empty() && walls_.empty()) return;
  const double range = model_.prox_range, ring = model_.prox_ring_radius;
  const double r2 = model_.radius * model_.radius;
  const auto& k2 = model_.prox_response;
  for (std::size_t k = 0; k < 8; ++k) {
    const Vec2& rd = model_.prox_ray_dirs[k];
    const double ux = c * rd.x() - s * rd.y(), uy = s * rd.x() + c * rd.y();
    double best = range + 1.0;
    // Robots, relative to this robot's centre: the ray starts at ring * u, unit direction u.
    for (const Neighbour& nb : close) {
      const double ox = ring * ux - nb.dx, oy = ring * uy - nb.dy;
      const double cc = ox * ox + oy * oy - r2;
      const double b = ox * ux + oy * uy;
      if (cc <= 0.0) {
        best = 0.0;  // the ray starts inside the other robot
        break;
      }
      if (b >= 0.0) continue;  // pointing away
      const double disc = b * b - cc;
      if (disc < 0.0) continue;
      const double t = -b - std::sqrt(disc);
      if (t < best) best = t;
    }
    if (!walls_.empty()) {
      const Vec2 dir(ux, uy);
      const Vec2 origin = p + ring * dir;
      for (int w : walls_) {
        const auto t = arena_.ray(origin, dir, static_cast<std::size_t>(w));
        if (t && *t < best) best = *t;
      }
    }
    if (best <= range) out[k] = std::clamp(k2[0] * best * best + k2[1] * best + k2[2], 0.0, 1.0);
  }
}

void ProximitySensor::read(const Vec2& p, double c, double s, std::span<const Neighbour> close,
                           const NoiseStream* noise, const Perturbation& pt,
                           std::array<double, 8>& out) {
  raw(p, c, s, close, out);
  std::array<double, 8> u{};
  if (noise != nullptr) noise->fill_uniform(-model_.prox_noise, model_.prox_noise, u.data(), 8);
  for (std::size_t k = 0; k < 8; ++k) {
    double v = out[k];
    // The map distorts the sensor's response, so it comes before the noise.
    if (mapped_) v = distort(v, pt.proximity_map[k], 1.0);
    out[k] = std::clamp(pt.proximity_gain[k] * (v + u[k]) + pt.proximity_offset[k], 0.0, 1.0);
  }
}

}  // namespace automode::sim
