// The pseudo-reality model features in a world (docs/pseudo-reality.md): each changes what it
// should and nothing else, a feature that is off leaves a reference run bit-identical, and the five
// files of sim/models/pseudo-reality/ load with their settings.
#include <gtest/gtest.h>
#include <unistd.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>
#include <vector>

#include "sim/error.hpp"
#include "sim/perturbation.hpp"
#include "sim/wanderer.hpp"
#include "sim/world.hpp"
#include "tests/support/scenes.hpp"
#include "tests/support/stats.hpp"
#include "tests/support/temp_dir.hpp"

namespace automode::sim {
namespace {

using testing::Scene;
using Shape = DistortionSpec::Shape;
using Factor = DistortionSpec::Factor;
constexpr double kDeg = kPi / 180.0;

Model pseudo_reality(const std::string& file) {
  return load_model(testing::source_path("sim/models/pseudo-reality/" + file));
}

Model reference_with(const std::function<void(Model&)>& edit) {
  Model m = testing::reference_model();
  edit(m);
  return m;
}

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof(double)) == 0; }

// ---------------------------------------------------------------------------------------
// The five files.

TEST(PseudoRealityFiles, AllFiveLoadWithTheirSettings) {
  const Model ref = testing::reference_model();

  const Model pr1 = pseudo_reality("pr1-noise.toml");
  EXPECT_EQ(pr1.wheel_noise, 0.15);
  EXPECT_EQ(pr1.light_noise, 0.90);
  EXPECT_EQ(pr1.rab_loss, 0.90);
  EXPECT_EQ(pr1.prox_noise, ref.prox_noise);
  EXPECT_EQ(pr1.ground_noise, ref.ground_noise);
  EXPECT_EQ(pr1.physics, PhysicsEngine::kPlanar);
  EXPECT_FALSE(switches_of(pr1.perturbation).any());

  const Model pr2 = pseudo_reality("pr2-distortions.toml");
  const PerturbationSpec& p2 = pr2.perturbation;
  EXPECT_EQ(p2.wheel_distortion.shape, Shape::kEither);
  EXPECT_EQ(p2.wheel_distortion.alpha, 0.3);
  EXPECT_EQ(p2.wheel_distortion.factor, Factor::kRobot);
  EXPECT_EQ(p2.wheel_distortion.power, 2.0);
  EXPECT_EQ(p2.proximity_distortion.factor, Factor::kOwn);
  EXPECT_EQ(p2.proximity_distortion.alpha, 1.0);
  EXPECT_EQ(p2.rab_range_distortion.factor, Factor::kRobot);
  EXPECT_EQ(p2.rab_range_distortion.alpha, 1.0);
  EXPECT_NEAR(pr2.rab_bearing_noise, 10.0 * kDeg, 1e-15);
  EXPECT_NEAR(pr2.rab_bearing_noise_limit, 30.0 * kDeg, 1e-15);
  EXPECT_EQ(pr2.rab_loss, 0.85);
  EXPECT_EQ(p2.rab_loss_offset.lo, 0.0);
  EXPECT_EQ(p2.rab_loss_offset.hi, 0.05);
  EXPECT_EQ(pr2.wheel_noise, ref.wheel_noise);

  const Model pr3 = pseudo_reality("pr3-biases.toml");
  const PerturbationSpec& p3 = pr3.perturbation;
  EXPECT_EQ(p3.wheel_gain_left.lo, 0.92);
  EXPECT_EQ(p3.wheel_gain_right.hi, 1.08);
  EXPECT_EQ(p3.proximity_gain.lo, 0.7);
  EXPECT_EQ(p3.proximity_gain.hi, 1.3);
  EXPECT_TRUE(p3.proximity_offset.is(0.03));
  EXPECT_EQ(p3.light_gain.lo, 0.7);
  EXPECT_EQ(p3.light_gain.hi, 1.0);
  EXPECT_TRUE(p3.light_offset.is(0.05));
  EXPECT_TRUE(p3.ground_gain.is(1.0));
  EXPECT_EQ(p3.ground_offset.lo, -0.01);
  EXPECT_EQ(p3.ground_offset.hi, 0.01);
  EXPECT_EQ(p3.rab_range_gain.lo, 0.9);
  EXPECT_EQ(p3.rab_range_gain.hi, 1.2);
  EXPECT_NEAR(p3.rab_bearing_offset.lo, -10.0 * kDeg, 1e-15);
  EXPECT_NEAR(p3.rab_bearing_offset.hi, 10.0 * kDeg, 1e-15);

  const Model pr4 = pseudo_reality("pr4-physics.toml");
  EXPECT_EQ(pr4.physics, PhysicsEngine::kBullet);
  EXPECT_EQ(pr4.bullet_robot_friction, 0.3);
  EXPECT_EQ(pr4.bullet_robot_restitution, 0.3);
  EXPECT_EQ(pr4.bullet_restitution_threshold, 0.0);
  EXPECT_EQ(pr4.motor_lag, 0.1);
  EXPECT_EQ(pr4.prox_noise, ref.prox_noise);
  EXPECT_EQ(pr4.wheel_noise, ref.wheel_noise);
  EXPECT_FALSE(switches_of(pr4.perturbation).any());

  const Model pr5 = pseudo_reality("pr5-rab.toml");
  EXPECT_TRUE(pr5.rab_range_noise.enabled);
  EXPECT_EQ(pr5.rab_range_noise.table.size(), 9u);
  EXPECT_EQ(pr5.rab_range_noise.a, 9.06422181283387);
  EXPECT_EQ(pr5.rab_range_noise.b, -0.00565074879677167);
  EXPECT_EQ(pr5.rab_position_noise, 0.05);
  ASSERT_EQ(pr5.rab_loss_by_distance.size(), 2u);
  EXPECT_EQ(pr5.rab_loss_by_distance[0], (std::array<double, 2>{0.0, 0.80}));
  EXPECT_EQ(pr5.rab_loss_by_distance[1], (std::array<double, 2>{0.7, 0.95}));

  // The reference: every feature off.
  EXPECT_FALSE(switches_of(ref.perturbation).any());
  EXPECT_EQ(ref.motor_lag, 0.0);
  EXPECT_FALSE(ref.bullet_robot_friction.has_value());
  EXPECT_FALSE(ref.bullet_robot_restitution.has_value());
  EXPECT_TRUE(ref.rab_loss_by_distance.empty());
  EXPECT_EQ(ref.rab_bearing_noise, 0.0);
  EXPECT_EQ(ref.rab_position_noise, 0.0);
  EXPECT_FALSE(ref.rab_range_noise.enabled);
}

// A whole run on each file works and repeats bit for bit.
TEST(PseudoRealityFiles, RunsAreReproducible) {
  for (const char* file : {"pr1-noise.toml", "pr2-distortions.toml", "pr3-biases.toml",
                           "pr4-physics.toml", "pr5-rab.toml"}) {
    const Model model = pseudo_reality(file);
    Mission mission = testing::mission("aggregation");
    mission.duration = model.physics == PhysicsEngine::kBullet ? 10.0 : 50.0;
    RunOptions o;
    o.trace = true;
    const RunResult a = run(mission, model, wanderer_factory(), 21, o);
    const RunResult b = run(mission, model, wanderer_factory(), 21, o);
    EXPECT_EQ(testing::hash_poses(a.trace.back()), testing::hash_poses(b.trace.back())) << file;
    EXPECT_NE(testing::hash_poses(a.trace.front()), testing::hash_poses(a.trace.back())) << file;
  }
}

// ---------------------------------------------------------------------------------------
// A disabled feature changes nothing: reference runs stay bit-identical.

// A controller whose wheels depend on every reading (proximity, light, ground, every
// message's range, bearing and sender) and on its random stream: any change of a reading
// or of a draw changes its trajectory.
class Probe final : public Controller {
 public:
  explicit Probe(const Model& model) : speed_(model.max_wheel_speed) {}
  void reset(Rng&) override {}
  Wheels step(const Readings& r, Rng& rng) override {
    double s = 0.0;
    for (std::size_t k = 0; k < 8; ++k)
      s += (r.proximity[k] + 0.1 * r.light[k]) * static_cast<double>(k + 1);
    for (std::size_t k = 0; k < 3; ++k) s += 0.3 * r.ground[k] * static_cast<double>(k + 1);
    for (const RabMessage& m : r.messages) s += 0.01 * m.range + m.bearing() + 0.1 * m.sender;
    const double turn = 0.5 * speed_ * std::sin(7.0 * s) + 0.02 * speed_ * (rng.uniform() - 0.5);
    return {0.8 * speed_ - turn, 0.8 * speed_ + turn};
  }

 private:
  double speed_;
};

ControllerFactory probe() {
  return [](int, const Model& m) { return std::make_unique<Probe>(m); };
}

std::uint64_t trace_hash(const RunResult& r) {
  std::uint64_t h = 0;
  for (const auto& poses : r.trace) h = h * 31 + testing::hash_poses(poses);
  return h;
}

RunResult probe_run(const char* mission_name, const Model& model, std::uint32_t seed) {
  Mission mission = testing::mission(mission_name);
  if (model.physics == PhysicsEngine::kBullet) mission.duration = 30.0;
  RunOptions o;
  o.trace = true;
  return run(mission, model, probe(), seed, o);
}

// Hashes of the whole traces of reference runs, recorded before the pseudo-reality features
// existed (commit 3bb186a), re-recorded when the noise became counter-based and the
// simulator was sped up (docs/model.md, "Noise") and when the planar engine became
// dynamics2d's impulse solver and proximity rays stopped seeing bodies they start inside
// (docs/fidelity.md): the features cost the reference nothing.
// If a deliberate change of the reference simulation alters them, re-record them (and say
// so in the commit).
TEST(DisabledFeatures, ReferenceRunsAreThoseOfTheSimulatorBeforeTheFeatures) {
  const Model planar = testing::reference_model();
  const Model bullet = testing::with_engine(planar, PhysicsEngine::kBullet);
  EXPECT_EQ(trace_hash(probe_run("aggregation", planar, 42)), 0x6cac8eb2c3315aa0ull);
  EXPECT_EQ(trace_hash(probe_run("foraging", planar, 42)), 0x7d3aba6bc0f11475ull);
  EXPECT_EQ(trace_hash(probe_run("aggregation", bullet, 42)), 0x8136086fefb77b13ull);
  EXPECT_EQ(trace_hash(probe_run("foraging", bullet, 42)), 0x837e95603f05b4adull);
}

namespace fs = std::filesystem;

// A fresh folder (mkdtemp, tests/support/temp_dir.hpp) removed at the end of the test.
class TempDir {
 public:
  explicit TempDir(const std::string& name) : dir_(name) {}
  std::string write(const std::string& file, const std::string& text) const {
    const std::string p = dir_.file(file);
    std::ofstream(p, std::ios::binary) << text;
    return p;
  }

 private:
  testing::TempDir dir_;
};

// Every feature written out with an off value that differs in form from the reference's
// (shape set but alpha 0, a fixed identity range, a truncation limit, a zero lag...).
TEST(DisabledFeatures, ExplicitOffValuesGiveTheReferenceRun) {
  TempDir dir("disabled_features");
  const std::string path = dir.write("off.toml", "inherit = \"" + reference_model_path() + R"("
[wheels]
motor_lag = 0.0
[range_and_bearing]
loss_by_distance = []
bearing_noise_sd_deg = 0.0
bearing_noise_limit_deg = 30.0
position_noise_sd = 0.0
[range_and_bearing.empirical_range_noise]
enabled = false
[bullet]
robot_friction = "product"
[perturbation]
wheel_gain_left = [1.0, 1.0]
proximity_gain = [1, 1]
ground_offset = [0.0, 0.0]
wheel_distortion = { shape = "either", alpha = 0.0, factor = "robot", power = 2.0 }
proximity_distortion = { shape = "concave", alpha = 0.0, factor = "own", power = 1.0 }
rab_loss_offset = [0.0, 0.0]
)");
  const Model off = load_model(path);
  const Model ref = testing::reference_model();
  for (const char* mission : {"aggregation", "foraging"}) {
    EXPECT_EQ(trace_hash(probe_run(mission, off, 7)), trace_hash(probe_run(mission, ref, 7)))
        << mission;
  }
  const Model off_bullet = testing::with_engine(off, PhysicsEngine::kBullet);
  const Model ref_bullet = testing::with_engine(ref, PhysicsEngine::kBullet);
  EXPECT_EQ(trace_hash(probe_run("aggregation", off_bullet, 7)),
            trace_hash(probe_run("aggregation", ref_bullet, 7)));
}

// ---------------------------------------------------------------------------------------
// Wheels.

// Least-squares circle through the points (Kasa's fit): centre and radius.
std::pair<Vec2, double> fit_circle(const std::vector<Pose>& poses) {
  Eigen::MatrixXd a(static_cast<Eigen::Index>(poses.size()), 3);
  Eigen::VectorXd b(static_cast<Eigen::Index>(poses.size()));
  for (std::size_t k = 0; k < poses.size(); ++k) {
    const auto row = static_cast<Eigen::Index>(k);
    a(row, 0) = poses[k].x;
    a(row, 1) = poses[k].y;
    a(row, 2) = 1.0;
    b(row) = -(poses[k].x * poses[k].x + poses[k].y * poses[k].y);
  }
  const Eigen::Vector3d s = a.colPivHouseholderQr().solve(b);
  const Vec2 centre(-s(0) / 2.0, -s(1) / 2.0);
  return {centre, std::sqrt(centre.squaredNorm() - s(2))};
}

// With v_L = 1.1 v and v_R = v a straight command drives a circle of radius
// R = (L/2)(v_L + v_R)/(v_L - v_R) = 0.0265 x 21 = 0.5565 m, clockwise (right turn).
TEST(WheelGain, LeftGainCurvesAStraightDriveByTheKinematicRadius) {
  const double v = 0.1, gain = 1.1;
  for (bool left : {true, false}) {
    const Model model = reference_with([&](Model& m) {
      (left ? m.perturbation.wheel_gain_left : m.perturbation.wheel_gain_right) = {gain, gain};
    });
    const double vl = left ? gain * v : v, vr = left ? v : gain * v;
    const double radius = model.wheel_separation / 2.0 * (vl + vr) / std::abs(vl - vr);
    EXPECT_NEAR(radius, 0.5565, 1e-12);
    // Start on the circle around the origin, heading along it.
    const double y0 = left ? radius : -radius;
    Scene s(testing::mission("aggregation"), model, {{0.0, y0, 0.0}});
    const double omega = (vr - vl) / model.wheel_separation;
    const int ticks = static_cast<int>(2.0 * kPi / std::abs(omega) / model.control_step);
    std::vector<Pose> path;
    for (int t = 0; t < ticks; ++t) {
      s->command(0, {v, v});
      EXPECT_DOUBLE_EQ(s->wheels(0).left, vl);
      EXPECT_DOUBLE_EQ(s->wheels(0).right, vr);
      s->physics_step();
      path.push_back(s->poses()[0]);
    }
    const auto [centre, fitted] = fit_circle(path);
    // The planar engine moves along chords, each along the heading at the start of its
    // tick: the vertices lie on a circle of radius (v dt) / (2 sin(w dt / 2)) (2e-5
    // relative above R here) whose centre is half a chord (v dt / 2) off the origin.
    EXPECT_NEAR(fitted, radius, 1e-3 * radius) << (left ? "left" : "right");
    const double chord = 0.5 * (vl + vr) * model.control_step;
    EXPECT_NEAR(centre.norm(), chord / 2.0, 1e-4) << (left ? "left" : "right");
    // Clockwise for a faster left wheel: the heading decreases.
    EXPECT_EQ(omega < 0.0, left);
  }
}

TEST(WheelGain, GainMultipliesTheNoisyCommandOfThatRobotOnly) {
  const Model ref = testing::reference_model();
  const Model biased = pseudo_reality("pr3-biases.toml");
  const std::vector<Pose> poses = {{0.0, 0.0, 0.0}, {0.5, 0.0, 1.0}};
  Scene a(testing::mission("aggregation"), ref, poses, Noise{}, 4);
  Scene b(testing::mission("aggregation"), biased, poses, Noise{}, 4);
  for (int i = 0; i < 2; ++i) {
    const Wheels w{0.1, -0.04};
    a->command(i, w);
    b->command(i, w);
    // The same noise draws (the robot stream is untouched by the perturbations).
    EXPECT_NEAR(b->wheels(i).left, a->wheels(i).left * b->perturbation(i).wheel_gain[0], 1e-15);
    EXPECT_NEAR(b->wheels(i).right, a->wheels(i).right * b->perturbation(i).wheel_gain[1], 1e-15);
    EXPECT_NE(b->perturbation(i).wheel_gain[0], b->perturbation(i).wheel_gain[1]);
  }
  EXPECT_NE(b->perturbation(0).wheel_gain[0], b->perturbation(1).wheel_gain[0]);
}

TEST(WheelDistortion, CommandsGoThroughTheMapWithTheSignKept) {
  for (Shape shape : {Shape::kConvex, Shape::kConcave}) {
    const Model model = reference_with([&](Model& m) {
      m.perturbation.wheel_distortion = {shape, 0.4, Factor::kFixed, 1.0};
    });
    Scene s(testing::mission("aggregation"), model, {{0.0, 0.0, 0.0}});
    const Distortion d{0.4, shape == Shape::kConcave};
    for (const Wheels& w : {Wheels{0.06, -0.03}, Wheels{0.12, 0.0}, Wheels{-0.12, 0.09}}) {
      s->command(0, w);
      const double m = model.max_wheel_speed;
      auto f = [&](double x) { return d.concave ? concave_map(x, 0.4) : convex_map(x, 0.4); };
      EXPECT_DOUBLE_EQ(s->wheels(0).left, std::copysign(m * f(std::abs(w.left) / m), w.left));
      EXPECT_DOUBLE_EQ(s->wheels(0).right, std::copysign(m * f(std::abs(w.right) / m), w.right));
    }
    s->command(0, {0.06, -0.06});
    if (shape == Shape::kConvex) {
      EXPECT_NEAR(s->wheels(0).left, 0.12 * (0.6 * 0.5 + 0.4 * 0.25), 1e-15);  // 0.048
    } else {
      EXPECT_GT(s->wheels(0).left, 0.06);
    }
    EXPECT_DOUBLE_EQ(s->wheels(0).right, -s->wheels(0).left);
  }
}

// Motor lag: per substep of dt, v <- v + (v_cmd - v) dt / tau: the step response of a
// first-order lag, and the full speed once it has settled.
TEST(MotorLag, PlanarStepResponse) {
  const double tau = 0.1;
  const Model model = reference_with([&](Model& m) {
    m.planar_substeps = 10;
    m.motor_lag = tau;
  });
  const Model no_lag = reference_with([](Model& m) { m.planar_substeps = 10; });
  const double dt = model.control_step / 10;
  Scene s(testing::mission("aggregation"), model, {{-0.5, 0.0, 0.0}});
  Scene r(testing::mission("aggregation"), no_lag, {{-0.5, 0.0, 0.0}});
  double v = 0.0, x = -0.5;
  for (int t = 0; t < 30; ++t) {
    s->command(0, {0.12, 0.12});
    r->command(0, {0.12, 0.12});
    const double before = s->poses()[0].x;
    s->physics_step();
    r->physics_step();
    // A substep moves with the velocity the last one reached; the lagged target rises by
    // at most 1.2 mm/s per substep, well within the drive's cap, so the body follows it.
    for (int k = 0; k < 10; ++k) {
      x += v * dt;
      v += (0.12 - v) * (dt / tau);
    }
    EXPECT_NEAR(s->poses()[0].x, x, 1e-12) << "tick " << t;
    EXPECT_NEAR(s->poses()[0].y, 0.0, 1e-15);
    const double moved = s->poses()[0].x - before;
    if (t == 0) {
      // sum_k 0.12 (1 - 0.9^k) dt, k = 0..9: 0.3487 of the lag-free 0.012 m.
      EXPECT_NEAR(moved / 0.012, 1.0 - (1.0 - std::pow(0.9, 10)) / (0.1 * 10), 1e-9);
      // No lag: the drive's capped force, 0.0375 m/s more per substep.
      EXPECT_NEAR(r->poses()[0].x + 0.5, 0.00945, 1e-12);
    }
    if (t == 29) {
      EXPECT_NEAR(moved, 0.012, 1e-9);
    }  // settled
  }
  // Release: the speed decays with the same time constant, the robot coasts.
  const double at = s->poses()[0].x;
  s->command(0, {0.0, 0.0});
  s->physics_step();
  EXPECT_NEAR(s->poses()[0].x - at, 0.012 * (1.0 - std::pow(0.9, 10)), 1e-9);
}

TEST(MotorLag, BulletFollowsTheLaggedSpeed) {
  const Model lagged = reference_with([](Model& m) {
    m.physics = PhysicsEngine::kBullet;
    m.motor_lag = 0.1;
  });
  const Model ref = testing::with_engine(testing::reference_model(), PhysicsEngine::kBullet);
  Scene s(testing::mission("aggregation"), lagged, {{-0.5, 0.0, 0.0}});
  Scene r(testing::mission("aggregation"), ref, {{-0.5, 0.0, 0.0}});
  std::vector<double> lag_moves, ref_moves;
  for (int t = 0; t < 30; ++t) {
    const double xs = s->poses()[0].x, xr = r->poses()[0].x;
    s->command(0, {0.12, 0.12});
    r->command(0, {0.12, 0.12});
    s->physics_step();
    r->physics_step();
    lag_moves.push_back(s->poses()[0].x - xs);
    ref_moves.push_back(r->poses()[0].x - xr);
  }
  // First tick: the lagged target rises by at most 1.2 mm/s per substep, within the drive's
  // force cap, so the body follows it (0.4138 of 0.012 m, Bullet moving each substep with
  // the velocity it reaches in it); the reference needs about three capped substeps to
  // reach v̄.
  EXPECT_NEAR(lag_moves[0], 0.012 * (1.0 - 0.9 * (1.0 - std::pow(0.9, 10))), 2e-4);
  EXPECT_LT(lag_moves[0], 0.5 * ref_moves[0]);
  EXPECT_LT(lag_moves[1], ref_moves[1]);
  EXPECT_NEAR(lag_moves.back(), ref_moves.back(), 1e-4 * ref_moves.back());
  EXPECT_NEAR(lag_moves.back(), 0.012, 1e-4);
}

TEST(MotorLag, ShorterThanASubstepIsRejected) {
  TempDir dir("motor_lag");
  // Planar: 10 substeps of 0.01 s.
  const std::string path = dir.write(
      "lag.toml", "inherit = \"" + reference_model_path() + "\"\n[wheels]\nmotor_lag = 0.005\n");
  try {
    load_model(path);
    FAIL() << "no error";
  } catch (const Error& e) {
    const std::string msg = e.what();
    EXPECT_EQ(msg.rfind(path, 0), 0u) << msg;
    EXPECT_NE(msg.find("wheels.motor_lag: must be 0 (off) or >= the physics substep"),
              std::string::npos)
        << msg;
  }
  // Bullet: 10 substeps of 0.01 s, so 0.05 s is fine.
  const std::string ok = dir.write("lag-bullet.toml", "inherit = \"" + reference_model_path() +
                                                          "\"\nphysics = \"bullet\"\n"
                                                          "[wheels]\nmotor_lag = 0.05\n");
  EXPECT_EQ(load_model(ok).motor_lag, 0.05);
}

// ---------------------------------------------------------------------------------------
// Sensors: gains and offsets on the noisy reading before clamping; the proximity map on
// the noiseless response.

// Robot 0 at the origin facing robot 1 ahead-left (proximity readings in (0, 1)), robot 2
// behind: on the foraging floor near the light.
std::vector<Pose> sensing_poses() {
  return {{0.3, -0.3, -0.6},
          {0.3 + 0.09 * std::cos(-0.4), -0.3 + 0.09 * std::sin(-0.4), 2.0},
          {0.2, -0.4, 1.0}};
}

// Replays robot 0's noise draws of one sense() with only the device `which` noisy
// (0 ground: 3 draws, 1 light: 8, 2 proximity: 8).
std::vector<double> replay_noise(std::uint32_t seed, int robot, NoiseDevice device, int count,
                                 double half) {
  const NoiseStream noise = CounterNoise(seed).stream(robot, device, 0);
  std::vector<double> out(static_cast<std::size_t>(count));
  noise.fill_uniform(-half, half, out.data(), count);
  return out;
}

double clamp01(double v) { return std::clamp(v, 0.0, 1.0); }

TEST(SensorBias, ProximityGainAndOffsetActBeforeClamping) {
  const Model model = reference_with([](Model& m) {
    m.perturbation.proximity_gain = {0.5, 1.5};
    m.perturbation.proximity_offset = {0.2, 0.2};
  });
  Noise only_prox = testing::quiet();
  only_prox.proximity = true;
  const std::uint32_t seed = 8;
  Scene clean(testing::mission("foraging"), testing::reference_model(), sensing_poses());
  Scene s(testing::mission("foraging"), model, sensing_poses(), only_prox, seed);
  const Readings raw = clean.sense(0);
  const Readings got = s.sense(0);
  const auto u = replay_noise(seed, 0, NoiseDevice::kProximity, 8, model.prox_noise);
  const Perturbation& p = s->perturbation(0);
  int hit = 0, below_zero_noise = 0;
  for (std::size_t k = 0; k < 8; ++k) {
    const double noisy = raw.proximity[k] + u[k];  // before clamping
    EXPECT_DOUBLE_EQ(got.proximity[k], clamp01(p.proximity_gain[k] * noisy + 0.2)) << k;
    EXPECT_NE(p.proximity_gain[k], 1.0);
    hit += raw.proximity[k] > 0.0;
    below_zero_noise += noisy < 0.0;
  }
  EXPECT_GE(hit, 1);
  // A sensor seeing nothing with negative noise: the offset acts on the unclamped value,
  // so it reads less than the offset.
  EXPECT_GE(below_zero_noise, 1);
  for (std::size_t k = 0; k < 8; ++k) {
    if (raw.proximity[k] + u[k] < 0.0) {
      EXPECT_LT(got.proximity[k], 0.2) << k;
    }
  }

  // Without noise, an offset shifts the reading by exactly the offset.
  const Model shifted = reference_with([](Model& m) {
    m.perturbation.proximity_offset = {0.1, 0.1};
  });
  Scene q(testing::mission("foraging"), shifted, sensing_poses());
  const Readings qr = q.sense(0);
  for (std::size_t k = 0; k < 8; ++k)
    EXPECT_DOUBLE_EQ(qr.proximity[k], clamp01(raw.proximity[k] + 0.1)) << k;
}

TEST(SensorBias, LightAndGroundGainAndOffset) {
  const Model model = reference_with([](Model& m) {
    m.perturbation.light_gain = {0.7, 1.0};
    m.perturbation.light_offset = {0.05, 0.05};
    m.perturbation.ground_gain = {0.9, 0.9};
    m.perturbation.ground_offset = {-0.02, 0.02};
  });
  const std::uint32_t seed = 12;
  const Model ref = testing::reference_model();
  Scene clean(testing::mission("foraging"), ref, sensing_poses());
  const Readings raw = clean.sense(0);
  {
    Noise only_light = testing::quiet();
    only_light.light = true;
    Scene s(testing::mission("foraging"), model, sensing_poses(), only_light, seed);
    const Readings got = s.sense(0);
    const auto u = replay_noise(seed, 0, NoiseDevice::kLight, 8, model.light_noise);
    int lit = 0;
    for (std::size_t k = 0; k < 8; ++k) {
      const double g = s->perturbation(0).light_gain[k];
      EXPECT_DOUBLE_EQ(got.light[k], clamp01(g * (raw.light[k] + u[k]) + 0.05)) << k;
      lit += raw.light[k] > 0.1;
    }
    EXPECT_GE(lit, 2);
  }
  {
    Noise only_ground = testing::quiet();
    only_ground.ground = true;
    Scene s(testing::mission("foraging"), model, sensing_poses(), only_ground, seed);
    const Readings got = s.sense(0);
    const auto u = replay_noise(seed, 0, NoiseDevice::kGround, 3, model.ground_noise);
    for (std::size_t k = 0; k < 3; ++k) {
      const double o = s->perturbation(0).ground_offset[k];
      EXPECT_DOUBLE_EQ(got.ground[k], clamp01(0.9 * (raw.ground[k] + u[k]) + o)) << k;
    }
  }
}

TEST(ProximityDistortion, ReadingIsTheMapOfTheResponse) {
  for (Shape shape : {Shape::kConvex, Shape::kConcave}) {
    const Model model = reference_with([&](Model& m) {
      m.perturbation.proximity_distortion = {shape, 0.6, Factor::kFixed, 1.0};
    });
    Scene clean(testing::mission("foraging"), testing::reference_model(), sensing_poses());
    Scene s(testing::mission("foraging"), model, sensing_poses());
    const Readings raw = clean.sense(0), got = s.sense(0);
    int inside = 0;
    for (std::size_t k = 0; k < 8; ++k) {
      const double want = shape == Shape::kConvex ? convex_map(raw.proximity[k], 0.6)
                                                  : concave_map(raw.proximity[k], 0.6);
      EXPECT_DOUBLE_EQ(got.proximity[k], want) << k;
      if (raw.proximity[k] > 0.0 && raw.proximity[k] < 1.0) {
        ++inside;
        if (shape == Shape::kConvex) {
          EXPECT_LT(got.proximity[k], raw.proximity[k]);
        }
        if (shape == Shape::kConcave) {
          EXPECT_GT(got.proximity[k], raw.proximity[k]);
        }
      }
    }
    EXPECT_GE(inside, 1);
  }
}

// Each device perturbation changes its own device and nothing else: the other readings,
// the messages and the robot streams stay bit-identical (all noise on).
TEST(SensorBias, EachPerturbationChangesOnlyItsDevice) {
  struct Case {
    const char* name;
    std::function<void(PerturbationSpec&)> edit;
    bool prox, light, ground, range, bearing;  // which may differ
  };
  const Case cases[] = {
      {"wheel gains",
       [](PerturbationSpec& p) {
         p.wheel_gain_left = {0.9, 1.1};
       },
       false, false, false, false, false},
      {"wheel map",
       [](PerturbationSpec& p) {
         p.wheel_distortion = {Shape::kEither, 0.3, Factor::kRobot, 2};
       },
       false, false, false, false, false},
      {"proximity",
       [](PerturbationSpec& p) {
         p.proximity_gain = {0.7, 1.3};
       },
       true, false, false, false, false},
      {"proximity map",
       [](PerturbationSpec& p) {
         p.proximity_distortion = {Shape::kEither, 1, Factor::kOwn, 2};
       },
       true, false, false, false, false},
      {"light",
       [](PerturbationSpec& p) {
         p.light_offset = {0.05, 0.05};
       },
       false, true, false, false, false},
      {"ground",
       [](PerturbationSpec& p) {
         p.ground_offset = {-0.01, 0.01};
       },
       false, false, true, false, false},
      {"range gain",
       [](PerturbationSpec& p) {
         p.rab_range_gain = {0.9, 1.2};
       },
       false, false, false, true, false},
      {"range map",
       [](PerturbationSpec& p) {
         p.rab_range_distortion = {Shape::kConvex, 0.5, Factor::kFixed, 1};
       },
       false, false, false, true, false},
      {"bearing offset",
       [](PerturbationSpec& p) {
         p.rab_bearing_offset = {-0.2, 0.2};
       },
       false, false, false, false, true},
  };
  const Model ref = testing::reference_model();
  for (const Case& c : cases) {
    Model model = ref;
    c.edit(model.perturbation);
    // No loss, so every robot hears the others.
    model.rab_loss = 0.0;
    Model ref0 = ref;
    ref0.rab_loss = 0.0;
    Scene a(testing::mission("foraging"), ref0, sensing_poses(), Noise{}, 3);
    Scene b(testing::mission("foraging"), model, sensing_poses(), Noise{}, 3);
    a->route_messages();
    b->route_messages();
    bool prox = false, light = false, ground = false, range = false, bearing = false;
    for (int i = 0; i < 3; ++i) {
      const Readings ra = a.sense(i), rb = b.sense(i);
      for (std::size_t k = 0; k < 8; ++k) {
        prox |= !same_bits(ra.proximity[k], rb.proximity[k]);
        light |= !same_bits(ra.light[k], rb.light[k]);
      }
      for (std::size_t k = 0; k < 3; ++k) ground |= !same_bits(ra.ground[k], rb.ground[k]);
      ASSERT_EQ(ra.messages.size(), rb.messages.size()) << c.name;
      ASSERT_EQ(ra.messages.size(), 2u) << c.name;
      for (std::size_t k = 0; k < ra.messages.size(); ++k) {
        EXPECT_EQ(ra.messages[k].sender, rb.messages[k].sender) << c.name;
        range |= !same_bits(ra.messages[k].range, rb.messages[k].range);
        bearing |= !same_bits(ra.messages[k].bearing(), rb.messages[k].bearing());
      }
      // The robot streams drew the same numbers.
      EXPECT_EQ(a->robot_rng(i).next_u32(), b->robot_rng(i).next_u32()) << c.name;
    }
    EXPECT_EQ(prox, c.prox) << c.name;
    EXPECT_EQ(light, c.light) << c.name;
    EXPECT_EQ(ground, c.ground) << c.name;
    EXPECT_EQ(range, c.range) << c.name;
    EXPECT_EQ(bearing, c.bearing) << c.name;
  }
}

// ---------------------------------------------------------------------------------------
// Range and bearing.

// Robot 0 and robot 1 at centre distance d, robot 1 at bearing 0.7 in robot 0's frame.
std::vector<Pose> rab_pair(double d) {
  const Vec2 p1 = d * unit(0.3 + 0.7);
  return {{0.0, 0.0, 0.3}, {p1.x(), p1.y(), -2.0}};
}

TEST(RangeAndBearingPerturbation, RangeMapGainAndBearingOffset) {
  const double d = 0.3;  // reported range 23 cm
  const Model model = reference_with([](Model& m) {
    m.perturbation.rab_range_distortion = {Shape::kConvex, 0.5, Factor::kFixed, 1.0};
    m.perturbation.rab_range_gain = {1.1, 1.1};
    m.perturbation.rab_bearing_offset = {10.0 * kDeg, 10.0 * kDeg};
  });
  Scene s(testing::mission("aggregation"), model, rab_pair(d));
  s->route_messages();
  ASSERT_EQ(s->messages_of(0).size(), 1u);
  const RabMessage& m = s->messages_of(0)[0];
  EXPECT_NEAR(m.range, 1.1 * 100.0 * convex_map(0.23, 0.5), 1e-12);  // 1.1 x 14.145 cm
  EXPECT_NEAR(m.range, 15.5595, 1e-9);
  EXPECT_NEAR(m.bearing(), 0.7 + 10.0 * kDeg, 1e-12);
  const Model concave = reference_with([](Model& m) {
    m.perturbation.rab_range_distortion = {Shape::kConcave, 0.5, Factor::kFixed, 1.0};
  });
  Scene c(testing::mission("aggregation"), concave, rab_pair(d));
  c->route_messages();
  ASSERT_EQ(c->messages_of(0).size(), 1u);
  EXPECT_NEAR(c->messages_of(0)[0].range, 100.0 * concave_map(0.23, 0.5), 1e-12);
  EXPECT_NEAR(c->messages_of(0)[0].bearing(), 0.7, 1e-12);
}

// Repeated routing of one pair on fixed poses: the messages robot `receiver` gets.
std::vector<RabMessage> packets(Scene& s, int rounds, int receiver = 0) {
  std::vector<RabMessage> out;
  for (int k = 0; k < rounds; ++k) {
    s->route_messages();
    s->next_step();  // the next round draws the next step's losses and noise
    for (const RabMessage& m : s->messages_of(receiver)) out.push_back(m);
  }
  return out;
}

TEST(RangeAndBearingPerturbation, BearingNoiseIsATruncatedNormal) {
  const Model model = reference_with([](Model& m) {
    m.rab_loss = 0.0;
    m.rab_bearing_noise = 10.0 * kDeg;
    m.rab_bearing_noise_limit = 30.0 * kDeg;
  });
  Noise noise = testing::quiet();
  Scene s(testing::mission("aggregation"), model, rab_pair(0.4), noise, 5);
  const auto got = packets(s, 20000);
  ASSERT_EQ(got.size(), 20000u);
  std::vector<double> errors;
  for (const RabMessage& m : got) {
    errors.push_back(wrap_signed(m.bearing() - 0.7) / kDeg);
    EXPECT_NEAR(m.range, 33.0, 1e-9);  // the range is untouched
  }
  const auto mo = testing::moments(errors);
  // N(0, 10) truncated to +-3 sd: sd 10 sqrt(1 - 6 phi(3) / (2 Phi(3) - 1)) = 9.866 degrees.
  EXPECT_NEAR(mo.mean, 0.0, 4.5 * 10.0 / std::sqrt(20000.0));
  EXPECT_NEAR(std::sqrt(mo.variance), 9.866, 0.25);
  EXPECT_LE(mo.max, 30.0);
  EXPECT_GE(mo.min, -30.0);
  EXPECT_GT(mo.max, 25.0);  // the tails reach the limit (P(|z| > 2.5) = 1.2 %)
  EXPECT_LT(mo.min, -25.0);
}

// Loss rising linearly with distance (pr5): at centre distance d, p = 0.8 + 0.15 d / 0.7.
// 20,000 rounds per distance, both robots receiving: the fraction received within 4.5
// binomial sd of 1 - p.
TEST(RangeAndBearingPerturbation, LossByDistanceStatistics) {
  const Model model = reference_with([](Model& m) {
    m.rab_loss_by_distance = {{0.0, 0.80}, {0.7, 0.95}};
  });
  Noise noise = testing::quiet();
  noise.rab_loss = true;
  const int rounds = 20000;
  for (double d : {0.08, 0.35, 0.69}) {
    Scene s(testing::mission("aggregation"), model, rab_pair(d), noise, 17);
    const auto got0 = packets(s, rounds, 0);
    const double p = 0.8 + 0.15 * d / 0.7;
    Scene s1(testing::mission("aggregation"), model, rab_pair(d), noise, 18);
    const auto got1 = packets(s1, rounds, 1);
    const double n = 2.0 * rounds;
    const double received = static_cast<double>(got0.size() + got1.size()) / n;
    EXPECT_NEAR(received, 1.0 - p, 4.5 * std::sqrt(p * (1.0 - p) / n)) << "d " << d;
  }
  // Beyond the last point the probability stays at its value: nothing passes 0.7 m anyway;
  // before the first point (a table starting at 0.2 m) it stays at the first value.
  const Model later = reference_with([](Model& m) {
    m.rab_loss_by_distance = {{0.2, 0.5}, {0.4, 1.0}};
  });
  Scene s(testing::mission("aggregation"), later, rab_pair(0.1), noise, 19);
  const double received = static_cast<double>(packets(s, rounds).size()) / rounds;
  EXPECT_NEAR(received, 0.5, 4.5 * std::sqrt(0.25 / rounds));
  Scene far(testing::mission("aggregation"), later, rab_pair(0.5), noise, 19);
  EXPECT_TRUE(packets(far, 1000).empty());
}

// pr2's loss 0.85 + U(0, 0.05), drawn once per receiving robot.
TEST(RangeAndBearingPerturbation, PerRobotLossOffset) {
  const Model model = pseudo_reality("pr2-distortions.toml");
  Noise noise = testing::quiet();
  noise.rab_loss = true;
  const int rounds = 40000;
  Scene s(testing::mission("aggregation"), model, rab_pair(0.3), noise, 23);
  std::array<int, 2> received{};
  for (int k = 0; k < rounds; ++k) {
    s->route_messages();
    s->next_step();
    for (int i = 0; i < 2; ++i)
      received[static_cast<std::size_t>(i)] += static_cast<int>(s->messages_of(i).size());
  }
  for (int i = 0; i < 2; ++i) {
    const double p = 0.85 + s->perturbation(i).rab_loss_offset;
    EXPECT_GE(p, 0.85);
    EXPECT_LT(p, 0.90);
    EXPECT_NEAR(received[static_cast<std::size_t>(i)] / static_cast<double>(rounds), 1.0 - p,
                4.5 * std::sqrt(p * (1.0 - p) / rounds))
        << "robot " << i;
  }
  EXPECT_NE(s->perturbation(0).rab_loss_offset, s->perturbation(1).rab_loss_offset);
}

// Position jitter sigma (docs/pseudo-reality.md): v + o with |o| ~ |N(0, sigma)| in the direction
// of inclination U(0, pi), azimuth U(0, 2 pi); E|v + o|^2 = d^2 + sigma^2 exactly.
TEST(RangeAndBearingPerturbation, PositionJitterStatistics) {
  const double d = 0.3, sigma = 0.05;
  const Model model = reference_with([&](Model& m) {
    m.rab_loss = 0.0;
    m.rab_position_noise = sigma;
  });
  Scene s(testing::mission("aggregation"), model, rab_pair(d), testing::quiet(), 29);
  const auto got = packets(s, 40000);
  std::vector<double> squared, bearing;
  for (const RabMessage& m : got) {
    const double length = (m.range + 7.0) / 100.0;
    squared.push_back(length * length);
    bearing.push_back(wrap_signed(m.bearing() - 0.7));
  }
  const auto sq = testing::moments(squared);
  // sd of |v + o|^2 about sqrt(d^2 sigma^2 + 2 sigma^4) = 0.0155: 5 standard errors.
  EXPECT_NEAR(sq.mean, d * d + sigma * sigma, 5.0 * 0.0155 / std::sqrt(40000.0));
  const auto b = testing::moments(bearing);
  EXPECT_NEAR(b.mean, 0.0, 0.002);
  // Horizontal cross-range offset: sd sigma sqrt(E sin^2 inclination / 2) = sigma / 2, over d.
  EXPECT_NEAR(std::sqrt(b.variance), sigma / 2.0 / d, 0.1 * sigma / 2.0 / d);
}

// The empirical range noise (docs/pseudo-reality.md): at surface distance s, ln(power) ~ N(mu(s),
// sigma(s)) (the table interpolated), range = exp(a + b power). Recover ln(power) from each range.
TEST(RangeAndBearingPerturbation, EmpiricalRangeNoiseStatistics) {
  const Model model = reference_with([](Model& m) {
    m.rab_loss = 0.0;
    m.rab_range_noise.enabled = true;
  });
  const auto& rn = model.rab_range_noise;
  struct Case {
    double surface_cm, mu, sigma;
  };
  const Case cases[] = {
      {10.0, 7.084636, 0.1529397},
      // Between the 15 and 30 cm rows.
      {20.0, 6.984497 + (6.917447 - 6.984497) / 3.0, 0.1092330 + (0.1216533 - 0.1092330) / 3.0},
      {50.0, 6.823188 + (6.828551 - 6.823188) / 3.0, 0.1531546 + (0.1418425 - 0.1531546) / 3.0},
  };
  for (const Case& c : cases) {
    const double d = (c.surface_cm + 7.0) / 100.0;
    Scene s(testing::mission("aggregation"), model, rab_pair(d), testing::quiet(), 31);
    const auto got = packets(s, 20000);
    std::vector<double> log_power;
    for (const RabMessage& m : got) {
      EXPECT_GT(m.range, 0.0);
      log_power.push_back(std::log((std::log(m.range) - rn.a) / rn.b));
      EXPECT_NEAR(m.bearing(), 0.7, 1e-12);  // the bearing is untouched
    }
    const auto mo = testing::moments(log_power);
    const double n = static_cast<double>(got.size());
    EXPECT_NEAR(mo.mean, c.mu, 5.0 * c.sigma / std::sqrt(n)) << c.surface_cm;
    EXPECT_NEAR(std::sqrt(mo.variance), c.sigma, 5.0 * c.sigma / std::sqrt(2.0 * n))
        << c.surface_cm;
  }
}

// ---------------------------------------------------------------------------------------
// Bullet contact parameters.

// Robot 0 drives at v̄ into robot 1 (stopped), head-on or off-centre: the poses after
// each tick.
std::vector<std::vector<Pose>> collide(const Model& model, double offset, int ticks) {
  Scene s(testing::mission("aggregation"), model, {{-0.2, 0.0, 0.0}, {0.0, offset, 0.0}});
  std::vector<std::vector<Pose>> out;
  for (int t = 0; t < ticks; ++t) {
    s->command(0, {0.12, 0.12});
    s->command(1, {0.0, 0.0});
    s->physics_step();
    out.push_back(s->poses());
  }
  return out;
}

TEST(BulletContacts, RobotRobotFrictionAndRestitutionChangeRobotCollisions) {
  const Model ref = testing::with_engine(testing::reference_model(), PhysicsEngine::kBullet);
  Model bouncy = ref;
  bouncy.bullet_robot_restitution = 0.9;
  bouncy.bullet_restitution_threshold = 0.0;
  Model slippery = ref;
  slippery.bullet_robot_friction = 0.05;
  // Head-on, the impact falls in tick 11 (index 10): with restitution the striker bounces
  // back and the struck robot jumps ahead. The drives (velocity servos capped at 1.5 N)
  // damp the bounce within a tick, so it shows in that tick only.
  const auto a = collide(ref, 0.0, 12), b = collide(bouncy, 0.0, 12);
  for (int t = 0; t < 10; ++t) EXPECT_EQ(a[static_cast<std::size_t>(t)][1].x, 0.0) << t;
  EXPECT_EQ(a[10][1].x, 0.0);
  EXPECT_GT(b[10][1].x, 3e-4);
  EXPECT_LT(b[10][0].x, a[10][0].x - 3e-4);
  // Without restitution (the reference), the same coefficient with a threshold of 0 still
  // gives the reference run: the threshold matters only when something bounces.
  Model zero = ref;
  zero.bullet_restitution_threshold = 0.0;
  const auto z = collide(zero, 0.0, 12);
  EXPECT_EQ(testing::hash_poses(z.back()), testing::hash_poses(a.back()));
  // Off-centre: friction turns the struck robot; less friction, much less turn.
  const auto c = collide(ref, 0.05, 25), d = collide(slippery, 0.05, 25);
  EXPECT_GT(std::abs(c.back()[1].theta), 0.3);
  EXPECT_LT(std::abs(d.back()[1].theta), 0.3 * std::abs(c.back()[1].theta))
      << "ref " << c.back()[1].theta << " slippery " << d.back()[1].theta;
}

TEST(BulletContacts, RobotWallContactsKeepTheReferenceCoefficients) {
  const Model ref = testing::with_engine(testing::reference_model(), PhysicsEngine::kBullet);
  const Model pr4 = reference_with([](Model& m) {
    m.physics = PhysicsEngine::kBullet;
    m.bullet_robot_friction = 0.3;
    m.bullet_robot_restitution = 0.3;
  });
  // One robot sliding along the wall facing +x at 30 degrees.
  const std::vector<Pose> start = {{0.9, 0.3, 0.5}};
  Scene a(testing::mission("aggregation"), ref, start),
      b(testing::mission("aggregation"), pr4, start);
  double worst = 0.0;
  for (int t = 0; t < 60; ++t) {
    for (Scene* s : {&a, &b}) {
      (*s)->command(0, {0.12, 0.12});
      (*s)->physics_step();
    }
    worst = std::max(
        worst, std::hypot(a->poses()[0].x - b->poses()[0].x, a->poses()[0].y - b->poses()[0].y));
  }
  EXPECT_GT(a->poses()[0].x, 1.1);  // it did reach the wall
  EXPECT_LT(worst, 1e-5);           // only rounding of sqrt(c) x (f^2 / sqrt(c)) differs
}

}  // namespace
}  // namespace automode::sim
