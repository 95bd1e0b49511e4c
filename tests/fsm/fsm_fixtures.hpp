#pragma once
// Helpers shared by the fsm/ suites: the reference model, hand-built readings, modules made
// through the registry tables, and the expected wheel speeds of docs/modules.md computed from the
// formulas (independently of sim::wheels_towards).
#include <gtest/gtest.h>

#include <cmath>
#include <initializer_list>
#include <memory>
#include <numbers>
#include <utility>
#include <vector>

#include "fsm/registry.hpp"
#include "sim/model.hpp"
#include "sim/readings.hpp"
#include "sim/robot_data.hpp"

namespace automode::fsm::testing {

// Loaded once: v̄ = 0.12 m/s, reported sensor angles about 17, 50, 90, 150, 210, 270, 310, 343°.
inline const sim::Model& model() {
  static const sim::Model m = sim::reference_model();
  return m;
}
inline double vbar() { return model().max_wheel_speed; }

// Nothing seen, gray floor (0.5 on all three ground sensors), no messages.
inline sim::Readings blank() {
  sim::Readings r;
  r.ground = {0.5, 0.5, 0.5};
  return r;
}

// Readings with proximity reading `value` on each listed sensor.
inline sim::Readings with_proximity(std::initializer_list<std::pair<int, double>> readings,
                                    sim::Readings r = blank()) {
  for (auto [i, v] : readings) r.proximity[static_cast<std::size_t>(i)] = v;
  return r;
}
inline sim::Readings with_light(std::initializer_list<std::pair<int, double>> readings,
                                sim::Readings r = blank()) {
  for (auto [i, v] : readings) r.light[static_cast<std::size_t>(i)] = v;
  return r;
}

// The direction (x forward, y left) at which reading i is reported.
inline sim::Vec2 sensor_dir(int i) {
  const double a = model().sensor_angles[static_cast<std::size_t>(i)];
  return {std::cos(a), std::sin(a)};
}

// docs/modules.md's P: the sum of (prox_i at the reported angle a_i), length capped at 1.
inline sim::Vec2 proximity_vector(const sim::Readings& r) {
  sim::Vec2 p(0, 0);
  for (int i = 0; i < 8; ++i) p += r.proximity[static_cast<std::size_t>(i)] * sensor_dir(i);
  return p.norm() > 1.0 ? sim::Vec2(p / p.norm()) : p;
}
// docs/modules.md's L: the unit vector along the sum of (light_i, a_i) if a reading exceeds 0.2.
inline sim::Vec2 light_vector(const sim::Readings& r) {
  sim::Vec2 l(0, 0);
  bool lit = false;
  for (int i = 0; i < 8; ++i) {
    l += r.light[static_cast<std::size_t>(i)] * sensor_dir(i);
    lit = lit || r.light[static_cast<std::size_t>(i)] > 0.2;
  }
  return lit ? sim::Vec2(l / l.norm()) : sim::Vec2(0, 0);
}
// One message's term of docs/modules.md's A(alpha): alpha / (1 + range_cm) at the bearing.
inline sim::Vec2 pull(double alpha, const sim::RabMessage& m) {
  return alpha / (1.0 + m.range) * sim::Vec2(std::cos(m.bearing()), std::sin(m.bearing()));
}

// A robot's data layer, fed `steps` times with the same readings.
inline sim::RobotData fed(const sim::Readings& r, int steps = 1) {
  sim::RobotData data(model());
  for (int k = 0; k < steps; ++k) data.update(r);
  return data;
}

inline std::unique_ptr<Behaviour> behaviour(int id, std::vector<double> params = {}) {
  return behaviours()[static_cast<std::size_t>(id)].make(params, model());
}
inline std::unique_ptr<Condition> condition(int id, std::vector<double> params = {}) {
  return conditions()[static_cast<std::size_t>(id)].make(params, model());
}

// docs/modules.md: a target shorter than 0.1 becomes (1, 0); theta = its angle in [0, 2 pi);
// 0 < theta < pi: right = v̄, left = v̄ cos theta; otherwise left = v̄, right = v̄ cos theta.
inline sim::Wheels expected_wheels(double x, double y) {
  const double v = vbar();
  if (std::hypot(x, y) < 0.1) x = 1.0, y = 0.0;
  double theta = std::atan2(y, x);
  if (theta < 0.0) theta += 2.0 * std::numbers::pi;
  if (theta > 0.0 && theta < std::numbers::pi) return {v * std::cos(theta), v};
  return {v, v * std::cos(theta)};
}
inline sim::Wheels expected_wheels(const sim::Vec2& t) { return expected_wheels(t.x(), t.y()); }

}  // namespace automode::fsm::testing

// Wheel speeds equal to 1e-12 m/s.
#define EXPECT_WHEELS(actual, expected)                \
  do {                                                 \
    const ::automode::sim::Wheels a_ = (actual);       \
    const ::automode::sim::Wheels e_ = (expected);     \
    EXPECT_NEAR(a_.left, e_.left, 1e-12) << "left";    \
    EXPECT_NEAR(a_.right, e_.right, 1e-12) << "right"; \
  } while (0)
