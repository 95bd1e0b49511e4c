#pragma once
// The robot model: every number of the e-puck and of its reference model (RM 1.2), loaded
// from a TOML file (default sim/models/reference.toml). Units: metres, seconds, radians,
// m/s; readings are in [0, 1]. Code never hides one of these numbers.
#include <array>
#include <optional>
#include <string>
#include <vector>

#include "sim/geometry.hpp"

namespace automode::sim {

enum class PhysicsEngine { kPlanar, kBullet };

// A per-robot value drawn once per run, uniform on [lo, hi); lo == hi is the fixed value lo
// and draws nothing.
struct UniformRange {
  double lo = 0.0, hi = 0.0;
  bool fixed() const { return lo == hi; }
  bool is(double v) const { return lo == v && hi == v; }
};

// A distortion map of a magnitude x normalised by its ceiling (docs/pseudo-reality.md): convex
// y = (1 - a) x + a x^2 or its inverse on [0, 1], concave. Per map, per robot and run:
// a = alpha * u^power, with u = 1 (kFixed), the robot's shared factor r ~ U(0, 1) (kRobot)
// or the map's own U(0, 1) draw (kOwn); the shape may be drawn by a fair coin (kEither).
struct DistortionSpec {
  enum class Shape { kNone, kConvex, kConcave, kEither };
  enum class Factor { kFixed, kRobot, kOwn };
  Shape shape = Shape::kNone;
  double alpha = 0.0;  // in [0, 1]
  Factor factor = Factor::kFixed;
  double power = 1.0;  // > 0
  bool on() const { return shape != Shape::kNone && alpha > 0.0; }
};

// The per-robot fixed perturbations of pseudo-reality models (docs/pseudo-reality.md), each
// drawn once per run per robot (sim/perturbation.hpp says in which order). The defaults are
// the identity: a robot of the reference model draws nothing.
struct PerturbationSpec {
  UniformRange wheel_gain_left{1.0, 1.0};   // multiplies the left wheel's speed
  UniformRange wheel_gain_right{1.0, 1.0};
  DistortionSpec wheel_distortion;           // one map per wheel, ceiling v̄, sign kept
  UniformRange proximity_gain{1.0, 1.0};     // one draw per sensor
  UniformRange proximity_offset{0.0, 0.0};   // one draw per sensor
  DistortionSpec proximity_distortion;       // one map per sensor, ceiling 1
  UniformRange light_gain{1.0, 1.0};
  UniformRange light_offset{0.0, 0.0};
  UniformRange ground_gain{1.0, 1.0};
  UniformRange ground_offset{0.0, 0.0};
  UniformRange rab_range_gain{1.0, 1.0};     // multiplies the reported range
  UniformRange rab_bearing_offset{0.0, 0.0};  // rad, added to every reported bearing
  UniformRange rab_loss_offset{0.0, 0.0};    // added to the loss probability, then clamped
  DistortionSpec rab_range_distortion;       // one map per robot, ceiling 100 cm
};

// The empirical range noise of the e-puck's range-and-bearing board (docs/pseudo-reality.md,
// off by default): for a surface distance s cm, mu and sigma are interpolated linearly in
// `table` (rows s, mu, sigma; extrapolated beyond its ends, as ARGoS's Interpolate), the
// received power is exp(mu + sigma N(0, 1)) and the reported range max(exp(a + b power), 0) cm.
struct RangeNoiseModel {
  bool enabled = false;
  std::vector<std::array<double, 3>> table;
  double a = 0.0, b = 0.0;
};

struct Model {
  std::string source;  // the file it was read from (for messages)

  double control_step = 0.0;  // s per tick
  PhysicsEngine physics = PhysicsEngine::kPlanar;
  int planar_substeps = 0;
  int planar_iterations = 0;          // sequential-impulse passes per substep
  double planar_robot_friction = 0.0;  // Coulomb friction of robot-robot contacts
  double planar_wall_friction = 0.0;   // and of robot-wall contacts
  int bullet_substeps = 0;
  double bullet_margin = 0.0;  // m, collision margin of Bullet shapes
  // Friction and restitution of robot-robot contacts in Bullet; empty: Bullet's product of
  // the two bodies' values (friction², restitution²). The planar engine has its own
  // friction (planar_*_friction) and no restitution.
  std::optional<double> bullet_robot_friction;
  std::optional<double> bullet_robot_restitution;
  // m/s: contacts approaching slower than this do not bounce (Bullet's solver setting).
  double bullet_restitution_threshold = 0.0;

  // Body (a cylinder).
  double radius = 0.0;
  double height = 0.0;
  double mass = 0.0;
  double friction = 0.0;
  double restitution = 0.0;
  double wheel_separation = 0.0;
  double max_wheel_speed = 0.0;  // v̄, m/s
  double max_force = 0.0;         // N, cap of the drive force (both engines)
  double max_torque = 0.0;        // N m, cap of the drive torque (both engines)
  double wheel_noise = 0.0;      // sd of the multiplicative wheel noise
  // s, first-order lag of the wheels (0: none): per physics substep of dt seconds,
  // v <- v + (v_cmd - v) dt / motor_lag. Non-zero values are >= the substep.
  double motor_lag = 0.0;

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
  // Loss as a function of the centre distance (m): piecewise linear through these
  // (distance, probability) points, constant beyond the ends; empty: rab_loss everywhere.
  std::vector<std::array<double, 2>> rab_loss_by_distance;
  double rab_bearing_noise = 0.0;        // rad, sd of a normal added to each bearing (0: off)
  double rab_bearing_noise_limit = 0.0;  // rad, the normal is truncated to +-this (redrawn)
  double rab_position_noise = 0.0;       // m, sd of the 3-D jitter of the sender's position
  RangeNoiseModel rab_range_noise;

  // Per-robot fixed perturbations (pseudo-reality).
  PerturbationSpec perturbation;

  // Reference model RM 1.2 (the data layer).
  double dao_light_threshold = 0.0;
  int dao_ground_window = 0;    // steps
  int dao_ground_votes = 0;    // more than this many of window x 3 readings
  double dao_black_below = 0.0;
  double dao_white_above = 0.0;
  int dao_message_steps = 0;   // steps a message stays in the buffer
  double dao_proximity_cap = 0.0;
};

// Loads and validates a model file; throws Error naming the file, key and problem. A file
// may start from another model with a top-level `inherit = "PATH"` (relative to the file)
// and override any subset of its keys (parse_toml_file_inheriting).
Model load_model(const std::string& path);

// sim/models/reference.toml of the source tree (its path is compiled in); for tests and
// as the default of the command line.
Model reference_model();
std::string reference_model_path();

}  // namespace automode::sim
