#pragma once
// Shared scenes for tests and benches: the repository's model and mission files, and
// helpers to pose robots by hand.
#include <string>
#include <vector>

#include "sim/mission.hpp"
#include "sim/model.hpp"
#include "sim/readings.hpp"

namespace automode::testing {

inline std::string source_path(const std::string& relative) {
  return std::string(AUTOMODE_SOURCE_DIR) + "/" + relative;
}
inline std::string mission_path(const std::string& name) {
  return source_path("irace_scenarios/missions/" + name + ".toml");
}
inline sim::Mission mission(const std::string& name) { return sim::load_mission(mission_path(name)); }
inline sim::Model reference_model() { return sim::reference_model(); }

// The same mission with `robots` robots (placement unchanged).
inline sim::Mission with_robots(sim::Mission m, int robots) {
  m.robot_count = robots;
  return m;
}

}  // namespace automode::testing
