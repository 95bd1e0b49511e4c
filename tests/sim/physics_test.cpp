// Motion and collisions (docs/model.md, "Physics"): differential drive, the one-tick actuation
// delay, robot-robot and robot-wall contacts. Every test runs on both engines (planar and Bullet),
// which must pass the same physics tests; wheel noise is tested once (it is the world's).
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "sim/rng.hpp"
#include "sim/world.hpp"
#include "tests/support/scenes.hpp"
#include "tests/support/stats.hpp"

namespace automode::sim {

// What gtest shows for the parameter of Motion (ADL finds it next to the enum).
static void PrintTo(PhysicsEngine engine, std::ostream* os) {
  *os << (engine == PhysicsEngine::kPlanar ? "planar" : "Bullet");
}

namespace {

using testing::Scene;

// m, robot-robot and robot-wall. Neither engine corrects positions fully: the planar one,
// as the reference's dynamics2d, only stops approach, so a contact keeps the overlap of
// the substep it began in (the reference's runs leave up to 2.1 mm, docs/fidelity.md).
constexpr double kMaxOverlap = 0.003;

class Motion : public ::testing::TestWithParam<PhysicsEngine> {
 protected:
  Model model() const { return testing::with_engine(testing::reference_model(), GetParam()); }
  bool bullet() const { return GetParam() == PhysicsEngine::kBullet; }
};

std::string engine_name(const ::testing::TestParamInfo<PhysicsEngine>& info) {
  return info.param == PhysicsEngine::kPlanar ? "Planar" : "Bullet";
}

// Heading change, unwrapped, between consecutive poses.
double turned(const Pose& from, const Pose& to) { return wrap_signed(to.theta - from.theta); }

TEST_P(Motion, BothWheelsAtMaxSpeedForTenSecondsMoveOnePointTwoMetres) {
  const Model m = model();
  for (double heading : {0.0, 0.3, -2.0}) {
    const Vec2 start = -0.6 * unit(heading);
    Scene s(testing::mission("aggregation"), m, {{start.x(), start.y(), heading}});
    for (int t = 0; t < 100; ++t) {
      s->command(0, {0.12, 0.12});
      s->physics_step();
    }
    const Pose& p = s->poses()[0];
    const Vec2 moved = Vec2(p.x, p.y) - start;
    EXPECT_NEAR(moved.dot(unit(heading)), 1.2, 0.005) << "heading " << heading;
    EXPECT_NEAR(cross(unit(heading), moved), 0.0, 1e-4) << "heading " << heading;
    EXPECT_NEAR(turned({0, 0, heading}, p), 0.0, 1e-4) << "heading " << heading;
  }
}

TEST_P(Motion, OppositeWheelsRotateOnTheSpot) {
  const Model m = model();
  for (double v : {0.05, -0.03, 0.12}) {
    Scene s(testing::mission("aggregation"), m, {{0.1, 0.2, 0.5}});
    double total = 0.0;
    Pose before = s->poses()[0];
    for (int t = 0; t < 10; ++t) {
      s->command(0, {-v, v});
      s->physics_step();
      total += turned(before, s->poses()[0]);
      before = s->poses()[0];
    }
    // (v_r - v_l) / 0.053 rad/s for 1 s (the planar engine: for 99 of its 100 substeps,
    // since a substep moves with the velocity the last one solved).
    const double expected = 2 * v / 0.053;
    EXPECT_NEAR(total, expected, 0.015 * std::abs(expected)) << "v " << v;
    EXPECT_NEAR(s->poses()[0].x, 0.1, 1e-3) << "v " << v;
    EXPECT_NEAR(s->poses()[0].y, 0.2, 1e-3) << "v " << v;
  }
}

TEST_P(Motion, TurningRateOfUnequalWheels) {
  const Model m = model();
  Scene s(testing::mission("aggregation"), m, {{0.0, 0.0, 0.0}});
  double total = 0.0;
  Pose before = s->poses()[0];
  for (int t = 0; t < 10; ++t) {
    s->command(0, {0.02, 0.08});
    s->physics_step();
    total += turned(before, s->poses()[0]);
    before = s->poses()[0];
  }
  EXPECT_NEAR(total, 0.06 / 0.053, 0.01 * 0.06 / 0.053);
}

TEST_P(Motion, CommandedSpeedActsOneTickLater) {
  const Model m = model();
  const Pose start{0.0, 0.0, 0.4};
  Scene s(testing::mission("aggregation"), m, {start});
  // Every controller step commands full speed ahead.
  s->set_controllers(testing::constant({0.12, 0.12}));
  s->tick();
  // The first tick's physics ran with the initial (zero) wheels (Debian's Bullet stores
  // poses in single precision: 0.4 rad comes back as 0.39999992).
  const double exact = bullet() ? 1e-6 : 0.0;
  EXPECT_NEAR(s->poses()[0].x, start.x, exact);
  EXPECT_NEAR(s->poses()[0].y, start.y, exact);
  EXPECT_NEAR(s->poses()[0].theta, start.theta, exact);
  s->tick();
  const double moved = std::hypot(s->poses()[0].x, s->poses()[0].y);
  if (bullet()) {
    EXPECT_GT(moved, 0.008);  // the drive force accelerates over a few substeps
    EXPECT_LE(moved, 0.012 + 1e-9);
  } else {
    // 1.5 N on 0.4 kg: 0.0375 m/s more per 0.01-s substep, each substep moving with the
    // velocity the last one reached: 0 + 0.0375 + 0.075 + 0.1125 + 6 x 0.12, times 0.01 s.
    EXPECT_NEAR(moved, 0.00945, 1e-12);
  }
}

TEST_P(Motion, CommandOnlyActsAtTheNextPhysicsStep) {
  const Model m = model();
  Scene s(testing::mission("aggregation"), m, {{0.0, 0.0, 0.0}});
  s->command(0, {0.12, 0.12});
  EXPECT_EQ(s->poses()[0].x, 0.0);
  s->physics_step();
  EXPECT_GT(s->poses()[0].x, 0.008);
  // A stop command: the robot stops (Bullet: within the drive's deceleration).
  s->command(0, {0.0, 0.0});
  for (int t = 0; t < 3; ++t) s->physics_step();
  const double x = s->poses()[0].x;
  s->physics_step();
  EXPECT_NEAR(s->poses()[0].x, x, 1e-9);
}

TEST_P(Motion, RobotsDrivingIntoEachOtherDoNotOverlap) {
  const Model m = model();
  Scene s(testing::mission("aggregation"), m, {{-0.2, 0.0, 0.0}, {0.2, 0.0, kPi}});
  double worst = 0.0;
  for (int t = 0; t < 60; ++t) {
    s->command(0, {0.12, 0.12});
    s->command(1, {0.12, 0.12});
    s->physics_step();
    worst = std::max(worst, testing::robot_overlap(m.radius, s->poses()));
  }
  EXPECT_LE(worst, kMaxOverlap);
  // They met and push against each other.
  EXPECT_LT(std::hypot(s->poses()[0].x - s->poses()[1].x, s->poses()[0].y - s->poses()[1].y),
            2 * m.radius + 0.001);
}

TEST_P(Motion, CrowdDrivingToTheCentreDoesNotOverlap) {
  const Model m = model();
  std::vector<Pose> ring;
  for (int i = 0; i < 20; ++i) {
    const double a = 2 * kPi * i / 20;
    ring.push_back({0.5 * std::cos(a), 0.5 * std::sin(a), wrap_signed(a + kPi)});
  }
  Scene s(testing::mission("aggregation"), m, ring);
  double worst = 0.0;
  for (int t = 0; t < 100; ++t) {
    for (int i = 0; i < 20; ++i) s->command(i, {0.12, 0.12});
    s->physics_step();
    worst = std::max(worst, testing::robot_overlap(m.radius, s->poses()));
  }
  RecordProperty("worst_overlap_m", std::to_string(worst));
  EXPECT_LE(worst, kMaxOverlap) << "planar.iterations = " << m.planar_iterations
                                << ", planar.substeps = " << m.planar_substeps;
}

TEST_P(Motion, RobotDrivingAtAWallStopsAtIt) {
  const Model m = model();
  const Mission mission = testing::mission("aggregation");
  // Straight at the +x wall, at a wall at 60 degrees, and into the corner at 15 degrees.
  for (double heading : {0.0, kPi / 3, kPi / 12}) {
    const Vec2 start = 0.9 * unit(heading);
    Scene s(mission, m, {{start.x(), start.y(), heading}});
    double worst = 0.0;
    for (int t = 0; t < 50; ++t) {
      s->command(0, {0.12, 0.12});
      s->physics_step();
      worst = std::max(worst, testing::arena_wall_overlap(mission, m.radius, s->poses()));
    }
    EXPECT_LE(worst, kMaxOverlap) << "heading " << heading;
    // It got to the wall: touching (to 1 mm).
    EXPECT_GE(testing::arena_wall_overlap(mission, m.radius, s->poses()), -0.001)
        << "heading " << heading;
  }
}

// Random driving of 20 robots (noisy wheels): nobody leaves the arena or overlaps a wall.
void random_driving(const Model& m, int steps) {
  const Mission mission = testing::mission("aggregation");
  World w(mission, m, 17, Noise{});
  Rng rng(99, 1);
  std::vector<Wheels> cmd(20);
  double wall = 0.0, robots = 0.0;
  for (int t = 0; t < steps; ++t) {
    if (t % 10 == 0) {
      for (Wheels& c : cmd) {
        const double v = m.max_wheel_speed;
        c = rng.bernoulli(0.5) ? Wheels{v, v} : Wheels{rng.uniform(-v, v), rng.uniform(-v, v)};
      }
    }
    for (int i = 0; i < 20; ++i) w.command(i, cmd[static_cast<std::size_t>(i)]);
    w.physics_step();
    for (const Pose& p : w.poses()) {
      ASSERT_TRUE(std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.theta));
    }
    wall = std::max(wall, testing::arena_wall_overlap(mission, m.radius, w.poses()));
    robots = std::max(robots, testing::robot_overlap(m.radius, w.poses()));
    ASSERT_LE(wall, kMaxOverlap) << "tick " << t;
  }
  ::testing::Test::RecordProperty("worst_wall_overlap_m", std::to_string(wall));
  ::testing::Test::RecordProperty("worst_robot_overlap_m", std::to_string(robots));
  EXPECT_LE(robots, kMaxOverlap);
}

TEST_P(Motion, NeverLeavesTheArenaWhileDrivingRandomly) {
  // 10,000 ticks on both engines (Bullet: about 2 s in Release).
  random_driving(model(), 10000);
}

INSTANTIATE_TEST_SUITE_P(Engines, Motion,
                         ::testing::Values(PhysicsEngine::kPlanar, PhysicsEngine::kBullet),
                         engine_name);

TEST(PlanarMotion, DrivingRobotPushesAStoppedOne) {
  // As dynamics2d: the contact is inelastic between equal masses, so both go on at half the
  // pusher's speed, the pusher's drive pushing with its capped force and the stopped
  // robot's holding back with the same cap. (Not on Bullet, whose solver lets the stopped
  // robot's drive hold it.)
  const Model m = testing::reference_model();
  Scene s(testing::mission("aggregation"), m, {{-0.2, 0.0, 0.0}, {0.0, 0.0, 0.0}});
  for (int t = 0; t < 50; ++t) {
    s->command(0, {0.12, 0.12});
    s->command(1, {0.0, 0.0});
    s->physics_step();
    ASSERT_LE(testing::robot_overlap(m.radius, s->poses()), kMaxOverlap);
  }
  // Robot 0 would drive 49 x 0.012 = 0.588 m; it meets robot 1 after 0.13 m, then each
  // overlap is split half and half, so the pair goes on at half speed: robot 1 moves
  // about (0.588 - 0.13) / 2 = 0.229 m.
  EXPECT_NEAR(s->poses()[1].x, 0.229, 0.01);
  EXPECT_NEAR(s->poses()[1].y, 0.0, 1e-9);
  EXPECT_NEAR(s->poses()[1].x - s->poses()[0].x, 2 * m.radius, kMaxOverlap);
}

TEST(WheelNoise, MultiplicativeNormalFivePercentPerWheel) {
  const Model m = testing::reference_model();
  Noise noise = testing::quiet();
  noise.wheels = true;
  Scene s(testing::mission("aggregation"), m, {{0.0, 0.0, 0.0}}, noise, 21);
  const double v = m.max_wheel_speed;
  const int n = 5000;
  std::vector<double> left, right;
  double sum_lr = 0.0;
  for (int t = 0; t < n; ++t) {
    s->command(0, {v, v});
    const Wheels w = s->wheels(0);
    left.push_back(w.left / v - 1);
    right.push_back(w.right / v - 1);
    sum_lr += left.back() * right.back();
  }
  const auto l = testing::moments(left), r = testing::moments(right);
  // sd 0.05: the mean's sd is 0.0007, the sd's 0.0005.
  EXPECT_NEAR(l.mean, 0.0, 0.003);
  EXPECT_NEAR(r.mean, 0.0, 0.003);
  EXPECT_NEAR(std::sqrt(l.variance), 0.05, 0.0025);
  EXPECT_NEAR(std::sqrt(r.variance), 0.05, 0.0025);
  // Independent wheels: correlation ~ N(0, 1/n), sd 0.014.
  EXPECT_NEAR(sum_lr / n / std::sqrt(l.variance * r.variance), 0.0, 0.06);
  auto normal_cdf = [](double x) { return 0.5 * std::erfc(-x / (0.05 * std::sqrt(2.0))); };
  EXPECT_LT(testing::ks_statistic(left, normal_cdf), testing::ks_critical(0.001, left.size()));
  EXPECT_LT(testing::ks_statistic(right, normal_cdf), testing::ks_critical(0.001, right.size()));
  // No clamping after noise: some commands at v̄ come out faster than v̄.
  EXPECT_GT(l.max, 0.05);
  EXPECT_GT(r.max, 0.05);
}

TEST(WheelNoise, OffMeansExactSpeeds) {
  Model m = testing::reference_model();
  // Switched off in the world...
  Scene quiet(testing::mission("aggregation"), m, {{0.0, 0.0, 0.0}});
  quiet->command(0, {0.1, 0.05});
  EXPECT_EQ(quiet->wheels(0).left, 0.1);
  EXPECT_EQ(quiet->wheels(0).right, 0.05);
  // ... or in the model.
  m.wheel_noise = 0.0;
  Scene noiseless(testing::mission("aggregation"), m, {{0.0, 0.0, 0.0}}, Noise{});
  noiseless->command(0, {0.1, 0.05});
  EXPECT_EQ(noiseless->wheels(0).left, 0.1);
  EXPECT_EQ(noiseless->wheels(0).right, 0.05);
}

}  // namespace
}  // namespace automode::sim
