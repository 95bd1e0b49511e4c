#pragma once
// The light sensor (docs/model.md, "Sensors"): each light with a positive intensity that no
// robot or wall shadows adds exp(-decay d) (d = distance / intensity, 0 beyond the
// cutoff), spread over the sensors within 90 degrees of its bearing.
#include <array>
#include <span>

#include "sim/arena.hpp"
#include "sim/mission.hpp"
#include "sim/model.hpp"
#include "sim/neighbours.hpp"
#include "sim/perturbation.hpp"
#include "sim/noise.hpp"

namespace automode::sim {

class LightSensor {
 public:
  LightSensor(const Mission& mission, const Model& model, const Arena& arena)
      : mission_(mission), model_(model), arena_(arena) {}

  // The noiseless (unclamped) readings of robot i at poses[i], with `near` its neighbours
  // within neighbour reach `reach` (farther robots are tested from `poses` when a shadow
  // can reach that far).
  void raw(int i, std::span<const Pose> poses, std::span<const Neighbour> near, double reach,
           std::array<double, 8>& out) const;
  // What the robot reads: raw plus the noise (drawn from `noise` unless it is null), times
  // its gain plus its offset, clamped to [0, 1].
  void read(int i, std::span<const Pose> poses, std::span<const Neighbour> near, double reach,
            const NoiseStream* noise, const Perturbation& pt, std::array<double, 8>& out) const;

 private:
  bool blocked(int i, std::span<const Pose> poses, std::span<const Neighbour> near,
               double reach, const Eigen::Vector3d& light) const;

  const Mission& mission_;
  const Model& model_;
  const Arena& arena_;
};

}  // namespace automode::sim
