#pragma once
// evostick::Perceptron: EvoStick's control software (docs/evostick.md), a perceptron with
// 24 inputs plus a bias and two logistic outputs that drive the wheels. It reads the robot
// data layer (sim::RobotData) like the PFSM modules do, so both methods see the same robot.
#include <array>

#include "evostick/genome.hpp"
#include "sim/controller.hpp"
#include "sim/geometry.hpp"
#include "sim/model.hpp"
#include "sim/robot_data.hpp"

namespace automode::evostick {

// Input i of the network (i = 0..24):
//   0-7    raw proximity readings, in the sensor order of sim::Readings;
//   8-15   raw light readings;
//   16-18  the left, centre and right raw ground readings, each mapped to the nearest of
//          0, 0.5, 1 (ground_level);
//   19     z̃(n) = 1 - 2 / (1 + e^n), n the distinct neighbours heard this step;
//   20-23  max(0, A·u_k) for u_k the unit vector at (2k+1)·π/4 (45°, 135°, 225°, 315°),
//          A the data layer's attraction vector with α = 1 rescaled to length
//          2 / (1 + e^-|A|) - 1 (attraction_inputs);
//   24     the bias, 1.
using Inputs = std::array<double, kInputs>;

// The nearest of 0, 0.5 and 1 to a ground reading in [0, 1] (0.25 maps to 0.5, 0.75 to 1).
double ground_level(double reading);
// z̃(n) = 1 - 2 / (1 + e^n): 0 for no neighbour, towards 1 for many.
double neighbour_input(int neighbours);
// Inputs 20-23 for the attraction vector `attraction` (robot frame, as RobotData gives it).
std::array<double, 4> attraction_inputs(const sim::Vec2& attraction);
// All 25 inputs from the data layer after its update for this step.
Inputs encode_inputs(const sim::RobotData& data);

// The standard logistic 1 / (1 + e^-x).
double logistic(double x);
// The wheel speeds (m/s) for `inputs`: output o = logistic(Σ_i w[o·25 + i]·x_i), wheel o =
// max_speed·(2·o - 1), so in [-max_speed, max_speed]; o = 0 left, 1 right.
sim::Wheels network_wheels(const Genome& weights, const Inputs& inputs, double max_speed);

class Perceptron final : public sim::Controller {
 public:
  // `weights` is copied; `model` (its v̄ and data-layer numbers) must outlive the controller.
  Perceptron(const Genome& weights, const sim::Model& model);

  void reset(sim::Rng& rng) override;
  sim::Wheels step(const sim::Readings& readings, sim::Rng& rng) override;

  const sim::RobotData& data() const { return data_; }
  // The inputs of the last step.
  const Inputs& inputs() const { return inputs_; }

 private:
  Genome weights_;
  sim::RobotData data_;
  double max_speed_;
  Inputs inputs_{};
};

// A factory that gives every robot its own Perceptron with `weights` (copied in).
sim::ControllerFactory perceptron_factory(const Genome& weights);

}  // namespace automode::evostick
