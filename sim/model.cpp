#include "sim/model.hpp"

#include "sim/toml_reader.hpp"

#ifndef AUTOMODE_SOURCE_DIR
#error "AUTOMODE_SOURCE_DIR must be defined by the build"
#endif

namespace automode::sim {

namespace {

int positive_int(TomlReader& r, std::string_view key) {
  const long long v = r.integer(key);
  if (v < 1 || v > 1000) r.fail(key, "must be an integer in [1, 1000], got " + std::to_string(v));
  return static_cast<int>(v);
}

Vec2 point(TomlReader& r, std::string_view key) {
  const auto a = r.fixed<2>(key);
  return {a[0], a[1]};
}

}  // namespace

Model load_model(const std::string& path) {
  const toml::table root = parse_toml_file(path);
  TomlReader r(path, root);
  Model m;
  m.source = path;
  m.control_step = r.positive("control_step");
  const std::string engine = r.string("physics");
  if (engine == "planar") {
    m.physics = PhysicsEngine::kPlanar;
  } else if (engine == "bullet") {
    m.physics = PhysicsEngine::kBullet;
  } else {
    r.fail("physics", "must be \"planar\" or \"bullet\", got \"" + engine + "\"");
  }
  {
    TomlReader t = r.table("planar");
    m.planar_substeps = positive_int(t, "substeps");
    m.planar_iterations = positive_int(t, "iterations");
    m.planar_tolerance = t.positive("tolerance");
    t.finish();
  }
  {
    TomlReader t = r.table("bullet");
    m.bullet_substeps = positive_int(t, "substeps");
    m.bullet_margin = t.positive("margin");
    t.finish();
  }
  {
    TomlReader t = r.table("body");
    m.radius = t.positive("radius");
    m.height = t.positive("height");
    m.mass = t.positive("mass");
    m.friction = t.non_negative("friction");
    m.restitution = t.probability("restitution");
    m.wheel_separation = t.positive("wheel_separation");
    m.max_wheel_speed = t.positive("max_wheel_speed");
    m.max_force = t.positive("max_force");
    m.max_torque = t.positive("max_torque");
    t.finish();
  }
  {
    TomlReader t = r.table("wheels");
    m.wheel_noise = t.non_negative("noise_sd");
    t.finish();
  }
  {
    TomlReader t = r.table("proximity");
    m.prox_ring_radius = t.positive("ring_radius");
    m.prox_range = t.positive("range");
    const auto rays = t.fixed<8>("ray_angles_deg");
    const auto reported = t.fixed<8>("reported_angles_pi_over");
    for (int i = 0; i < 8; ++i) {
      m.prox_ray_angles[i] = rays[i] * kPi / 180.0;
      m.prox_ray_dirs[i] = unit(m.prox_ray_angles[i]);
      if (reported[i] <= 0.0) t.fail("reported_angles_pi_over", "every divisor must be > 0");
      m.sensor_angles[i] = wrap_signed(kPi / reported[i]);
      m.sensor_dirs[i] = unit(m.sensor_angles[i]);
    }
    m.prox_response = t.fixed<3>("response");
    m.prox_noise = t.non_negative("noise");
    t.finish();
  }
  {
    TomlReader t = r.table("light");
    m.light_decay = t.positive("decay");
    m.light_cutoff = t.positive("cutoff");
    m.light_noise = t.non_negative("noise");
    t.finish();
  }
  {
    TomlReader t = r.table("ground");
    m.ground_offsets = {point(t, "left"), point(t, "centre"), point(t, "right")};
    m.ground_noise = t.non_negative("noise");
    t.finish();
  }
  {
    TomlReader t = r.table("range_and_bearing");
    m.rab_height = t.positive("height");
    m.rab_range = t.positive("range");
    m.rab_loss = t.probability("loss");
    m.rab_range_offset = t.number("range_offset_cm");
    t.finish();
  }
  {
    TomlReader t = r.table("reference_model");
    m.dao_light_threshold = t.non_negative("light_threshold");
    m.dao_ground_window = positive_int(t, "ground_window");
    m.dao_ground_votes = static_cast<int>(t.integer("ground_votes"));
    if (m.dao_ground_votes < 0 || m.dao_ground_votes >= 3 * m.dao_ground_window)
      t.fail("ground_votes", "must be in [0, 3 x ground_window)");
    m.dao_black_below = t.probability("black_below");
    m.dao_white_above = t.probability("white_above");
    m.dao_message_steps = positive_int(t, "message_steps");
    m.dao_proximity_cap = t.positive("proximity_cap");
    t.finish();
  }
  r.finish();
  if (m.prox_ring_radius < m.radius)
    r.fail("proximity.ring_radius", "must be >= body.radius");
  return m;
}

std::string reference_model_path() {
  return std::string(AUTOMODE_SOURCE_DIR) + "/sim/models/reference.toml";
}

Model reference_model() { return load_model(reference_model_path()); }

}  // namespace automode::sim
