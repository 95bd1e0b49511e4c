// The tick (docs/model.md, "The tick"): actuate with the previous commands, physics,
// range-and-bearing routing on the new poses, then each robot senses and steps its controller.
#include "sim/world.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <vector>

#include "sim/wanderer.hpp"
#include "tests/support/scenes.hpp"

namespace automode::sim {
namespace {

using testing::Scene;
using testing::ScriptedController;

TEST(World, StepsOfAMission) {
  const Mission m = testing::mission("aggregation");
  const Model model = testing::reference_model();
  World w(m, model, 1);
  EXPECT_EQ(w.robot_count(), 20);
  EXPECT_EQ(w.steps_total(), 2500);
  EXPECT_EQ(w.steps_done(), 0);
  w.set_controllers(wanderer_factory());
  w.tick();
  EXPECT_EQ(w.steps_done(), 1);
  w.run_to_end();
  EXPECT_EQ(w.steps_done(), 2500);
  const RunResult r = run(m, model, wanderer_factory(), 1);
  EXPECT_TRUE(r.trace.empty());
  EXPECT_GE(r.score, 0.0);
  EXPECT_LE(r.score, 1.0);
}

TEST(World, ControllersSeeThisTicksPosesAndMessages) {
  const Model model = testing::reference_model();
  // Robot 0 drives along +x over the black spot at (0.55, 0); robot 1 stays and listens.
  Scene s(testing::mission("aggregation"), model, {{0.1, 0.0, 0.0}, {-0.1, 0.0, 0.0}});
  struct Seen {
    std::vector<RabMessage> messages;
    double ground = 0.0;
  };
  std::vector<Seen> heard_by_1, seen_by_0;
  s->set_controllers([&](int robot, const Model&) -> std::unique_ptr<Controller> {
    if (robot == 0) {
      return std::make_unique<ScriptedController>([&](int, const Readings& r) {
        seen_by_0.push_back({{}, r.ground[1]});
        return Wheels{0.12, 0.12};
      });
    }
    return std::make_unique<ScriptedController>([&](int, const Readings& r) {
      heard_by_1.push_back({{r.messages.begin(), r.messages.end()}, 0.0});
      return Wheels{};
    });
  });
  for (int t = 0; t < 60; ++t) {
    s->tick();
    const auto& p = s->poses();
    ASSERT_EQ(heard_by_1.size(), static_cast<std::size_t>(t + 1));
    const double d = std::hypot(p[0].x - p[1].x, p[0].y - p[1].y);
    // Routed on the poses after this tick's physics (the world has no loss here).
    if (d < model.rab_range) {
      ASSERT_EQ(heard_by_1.back().messages.size(), 1u) << "tick " << t;
      EXPECT_NEAR(heard_by_1.back().messages[0].range, 100 * d - 7, 1e-9) << "tick " << t;
    } else {
      EXPECT_TRUE(heard_by_1.back().messages.empty()) << "tick " << t;
    }
    // Sensed on the same poses.
    const double c = std::cos(p[0].theta), sn = std::sin(p[0].theta);
    const Vec2 under(p[0].x + 0.03 * c, p[0].y + 0.03 * sn);
    EXPECT_EQ(seen_by_0.back().ground, s.mission.floor_at(under)) << "tick " << t;
  }
  // Robot 0 did cross the spot and leave the range.
  EXPECT_TRUE(heard_by_1.back().messages.empty());
}

}  // namespace
}  // namespace automode::sim
