#pragma once
// The ground sensor (docs/model.md, "Ground"): 3 sensors at robot-frame offsets read the
// grey level of the floor under them (black 0, gray 0.498, white 1).
#include <array>

#include "sim/mission.hpp"
#include "sim/model.hpp"
#include "sim/perturbation.hpp"
#include "sim/noise.hpp"

namespace automode::sim {

class GroundSensor {
 public:
  GroundSensor(const Mission& mission, const Model& model) : mission_(mission), model_(model) {}

  // What a robot at p heading (c, s) = (cos, sin) reads: the floor's grey level under each
  // sensor plus the noise (drawn from `noise` unless it is null), times its gain plus its
  // offset, clamped to [0, 1].
  void read(const Vec2& p, double c, double s, const NoiseStream* noise, const Perturbation& pt,
            std::array<double, 3>& out) const;

 private:
  const Mission& mission_;
  const Model& model_;
};

}  // namespace automode::sim
