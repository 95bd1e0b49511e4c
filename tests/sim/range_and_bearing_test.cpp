// Range-and-bearing (docs/model.md, "Sensors"): a robot hears another within 0.7 m (centres) when
// no third robot or obstacle lies between them; each message is lost with probability 0.85; range =
// 100 d - 7 cm, bearing in the receiver's frame in [-pi, pi].
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "sim/world.hpp"
#include "tests/support/scenes.hpp"

namespace automode::sim {
namespace {

using testing::Scene;

// Robot 0 at a generic pose, robot 1 at distance d and bearing b in robot 0's frame.
constexpr double kHeading = 0.3;
std::vector<Pose> pair(double d, double b) {
  const Vec2 p0(0.1, -0.2);
  const Vec2 p1 = p0 + d * unit(kHeading + b);
  return {{p0.x(), p0.y(), kHeading}, {p1.x(), p1.y(), -1.0}};
}

TEST(RangeAndBearing, RangeIsCentreDistanceInCmMinusSeven) {
  const Model model = testing::reference_model();
  for (double d : {0.08, 0.3, 0.5, 0.699}) {
    Scene s(testing::mission("aggregation"), model, pair(d, 1.0));
    s->route_messages();
    ASSERT_EQ(s->messages_of(0).size(), 1u) << "d " << d;
    ASSERT_EQ(s->messages_of(1).size(), 1u) << "d " << d;
    EXPECT_EQ(s->messages_of(0)[0].sender, 1);
    EXPECT_EQ(s->messages_of(1)[0].sender, 0);
    EXPECT_NEAR(s->messages_of(0)[0].range, 100 * d - 7, 1e-9);
    EXPECT_NEAR(s->messages_of(1)[0].range, 100 * d - 7, 1e-9);
  }
}

TEST(RangeAndBearing, BearingInTheReceiversFrame) {
  const Model model = testing::reference_model();
  struct {
    double bearing;
    const char* what;
  } cases[] = {{kPi / 2, "left"},
               {-kPi / 2, "right"},
               {0.0, "ahead"},
               {0.8, "front-left"},
               {-2.5, "back-right"}};
  for (const auto& c : cases) {
    Scene s(testing::mission("aggregation"), model, pair(0.4, c.bearing));
    s->route_messages();
    ASSERT_EQ(s->messages_of(0).size(), 1u) << c.what;
    EXPECT_NEAR(s->messages_of(0)[0].bearing(), c.bearing, 1e-9) << c.what;
    // Robot 1 (heading -1) sees robot 0 in the opposite direction.
    EXPECT_NEAR(s->messages_of(1)[0].bearing(), wrap_signed(kHeading + c.bearing + kPi + 1.0), 1e-9)
        << c.what;
  }
  // Straight behind: +-pi, in range.
  Scene s(testing::mission("aggregation"), model, pair(0.4, kPi));
  s->route_messages();
  ASSERT_EQ(s->messages_of(0).size(), 1u);
  EXPECT_NEAR(std::abs(s->messages_of(0)[0].bearing()), kPi, 1e-9);
  EXPECT_LE(std::abs(s->messages_of(0)[0].bearing()), kPi);
}

TEST(RangeAndBearing, NothingBeyondSeventyCentimetres) {
  const Model model = testing::reference_model();
  for (double d : {0.7001, 0.75, 0.9}) {
    Scene s(testing::mission("aggregation"), model, pair(d, 0.5));
    s->route_messages();
    EXPECT_TRUE(s->messages_of(0).empty()) << "d " << d;
    EXPECT_TRUE(s->messages_of(1).empty()) << "d " << d;
  }
}

TEST(RangeAndBearing, ThirdRobotInBetweenBlocks) {
  const Model model = testing::reference_model();
  std::vector<Pose> poses = pair(0.5, 0.0);
  const Vec2 mid = 0.5 * (Vec2(poses[0].x, poses[0].y) + Vec2(poses[1].x, poses[1].y));
  const Vec2 side = unit(kHeading + kPi / 2);
  // On the line, then 3 cm aside (its body still crosses the line), then 4 cm aside (clear).
  for (double offset : {0.0, 0.03, 0.04}) {
    const Vec2 c = mid + offset * side;
    std::vector<Pose> three = poses;
    three.push_back({c.x(), c.y(), 0.0});
    Scene s(testing::mission("aggregation"), model, three);
    s->route_messages();
    std::vector<int> heard;
    for (const RabMessage& msg : s->messages_of(0)) heard.push_back(msg.sender);
    if (offset < model.radius) {
      EXPECT_EQ(heard, std::vector<int>{2}) << "offset " << offset;
    } else {
      EXPECT_EQ(heard.size(), 2u) << "offset " << offset;
    }
    // Robot 2 hears both ends.
    EXPECT_EQ(s->messages_of(2).size(), 2u);
  }
}

TEST(RangeAndBearing, ObstacleInBetweenBlocks) {
  const Model model = testing::reference_model();
  // Two robots 0.4 m apart on the x axis, a short wall across the line between them.
  const Mission m =
      testing::with_obstacle(testing::mission("aggregation"), {0.0, -0.1}, {0.0, 0.1});
  Scene s(m, model, {{-0.2, 0.0, 0.0}, {0.2, 0.0, kPi}});
  s->route_messages();
  EXPECT_TRUE(s->messages_of(0).empty());
  EXPECT_TRUE(s->messages_of(1).empty());
  // A wall beside the line does not.
  const Mission beside =
      testing::with_obstacle(testing::mission("aggregation"), {0.0, 0.05}, {0.0, 0.3});
  Scene t(beside, model, {{-0.2, 0.0, 0.0}, {0.2, 0.0, kPi}});
  t->route_messages();
  EXPECT_EQ(t->messages_of(0).size(), 1u);
  EXPECT_EQ(t->messages_of(1).size(), 1u);
}

TEST(RangeAndBearing, FifteenPercentOfMessagesArrive) {
  const Model model = testing::reference_model();
  Noise noise = testing::quiet();
  noise.rab_loss = true;
  Scene s(testing::mission("aggregation"), model, pair(0.3, 0.0), noise, 3);
  const int steps = 20000;
  int received = 0, both = 0;
  for (int t = 0; t < steps; ++t) {
    s->route_messages();
    s->next_step();  // each step draws its own losses
    for (int i = 0; i < 2; ++i) ASSERT_LE(s->messages_of(i).size(), 1u);
    received += static_cast<int>(s->messages_of(0).size() + s->messages_of(1).size());
    both += s->messages_of(0).size() == 1 && s->messages_of(1).size() == 1;
  }
  // 2 x 20000 messages, Binomial with p = 0.15: sd of the fraction 0.0018.
  EXPECT_NEAR(received / (2.0 * steps), 0.15, 0.01);
  // Losses are independent per direction: both arrive with probability 0.15^2 = 0.0225
  // (sd of the fraction 0.001).
  EXPECT_NEAR(both / static_cast<double>(steps), 0.0225, 0.005);
}

}  // namespace
}  // namespace automode::sim
