#pragma once
// Factories of the six Vanilla conditions (docs/modules.md).
#include <memory>
#include <span>

#include "fsm/registry.hpp"

namespace automode::fsm {

std::unique_ptr<Condition> make_black_floor(std::span<const double> p, const sim::Model& m);
std::unique_ptr<Condition> make_gray_floor(std::span<const double> p, const sim::Model& m);
std::unique_ptr<Condition> make_white_floor(std::span<const double> p, const sim::Model& m);
std::unique_ptr<Condition> make_neighbour_count(std::span<const double> p, const sim::Model& m);
std::unique_ptr<Condition> make_inverted_neighbour_count(std::span<const double> p,
                                                         const sim::Model& m);
std::unique_ptr<Condition> make_fixed_probability(std::span<const double> p, const sim::Model& m);

// z(n) = 1 / (1 + exp(eta (xi - n))), the neighbour-count probability.
double neighbour_probability(double xi, double eta, int n);

}  // namespace automode::fsm
