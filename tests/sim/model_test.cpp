// The reference robot model file (SPEC §1): every number as the reference stack has it.
#include "sim/model.hpp"

#include <gtest/gtest.h>

#include <cmath>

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
  EXPECT_GE(m.planar_substeps, 1);
  EXPECT_LE(m.planar_substeps, 2);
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

}  // namespace
}  // namespace automode::sim
