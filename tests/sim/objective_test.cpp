// Objectives (docs/missions.md, "Objectives"): aggregation scores the fuller spot's share of the
// robots; foraging counts deliveries (a source gives one item, the nest takes it).
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "sim/world.hpp"
#include "tests/support/scenes.hpp"

namespace automode::sim {
namespace {

using testing::Scene;

// `count` robots spaced 8 cm apart in a row centred at `c` (none overlapping).
void row(std::vector<Pose>& poses, Vec2 c, int count) {
  for (int k = 0; k < count; ++k)
    poses.push_back({c.x() + 0.08 * (k - (count - 1) / 2.0), c.y(), 0.0});
}

// Spots r = 0.3 at (+-0.55, 0). The others wait in a row along y = 0.8.
std::vector<Pose> aggregation_poses(int right, int left) {
  std::vector<Pose> poses;
  for (int k = 0; k < right; ++k) {
    poses.push_back({0.55 + 0.2 * std::cos(0.6 * k), 0.2 * std::sin(0.6 * k), 0.0});
  }
  for (int k = 0; k < left; ++k) {
    poses.push_back({-0.55 + 0.2 * std::cos(0.6 * k), 0.2 * std::sin(0.6 * k), 0.0});
  }
  row(poses, {0.0, 0.8}, 20 - right - left);
  return poses;
}

TEST(Aggregation, ScoreIsTheFullerSpotsShare) {
  const Model model = testing::reference_model();
  const Mission m = testing::mission("aggregation");
  struct {
    int right, left;
    double score;
  } cases[] = {{0, 0, 0.0}, {7, 4, 0.35}, {4, 7, 0.35}, {10, 10, 0.5}, {1, 0, 0.05}, {0, 9, 0.45}};
  for (const auto& c : cases) {
    Scene s(m, model, aggregation_poses(c.right, c.left));
    ASSERT_EQ(s->robot_count(), 20);
    ASSERT_LE(testing::robot_overlap(model.radius, s->poses()), 0.0);
    EXPECT_DOUBLE_EQ(s->score(), c.score) << c.right << " right, " << c.left << " left";
  }
  // All 20 robots in one spot.
  std::vector<Pose> packed;
  for (int k = 0; k < 20; ++k)
    packed.push_back({-0.55 + 0.08 * (k % 5 - 2), 0.08 * (k / 5 - 1.5), 0.0});
  Scene all(m, model, packed);
  EXPECT_DOUBLE_EQ(all->score(), 1.0);
}

TEST(Aggregation, TheCentreCounts) {
  const Model model = testing::reference_model();
  const Mission m = testing::mission("aggregation");
  // A body overlapping the spot whose centre is outside does not count.
  std::vector<Pose> poses = aggregation_poses(0, 0);
  poses[0] = {0.55 + 0.29, 0.0, 0.0};
  poses[1] = {-0.55 - 0.31, 0.0, 0.0};
  Scene s(m, model, poses);
  EXPECT_DOUBLE_EQ(s->score(), 1.0 / 20);
}

TEST(Aggregation, ScoreIsTakenAtTheCurrentPoses) {
  const Model model = testing::reference_model();
  const Mission m = testing::mission("aggregation");
  Scene s(m, model, aggregation_poses(5, 0));
  s->set_controllers(testing::stop());
  s->tick();
  EXPECT_DOUBLE_EQ(s->score(), 0.25);
  s->set_poses(aggregation_poses(2, 3));
  EXPECT_DOUBLE_EQ(s->score(), 0.15);
}

// Foraging: sources r = 0.15 at (+-0.75, 0), nest y <= -0.6.
class Foraging : public ::testing::Test {
 protected:
  Foraging() : scene_(testing::mission("foraging"), testing::reference_model(), {kMiddle}) {
    scene_->set_controllers(testing::stop());
  }
  // Puts the robot at p for one tick (it stays there: its controller stops).
  void visit(const Pose& p) {
    scene_->set_poses({p});
    scene_->tick();
  }
  int deliveries() { return scene_->deliveries(); }

  static constexpr Pose kMiddle{0.0, 0.0, 0.0};
  static constexpr Pose kSourceRight{0.75, 0.05, 1.0};
  static constexpr Pose kSourceLeft{-0.75, -0.1, 2.0};
  static constexpr Pose kNest{0.1, -0.8, -1.0};
  testing::Scene scene_;
};

TEST_F(Foraging, SourceNestSourceNestDeliversTwice) {
  visit(kSourceRight);
  EXPECT_EQ(deliveries(), 0);
  visit(kMiddle);
  visit(kNest);
  EXPECT_EQ(deliveries(), 1);
  visit(kMiddle);
  visit(kSourceLeft);
  visit(kMiddle);
  visit(kNest);
  EXPECT_EQ(deliveries(), 2);
  EXPECT_DOUBLE_EQ(scene_->score(), 2.0);
}

TEST_F(Foraging, NestWithoutASourceDeliversNothing) {
  visit(kNest);
  visit(kMiddle);
  visit(kNest);
  EXPECT_EQ(deliveries(), 0);
  EXPECT_DOUBLE_EQ(scene_->score(), 0.0);
}

TEST_F(Foraging, OneItemPerVisit) {
  // Staying in a source picks up one item only; staying in the nest delivers it once.
  visit(kSourceRight);
  visit(kSourceRight);
  visit(kSourceLeft);
  visit(kNest);
  visit(kNest);
  visit(kNest);
  EXPECT_EQ(deliveries(), 1);
  // Just outside the nest and the source.
  visit({0.75 + 0.16, 0.0, 0.0});
  visit({0.0, -0.59, 0.0});
  EXPECT_EQ(deliveries(), 1);
}

TEST(ForagingRun, DrivingFromTheSourceIntoTheNestDelivers) {
  const Model model = testing::reference_model();
  // Heading -y from inside the right source: the nest (y <= -0.6) is 0.594 m away.
  Scene s(testing::mission("foraging"), model, {{0.75, -0.006, -kPi / 2}});
  s->set_controllers(testing::constant({0.12, 0.12}));
  int first_delivery = -1;
  for (int t = 1; t <= 60; ++t) {
    s->tick();
    if (first_delivery < 0 && s->deliveries() == 1) first_delivery = t;
  }
  EXPECT_EQ(s->deliveries(), 1);
  // The command acts one tick late: after tick t, y = -0.006 - 0.012 (t - 1), so the
  // robot is in the nest from tick 51 (y = -0.606).
  EXPECT_EQ(first_delivery, 51);
}

}  // namespace
}  // namespace automode::sim
