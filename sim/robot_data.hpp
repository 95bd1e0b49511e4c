#pragma once
// The robot data layer of the reference model RM 1.2 (the reference stack's DAO,
// docs/model.md): what modules and EvoStick read instead of raw readings. Vectors are in
// the robot frame (x forward, y left).
#include <array>
#include <vector>

#include "sim/geometry.hpp"
#include "sim/model.hpp"
#include "sim/readings.hpp"

namespace automode::sim {

class RobotData {
 public:
  explicit RobotData(const Model& model);

  // Starts a run: clears the message buffer and the ground window.
  void reset();
  // Takes this step's readings (call once per control step, before the modules run),
  // updating only what derives from the sensors in readings.sensed: the other values keep
  // those of the last step that sensed them (a controller that senses on demand does not
  // read them). The ground window takes readings only on steps that sense ground, and the
  // message buffer's slot of a step that senses no messages keeps an old sum: a controller
  // that reads either must sense it on every step (fsm::Machine does).
  void update(const Readings& readings);

  // Sum of (proximity_i at reported angle a_i), length capped at Model::dao_proximity_cap.
  const Vec2& proximity() const { return proximity_; }
  // Unit vector along the sum of (light_i, a_i) when a reading exceeds the threshold, else 0.
  const Vec2& light() const { return light_; }
  // Voted floor colour over the ground window: 0 black, 0.5 gray, 1 white.
  double ground() const { return ground_; }
  // Distinct senders heard this step.
  int neighbours() const { return neighbours_; }
  // Sum over the buffered messages (last Model::dao_message_steps steps) of
  // alpha / (1 + range_cm) at the message's bearing; several entries of one neighbour
  // (from different steps) all count.
  Vec2 attraction(double alpha) const { return alpha * attraction_unit_; }

  // The readings of the last update() (a copy; its messages span is valid during the
  // controller's step only).
  const Readings& readings() const { return readings_; }
  double max_speed() const { return max_speed_; }

 private:

  const Model* model_;
  double max_speed_;
  Readings readings_;
  Vec2 proximity_{0, 0}, light_{0, 0};
  double ground_ = 0.5;
  int neighbours_ = 0;
  Vec2 attraction_unit_{0, 0};  // attraction(1)
  int step_ = 0;
  std::vector<double> window_;  // ring of the last ground_window steps x 3 readings
  int window_filled_ = 0;
  int black_ = 0, white_ = 0;  // readings of the window below / above the thresholds
  int window_next_ = 0;
  // Per step slot (a ring of message_steps), the sum of unit(bearing) / (1 + range) of
  // that step's messages.
  std::vector<Vec2> step_pull_;
};

// Reference-model wheel speeds that turn towards `target` (docs/model.md, "Numerics"): with
// theta its angle in [0, 2 pi): 0 < theta < pi gives right = v, left = v cos(theta);
// otherwise left = v, right = v cos(theta).
Wheels wheels_towards(const Vec2& target, double max_speed);
// Below this |y| / |x| (x < 0) a target counts as straight behind: where atan2(y, x) rounds
// to the double nearest pi, (pi - that double) plus half an ulp of pi.
inline constexpr double kBehindSlope = 3.4450928483976664e-16;

}  // namespace automode::sim
