// The reference robot model file (docs/model.md): every number as the reference stack has it.
#include "sim/model.hpp"

#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include "sim/error.hpp"
#include "tests/support/temp_dir.hpp"

namespace automode::sim {
namespace {

constexpr double kDeg = kPi / 180.0;

TEST(Model, ReferenceBodyAndTiming) {
  const Model m = reference_model();
  EXPECT_EQ(m.source, reference_model_path());
  EXPECT_DOUBLE_EQ(m.control_step, 0.1);
  EXPECT_EQ(m.physics, PhysicsEngine::kPlanar);
  EXPECT_DOUBLE_EQ(m.radius, 0.035);
  EXPECT_DOUBLE_EQ(m.height, 0.076);
  EXPECT_DOUBLE_EQ(m.mass, 0.4);
  EXPECT_DOUBLE_EQ(m.friction, 0.7);
  EXPECT_DOUBLE_EQ(m.restitution, 0.0);
  EXPECT_DOUBLE_EQ(m.wheel_separation, 0.053);
  EXPECT_DOUBLE_EQ(m.max_wheel_speed, 0.12);
  EXPECT_DOUBLE_EQ(m.max_force, 1.5);
  EXPECT_DOUBLE_EQ(m.max_torque, 1.5);
  EXPECT_DOUBLE_EQ(m.wheel_noise, 0.05);
  EXPECT_EQ(m.bullet_substeps, 10);
  // Bullet's default margin (0.04 m) would exceed the e-puck radius.
  EXPECT_LT(m.bullet_margin, 0.1 * m.radius);
  // The planar engine steps and solves as the reference's dynamics2d: 10 substeps of
  // 0.01 s, 10 solver passes, friction 0.7 x 0.7 between robots and 0.7 x 0.1 with walls.
  EXPECT_EQ(m.planar_substeps, 10);
  EXPECT_EQ(m.planar_iterations, 10);
  EXPECT_DOUBLE_EQ(m.planar_robot_friction, 0.49);
  EXPECT_DOUBLE_EQ(m.planar_wall_friction, 0.07);
  // No tunnelling: one substep moves less than the radius.
  EXPECT_LT(m.max_wheel_speed * m.control_step / m.planar_substeps, m.radius);
}

TEST(Model, ProximityRaysAndReportedAngles) {
  const Model m = reference_model();
  EXPECT_DOUBLE_EQ(m.prox_ring_radius, 0.036);
  EXPECT_DOUBLE_EQ(m.prox_range, 0.05);
  const double reported_deg[8] = {17, 50, 90, 150, 210, 270, 310, 343};
  for (int i = 0; i < 8; ++i) {
    EXPECT_NEAR(m.prox_ray_angles[i], kPi / 16 + i * kPi / 4, 1e-12) << "ray " << i;
    EXPECT_NEAR(m.prox_ray_dirs[i].norm(), 1.0, 1e-12);
    EXPECT_NEAR(std::atan2(m.prox_ray_dirs[i].y(), m.prox_ray_dirs[i].x()),
                wrap_signed(m.prox_ray_angles[i]), 1e-12);
    // Reported angles are kept in [-pi, pi].
    EXPECT_LE(std::abs(m.sensor_angles[i]), kPi);
    EXPECT_NEAR(wrap_unsigned(m.sensor_angles[i]) / kDeg, reported_deg[i], 0.1) << "sensor " << i;
  }
  EXPECT_DOUBLE_EQ(m.sensor_angles[2], kPi / 2);
  EXPECT_DOUBLE_EQ(m.prox_response[0], 298.701);
  EXPECT_DOUBLE_EQ(m.prox_response[1], -36.8961);
  EXPECT_DOUBLE_EQ(m.prox_response[2], 1.08212);
  EXPECT_DOUBLE_EQ(m.prox_noise, 0.05);
}

TEST(Model, LightGroundAndRangeAndBearing) {
  const Model m = reference_model();
  EXPECT_DOUBLE_EQ(m.light_decay, 2.0);
  EXPECT_DOUBLE_EQ(m.light_cutoff, 2.5);
  EXPECT_DOUBLE_EQ(m.light_noise, 0.05);
  EXPECT_EQ(m.ground_offsets[0], Vec2(0.03, 0.009));
  EXPECT_EQ(m.ground_offsets[1], Vec2(0.03, 0.0));
  EXPECT_EQ(m.ground_offsets[2], Vec2(0.03, -0.009));
  EXPECT_DOUBLE_EQ(m.ground_noise, 0.05);
  EXPECT_DOUBLE_EQ(m.rab_height, 0.052);
  EXPECT_DOUBLE_EQ(m.rab_range, 0.7);
  EXPECT_DOUBLE_EQ(m.rab_loss, 0.85);
  EXPECT_DOUBLE_EQ(m.rab_range_offset, 7.0);
}

TEST(Model, ReferenceModelDataLayer) {
  const Model m = reference_model();
  EXPECT_DOUBLE_EQ(m.dao_light_threshold, 0.2);
  EXPECT_EQ(m.dao_ground_window, 5);
  EXPECT_EQ(m.dao_ground_votes, 10);
  EXPECT_DOUBLE_EQ(m.dao_black_below, 0.03);
  EXPECT_DOUBLE_EQ(m.dao_white_above, 0.85);
  EXPECT_EQ(m.dao_message_steps, 11);
  EXPECT_DOUBLE_EQ(m.dao_proximity_cap, 1.0);
}

TEST(Model, ReferencePseudoRealityFeaturesAreOff) {
  const Model m = reference_model();
  EXPECT_EQ(m.motor_lag, 0.0);
  EXPECT_FALSE(m.bullet_robot_friction.has_value());
  EXPECT_FALSE(m.bullet_robot_restitution.has_value());
  EXPECT_FLOAT_EQ(m.bullet_restitution_threshold, 0.2);  // Bullet's own default
  EXPECT_TRUE(m.rab_loss_by_distance.empty());
  EXPECT_EQ(m.rab_bearing_noise, 0.0);
  EXPECT_EQ(m.rab_position_noise, 0.0);
  EXPECT_FALSE(m.rab_range_noise.enabled);
  // The empirical range-noise table (docs/pseudo-reality.md), kept in the file for when it is
  // switched on.
  ASSERT_EQ(m.rab_range_noise.table.size(), 9u);
  EXPECT_EQ(m.rab_range_noise.table[0], (std::array<double, 3>{0.0, 7.646890, 0.3570609}));
  EXPECT_EQ(m.rab_range_noise.table[8], (std::array<double, 3>{80.0, 6.828551, 0.1418425}));
  const PerturbationSpec& p = m.perturbation;
  for (const UniformRange* g : {&p.wheel_gain_left, &p.wheel_gain_right, &p.proximity_gain,
                                &p.light_gain, &p.ground_gain, &p.rab_range_gain})
    EXPECT_TRUE(g->is(1.0));
  for (const UniformRange* o : {&p.proximity_offset, &p.light_offset, &p.ground_offset,
                                &p.rab_bearing_offset, &p.rab_loss_offset})
    EXPECT_TRUE(o->is(0.0));
  for (const DistortionSpec* d : {&p.wheel_distortion, &p.proximity_distortion,
                                  &p.rab_range_distortion})
    EXPECT_FALSE(d->on());
}

// `inherit`: a model file that starts from another and overrides a subset of its keys.
class Inherit : public ::testing::Test {
 protected:
  // A fresh folder of its own (mkdtemp), removed with the fixture.
  Inherit() : dir_(tmp_.path()) { std::filesystem::create_directories(dir_ / "sub"); }
  std::string write(const std::string& name, const std::string& text) {
    const std::string p = (dir_ / name).string();
    std::ofstream(p, std::ios::binary) << text;
    return p;
  }
  std::string inherit_reference() { return "inherit = \"" + reference_model_path() + "\"\n"; }
  // The Error message of loading `path` ("" if none).
  static std::string error_of(const std::string& path) {
    try {
      load_model(path);
    } catch (const Error& e) {
      return e.what();
    }
    return "";
  }
  testing::TempDir tmp_{"inherit"};  // declared before dir_, which is made from it
  std::filesystem::path dir_;
};

TEST_F(Inherit, OverridesOnlyTheGivenKeys) {
  const std::string path = write("m.toml", inherit_reference() + R"(
[wheels]
noise_sd = 0.15
[perturbation]
wheel_gain_left = [0.9, 1.1]
)");
  const Model m = load_model(path);
  const Model ref = reference_model();
  EXPECT_EQ(m.source, path);
  EXPECT_EQ(m.wheel_noise, 0.15);
  EXPECT_EQ(m.perturbation.wheel_gain_left.lo, 0.9);
  EXPECT_EQ(m.perturbation.wheel_gain_left.hi, 1.1);
  EXPECT_TRUE(m.perturbation.wheel_gain_right.is(1.0));  // same table, not given: inherited
  EXPECT_EQ(m.motor_lag, ref.motor_lag);                 // same table as noise_sd
  EXPECT_EQ(m.radius, ref.radius);
  EXPECT_EQ(m.sensor_angles, ref.sensor_angles);
  EXPECT_EQ(m.rab_loss, ref.rab_loss);
}

TEST_F(Inherit, PathIsRelativeToTheFileAndChainsAndInlineTablesMerge) {
  const std::string base = write("base.toml", inherit_reference() + R"(
[light]
noise = 0.5
[perturbation]
proximity_distortion = { shape = "convex", alpha = 0.2, factor = "fixed", power = 1.0 }
)");
  (void)base;
  const std::string top = write("sub/top.toml", R"(inherit = "../base.toml"
[range_and_bearing]
loss = 0.9
[perturbation.proximity_distortion]
alpha = 0.4
)");
  const Model m = load_model(top);
  EXPECT_EQ(m.light_noise, 0.5);
  EXPECT_EQ(m.rab_loss, 0.9);
  EXPECT_EQ(m.perturbation.proximity_distortion.shape, DistortionSpec::Shape::kConvex);
  EXPECT_EQ(m.perturbation.proximity_distortion.alpha, 0.4);
}

TEST_F(Inherit, ErrorsNameTheFileThatWroteTheKey) {
  // An unknown key in the inheriting file.
  const std::string unknown =
      write("unknown.toml", inherit_reference() + "[perturbation]\nwheel_gian_left = [1, 1]\n");
  std::string msg = error_of(unknown);
  EXPECT_EQ(msg.rfind(unknown + ": perturbation.wheel_gian_left: unknown key", 0), 0u) << msg;
  // A bad value in the inheriting file.
  const std::string bad =
      write("bad.toml", inherit_reference() + "[perturbation]\nlight_gain = [1.2, 0.8]\n");
  msg = error_of(bad);
  EXPECT_EQ(msg.rfind(bad + ": perturbation.light_gain: must be [lo, hi] with lo <= hi", 0), 0u)
      << msg;
  // A bad value inherited from the middle of a chain: named in the file that wrote it.
  const std::string middle = write("middle.toml", inherit_reference() + "[light]\nnoise = -1.0\n");
  const std::string leaf =
      write("leaf.toml", "inherit = \"middle.toml\"\n[wheels]\nnoise_sd = 0.1\n");
  msg = error_of(leaf);
  EXPECT_EQ(msg.rfind(middle + ": light.noise: must be >= 0", 0), 0u) << msg;
  // A table given a number.
  const std::string shape =
      write("shape.toml", inherit_reference() + "[perturbation]\nwheel_distortion = 0.3\n");
  msg = error_of(shape);
  EXPECT_EQ(msg.rfind(shape + ": perturbation.wheel_distortion: must be a table", 0), 0u) << msg;
  // A cycle.
  const std::string a = write("a.toml", "inherit = \"b.toml\"\n");
  write("b.toml", "inherit = \"a.toml\"\n");
  msg = error_of(a);
  EXPECT_NE(msg.find(": inherit: inherits itself"), std::string::npos) << msg;
  // A missing base.
  const std::string orphan = write("orphan.toml", "inherit = \"nowhere.toml\"\n");
  msg = error_of(orphan);
  EXPECT_EQ(msg.rfind(orphan + ": inherit: cannot open", 0), 0u) << msg;
  // A file without inherit must still give every key.
  const std::string partial = write("partial.toml", "control_step = 0.1\n");
  msg = error_of(partial);
  EXPECT_EQ(msg.rfind(partial + ": ", 0), 0u) << msg;
  EXPECT_NE(msg.find("missing"), std::string::npos) << msg;
}

}  // namespace
}  // namespace automode::sim
