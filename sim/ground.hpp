#pragma once
// The ground sensor (docs/model.md, "Sensors"): 3 sensors at robot-frame offsets read the
// grey level of the floor under them (black 0, gray 0.498, white 1).
#include <array>
#include <vector>

#include "sim/mission.hpp"
#include "sim/model.hpp"
#include "sim/noise.hpp"
#include "sim/perturbation.hpp"

namespace automode::sim {

class GroundSensor {
 public:
  GroundSensor(const Mission& mission, const Model& model);

  // What a robot at p heading (c, s) = (cos, sin) reads: the floor's grey level under each
  // sensor plus the noise (drawn from `noise` unless it is null), times its gain plus its
  // offset, clamped to [0, 1].
  void read(const Vec2& p, double c, double s, const NoiseStream* noise, const Perturbation& pt,
            std::array<double, 3>& out) const;

  // Mission::floor_at, through the flat copy of the patches.
  double floor_at(double x, double y) const;

 private:
  // A floor patch without the variant: circles and half-planes inline, polygons by pointer.
  struct Patch {
    enum class Kind { kCircle, kHalfPlane, kPolygon } kind;
    double ax, ay, bx, by;  // circle: centre, r^2, r; half-plane: point, normal
    const Polygon* polygon;
    double grey;
  };

  bool uniform_around(double x, double y, double& grey) const;

  const Model& model_;
  double margin_ = 0.0;
  std::vector<Patch> patches_;  // the last patch (which wins) first
  double floor_grey_;
};

}  // namespace automode::sim
