#pragma once
// One simulation: a mission, a robot model, a seed, and the robots' controllers. Owns
// everything it touches, so worlds on different threads never interfere.
#include <chrono>
#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include "sim/controller.hpp"
#include "sim/arena.hpp"
#include "sim/ground.hpp"
#include "sim/light.hpp"
#include "sim/mission.hpp"
#include "sim/neighbours.hpp"
#include "sim/objective.hpp"
#include "sim/model.hpp"
#include "sim/perturbation.hpp"
#include "sim/physics.hpp"
#include "sim/proximity.hpp"
#include "sim/range_and_bearing.hpp"
#include "sim/readings.hpp"
#include "sim/noise.hpp"
#include "sim/rng.hpp"

namespace automode::sim {

// Switches for tests: turn the noise of single devices off. `rab_loss` covers every loss
// (constant, by distance, per-robot offsets); the other pseudo-reality features are model
// keys (Model, Model::perturbation) and are not switched here.
struct Noise {
  bool wheels = true;
  bool proximity = true;
  bool light = true;
  bool ground = true;
  bool rab_loss = true;
};

// How the tick computes sensors: only those the controller's needs() names (the default),
// or all of them for every robot and step. Both give bit-identical runs for controllers
// that declare what they read (the noise is counter-based, sim/noise.hpp).
enum class Sensing { kOnDemand, kEager };

// How many times each device was evaluated (per robot and step) since the world was made.
struct DeviceCounts {
  long proximity = 0, light = 0, ground = 0, messages = 0;
};

// Wall-clock time spent in each part of a run (filled when profiling is on). `controllers`
// includes the data layer; `other` is the objective's bookkeeping. bench/instructions gives
// the exact split in instructions.
struct Profile {
  std::chrono::nanoseconds physics{0}, neighbours{0}, proximity{0}, light{0}, ground{0},
      messages{0}, controllers{0}, wheels{0}, other{0};
  Profile& operator+=(const Profile& o) {
    physics += o.physics, neighbours += o.neighbours, proximity += o.proximity;
    light += o.light, ground += o.ground, messages += o.messages;
    controllers += o.controllers, wheels += o.wheels, other += o.other;
    return *this;
  }
  std::chrono::nanoseconds total() const {
    return physics + neighbours + proximity + light + ground + messages + controllers + wheels +
           other;
  }
};

class World {
 public:
  // Places the robots (uniform in the mission's disc, redrawn on overlap) and draws each
  // robot's fixed perturbations (Model::perturbation, nothing for the reference model);
  // throws Error if a robot cannot be placed or if the duration at the model's control step
  // makes no step or more than 10^8. `mission` and `model` must outlive the world.
  World(const Mission& mission, const Model& model, std::uint32_t seed, Noise noise = {});
  ~World();
  World(const World&) = delete;
  World& operator=(const World&) = delete;

  int robot_count() const { return static_cast<int>(poses_.size()); }
  int steps_total() const { return steps_total_; }
  int steps_done() const { return step_; }
  const std::vector<Pose>& poses() const { return poses_; }
  // Replaces the poses of all robots, one per robot in id order (tests, scripted scenes); takes
  // effect in the physics engine at once. Throws std::invalid_argument (a programming error,
  // not automode::Error) when the count differs from robot_count().
  void set_poses(const std::vector<Pose>& poses);

  // Gives every robot its controller (and resets it).
  void set_controllers(const ControllerFactory& factory);

  // One control tick in the order of docs/model.md, "The tick" (needs, physics, neighbour
  // lists, sense on demand + control per robot, objective).
  void tick();
  // Runs the remaining ticks of the mission.
  void run_to_end();

  // Score of the objective so far (aggregation: at the current poses).
  double score() const;

  // Sensor readings of robot i at the current poses (its noise of this step), with the
  // messages of the last route_messages(); for tests.
  void sense(int i, Readings& out) {
    sense(i, out, kSenseAll & ~kSenseMessages);
    out.sensed = kSenseAll;
  }
  // The readings of the sensors in `mask` only; kSenseMessages routes robot i's messages.
  void sense(int i, Readings& out, SensorMask mask);
  void set_sensing(Sensing sensing) { sensing_ = sensing; }
  const DeviceCounts& device_counts() const { return counts_; }
  // Sets the wheel speeds that act on the next tick from the controller's command: the
  // robot's wheel distortion maps, then its wheel gains, then the wheel noise.
  void command(int i, Wheels commanded);
  // The speeds set by the last command (m/s), as the physics engine receives them.
  Wheels wheels(int i) const { return wheels_[static_cast<std::size_t>(i)]; }
  // Range-and-bearing routing to every robot on the current poses (draws the losses).
  void route_messages();
  const std::vector<RabMessage>& messages_of(int i) const { return inbox_[i]; }
  // Advances physics one tick with the current wheel speeds (no sensing, no control).
  void physics_step();
  // Advances the step counter alone, so the next sense() draws the next step's noise at
  // the same poses (tests sample a device's noise).
  void next_step() { ++step_; }

  // Foraging bookkeeping.
  int deliveries() const { return objective_.deliveries(); }
  bool carrying(int i) const { return objective_.carrying(i); }

  void enable_profile(bool on) { profiling_ = on; }
  const Profile& profile() const { return profile_; }

  const Mission& mission() const { return mission_; }
  const Model& model() const { return model_; }
  Rng& robot_rng(int i) { return robot_rng_[static_cast<std::size_t>(i)]; }
  // Robot i's fixed perturbations of this run (the identity for the reference model).
  const Perturbation& perturbation(int i) const {
    return perturbations_[static_cast<std::size_t>(i)];
  }

 private:
  const Mission& mission_;
  const Model& model_;
  Noise noise_;
  int steps_total_ = 0;
  int step_ = 0;

  std::vector<Pose> poses_;
  std::vector<double> cos_, sin_;  // of each robot's heading at the current poses
  std::vector<Wheels> wheels_;  // acting on the next tick
  std::unique_ptr<Physics> physics_;
  std::vector<Rng> robot_rng_;  // wheel noise and the controllers' draws
  CounterNoise sensor_noise_;   // every sensor noise and loss draw
  std::vector<Perturbation> perturbations_;  // per robot, drawn at construction
  PerturbationSwitches perturbed_;
  bool wheels_perturbed_ = false;  // some wheel gain or map is on
  std::vector<std::unique_ptr<Controller>> controllers_;
  std::vector<std::vector<RabMessage>> inbox_;
  std::vector<SensorMask> needs_;  // per robot, this tick

  // The devices, in the order the tick uses them.
  Arena arena_;
  NeighbourLists neighbours_;
  RangeAndBearing rab_;
  GroundSensor ground_;
  LightSensor light_;
  ProximitySensor proximity_;
  ObjectiveTracker objective_;

  void route(int i);
  // After the poses changed: headings and neighbour lists (the near lists `with_near`, or
  // later, on the first routing that needs them).
  void moved(bool with_near = true);

  Sensing sensing_ = Sensing::kOnDemand;
  DeviceCounts counts_;
  bool profiling_ = false;
  Profile profile_;
};

struct RunOptions {
  bool trace = false;      // record all poses after every tick
  bool profile = false;    // fill RunResult::profile
  Sensing sensing = Sensing::kOnDemand;
  Noise noise = {};
};

struct RunResult {
  double score = 0.0;
  // trace[t][i]: pose of robot i after tick t+1 (when RunOptions::trace); trace[0] is
  // the initial placement.
  std::vector<std::vector<Pose>> trace;
  Profile profile;
  DeviceCounts device_counts;
};

// One whole run. Throws Error if the robots cannot be placed.
RunResult run(const Mission& mission, const Model& model, const ControllerFactory& factory,
              std::uint32_t seed, const RunOptions& options = {});

}  // namespace automode::sim
