#include "sim/model.hpp"

#include "base/files.hpp"
#include "base/numbers.hpp"
#include "sim/toml_reader.hpp"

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

// [lo, hi] with lo <= hi, optionally within [min, max]; `scale` converts units (degrees).
UniformRange uniform_range(TomlReader& r, std::string_view key, double min, double max,
                           double scale = 1.0) {
  const auto a = r.fixed<2>(key);
  if (a[0] > a[1]) r.fail(key, "must be [lo, hi] with lo <= hi");
  if (a[0] < min || a[1] > max)
    r.fail(key, "must lie within [" + base::shortest(min) + ", " + base::shortest(max) + "]");
  return {a[0] * scale, a[1] * scale};
}

// "product" (nullopt) or a number >= 0 (<= 1 for a restitution).
std::optional<double> product_or_number(TomlReader& r, std::string_view key, double max) {
  const toml::node* n = r.node(key);
  if (n == nullptr) r.fail(key, "missing");
  if (const auto* s = n->as_string()) {
    if (s->get() != "product")
      r.fail(key, "must be \"product\" or a number, got \"" + s->get() + "\"");
    return std::nullopt;
  }
  const double v = r.number(key);
  if (v < 0.0 || v > max) r.fail(key, "must be in [0, " + base::shortest(max) + "]");
  return v;
}

DistortionSpec distortion(TomlReader& parent, std::string_view key) {
  TomlReader t = parent.table(key);
  DistortionSpec d;
  const std::string shape = t.string("shape");
  using Shape = DistortionSpec::Shape;
  using Factor = DistortionSpec::Factor;
  if (shape == "none") {
    d.shape = Shape::kNone;
  } else if (shape == "convex") {
    d.shape = Shape::kConvex;
  } else if (shape == "concave") {
    d.shape = Shape::kConcave;
  } else if (shape == "either") {
    d.shape = Shape::kEither;
  } else {
    t.fail("shape",
           "must be \"none\", \"convex\", \"concave\" or \"either\", got \"" + shape + "\"");
  }
  d.alpha = t.probability("alpha");
  const std::string factor = t.string("factor");
  if (factor == "fixed") {
    d.factor = Factor::kFixed;
  } else if (factor == "robot") {
    d.factor = Factor::kRobot;
  } else if (factor == "own") {
    d.factor = Factor::kOwn;
  } else {
    t.fail("factor", "must be \"fixed\", \"robot\" or \"own\", got \"" + factor + "\"");
  }
  d.power = t.positive("power");
  t.finish();
  return d;
}

double substep_of(const Model& m) {
  return m.control_step /
         (m.physics == PhysicsEngine::kBullet ? m.bullet_substeps : m.planar_substeps);
}

}  // namespace

Model load_model(const std::string& path) {
  const toml::table root = parse_toml_file_inheriting(path);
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
    m.planar_robot_friction = t.non_negative("robot_friction");
    m.planar_wall_friction = t.non_negative("wall_friction");
    t.finish();
  }
  {
    TomlReader t = r.table("bullet");
    m.bullet_substeps = positive_int(t, "substeps");
    m.bullet_margin = t.positive("margin");
    m.bullet_robot_friction = product_or_number(t, "robot_friction", 1000.0);
    m.bullet_robot_restitution = product_or_number(t, "robot_restitution", 1.0);
    m.bullet_restitution_threshold = t.non_negative("restitution_threshold");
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
    m.motor_lag = t.non_negative("motor_lag");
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
    for (const auto& row : t.rows("loss_by_distance", 2)) {
      if (row[0] < 0.0) t.fail("loss_by_distance", "distances must be >= 0");
      if (row[1] < 0.0 || row[1] > 1.0)
        t.fail("loss_by_distance", "probabilities must be in [0, 1]");
      if (!m.rab_loss_by_distance.empty() && !(row[0] > m.rab_loss_by_distance.back()[0]))
        t.fail("loss_by_distance", "distances must increase");
      m.rab_loss_by_distance.push_back({row[0], row[1]});
    }
    if (m.rab_loss_by_distance.size() == 1)
      t.fail("loss_by_distance", "needs at least 2 points (or none)");
    m.rab_bearing_noise = t.non_negative("bearing_noise_sd_deg") * kPi / 180.0;
    const double limit = t.positive("bearing_noise_limit_deg");
    if (limit > 180.0) t.fail("bearing_noise_limit_deg", "must be in (0, 180]");
    m.rab_bearing_noise_limit = limit * kPi / 180.0;
    m.rab_position_noise = t.non_negative("position_noise_sd");
    {
      TomlReader e = t.table("empirical_range_noise");
      RangeNoiseModel& rn = m.rab_range_noise;
      rn.enabled = e.boolean("enabled");
      for (const auto& row : e.rows("table", 3)) {
        if (!rn.table.empty() && !(row[0] > rn.table.back()[0]))
          e.fail("table", "distances must increase");
        if (row[2] < 0.0) e.fail("table", "sigmas must be >= 0");
        rn.table.push_back({row[0], row[1], row[2]});
      }
      if (rn.table.size() < 2) e.fail("table", "needs at least 2 rows");
      const auto ab = e.fixed<2>("power_to_range");
      rn.a = ab[0];
      rn.b = ab[1];
      e.finish();
    }
    t.finish();
  }
  {
    TomlReader t = r.table("reference_model");
    m.dao_light_threshold = t.non_negative("light_threshold");
    m.dao_ground_window = positive_int(t, "ground_window");
    // Checked before the cast: 2^32 + 1 would otherwise become 1 and pass.
    const long long votes = t.integer("ground_votes");
    if (votes < 0 || votes >= 3LL * m.dao_ground_window)
      t.fail("ground_votes", "must be in [0, 3 x ground_window)");
    m.dao_ground_votes = static_cast<int>(votes);
    m.dao_black_below = t.probability("black_below");
    m.dao_white_above = t.probability("white_above");
    m.dao_message_steps = positive_int(t, "message_steps");
    m.dao_proximity_cap = t.positive("proximity_cap");
    t.finish();
  }
  {
    TomlReader t = r.table("perturbation");
    PerturbationSpec& p = m.perturbation;
    const double big = 1e6;
    p.wheel_gain_left = uniform_range(t, "wheel_gain_left", 0.0, big);
    p.wheel_gain_right = uniform_range(t, "wheel_gain_right", 0.0, big);
    p.proximity_gain = uniform_range(t, "proximity_gain", 0.0, big);
    p.proximity_offset = uniform_range(t, "proximity_offset", -1.0, 1.0);
    p.light_gain = uniform_range(t, "light_gain", 0.0, big);
    p.light_offset = uniform_range(t, "light_offset", -1.0, 1.0);
    p.ground_gain = uniform_range(t, "ground_gain", 0.0, big);
    p.ground_offset = uniform_range(t, "ground_offset", -1.0, 1.0);
    p.rab_range_gain = uniform_range(t, "rab_range_gain", 0.0, big);
    p.rab_bearing_offset = uniform_range(t, "rab_bearing_offset_deg", -180.0, 180.0, kPi / 180.0);
    p.rab_loss_offset = uniform_range(t, "rab_loss_offset", -1.0, 1.0);
    p.wheel_distortion = distortion(t, "wheel_distortion");
    p.proximity_distortion = distortion(t, "proximity_distortion");
    p.rab_range_distortion = distortion(t, "rab_range_distortion");
    t.finish();
  }
  r.finish();
  if (m.motor_lag > 0.0 && m.motor_lag < substep_of(m))
    r.fail("wheels.motor_lag", "must be 0 (off) or >= the physics substep, " +
                                   base::shortest(substep_of(m)) + " s for this engine");
  // Bullet combines per-body coefficients by product (sim/bullet_physics.cpp): a zero
  // robot-robot value would zero the robot-wall one too.
  if (m.bullet_robot_friction == 0.0 && m.friction > 0.0)
    r.fail("bullet.robot_friction", "must be > 0 while body.friction > 0");
  if (m.bullet_robot_restitution == 0.0 && m.restitution > 0.0)
    r.fail("bullet.robot_restitution", "must be > 0 while body.restitution > 0");
  if (m.prox_ring_radius < m.radius)
    r.fail("proximity.ring_radius", "must be >= body.radius");
  return m;
}

std::string reference_model_path() { return base::data_dir() + "/sim/models/reference.toml"; }

Model reference_model() { return load_model(reference_model_path()); }

}  // namespace automode::sim
