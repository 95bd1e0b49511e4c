#include "sim/ground.hpp"

#include <algorithm>
#include <cmath>

namespace automode::sim {

GroundSensor::GroundSensor(const Mission& mission, const Model& model)
    : model_(model), floor_grey_(mission.floor_grey) {
  for (auto it = mission.patches.rbegin(); it != mission.patches.rend(); ++it) {
    Patch p{Patch::Kind::kPolygon, 0, 0, 0, 0, nullptr, it->grey};
    if (const auto* c = std::get_if<Circle>(&it->shape)) {
      p.kind = Patch::Kind::kCircle;
      p.ax = c->centre.x(), p.ay = c->centre.y(), p.bx = c->radius * c->radius, p.by = c->radius;
    } else if (const auto* h = std::get_if<HalfPlane>(&it->shape)) {
      p.kind = Patch::Kind::kHalfPlane;
      p.ax = h->point.x(), p.ay = h->point.y(), p.bx = h->normal.x(), p.by = h->normal.y();
    } else {
      p.polygon = &std::get<Polygon>(it->shape);
    }
    patches_.push_back(p);
  }
  // Every sensor lies within this distance of the robot's centre (with room for rounding).
  for (const Vec2& o : model.ground_offsets) margin_ = std::max(margin_, o.norm());
  margin_ = margin_ * (1.0 + 1e-9) + 1e-12;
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

// Whether every point within margin_ of (x, y) has the same floor; if so, its grey.
bool GroundSensor::uniform_around(double x, double y, double& grey) const {
  const double m = margin_;
  for (const Patch& p : patches_) {
    switch (p.kind) {
      case Patch::Kind::kCircle: {
        const double d2 = (x - p.ax) * (x - p.ax) + (y - p.ay) * (y - p.ay);
        const double r = p.by;
        if (d2 > (r + m) * (r + m)) continue;  // wholly outside
        if (r > m && d2 < (r - m) * (r - m)) {
          grey = p.grey;  // wholly inside
          return true;
        }
        return false;
      }
      case Patch::Kind::kHalfPlane: {
        const double s = (x - p.ax) * p.bx + (y - p.ay) * p.by;
        if (s < -m) continue;
        if (s > m) {
          grey = p.grey;
          return true;
        }
        return false;
      }
      case Patch::Kind::kPolygon:
        return false;
    }
  }
  grey = floor_grey_;
  return true;
}

void GroundSensor::read(const Vec2& p, double c, double s, const NoiseStream* noise,
                        const Perturbation& pt, std::array<double, 3>& out) const {
  std::array<double, 3> u{};
  if (noise != nullptr) noise->fill_uniform(-model_.ground_noise, model_.ground_noise, u.data(), 3);
  // Most of the time all three sensors stand on one patch: one lookup for the robot.
  double same = 0.0;
  const bool uniform = uniform_around(p.x(), p.y(), same);
  for (std::size_t k = 0; k < 3; ++k) {
    const Vec2& o = model_.ground_offsets[k];
    const double v =
        uniform ? same : floor_at(p.x() + c * o.x() - s * o.y(), p.y() + s * o.x() + c * o.y());
    out[k] = std::clamp(pt.ground_gain[k] * (v + u[k]) + pt.ground_offset[k], 0.0, 1.0);
  }
}

}  // namespace automode::sim
