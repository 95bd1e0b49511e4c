#include "evostick/perceptron.hpp"

#include <algorithm>
#include <cmath>
#include <memory>

namespace automode::evostick {

double ground_level(double reading) {
  if (reading < 0.25) return 0.0;
  if (reading < 0.75) return 0.5;
  return 1.0;
}

double neighbour_input(int neighbours) {
  return 1.0 - 2.0 / (1.0 + std::exp(static_cast<double>(neighbours)));
}

std::array<double, 4> attraction_inputs(const sim::Vec2& attraction) {
  std::array<double, 4> out{};
  const double length = attraction.norm();
  if (length <= 0.0) return out;
  const sim::Vec2 v = attraction * ((2.0 / (1.0 + std::exp(-length)) - 1.0) / length);
  for (int k = 0; k < 4; ++k) {
    const double angle = (2.0 * k + 1.0) * sim::kPi / 4.0;
    out[static_cast<std::size_t>(k)] = std::max(0.0, v.dot(sim::unit(angle)));
  }
  return out;
}

Inputs encode_inputs(const sim::RobotData& data) {
  const sim::Readings& r = data.readings();
  Inputs x{};
  for (std::size_t i = 0; i < 8; ++i) {
    x[i] = r.proximity[i];
    x[8 + i] = r.light[i];
  }
  for (std::size_t k = 0; k < 3; ++k) x[16 + k] = ground_level(r.ground[k]);
  x[19] = neighbour_input(data.neighbours());
  const std::array<double, 4> a = attraction_inputs(data.attraction(1.0));
  for (std::size_t k = 0; k < 4; ++k) x[20 + k] = a[k];
  x[24] = 1.0;
  return x;
}

double logistic(double x) { return 1.0 / (1.0 + std::exp(-x)); }

sim::Wheels network_wheels(const Genome& w, const Inputs& x, double max_speed) {
  std::array<double, kOutputs> out{};
  for (std::size_t o = 0; o < kOutputs; ++o) {
    double sum = 0.0;
    for (std::size_t i = 0; i < kInputs; ++i) sum += w[o * kInputs + i] * x[i];
    out[o] = logistic(sum);
  }
  return {max_speed * (2.0 * out[0] - 1.0), max_speed * (2.0 * out[1] - 1.0)};
}

Perceptron::Perceptron(const Genome& weights, const sim::Model& model)
    : weights_(weights), data_(model), max_speed_(model.max_wheel_speed) {}

void Perceptron::reset(sim::Rng&) {
  data_.reset();
  inputs_ = {};
}

sim::Wheels Perceptron::step(const sim::Readings& readings, sim::Rng&) {
  data_.update(readings);
  inputs_ = encode_inputs(data_);
  return network_wheels(weights_, inputs_, max_speed_);
}

sim::ControllerFactory perceptron_factory(const Genome& weights) {
  return [weights](int, const sim::Model& model) {
    return std::make_unique<Perceptron>(weights, model);
  };
}

}  // namespace automode::evostick
