#pragma once
// The proximity sensor (docs/model.md, "Sensors"): 8 rays from a ring around the robot
// that hit other robots and walls; a hit at distance d reads c2 d^2 + c1 d + c0 clamped to
// [0, 1], no hit reads 0. Reading k is reported at Model::sensor_angles[k].
#include <array>
#include <span>
#include <vector>

#include "sim/arena.hpp"
#include "sim/model.hpp"
#include "sim/neighbours.hpp"
#include "sim/perturbation.hpp"
#include "sim/noise.hpp"

namespace automode::sim {

class ProximitySensor {
 public:
  ProximitySensor(const Model& model, const Arena& arena, bool mapped)
      : model_(model), arena_(arena), mapped_(mapped) {
    walls_.reserve(16);
  }

  // The noiseless readings of a robot at p heading (c, s) = (cos, sin), against the robots
  // in `close` (relative positions) and the walls.
  void raw(const Vec2& p, double c, double s, std::span<const Neighbour> close,
           std::array<double, 8>& out);
  // What the robot reads: the raw value through its distortion map (if the model has one),
  // plus the noise (drawn from `noise` unless it is null), times its gain plus its offset,
  // clamped to [0, 1].
  void read(const Vec2& p, double c, double s, std::span<const Neighbour> close, const NoiseStream* noise,
            const Perturbation& pt, std::array<double, 8>& out);

 private:
  const Model& model_;
  const Arena& arena_;
  bool mapped_;
  std::vector<int> walls_;  // scratch: walls in reach
};

}  // namespace automode::sim
