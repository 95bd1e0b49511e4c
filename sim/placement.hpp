#pragma once
// The initial placement (docs/missions.md, "Robots"): each robot uniform in the mission's
// placement disc with a uniform heading, redrawn while it overlaps a wall or a robot placed
// before it, at most Mission::placement_tries times.
#include <vector>

#include "sim/mission.hpp"
#include "sim/model.hpp"
#include "sim/readings.hpp"
#include "sim/rng.hpp"

namespace automode::sim {

// The poses of Mission::robot_count robots, drawn from `rng`; throws Error naming the
// mission file when a robot cannot be placed.
std::vector<Pose> place_robots(const Mission& mission, const Model& model, Rng& rng);

}  // namespace automode::sim
