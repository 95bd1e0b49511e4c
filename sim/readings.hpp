#pragma once
// What the reference model gives the control software at each control step, and what the
// control software gives back.
#include <array>
#include <cmath>
#include <span>

namespace automode::sim {

struct Pose {
  double x = 0.0, y = 0.0;  // m
  double theta = 0.0;       // rad, heading, counter-clockwise from +x
};

// Wheel speeds in m/s (left, right). Controllers command within [-v̄, v̄].
struct Wheels {
  double left = 0.0, right = 0.0;
};

// One range-and-bearing message received this step.
struct RabMessage {
  int sender = 0;         // robot id (index), distinct for every robot
  double range = 0.0;     // cm, surface to surface (100 x centre distance - 7)
  // The bearing as a unit vector in the receiver's frame (x forward, y left): what the
  // data layer sums, with no angle taken and turned back into a vector.
  double ux = 1.0, uy = 0.0;

  RabMessage() = default;
  // From a bearing in rad.
  RabMessage(int sender_id, double range_cm, double bearing)
      : sender(sender_id), range(range_cm), ux(std::cos(bearing)), uy(std::sin(bearing)) {}
  // From a direction (x, y) in the receiver's frame of length `length` > 0.
  static RabMessage towards(int sender_id, double range_cm, double x, double y, double length) {
    RabMessage m;
    m.sender = sender_id;
    m.range = range_cm;
    m.ux = x / length;
    m.uy = y / length;
    return m;
  }
  // rad in [-pi, pi], in the receiver's frame.
  double bearing() const { return std::atan2(uy, ux); }
};

// Sets of sensors (bits), so the world computes only the sensors a controller reads in a
// step (docs/model.md, "Sensing on demand"). kSenseMessages is the range-and-bearing
// routing of the messages the robot receives.
using SensorMask = unsigned;
inline constexpr SensorMask kSenseProximity = 1u;
inline constexpr SensorMask kSenseLight = 2u;
inline constexpr SensorMask kSenseGround = 4u;
inline constexpr SensorMask kSenseMessages = 8u;
inline constexpr SensorMask kSenseAll = 15u;

struct Readings {
  // In [0, 1]; reading i is reported at Model::sensor_angles[i] (not the ray angle).
  std::array<double, 8> proximity{};
  std::array<double, 8> light{};
  // Raw noisy grey levels of the left, centre and right ground sensors, in [0, 1].
  std::array<double, 3> ground{};
  // The sensors written this step (the world computes those the controller needs); the
  // other fields keep older values and must not be read.
  SensorMask sensed = kSenseAll;
  // The messages received this step, one per sender; valid during the controller's step.
  std::span<const RabMessage> messages;
};

}  // namespace automode::sim
