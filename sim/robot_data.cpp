#include "sim/robot_data.hpp"

#include <algorithm>
#include <cmath>

namespace automode::sim {

RobotData::RobotData(const Model& model)
    : model_(&model),
      max_speed_(model.max_wheel_speed),
      window_(static_cast<std::size_t>(3 * model.dao_ground_window), 0.0) {
  step_pull_.assign(static_cast<std::size_t>(model.dao_message_steps), Vec2(0, 0));
}

void RobotData::reset() {
  std::fill(step_pull_.begin(), step_pull_.end(), Vec2(0, 0));
  window_filled_ = 0;
  window_next_ = 0;
  black_ = white_ = 0;
  step_ = 0;
  ground_ = 0.5;
  neighbours_ = 0;
  proximity_ = light_ = attraction_unit_ = Vec2(0, 0);
}

void RobotData::update(const Readings& r) {
  const SensorMask sensed = r.sensed;
  readings_ = r;
  const Model& m = *model_;
  const int step = step_++;

  if (sensed & kSenseMessages) {
    // Message buffer: this step's messages replace those of message_steps steps ago.
    Vec2 pull(0, 0);
    for (const RabMessage& msg : r.messages) pull += Vec2(msg.ux, msg.uy) / (1.0 + msg.range);
    step_pull_[static_cast<std::size_t>(step % m.dao_message_steps)] = pull;
    attraction_unit_ = Vec2(0, 0);
    for (const Vec2& v : step_pull_) attraction_unit_ += v;
    neighbours_ = static_cast<int>(r.messages.size());  // routing delivers one per sender
  }

  if (sensed & kSenseGround) {
    // Ground vote over the window: counts kept up to date as readings enter and leave.
    const bool full = window_filled_ == static_cast<int>(window_.size());
    for (int k = 0; k < 3; ++k) {
      double& slot = window_[static_cast<std::size_t>(window_next_ + k)];
      if (full) {
        black_ -= slot < m.dao_black_below;
        white_ -= slot > m.dao_white_above;
      }
      slot = r.ground[static_cast<std::size_t>(k)];
      black_ += slot < m.dao_black_below;
      white_ += slot > m.dao_white_above;
    }
    window_next_ = (window_next_ + 3) % static_cast<int>(window_.size());
    window_filled_ = std::min(window_filled_ + 3, static_cast<int>(window_.size()));
    ground_ = black_ > m.dao_ground_votes ? 0.0 : (white_ > m.dao_ground_votes ? 1.0 : 0.5);
  }

  if (sensed & kSenseProximity) {
    Vec2 p(0, 0);
    for (std::size_t i = 0; i < 8; ++i) p += r.proximity[i] * m.sensor_dirs[i];
    const double pn = p.norm();
    proximity_ = pn > m.dao_proximity_cap ? Vec2(p * (m.dao_proximity_cap / pn)) : p;
  }
  if (sensed & kSenseLight) {
    Vec2 l(0, 0);
    bool lit = false;
    for (std::size_t i = 0; i < 8; ++i) {
      l += r.light[i] * m.sensor_dirs[i];
      lit = lit || r.light[i] > m.dao_light_threshold;
    }
    const double ln = l.norm();
    light_ = lit && ln > 0.0 ? Vec2(l / ln) : Vec2(0, 0);
  }
}

Wheels wheels_towards(const Vec2& target, double v) {
  // cos(theta) = x / |target| without the angle. theta is in (0, pi) when y > 0, except
  // where the reference's atan2 rounds to exactly pi: a target straight behind, |y| below
  // half an ulp of pi times |x|, spins the way theta = pi does.
  const double x = target.x(), y = target.y();
  const double c = x / std::sqrt(x * x + y * y);
  const bool left_side = y > 0.0 && !(x < 0.0 && y < kBehindSlope * -x);
  if (left_side) return {v * c, v};
  return {v, v * c};
}

}  // namespace automode::sim
