#pragma once
// A scripted controller for benches, tests and the smoke run: drive straight at v̄ and
// turn on the spot, away from the obstacle, while a front proximity reading exceeds 0.1.
#include "sim/controller.hpp"
#include "sim/model.hpp"

namespace automode::sim {

class Wanderer final : public Controller {
 public:
  explicit Wanderer(const Model& model) : speed_(model.max_wheel_speed) {}
  void reset(Rng&) override {}
  Wheels step(const Readings& r, Rng&) override {
    // Sensors 0, 1 face front-left, 6, 7 front-right.
    const double left = std::max(r.proximity[0], r.proximity[1]);
    const double right = std::max(r.proximity[6], r.proximity[7]);
    if (left > 0.1 || right > 0.1) {
      return left >= right ? Wheels{speed_, -speed_} : Wheels{-speed_, speed_};
    }
    return {speed_, speed_};
  }

 private:
  double speed_;
};

inline ControllerFactory wanderer_factory() {
  return [](int, const Model& model) { return std::make_unique<Wanderer>(model); };
}

}  // namespace automode::sim
