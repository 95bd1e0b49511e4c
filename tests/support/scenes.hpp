#pragma once
// Shared scenes for tests and benches: the repository's model and mission files, and
// helpers to pose robots by hand.
#include <cmath>
#include <cstdint>
#include <cstring>
#include <functional>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "sim/controller.hpp"
#include "sim/mission.hpp"
#include "sim/model.hpp"
#include "sim/readings.hpp"
#include "sim/world.hpp"

namespace automode::testing {

inline std::string source_path(const std::string& relative) {
  return std::string(AUTOMODE_SOURCE_DIR) + "/" + relative;
}
inline std::string mission_path(const std::string& name) {
  return source_path("irace_scenarios/missions/" + name + ".toml");
}
inline sim::Mission mission(const std::string& name) {
  return sim::load_mission(mission_path(name));
}
inline sim::Model reference_model() { return sim::reference_model(); }

// PA1 and PF1 of `automode bench`: a PFSM that aggregates (attraction until the black floor,
// then stop) and one that forages (exploration, then phototaxis on the black floor).
inline constexpr const char* kPa1 =
    "--nstates 2 --s0 4 --att0 3 --n0 1 --n0x0 0 --c0x0 0 --p0x0 1 --s1 1 --n1 1 --n1x0 0 "
    "--c1x0 5 --p1x0 0.25";
inline constexpr const char* kPf1 =
    "--nstates 2 --s0 0 --rwm0 50 --n0 1 --n0x0 0 --c0x0 0 --p0x0 1 --s1 2 --n1 1 --n1x0 0 "
    "--c1x0 2 --p1x0 1";

// The same mission with `robots` robots (placement unchanged).
inline sim::Mission with_robots(sim::Mission m, int robots) {
  m.robot_count = robots;
  return m;
}

// The same model with another physics engine.
inline sim::Model with_engine(sim::Model m, sim::PhysicsEngine engine) {
  m.physics = engine;
  return m;
}

// Adds a straight obstacle wall (a capsule from a to b) inside the arena.
inline sim::Mission with_obstacle(sim::Mission m, sim::Vec2 a, sim::Vec2 b, double thickness = 0.01,
                                  double height = 0.08) {
  m.walls.push_back({a, b, thickness / 2.0, height});
  m.has_obstacles = true;
  return m;
}

// Every device noise switched off.
inline sim::Noise quiet() { return {false, false, false, false, false}; }

// A scene: a mission, a model and a world whose robots stand at the given poses. The
// world refers to the scene's own mission and model, so a scene is never copied or moved.
struct Scene {
  sim::Mission mission;
  sim::Model model;
  std::unique_ptr<sim::World> world;

  Scene(sim::Mission m, sim::Model mo, const std::vector<sim::Pose>& poses,
        sim::Noise noise = quiet(), std::uint32_t seed = 1)
      : mission(std::move(m)), model(std::move(mo)) {
    mission.robot_count = static_cast<int>(poses.size());
    world = std::make_unique<sim::World>(mission, model, seed, noise);
    world->set_poses(poses);
  }
  Scene(const Scene&) = delete;
  Scene& operator=(const Scene&) = delete;

  sim::World& operator*() { return *world; }
  sim::World* operator->() { return world.get(); }

  sim::Readings sense(int i) {
    sim::Readings r;
    world->sense(i, r);
    return r;
  }
};

// A controller that calls a function of (step, readings); step counts from 0.
class ScriptedController final : public sim::Controller {
 public:
  using Script = std::function<sim::Wheels(int step, const sim::Readings&)>;
  explicit ScriptedController(Script script) : script_(std::move(script)) {}
  void reset(sim::Rng&) override { step_ = 0; }
  sim::Wheels step(const sim::Readings& r, sim::Rng&) override { return script_(step_++, r); }

 private:
  Script script_;
  int step_ = 0;
};

// Every robot runs a copy of the same script.
inline sim::ControllerFactory scripted(ScriptedController::Script script) {
  return [script](int, const sim::Model&) { return std::make_unique<ScriptedController>(script); };
}
inline sim::ControllerFactory constant(sim::Wheels w) {
  return scripted([w](int, const sim::Readings&) { return w; });
}
inline sim::ControllerFactory stop() { return constant({0.0, 0.0}); }

// The largest depth (m) by which any robot's body enters an arena wall of `m`: 0 if none
// does. Arena wall k's inward normal is -unit(2 pi k / sides).
inline double arena_wall_overlap(const sim::Mission& m, double robot_radius,
                                 const std::vector<sim::Pose>& poses) {
  const double limit = m.arena_apothem() - m.wall_thickness / 2.0 - robot_radius;
  double worst = 0.0;
  for (const sim::Pose& p : poses) {
    for (int k = 0; k < m.arena_sides; ++k) {
      const sim::Vec2 n = sim::unit(2.0 * sim::kPi * k / m.arena_sides);
      worst = std::max(worst, sim::Vec2(p.x, p.y).dot(n) - limit);
    }
  }
  return worst;
}

// The largest overlap (m) between two robots' bodies: 0 if none.
inline double robot_overlap(double robot_radius, const std::vector<sim::Pose>& poses) {
  double worst = 0.0;
  for (std::size_t i = 0; i < poses.size(); ++i) {
    for (std::size_t j = i + 1; j < poses.size(); ++j) {
      const double d = std::hypot(poses[i].x - poses[j].x, poses[i].y - poses[j].y);
      worst = std::max(worst, 2.0 * robot_radius - d);
    }
  }
  return worst;
}

// FNV-1a over the bytes of every pose, in robot order (Box2D's cross-thread check).
inline std::uint64_t hash_poses(const std::vector<sim::Pose>& poses) {
  std::uint64_t h = 14695981039346656037ull;
  for (const sim::Pose& p : poses) {
    for (double v : {p.x, p.y, p.theta}) {
      unsigned char bytes[sizeof(double)];
      std::memcpy(bytes, &v, sizeof(double));
      for (unsigned char b : bytes) {
        h ^= b;
        h *= 1099511628211ull;
      }
    }
  }
  return h;
}

}  // namespace automode::testing
