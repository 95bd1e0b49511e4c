#include "sim/ground.hpp"

#include <algorithm>

namespace automode::sim {

GroundSensor::GroundSensor(const Mission& mission, const Model& model)
    : model_(model), floor_grey_(mission.floor_grey) {
  for (auto it = mission.patches.rbegin(); it != mission.patches.rend(); ++it) {
    Patch p{Patch::Kind::kPolygon, 0, 0, 0, 0, nullptr, it->grey};
    if (const auto* c = std::get_if<Circle>(&it->shape)) {
      p.kind = Patch::Kind::kCircle;
      p.ax = c->centre.x(), p.ay = c->centre.y(), p.bx = c->radius * c->radius;
    } else if (const auto* h = std::get_if<HalfPlane>(&it->shape)) {
      p.kind = Patch::Kind::kHalfPlane;
      p.ax = h->point.x(), p.ay = h->point.y(), p.bx = h->normal.x(), p.by = h->normal.y();
    } else {
      p.polygon = &std::get<Polygon>(it->shape);
    }
    patches_.push_back(p);
  }
}

double GroundSensor::floor_at(double x, double y) const {
  for (const Patch& p : patches_) {
    bool in = false;
    switch (p.kind) {
      case Patch::Kind::kCircle:
        in = (x - p.ax) * (x - p.ax) + (y - p.ay) * (y - p.ay) <= p.bx;
        break;
      case Patch::Kind::kHalfPlane:
        in = (x - p.ax) * p.bx + (y - p.ay) * p.by >= 0.0;
        break;
      case Patch::Kind::kPolygon:
        in = p.polygon->contains(Vec2(x, y));
        break;
    }
    if (in) return p.grey;
  }
  return floor_grey_;
}

void GroundSensor::read(const Vec2& p, double c, double s, const NoiseStream* noise,
                        const Perturbation& pt, std::array<double, 3>& out) const {
  std::array<double, 3> u{};
  if (noise != nullptr) noise->fill_uniform(-model_.ground_noise, model_.ground_noise, u.data(), 3);
  for (std::size_t k = 0; k < 3; ++k) {
    const Vec2& o = model_.ground_offsets[k];
    const double v = floor_at(p.x() + c * o.x() - s * o.y(), p.y() + s * o.x() + c * o.y());
    out[k] = std::clamp(pt.ground_gain[k] * (v + u[k]) + pt.ground_offset[k], 0.0, 1.0);
  }
}

}  // namespace automode::sim
