#pragma once
// A mission (the irace instance): arena, floor, lights, robots, duration and objective,
// loaded from a TOML file in irace_scenarios/missions/. Units: metres, seconds.
#include <string>
#include <variant>
#include <vector>

#include "sim/geometry.hpp"

namespace automode::sim {

// Grey levels of the floor as the ground sensors read them.
inline constexpr double kBlack = 0.0;
inline constexpr double kGray = 127.0 / 255.0;  // ARGoS GRAY50, 0.498
inline constexpr double kWhite = 1.0;

struct Circle {
  Vec2 centre;
  double radius = 0.0;
  bool contains(const Vec2& p) const { return (p - centre).squaredNorm() <= radius * radius; }
};
// Points p with (p - point) . normal >= 0.
struct HalfPlane {
  Vec2 point;
  Vec2 normal;
  bool contains(const Vec2& p) const { return (p - point).dot(normal) >= 0.0; }
};
struct Polygon {
  std::vector<Vec2> vertices;  // simple polygon, either orientation
  bool contains(const Vec2& p) const;
};
using Shape = std::variant<Circle, HalfPlane, Polygon>;
bool contains(const Shape& shape, const Vec2& p);

struct FloorPatch {
  Shape shape;
  double grey = kGray;
};

struct Light {
  Eigen::Vector3d position;
  double intensity = 0.0;  // <= 0: the light is off
};

struct AggregationObjective {
  std::vector<Circle> spots;
};
struct ForagingObjective {
  std::vector<Circle> sources;
  HalfPlane nest;
};
using Objective = std::variant<AggregationObjective, ForagingObjective>;

struct Mission {
  std::string source;  // the file it was read from
  std::string name;

  // Arena: a regular polygon centred at the origin with a flat side facing +x.
  int arena_sides = 0;
  double arena_side = 0.0;  // m, length of one side (wall centre line)
  double wall_thickness = 0.0;
  double wall_height = 0.0;
  std::vector<Wall> walls;    // arena walls then extra obstacles
  bool has_obstacles = false;  // walls inside the arena (they can block range-and-bearing)
  double arena_apothem() const;

  double floor_grey = kGray;
  std::vector<FloorPatch> patches;  // later patches win
  std::vector<Light> lights;

  int robot_count = 0;
  double placement_radius = 0.0;  // uniform in a disc of this radius centred at the origin
  int placement_tries = 0;        // redraws per robot before giving up

  double duration = 0.0;  // s
  Objective objective;

  // Grey level of the floor at p.
  double floor_at(const Vec2& p) const;
};

// Loads and validates a mission file; throws Error naming the file, key and problem.
Mission load_mission(const std::string& path);

}  // namespace automode::sim
