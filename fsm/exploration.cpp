// Exploration (id 0): straight ahead; on an obstacle in front, turn on the spot away from
// it for max(k, 1) steps, k uniform on {0, ..., tau - 1} (docs/modules.md).
#include <cmath>

#include "fsm/behaviours.hpp"
#include "sim/model.hpp"
#include "sim/robot_data.hpp"

namespace automode::fsm {

namespace {

class Exploration final : public Behaviour {
 public:
  Exploration(int tau, double speed) : tau_(tau), speed_(speed) {}

  Reads reads() const override { return {sim::kSenseProximity, 0}; }

  void reset() override { turns_left_ = 0, avoiding_ = false; }

  sim::Wheels step(const sim::RobotData& data, sim::Rng& rng) override {
    if (avoiding_) {
      --turns_left_;
      if (turns_left_ <= 0) avoiding_ = false;
      return turn_left_ ? sim::Wheels{-speed_, speed_} : sim::Wheels{speed_, -speed_};
    }
    const sim::Vec2& p = data.proximity();
    // P's angle in [-pi/2, pi/2] is x >= 0; an angle below 0 is y < 0.
    if (p.norm() >= 0.1 && p.x() >= 0.0) {
      // The detection step itself still drives straight.
      avoiding_ = true;
      turns_left_ = static_cast<int>(rng.uniform_int(static_cast<std::uint32_t>(tau_)));
      turn_left_ = p.y() < 0.0;
    }
    return {speed_, speed_};
  }

 private:
  int tau_;
  double speed_;
  int turns_left_ = 0;
  bool avoiding_ = false;
  bool turn_left_ = false;
};

}  // namespace

std::unique_ptr<Behaviour> make_exploration(std::span<const double> p, const sim::Model& m) {
  return std::make_unique<Exploration>(static_cast<int>(p[0]), m.max_wheel_speed);
}

}  // namespace automode::fsm
