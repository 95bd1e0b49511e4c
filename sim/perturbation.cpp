#include "sim/perturbation.hpp"

#include <cmath>

namespace automode::sim {

double convex_map(double x, double a) { return (1.0 - a) * x + a * x * x; }

double concave_map(double y, double a) {
  if (!(y > 0.0)) return y;  // 0 (and a = 1, where the formula would be 0 / 0)
  const double b = 1.0 - a;
  return 2.0 * y / (b + std::sqrt(b * b + 4.0 * a * y));
}

double distort(double x, const Distortion& d, double ceiling) {
  if (d.alpha == 0.0) return x;
  const double m = std::abs(x) / ceiling;
  const double y = ceiling * (d.concave ? concave_map(m, d.alpha) : convex_map(m, d.alpha));
  return x < 0.0 ? -y : y;
}

namespace {

double draw(const UniformRange& r, Rng& rng) { return r.fixed() ? r.lo : rng.uniform(r.lo, r.hi); }

Distortion draw_map(const DistortionSpec& spec, double factor, Rng& rng) {
  using Shape = DistortionSpec::Shape;
  using Factor = DistortionSpec::Factor;
  Distortion d;
  if (!spec.on()) return d;
  d.concave = spec.shape == Shape::kEither ? rng.uniform() < 0.5 : spec.shape == Shape::kConcave;
  double u = 1.0;
  if (spec.factor == Factor::kRobot) u = factor;
  if (spec.factor == Factor::kOwn) u = rng.uniform();
  d.alpha = spec.factor == Factor::kFixed ? spec.alpha : spec.alpha * std::pow(u, spec.power);
  return d;
}

bool uses_factor(const DistortionSpec& d) {
  return d.on() && d.factor == DistortionSpec::Factor::kRobot;
}

}  // namespace

Perturbation draw_perturbation(const PerturbationSpec& spec, Rng& rng) {
  Perturbation p;
  if (uses_factor(spec.wheel_distortion) || uses_factor(spec.proximity_distortion) ||
      uses_factor(spec.rab_range_distortion))
    p.factor = rng.uniform();
  p.wheel_gain[0] = draw(spec.wheel_gain_left, rng);
  p.wheel_gain[1] = draw(spec.wheel_gain_right, rng);
  for (Distortion& d : p.wheel_map) d = draw_map(spec.wheel_distortion, p.factor, rng);
  for (std::size_t k = 0; k < 8; ++k) {
    p.proximity_gain[k] = draw(spec.proximity_gain, rng);
    p.proximity_offset[k] = draw(spec.proximity_offset, rng);
    p.proximity_map[k] = draw_map(spec.proximity_distortion, p.factor, rng);
  }
  for (std::size_t k = 0; k < 8; ++k) {
    p.light_gain[k] = draw(spec.light_gain, rng);
    p.light_offset[k] = draw(spec.light_offset, rng);
  }
  for (std::size_t k = 0; k < 3; ++k) {
    p.ground_gain[k] = draw(spec.ground_gain, rng);
    p.ground_offset[k] = draw(spec.ground_offset, rng);
  }
  p.rab_range_gain = draw(spec.rab_range_gain, rng);
  p.rab_bearing_offset = draw(spec.rab_bearing_offset, rng);
  p.rab_loss_offset = draw(spec.rab_loss_offset, rng);
  p.rab_range_map = draw_map(spec.rab_range_distortion, p.factor, rng);
  return p;
}

PerturbationSwitches switches_of(const PerturbationSpec& s) {
  PerturbationSwitches on;
  on.wheel_map = s.wheel_distortion.on();
  on.wheel_gain = !(s.wheel_gain_left.is(1.0) && s.wheel_gain_right.is(1.0));
  on.proximity_map = s.proximity_distortion.on();
  on.proximity_affine = !(s.proximity_gain.is(1.0) && s.proximity_offset.is(0.0));
  on.light_affine = !(s.light_gain.is(1.0) && s.light_offset.is(0.0));
  on.ground_affine = !(s.ground_gain.is(1.0) && s.ground_offset.is(0.0));
  on.rab_range_map = s.rab_range_distortion.on();
  on.rab_range_gain = !s.rab_range_gain.is(1.0);
  on.rab_bearing_offset = !s.rab_bearing_offset.is(0.0);
  on.rab_loss_offset = !s.rab_loss_offset.is(0.0);
  return on;
}

}  // namespace automode::sim
