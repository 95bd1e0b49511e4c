#pragma once
// The control software of one robot, stepped once per control step by the simulator.
#include <functional>
#include <memory>

#include "sim/readings.hpp"
#include "sim/rng.hpp"

namespace automode::sim {

struct Model;

class Controller {
 public:
  virtual ~Controller() = default;
  // Called once before the first step of a run.
  virtual void reset(Rng& rng) = 0;
  // Maps this step's readings to wheel speeds (m/s, within the model's ±v̄). `rng` is the
  // robot's own seeded stream: the only source of randomness a controller may use.
  virtual Wheels step(const Readings& readings, Rng& rng) = 0;
  // The sensors the next step() reads (called just before it); the world computes only
  // these, so a controller must not read any other field of its Readings. Reading more
  // than is declared would make a run depend on what was computed: the default is all.
  virtual SensorMask needs() const { return kSenseAll; }
};

// Makes the controller of robot `robot` (0-based id) for a run with model `model`.
using ControllerFactory =
    std::function<std::unique_ptr<Controller>(int robot, const Model& model)>;

}  // namespace automode::sim
