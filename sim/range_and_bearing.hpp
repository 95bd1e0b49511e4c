#pragma once
// The range-and-bearing medium (docs/model.md, "Sensors"): a robot hears another
// within Model::rab_range (centres) when no third robot or obstacle stands between them;
// each message is lost with the model's probability; range = 100 d - offset cm, the bearing
// a unit vector in the receiver's frame. Pseudo-reality models add loss by distance, per-robot
// loss offsets, position and bearing noise, the empirical range noise and per-robot range
// maps, gains and bearing offsets.
#include <span>
#include <vector>

#include "sim/mission.hpp"
#include "sim/model.hpp"
#include "sim/neighbours.hpp"
#include "sim/perturbation.hpp"
#include "sim/readings.hpp"
#include "sim/noise.hpp"

namespace automode::sim {

class RangeAndBearing {
 public:
  // `lossy`: draw the losses (tests switch them off).
  RangeAndBearing(const Mission& mission, const Model& model, const PerturbationSwitches& on,
                  bool lossy);

  // The messages a receiver at `pose`, with neighbours `near`, receives this step (one per
  // sender), in the order of `near`. Loss draws come from `loss` (32-bit word: the
  // sender's id), per-packet noise from `packet` (draw slot q of sender j: 53-bit uniform
  // channel 2 (j 2^16 + q), a normal from channels 2 (j 2^16 + q) and that + 1).
  // (c, s) are the cosine and sine of the receiver's heading.
  void route(const Pose& pose, double c, double s, std::span<const Neighbour> near,
             const Perturbation& pt,
             const NoiseStream& loss, const NoiseStream& packet,
             std::vector<RabMessage>& box) const;

  // Loss probability of a message to `pt`'s robot from a sender `distance` m away.
  double loss_probability(const Perturbation& pt, double distance) const;

 private:
  RabMessage perturbed_message(const Neighbour& sender, double c, double s,
                               const Perturbation& pt, const NoiseStream& packet) const;

  static constexpr int kAllWords = 32;  // up to 64 robots: all loss words at once

  const Mission& mission_;
  const Model& model_;
  int robots_;
  mutable std::vector<std::uint32_t> survivors_;  // scratch of route()
  PerturbationSwitches on_;
  bool lossy_;
  bool by_distance_;  // loss from Model::rab_loss_by_distance
  // Some feature beyond the reference's range and bearing is on (per-packet noise,
  // per-robot range or bearing perturbation).
  bool perturbed_;
};

}  // namespace automode::sim
