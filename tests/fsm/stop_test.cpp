// Stop (docs/modules.md, "Behaviours"): both wheels at 0 whatever the robot perceives.
#include <gtest/gtest.h>

#include <vector>

#include "fsm/registry.hpp"
#include "sim/robot_data.hpp"
#include "tests/fsm/fsm_fixtures.hpp"

namespace automode::fsm {
namespace {

using namespace automode::fsm::testing;

constexpr int kStop = 1;

TEST(Stop, WheelsAreZeroWhateverTheInputs) {
  const std::vector<sim::RabMessage> messages = {{1, 5.0, 0.7}, {2, 12.0, -2.0}};
  sim::Readings busy = with_proximity({{0, 0.8}, {1, 0.4}}, with_light({{2, 0.9}}));
  busy.messages = messages;
  busy.ground = {0.0, 0.0, 0.0};
  auto b = behaviour(kStop);
  sim::Rng rng(1, 1);
  for (const sim::Readings& r : {blank(), busy}) {
    const sim::RobotData data = fed(r, 5);
    b->reset();
    for (int k = 0; k < 10; ++k) {
      const sim::Wheels w = b->step(data, rng);
      EXPECT_EQ(w.left, 0.0);
      EXPECT_EQ(w.right, 0.0);
    }
  }
}

TEST(Stop, DrawsNoRandomNumbers) {
  auto b = behaviour(kStop);
  sim::Rng used(3, 1), fresh(3, 1);
  const sim::RobotData data = fed(with_proximity({{0, 1.0}}));
  for (int k = 0; k < 10; ++k) b->step(data, used);
  EXPECT_EQ(used.next_u32(), fresh.next_u32());
}

}  // namespace
}  // namespace automode::fsm
