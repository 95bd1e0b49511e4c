// Per-robot fixed perturbations (docs/pseudo-reality.md, sim/perturbation.hpp): the distortion
// maps, the draws (reproducible from the seed, distinct between robots, none for a fixed or
// identity value) and which switches a spec turns on.
#include "sim/perturbation.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <vector>

#include "sim/world.hpp"
#include "tests/support/scenes.hpp"

namespace automode::sim {
namespace {

using Shape = DistortionSpec::Shape;
using Factor = DistortionSpec::Factor;

TEST(DistortionMap, ConvexIsTheFormula) {
  for (double a : {0.0, 0.1, 0.3, 0.5, 1.0}) {
    for (double x : {0.0, 0.1, 0.25, 0.5, 0.9, 1.0}) {
      EXPECT_DOUBLE_EQ(convex_map(x, a), (1.0 - a) * x + a * x * x) << "a " << a << " x " << x;
    }
    // Ends fixed, below the diagonal inside.
    EXPECT_DOUBLE_EQ(convex_map(0.0, a), 0.0);
    EXPECT_DOUBLE_EQ(convex_map(1.0, a), 1.0);
    if (a > 0.0) {
      EXPECT_LT(convex_map(0.5, a), 0.5);
    }
  }
  EXPECT_DOUBLE_EQ(convex_map(0.5, 0.3), 0.425);
}

TEST(DistortionMap, ConcaveIsTheInverseOfConvex) {
  for (double a : {0.0, 1e-9, 0.1, 0.3, 0.5, 0.99, 1.0}) {
    for (double y : {0.0, 1e-6, 0.1, 0.25, 0.5, 0.9, 1.0}) {
      const double x = concave_map(y, a);
      EXPECT_NEAR(convex_map(x, a), y, 1e-14) << "a " << a << " y " << y;
      if (a >= 0.1) {  // the textbook root of a x^2 + (1 - a) x - y = 0 (cancels for small a)
        const double root =
            ((a - 1.0) + std::sqrt((1.0 - a) * (1.0 - a) + 4.0 * a * y)) / (2.0 * a);
        EXPECT_NEAR(x, root, 1e-14) << "a " << a << " y " << y;
      }
    }
    EXPECT_DOUBLE_EQ(concave_map(1.0, a), 1.0);
  }
  EXPECT_DOUBLE_EQ(concave_map(0.25, 1.0), 0.5);   // a = 1: sqrt
  EXPECT_DOUBLE_EQ(concave_map(0.37, 0.0), 0.37);  // a = 0: identity
  EXPECT_GT(concave_map(0.5, 0.3), 0.5);
}

TEST(DistortionMap, DistortKeepsTheSignAndScalesByTheCeiling) {
  const Distortion convex{0.5, false}, concave{0.5, true}, none{};
  const double vbar = 0.12;
  EXPECT_DOUBLE_EQ(distort(0.06, convex, vbar), vbar * convex_map(0.5, 0.5));
  EXPECT_DOUBLE_EQ(distort(-0.06, convex, vbar), -vbar * convex_map(0.5, 0.5));
  EXPECT_DOUBLE_EQ(distort(-0.03, concave, vbar), -vbar * concave_map(0.25, 0.5));
  EXPECT_DOUBLE_EQ(distort(23.0, convex, 100.0), 100.0 * convex_map(0.23, 0.5));
  EXPECT_EQ(distort(0.0, convex, vbar), 0.0);
  EXPECT_EQ(distort(0.0, concave, vbar), 0.0);
  for (double x : {-0.12, -0.05, 0.0, 0.07, 0.12}) EXPECT_EQ(distort(x, none, vbar), x);
}

PerturbationSpec spec_of(const char* file) {
  return load_model(testing::source_path(std::string("sim/models/pseudo-reality/") + file))
      .perturbation;
}

TEST(PerturbationDraw, IdentityAndFixedValuesDrawNothing) {
  PerturbationSpec fixed;
  fixed.wheel_gain_left = {1.1, 1.1};
  fixed.proximity_offset = {0.03, 0.03};
  fixed.rab_bearing_offset = {0.2, 0.2};
  fixed.wheel_distortion = {Shape::kConvex, 0.4, Factor::kFixed, 1.0};
  fixed.proximity_distortion = {Shape::kEither, 0.0, Factor::kOwn, 2.0};  // alpha 0: off
  for (const PerturbationSpec& spec : {PerturbationSpec{}, fixed}) {
    Rng rng(7, 3), fresh(7, 3);
    draw_perturbation(spec, rng);
    EXPECT_EQ(rng.next_u32(), fresh.next_u32());
  }
  Rng rng(7, 3);
  const Perturbation p = draw_perturbation(fixed, rng);
  EXPECT_EQ(p.wheel_gain[0], 1.1);
  EXPECT_EQ(p.wheel_gain[1], 1.0);
  for (double o : p.proximity_offset) EXPECT_EQ(o, 0.03);
  EXPECT_EQ(p.rab_bearing_offset, 0.2);
  for (const Distortion& d : p.wheel_map) {
    EXPECT_EQ(d.alpha, 0.4);
    EXPECT_FALSE(d.concave);
  }
  for (const Distortion& d : p.proximity_map) EXPECT_EQ(d.alpha, 0.0);
  EXPECT_FALSE(switches_of(PerturbationSpec{}).any());
  EXPECT_FALSE(switches_of(reference_model().perturbation).any());
}

TEST(PerturbationDraw, ValuesLieInTheirRanges) {
  const PerturbationSpec spec = spec_of("pr3-biases.toml");
  for (std::uint64_t robot = 0; robot < 50; ++robot) {
    Rng rng(11, robot);
    const Perturbation p = draw_perturbation(spec, rng);
    for (double g : p.wheel_gain) {
      EXPECT_GE(g, 0.92);
      EXPECT_LT(g, 1.08);
    }
    for (std::size_t k = 0; k < 8; ++k) {
      EXPECT_GE(p.proximity_gain[k], 0.7);
      EXPECT_LT(p.proximity_gain[k], 1.3);
      EXPECT_EQ(p.proximity_offset[k], 0.03);
      EXPECT_GE(p.light_gain[k], 0.7);
      EXPECT_LT(p.light_gain[k], 1.0);
      EXPECT_EQ(p.light_offset[k], 0.05);
    }
    for (std::size_t k = 0; k < 3; ++k) {
      EXPECT_EQ(p.ground_gain[k], 1.0);
      EXPECT_GE(p.ground_offset[k], -0.01);
      EXPECT_LT(p.ground_offset[k], 0.01);
    }
    EXPECT_GE(p.rab_range_gain, 0.9);
    EXPECT_LT(p.rab_range_gain, 1.2);
    EXPECT_GE(p.rab_bearing_offset, -10.0 * kPi / 180.0);
    EXPECT_LT(p.rab_bearing_offset, 10.0 * kPi / 180.0);
  }
}

TEST(PerturbationDraw, SharedFactorSetsTheWheelAndRangeMaps) {
  const PerturbationSpec spec = spec_of("pr2-distortions.toml");
  int concave_wheels = 0, differ_in_shape = 0, concave_sensors = 0;
  const int robots = 400;
  for (int robot = 0; robot < robots; ++robot) {
    Rng rng(5, static_cast<std::uint64_t>(robot));
    const Perturbation p = draw_perturbation(spec, rng);
    const double r = p.factor;
    ASSERT_GE(r, 0.0);
    ASSERT_LT(r, 1.0);
    // Both wheels alpha = 0.3 r^2, each its own coin; the range map alpha = r^2.
    for (const Distortion& d : p.wheel_map) {
      EXPECT_DOUBLE_EQ(d.alpha, 0.3 * r * r);
      concave_wheels += d.concave;
    }
    differ_in_shape += p.wheel_map[0].concave != p.wheel_map[1].concave;
    EXPECT_DOUBLE_EQ(p.rab_range_map.alpha, r * r);
    // Each proximity sensor its own alpha in [0, 1) and coin.
    std::set<double> alphas;
    for (const Distortion& d : p.proximity_map) {
      EXPECT_GE(d.alpha, 0.0);
      EXPECT_LT(d.alpha, 1.0);
      alphas.insert(d.alpha);
      concave_sensors += d.concave;
    }
    EXPECT_EQ(alphas.size(), 8u);
    EXPECT_GE(p.rab_loss_offset, 0.0);
    EXPECT_LT(p.rab_loss_offset, 0.05);
  }
  // Fair coins: 800 wheels, 3200 sensors (4.5 sd bounds).
  EXPECT_NEAR(concave_wheels, 400, 4.5 * std::sqrt(200.0));
  EXPECT_NEAR(differ_in_shape, 200, 4.5 * 10.0);
  EXPECT_NEAR(concave_sensors, 1600, 4.5 * std::sqrt(800.0));
}

TEST(PerturbationDraw, SwitchesFollowTheSpec) {
  const auto pr2 = switches_of(spec_of("pr2-distortions.toml"));
  EXPECT_TRUE(pr2.wheel_map && pr2.proximity_map && pr2.rab_range_map && pr2.rab_loss_offset);
  EXPECT_FALSE(pr2.wheel_gain || pr2.proximity_affine || pr2.light_affine || pr2.ground_affine ||
               pr2.rab_range_gain || pr2.rab_bearing_offset);
  const auto pr3 = switches_of(spec_of("pr3-biases.toml"));
  EXPECT_TRUE(pr3.wheel_gain && pr3.proximity_affine && pr3.light_affine && pr3.ground_affine &&
              pr3.rab_range_gain && pr3.rab_bearing_offset);
  EXPECT_FALSE(pr3.wheel_map || pr3.proximity_map || pr3.rab_range_map || pr3.rab_loss_offset);
  for (const char* file : {"pr1-noise.toml", "pr4-physics.toml", "pr5-rab.toml"})
    EXPECT_FALSE(switches_of(spec_of(file)).any()) << file;
}

// In a world: drawn once per robot at construction from the perturbation stream of the
// run's seed; the same seed gives the same values, robots and seeds differ.
TEST(PerturbationDraw, WorldDrawsReproduciblyPerRobot) {
  const Mission mission = testing::mission("aggregation");
  const Model model = load_model(testing::source_path("sim/models/pseudo-reality/pr3-biases.toml"));
  World a(mission, model, 99), b(mission, model, 99), c(mission, model, 100);
  std::set<double> gains;
  int same_as_other_seed = 0;
  for (int i = 0; i < a.robot_count(); ++i) {
    const Perturbation& pa = a.perturbation(i);
    const Perturbation& pb = b.perturbation(i);
    EXPECT_EQ(pa.wheel_gain, pb.wheel_gain);
    EXPECT_EQ(pa.proximity_gain, pb.proximity_gain);
    EXPECT_EQ(pa.light_gain, pb.light_gain);
    EXPECT_EQ(pa.ground_offset, pb.ground_offset);
    EXPECT_EQ(pa.rab_range_gain, pb.rab_range_gain);
    EXPECT_EQ(pa.rab_bearing_offset, pb.rab_bearing_offset);
    // Exactly the stream of robot i.
    Rng rng = Rng::for_stream(99, StreamKind::kPerturbation, i);
    EXPECT_EQ(pa.wheel_gain, draw_perturbation(model.perturbation, rng).wheel_gain);
    gains.insert(pa.wheel_gain[0]);
    same_as_other_seed += pa.wheel_gain == c.perturbation(i).wheel_gain;
  }
  EXPECT_EQ(gains.size(), static_cast<std::size_t>(a.robot_count()));
  EXPECT_EQ(same_as_other_seed, 0);
  // The reference model: every robot the identity.
  const Model reference = reference_model();
  World r(mission, reference, 99);
  for (int i = 0; i < r.robot_count(); ++i) {
    EXPECT_EQ(r.perturbation(i).wheel_gain, (std::array<double, 2>{1.0, 1.0}));
    EXPECT_EQ(r.perturbation(i).proximity_offset, (std::array<double, 8>{}));
  }
}

}  // namespace
}  // namespace automode::sim
