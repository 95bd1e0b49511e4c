// Stop (id 1): both wheels at 0.
#include "fsm/behaviours.hpp"

namespace automode::fsm {

namespace {

class Stop final : public Behaviour {
 public:
  sim::Wheels step(const sim::RobotData&, sim::Rng&) override { return {0.0, 0.0}; }
  Reads reads() const override { return {}; }
};

}  // namespace

std::unique_ptr<Behaviour> make_stop(std::span<const double>, const sim::Model&) {
  return std::make_unique<Stop>();
}

}  // namespace automode::fsm
