#pragma once
// The mission's objective function (docs/missions.md): aggregation scores the largest
// fraction of the robots on one spot at the end; foraging counts the items delivered, an
// item being picked up by entering a source and delivered by entering the nest.
#include <span>
#include <vector>

#include "sim/mission.hpp"
#include "sim/readings.hpp"

namespace automode::sim {

class ObjectiveTracker {
 public:
  ObjectiveTracker(const Mission& mission, int robots);

  // The mission's post-step: picks up and delivers items at the new poses.
  void update(std::span<const Pose> poses);
  // The score so far (aggregation: at `poses`).
  double score(std::span<const Pose> poses) const;
  int deliveries() const { return deliveries_; }
  // Whether robot i carries an item (foraging; always false otherwise).
  bool carrying(int i) const { return carrying_[static_cast<std::size_t>(i)] != 0; }

 private:
  const Mission& mission_;
  std::vector<unsigned char> carrying_;
  int deliveries_ = 0;
};

}  // namespace automode::sim
