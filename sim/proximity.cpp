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
  std::array<double, 8> best;
  best.fill(range + 1.0);
  // Each ray is the radial segment from ring to ring + range along its fixed direction in
  // the robot's frame: a robot whose centre lies `along` ahead of the robot on that line
  // and `across` beside it is entered at along - sqrt(r^2 - across^2) - ring.
  for (const Neighbour& nb : close) {
    const double fx = nb.dx * c + nb.dy * s, fy = nb.dy * c - nb.dx * s;  // robot frame
    for (std::size_t k = 0; k < 8; ++k) {
      const Vec2& rd = model_.prox_ray_dirs[k];
      const double along = fx * rd.x() + fy * rd.y();
      const double across = fy * rd.x() - fx * rd.y();
      const double h2 = r2 - across * across;
      if (h2 <= 0.0) continue;
      const double h = std::sqrt(h2);
      // A ray sees a body only where it enters it (docs/model.md, "Sensors"): not a robot
      // it starts inside of, nor one wholly behind its start.
      if (along - h < ring) continue;
      best[k] = std::min(best[k], along - h - ring);
    }
  }
  for (int wi : walls_) {
    const auto w = static_cast<std::size_t>(wi);
    if (w < static_cast<std::size_t>(arena_.sides())) {
      // An arena wall in the robot's frame: the ray along unit u leaves through the face at
      // t = gap / (u . n) - ring, with gap the centre's distance to the face.
      const Vec2& n = arena_.normal(w);
      const double nx = n.x() * c + n.y() * s, ny = n.y() * c - n.x() * s;
      const double gap = arena_.inner_face(w) - p.dot(n);
      for (std::size_t k = 0; k < 8; ++k) {
        const Vec2& rd = model_.prox_ray_dirs[k];
        const double dn = rd.x() * nx + rd.y() * ny;
        if (dn <= 0.0) continue;
        const double t = gap / dn - ring;
        if (t < 0.0) continue;  // the ray starts inside the wall: it does not see it
        best[k] = std::min(best[k], t);
      }
      continue;
    }
    for (std::size_t k = 0; k < 8; ++k) {
      const Vec2& rd = model_.prox_ray_dirs[k];
      const Vec2 dir(c * rd.x() - s * rd.y(), s * rd.x() + c * rd.y());
      const Wall& wall = arena_.walls()[w];
      const Vec2 start = p + ring * dir;
      if (segment_distance(start, wall.a, wall.b) < wall.half_thickness) continue;  // inside
      const auto t = ray_capsule(start, dir, wall);
      if (t && *t < best[k]) best[k] = *t;
    }
  }
  const auto& k2 = model_.prox_response;
  for (std::size_t k = 0; k < 8; ++k) {
    const double d = best[k];
    if (d <= range) out[k] = std::clamp(k2[0] * d * d + k2[1] * d + k2[2], 0.0, 1.0);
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
