#pragma once
// Factories of the six Vanilla behaviours (docs/modules.md). Parameters
// arrive in registry order and already validated.
#include <memory>
#include <span>

#include "fsm/registry.hpp"

namespace automode::fsm {

std::unique_ptr<Behaviour> make_exploration(std::span<const double> p, const sim::Model& m);
std::unique_ptr<Behaviour> make_stop(std::span<const double> p, const sim::Model& m);
std::unique_ptr<Behaviour> make_phototaxis(std::span<const double> p, const sim::Model& m);
std::unique_ptr<Behaviour> make_anti_phototaxis(std::span<const double> p, const sim::Model& m);
std::unique_ptr<Behaviour> make_attraction(std::span<const double> p, const sim::Model& m);
std::unique_ptr<Behaviour> make_repulsion(std::span<const double> p, const sim::Model& m);

}  // namespace automode::fsm
