#pragma once
// The robot model: every number of the e-puck and of its reference model (RM 1.2), loaded
// from a TOML file (default sim/models/reference.toml). Units: metres, seconds, radians,
// m/s; readings are in [0, 1]. Code never hides one of these numbers.
#include <array>
#include <string>

#include "sim/geometry.hpp"

namespace automode::sim {

enum class PhysicsEngine { kPlanar, kBullet };

struct Model {
  std::string source;  // the file it was read from (for messages)

  double control_step = 0.0;  // s per tick
  PhysicsEngine physics = PhysicsEngine::kPlanar;
  int planar_substeps = 0;
  int planar_iterations = 0;         // overlap-resolution passes per substep (at most)
  double planar_tolerance = 0.0;  // m: overlaps below this end the passes early
  int bullet_substeps = 0;
  double bullet_margin = 0.0;  // m, collision margin of Bullet shapes

  // Body (a cylinder).
  double radius = 0.0;
  double height = 0.0;
  double mass = 0.0;
  double friction = 0.0;
  double restitution = 0.0;
  double wheel_separation = 0.0;
  double max_wheel_speed = 0.0;  // v̄, m/s
  double max_force = 0.0;         // N, Bullet drive
  double max_torque = 0.0;        // N m, Bullet drive
  double wheel_noise = 0.0;      // sd of the multiplicative wheel noise

  // Proximity: 8 rays.
  double prox_ring_radius = 0.0;
  double prox_range = 0.0;
  std::array<double, 8> prox_ray_angles{};       // ray directions, robot frame
  std::array<Vec2, 8> prox_ray_dirs{};           // unit vectors of prox_ray_angles
  std::array<double, 8> sensor_angles{};         // reported angles (also used by light)
  std::array<Vec2, 8> sensor_dirs{};             // unit vectors of sensor_angles
  std::array<double, 3> prox_response{};         // c2, c1, c0 of c2 d^2 + c1 d + c0
  double prox_noise = 0.0;                      // half-width of the uniform noise

  // Light.
  double light_decay = 0.0;      // base = exp(-decay * d)
  double light_cutoff = 0.0;     // base = 0 beyond this scaled distance
  double light_noise = 0.0;

  // Ground: offsets (x forward, y left) of the left, centre and right sensors.
  std::array<Vec2, 3> ground_offsets{};
  double ground_noise = 0.0;

  // Range and bearing.
  double rab_height = 0.0;
  double rab_range = 0.0;        // m, centre to centre
  double rab_loss = 0.0;        // probability a message is lost
  double rab_range_offset = 0.0;  // cm subtracted from 100 x distance

  // Reference model RM 1.2 (the data layer).
  double dao_light_threshold = 0.0;
  int dao_ground_window = 0;    // steps
  int dao_ground_votes = 0;    // more than this many of window x 3 readings
  double dao_black_below = 0.0;
  double dao_white_above = 0.0;
  int dao_message_steps = 0;   // steps a message stays in the buffer
  double dao_proximity_cap = 0.0;
};

// Loads and validates a model file; throws Error naming the file, key and problem.
Model load_model(const std::string& path);

// sim/models/reference.toml of the source tree (its path is compiled in); for tests and
// as the default of the command line.
Model reference_model();
std::string reference_model_path();

}  // namespace automode::sim
