#pragma once
// The physics engines: each moves the robots for one control tick, with collisions
// against walls and other robots. Chosen by the model file's `physics` key.
#include <memory>
#include <span>

#include "sim/readings.hpp"

namespace automode::sim {

struct Model;
struct Mission;

class Physics {
 public:
  virtual ~Physics() = default;
  // Sets the poses of all robots (a fresh start: velocities and lagged wheel speeds zero).
  virtual void reset(std::span<const Pose> poses) = 0;
  // Advances one tick of Model::control_step seconds with the given wheel speeds (m/s,
  // already noisy); writes the new poses. With Model::motor_lag > 0 the engine's own wheel
  // speeds follow these per substep (v += (v_cmd - v) dt / motor_lag); reset() zeroes them.
  virtual void step(std::span<const Wheels> wheels, std::span<Pose> poses) = 0;
};

// Rigid discs as the reference's dynamics2d moves them: capped drive impulses, contacts
// with friction, sequential impulses (the default; docs/model.md, "Physics").
std::unique_ptr<Physics> make_planar_physics(const Mission& mission, const Model& model,
                                             int robots);
// A Bullet rigid-body world.
std::unique_ptr<Physics> make_bullet_physics(const Mission& mission, const Model& model,
                                             int robots);
// The engine the model asks for.
std::unique_ptr<Physics> make_physics(const Mission& mission, const Model& model, int robots);

}  // namespace automode::sim
