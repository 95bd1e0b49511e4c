#include "sim/light.hpp"

#include <algorithm>
#include <cmath>

namespace automode::sim {

bool LightSensor::blocked(int i, std::span<const Pose> poses, std::span<const Neighbour> near,
                          double reach, const Eigen::Vector3d& light) const {
  const Pose& pi = poses[static_cast<std::size_t>(i)];
  const Vec2 p(pi.x, pi.y);
  const Vec2 d = light.head<2>() - p;  // segment p + t d, t in [0, 1], height t * light.z
  const double lz = light.z();
  const double horizontal = d.norm();
  // A body of height h blocks when the segment enters its footprint below h.
  auto blocks = [&](std::optional<double> t, double h) { return t && *t <= 1.0 && *t * lz < h; };
  // Only bodies within this horizontal distance can be entered low enough.
  auto reach_for = [&](double h) { return lz > h ? horizontal * h / lz : horizontal; };
  const double robot_reach = reach_for(model_.height) + model_.radius;
  auto test_robot = [&](const Vec2& c) {
    return (c - p).squaredNorm() <= robot_reach * robot_reach &&
           blocks(ray_circle(p, d, c, model_.radius), model_.height);
  };
  if (robot_reach < reach) {
    // The centres from the poses, as the full scan takes them, so both paths agree bit for bit.
    for (const Neighbour& nb : near) {
      const Pose& q = poses[static_cast<std::size_t>(nb.id)];
      if (test_robot(Vec2(q.x, q.y))) return true;
    }
  } else {
    for (std::size_t j = 0; j < poses.size(); ++j) {
      if (static_cast<int>(j) != i && test_robot(Vec2(poses[j].x, poses[j].y))) return true;
    }
  }
  const double wall_reach = reach_for(mission_.wall_height);
  const auto& walls = arena_.walls();
  for (std::size_t w = arena_.first_wall_near(p, wall_reach); w < walls.size(); ++w) {
    if (w < static_cast<std::size_t>(arena_.sides())) {
      if (arena_.arena_wall_beyond(p, w, wall_reach)) continue;
      if (blocks(arena_.exit(p, d, w), walls[w].height)) return true;
    } else if (blocks(ray_capsule(p, d, walls[w]), walls[w].height)) {
      return true;
    }
  }
  return false;
}

void LightSensor::raw(int i, std::span<const Pose> poses, std::span<const Neighbour> near,
                      double reach, std::array<double, 8>& out) const {
  out.fill(0.0);
  const Pose& pi = poses[static_cast<std::size_t>(i)];
  for (const Light& light : mission_.lights) {
    if (!(light.intensity > 0.0)) continue;
    if (blocked(i, poses, near, reach, light.position)) continue;
    const Eigen::Vector3d rel = light.position - Eigen::Vector3d(pi.x, pi.y, 0.0);
    const double d = rel.norm() / light.intensity;
    if (d > model_.light_cutoff) continue;
    const double base = std::exp(-model_.light_decay * d);
    const double phi = wrap_signed(std::atan2(rel.y(), rel.x()) - pi.theta);
    for (std::size_t k = 0; k < 8; ++k) {
      const double diff = std::abs(wrap_signed(phi - model_.sensor_angles[k]));
      if (diff < kPi / 2.0) out[k] += base * (1.0 - 2.0 * diff / kPi);
    }
  }
}

void LightSensor::read(int i, std::span<const Pose> poses, std::span<const Neighbour> near,
                       double reach, const NoiseStream* noise, const Perturbation& pt,
                       std::array<double, 8>& out) const {
  raw(i, poses, near, reach, out);
  std::array<double, 8> u{};
  if (noise != nullptr) noise->fill_uniform(-model_.light_noise, model_.light_noise, u.data(), 8);
  for (std::size_t k = 0; k < 8; ++k)
    out[k] = std::clamp(pt.light_gain[k] * (out[k] + u[k]) + pt.light_offset[k], 0.0, 1.0);
}

}  // namespace automode::sim
