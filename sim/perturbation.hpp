#pragma once
// Per-robot fixed perturbations of pseudo-reality models (docs/pseudo-reality.md): the values
// one robot draws once per run from its own perturbation stream (Rng::for_stream(seed,
// StreamKind::kPerturbation, robot)), and the distortion maps they use. The specification
// of what to draw is Model::perturbation (sim/models/reference.toml, [perturbation]).
#include <array>

#include "sim/model.hpp"
#include "sim/rng.hpp"

namespace automode::sim {

// One drawn distortion map; alpha 0 is the identity.
struct Distortion {
  double alpha = 0.0;  // in [0, 1]
  bool concave = false;
};

// y = (1 - a) x + a x^2 for x >= 0 (a in [0, 1]); maps [0, 1] onto itself.
double convex_map(double x, double a);
// The inverse of convex_map for y >= 0: x = 2y / ((1 - a) + sqrt((1 - a)^2 + 4 a y)), the
// root ((a - 1) + sqrt(...)) / (2a) written without cancellation (and equal to y at a = 0).
double concave_map(double y, double a);
// The map applied to |x| / ceiling, the sign of x kept: ceiling · f(|x| / ceiling).
double distort(double x, const Distortion& d, double ceiling);

// One robot's values for a run. Defaults are the identity.
struct Perturbation {
  double factor = 0.0;                         // the shared factor r (0 when not drawn)
  std::array<double, 2> wheel_gain{1.0, 1.0};  // left, right
  std::array<Distortion, 2> wheel_map{};
  std::array<double, 8> proximity_gain{1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0};
  std::array<double, 8> proximity_offset{};
  std::array<Distortion, 8> proximity_map{};
  std::array<double, 8> light_gain{1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0};
  std::array<double, 8> light_offset{};
  std::array<double, 3> ground_gain{1.0, 1.0, 1.0};  // left, centre, right
  std::array<double, 3> ground_offset{};
  double rab_range_gain = 1.0;
  double rab_bearing_offset = 0.0;  // rad
  double rab_loss_offset = 0.0;
  Distortion rab_range_map;
};

// Draws one robot's values, in this fixed order, each value only if its range is not a
// single point ([x, x] gives x and draws nothing) and each map only if it is on (else the
// identity, no draw):
//   1. the shared factor r ~ U(0, 1), if a map that is on has factor "robot";
//   2. wheel gains: left, right;
//   3. wheel maps, left then right: each its coin (shape "either"), then its u (factor "own");
//   4. per proximity sensor 0..7: gain, offset, map coin, map u;
//   5. per light sensor 0..7: gain, offset;
//   6. per ground sensor (left, centre, right): gain, offset;
//   7. range and bearing: range gain, bearing offset, loss offset, range map coin, map u.
// A coin is one uniform() < 0.5 (heads: concave); a range is lo + (hi - lo) uniform().
Perturbation draw_perturbation(const PerturbationSpec& spec, Rng& rng);

// Which device perturbations a spec switches on (some robot may differ from the
// identity); the world skips every computation of a switch that is off.
struct PerturbationSwitches {
  bool wheel_map = false, wheel_gain = false;
  bool proximity_map = false, proximity_affine = false;
  bool light_affine = false, ground_affine = false;
  bool rab_range_map = false, rab_range_gain = false, rab_bearing_offset = false,
       rab_loss_offset = false;
  bool any() const {
    return wheel_map || wheel_gain || proximity_map || proximity_affine || light_affine ||
           ground_affine || rab_range_map || rab_range_gain || rab_bearing_offset ||
           rab_loss_offset;
  }
};
PerturbationSwitches switches_of(const PerturbationSpec& spec);

}  // namespace automode::sim
