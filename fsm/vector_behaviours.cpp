// The behaviours that steer towards a target vector (docs/modules.md): phototaxis L - 5P,
// anti-phototaxis -L - 5P, attraction A(alpha) - 6P, repulsion -A(alpha) - 5P (alpha once,
// docs/modules.md). A target shorter than 0.1 becomes straight ahead (1, 0).
#include "fsm/behaviours.hpp"
#include "sim/model.hpp"
#include "sim/robot_data.hpp"

namespace automode::fsm {

namespace {

using sim::Vec2;

// light_sign L + neighbour_sign A(alpha) - obstacle_weight P.
class Steer final : public Behaviour {
 public:
  Steer(double light_sign, double neighbour_sign, double alpha, double obstacle_weight,
        double speed)
      : light_sign_(light_sign),
        neighbour_sign_(neighbour_sign),
        alpha_(alpha),
        obstacle_weight_(obstacle_weight),
        speed_(speed) {}

  Reads reads() const override {
    Reads r{sim::kSenseProximity, 0};
    if (light_sign_ != 0.0) r.now |= sim::kSenseLight;
    if (neighbour_sign_ != 0.0) r.window |= sim::kSenseMessages;  // the message buffer
    return r;
  }

  sim::Wheels step(const sim::RobotData& data, sim::Rng&) override {
    Vec2 target = -obstacle_weight_ * data.proximity();
    if (light_sign_ != 0.0) target += light_sign_ * data.light();
    if (neighbour_sign_ != 0.0) target += neighbour_sign_ * data.attraction(alpha_);
    if (target.norm() < 0.1) target = Vec2(1.0, 0.0);
    return sim::wheels_towards(target, speed_);
  }

 private:
  double light_sign_, neighbour_sign_, alpha_, obstacle_weight_, speed_;
};

}  // namespace

std::unique_ptr<Behaviour> make_phototaxis(std::span<const double>, const sim::Model& m) {
  return std::make_unique<Steer>(1.0, 0.0, 0.0, 5.0, m.max_wheel_speed);
}
std::unique_ptr<Behaviour> make_anti_phototaxis(std::span<const double>, const sim::Model& m) {
  return std::make_unique<Steer>(-1.0, 0.0, 0.0, 5.0, m.max_wheel_speed);
}
std::unique_ptr<Behaviour> make_attraction(std::span<const double> p, const sim::Model& m) {
  return std::make_unique<Steer>(0.0, 1.0, p[0], 6.0, m.max_wheel_speed);
}
std::unique_ptr<Behaviour> make_repulsion(std::span<const double> p, const sim::Model& m) {
  return std::make_unique<Steer>(0.0, -1.0, p[0], 5.0, m.max_wheel_speed);
}

}  // namespace automode::fsm
