#include "sim/ground.hpp"

#include <algorithm>

namespace automode::sim {

void GroundSensor::read(const Vec2& p, double c, double s, const NoiseStream* noise, const Perturbation& pt,
                        std::array<double, 3>& out) const {
  const double half_width = model_.ground_noise;
  for (std::size_t k = 0; k < 3; ++k) {
    const Vec2& o = model_.ground_offsets[k];
    double v = mission_.floor_at(Vec2(p.x() + c * o.x() - s * o.y(), p.y() + s * o.x() + c * o.y()));
    if (noise != nullptr) v += noise->uniform(k, -half_width, half_width);
    out[k] = std::clamp(pt.ground_gain[k] * v + pt.ground_offset[k], 0.0, 1.0);
  }
}

}  // namespace automode::sim
