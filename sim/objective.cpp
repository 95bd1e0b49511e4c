#include "sim/objective.hpp"

#include <algorithm>

namespace automode::sim {

ObjectiveTracker::ObjectiveTracker(const Mission& mission, int robots)
    : mission_(mission), carrying_(static_cast<std::size_t>(robots), 0) {}

void ObjectiveTracker::update(std::span<const Pose> poses) {
  const auto* fo = std::get_if<ForagingObjective>(&mission_.objective);
  if (fo == nullptr) return;
  for (std::size_t i = 0; i < poses.size(); ++i) {
    const Vec2 p(poses[i].x, poses[i].y);
    bool in_source = false;
    for (const Circle& s : fo->sources) in_source = in_source || s.contains(p);
    if (in_source) {
      carrying_[i] = 1;
    } else if (fo->nest.contains(p)) {
      deliveries_ += carrying_[i];
      carrying_[i] = 0;
    }
  }
}

double ObjectiveTracker::score(std::span<const Pose> poses) const {
  const auto* agg = std::get_if<AggregationObjective>(&mission_.objective);
  if (agg == nullptr) return static_cast<double>(deliveries_);
  std::vector<int> counts(agg->spots.size(), 0);
  for (const Pose& pose : poses) {
    const Vec2 p(pose.x, pose.y);
    for (std::size_t s = 0; s < agg->spots.size(); ++s) {
      if (agg->spots[s].contains(p)) {
        ++counts[s];
        break;
      }
    }
  }
  const int best = *std::max_element(counts.begin(), counts.end());
  return static_cast<double>(best) / static_cast<double>(poses.size());
}

}  // namespace automode::sim
